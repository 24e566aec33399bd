// Benchmarks of the adaptive controller: one update, and 60 s of closed-loop flight (RMAX model
// + controller, no sensors, h = 0.01 s, controller every step).
#include <cstdio>
#include <cstdlib>

#include <benchmark/benchmark.h>

#include "vehicle/rmax_vehicle.h"

using namespace ofn;
using namespace ofn::vehicle;

namespace {

core::CommandSample cmd_at(double t) {
  core::CommandSample c;
  c.p_W = Eigen::Vector3d(5.0 * t, 2.0 * std::sin(0.3 * t), 30.0);
  c.v_W = Eigen::Vector3d(5.0, 0.6 * std::cos(0.3 * t), 0.0);
  c.valid = true;
  return c;
}

// A failed step ends the benchmark: its timings would be of a broken flight.
void must(const core::Status& s) {
  if (!s.ok) {
    std::fprintf(stderr, "bench_controller: %s\n", s.what.c_str());
    std::abort();
  }
}

void BM_ControllerUpdate(benchmark::State& st) {
  RmaxVehicleConfig cfg;
  RmaxVehicle v(cfg, 1);
  InitialCondition ic;
  ic.p_W = Eigen::Vector3d(0, 0, 30);
  must(v.reset(ic));
  // Fly 2 s so the network is away from zero, then time updates on a fixed navigation state.
  for (int k = 0; k < 200; ++k) {
    must(v.control(k * 0.01, cmd_at(k * 0.01), v.truth_nav()));
    must(v.integrate(0.01));
  }
  const core::NavState nav = v.truth_nav();
  AdaptiveController& c = v.controller();
  RmaxControls out;
  PowerSensing sensed;
  sensed.rotor_speed_rad_s = v.rmax().state().rotor_speed_rad_s;
  double t = 2.0;
  for (auto _ : st) {
    t += 0.01;
    auto s = c.update(t, cmd_at(t), nav, false, sensed, 15000.0, out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_ControllerUpdate);

void BM_ClosedLoop60s(benchmark::State& st) {
  RmaxVehicleConfig cfg;
  RmaxVehicle v(cfg, 1);
  InitialCondition ic;
  ic.p_W = Eigen::Vector3d(0, 0, 30);
  for (auto _ : st) {
    must(v.reset(ic));
    for (int k = 0; k < 6000; ++k) {
      const double t = k * 0.01;
      must(v.control(t, cmd_at(t), v.truth_nav()));
      must(v.integrate(0.01));
    }
    benchmark::DoNotOptimize(v.state().p_W);
  }
  st.counters["x_realtime"] =
      benchmark::Counter(60.0 * st.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ClosedLoop60s)->Unit(benchmark::kMillisecond);

}  // namespace
