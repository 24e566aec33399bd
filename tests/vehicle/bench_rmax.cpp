// Benchmarks of the RMAX-class model (Google Benchmark; not run by ctest). This file holds the
// BENCHMARK_MAIN of bench_vehicle.
//   bench_vehicle --benchmark_filter=Rmax --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "vehicle/rmax.h"
#include "vehicle/trim.h"

namespace ofn::vehicle {
namespace {

TrimResult forward_trim(const RmaxParams& p) {
  TrimRequest req;
  req.speed = 10.0;
  return trim_rmax(p, req);
}

// Right-hand side alone.
void BM_RmaxDerivatives(benchmark::State& state) {
  const RmaxParams p;
  const TrimResult t = forward_trim(p);
  RmaxInputs in;
  in.cmd = t.controls;
  in.available_power_W = p.rated_power_W;
  RmaxStateVector x = t.state, xd;
  for (auto _ : state) {
    benchmark::DoNotOptimize(x.data());
    rmax_derivatives(p, in, x.data(), xd.data(), nullptr);
    benchmark::DoNotOptimize(xd.data());
  }
}
BENCHMARK(BM_RmaxDerivatives);

// One dynamics step: new controls, ARKODE RK4 step (4 derivative evaluations), checks.
void BM_RmaxStep(benchmark::State& state) {
  const RmaxParams p;
  const TrimResult t = forward_trim(p);
  RmaxModel m(p);
  m.set_state_vector(t.state);
  int k = 0;
  for (auto _ : state) {
    RmaxControls c = t.controls;
    c.collective += 1e-4 * ((k++ & 1) ? 1 : -1);
    m.set_controls(c);
    benchmark::DoNotOptimize(m.integrate(0.01).ok);
    if ((k & 4095) == 0) m.set_state_vector(t.state);  // stay near trim
  }
}
BENCHMARK(BM_RmaxStep);

// One step in a slow descent (5 m/s forward, 1.5 m/s down): the main rotor is in the blended
// vortex-ring inflow region, the most expensive inflow path.
void BM_RmaxStepSlowDescent(benchmark::State& state) {
  const RmaxParams p;
  TrimRequest req;
  req.speed = 5.0;
  req.climb = -1.5;
  const TrimResult t = trim_rmax(p, req);
  RmaxModel m(p);
  m.set_state_vector(t.state);
  int k = 0;
  for (auto _ : state) {
    RmaxControls c = t.controls;
    c.collective += 1e-4 * ((k++ & 1) ? 1 : -1);
    m.set_controls(c);
    benchmark::DoNotOptimize(m.integrate(0.01).ok);
    if ((k & 4095) == 0) m.set_state_vector(t.state);
  }
  state.SetLabel(t.converged ? "trimmed" : "trim failed");
}
BENCHMARK(BM_RmaxStepSlowDescent);

// One step plus reading the full truth state (one more derivative evaluation).
void BM_RmaxStepAndState(benchmark::State& state) {
  const RmaxParams p;
  const TrimResult t = forward_trim(p);
  RmaxModel m(p);
  m.set_state_vector(t.state);
  int k = 0;
  for (auto _ : state) {
    RmaxControls c = t.controls;
    c.collective += 1e-4 * ((k++ & 1) ? 1 : -1);
    m.set_controls(c);
    benchmark::DoNotOptimize(m.integrate(0.01).ok);
    benchmark::DoNotOptimize(m.state().a_W.x());
    if ((k & 4095) == 0) m.set_state_vector(t.state);
  }
}
BENCHMARK(BM_RmaxStepAndState);

// 60 s of open-loop flight at the 0.01 s base step from the trimmed hover, controls held.
void BM_Rmax60sOpenLoop(benchmark::State& state) {
  const RmaxParams p;
  const TrimResult t = trim_rmax(p, TrimRequest{});
  RmaxModel m(p);
  for (auto _ : state) {
    m.set_state_vector(t.state);
    m.set_controls(t.controls);
    bool ok = true;
    for (int k = 0; k < 6000; ++k) {
      ok = m.integrate(0.01).ok && ok;
      benchmark::DoNotOptimize(m.state().p_W.z());
    }
    if (!ok) state.SkipWithError("step failed");
  }
  state.SetLabel("6000 steps, state() read every step");
}
BENCHMARK(BM_Rmax60sOpenLoop)->Unit(benchmark::kMillisecond);

// 60 s with Dryden turbulence on (turbulence update every step).
void BM_Rmax60sTurbulence(benchmark::State& state) {
  RmaxParams p;
  p.turbulence.enabled = true;
  p.turbulence.wind_speed_20ft = 7.7;
  const TrimResult t = trim_rmax(p, TrimRequest{});
  for (auto _ : state) {
    RmaxModel m(p, 1);
    m.set_state_vector(t.state);
    m.set_controls(t.controls);
    for (int k = 0; k < 6000; ++k) {
      benchmark::DoNotOptimize(m.integrate(0.01).ok);
      benchmark::DoNotOptimize(m.state().p_W.z());
    }
  }
}
BENCHMARK(BM_Rmax60sTurbulence)->Unit(benchmark::kMillisecond);

void BM_RmaxTrimForward(benchmark::State& state) {
  const RmaxParams p;
  for (auto _ : state) benchmark::DoNotOptimize(forward_trim(p).converged);
}
BENCHMARK(BM_RmaxTrimForward)->Unit(benchmark::kMicrosecond);

void BM_RmaxRotorSolve(benchmark::State& state) {
  const RotorParams r;
  double mu = 0.05;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mu);
    benchmark::DoNotOptimize(solve_rotor(r, 1.225, 89.0, 0.17, mu, 0.01).thrust);
  }
}
BENCHMARK(BM_RmaxRotorSolve);

// Slow descent: the vortex-ring inflow path (root-find on lambda_h), pure axial and blended.
void BM_RmaxRotorSolveDescent(benchmark::State& state) {
  const RotorParams r;
  double mu = state.range(0) * 1e-3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mu);
    benchmark::DoNotOptimize(solve_rotor(r, 1.225, 89.0, 0.17, mu, -0.03).thrust);
  }
}
BENCHMARK(BM_RmaxRotorSolveDescent)->Arg(0)->Arg(50);

}  // namespace
}  // namespace ofn::vehicle
BENCHMARK_MAIN();
