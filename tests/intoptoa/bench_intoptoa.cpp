// bench_intoptoa: horizon solve times (cold / warm, exact / limited-memory Hessian) and a
// receding-horizon loop over a wall. Counters: iterations per solve, ms per iteration, and for
// the loop the median / p95 / max solve time (thread CPU time) and failures.
//   build-opt/tests/intoptoa/bench_intoptoa --benchmark_min_time=0.1
#include <benchmark/benchmark.h>

#include <vector>

#include "guidance/intoptoa/horizon_problem.h"
#include "guidance/intoptoa/ipopt/ipopt_solver.h"
#include "guidance/intoptoa/planner.h"
#include "guidance/intoptoa/trajectory.h"
#include "test_maps.h"

namespace ofn::intoptoa {
namespace {

using testing::BumpMap;

HorizonInput wall_input(const HeightMap* map) {
  HorizonInput in;
  in.p0_G = {0.0, 0.0, 10.0};
  in.v0_G = {5.0, 0.0, 0.0};
  in.target_G = {300.0, 0.0, 10.0};
  in.x_final_G = 100.0;
  in.map = map;
  return in;
}

// state.range(0): 1 = exact Hessian, 0 = limited memory; range(1): 0 cold, 1 warm (shifted).
void BM_WallSolve(benchmark::State& state) {
  BumpMap wall(25.0, 60.0, 0.0, 10.0, 1e4);
  HorizonParams p;
  p.w_max = 4.0;
  HorizonProblem prob(p);
  prob.set_input(wall_input(&wall));
  SolverOptions o;
  o.exact_hessian = state.range(0) == 1;
  o.max_iter = 500;
  IpoptSolver solver(o);
  std::vector<double> x0 = prob.straight_guess();
  if (state.range(1) == 1) {
    // Warm: the previous step's solution, 0.5 s earlier, shifted to the state it predicts now.
    const SolveResult first = solver.solve(prob, x0);
    const Trajectory prev = make_trajectory(prob, first.x, 0.0);
    const TrajectorySample s = prev.sample(0.5);
    HorizonInput in = wall_input(&wall);
    in.p0_G = s.p_W;
    in.v0_G = s.v_W;
    in.a0_G = s.a_W;
    in.x_final_G = s.p_W.x() + 100.0;
    prob.set_input(in);
    x0 = shifted_guess(prob, prev, 0.5);
  }
  long iters = 0, solves = 0, fails = 0;
  double cpu = 0.0;
  for (auto _ : state) {
    const SolveResult r = solver.solve(prob, x0);
    iters += r.iterations;
    cpu += r.cpu_time_s;
    fails += !r.usable();
    ++solves;
  }
  state.counters["iterations"] = static_cast<double>(iters) / solves;
  state.counters["ms_per_iter"] = iters ? 1e3 * cpu / iters : 0.0;
  state.counters["failures"] = static_cast<double>(fails);
}
BENCHMARK(BM_WallSolve)
    ->ArgNames({"exact", "warm"})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Unit(benchmark::kMillisecond);

// A 30 s receding-horizon flight over a 25 m wall at 2 Hz with perfect tracking, one solve per
// step; range(0): initial guess 0 straight, 1 shifted; range(1): exact Hessian 1 / L-BFGS 0;
// range(2): backend 0 Ipopt, 1 the SQP (always the exact Hessian).
void BM_RecedingHorizonLoop(benchmark::State& state) {
  BumpMap wall(25.0, 120.0, 0.0, 10.0, 1e4);
  PlannerParams pp;
  pp.horizon.w_max = 4.0;
  pp.guess = state.range(0) == 1 ? GuessKind::kShifted : GuessKind::kStraight;
  pp.solver.exact_hessian = state.range(1) == 1;
  pp.solver.max_iter = 500;
  pp.backend = state.range(2) == 1 ? SolverBackend::kSqp : SolverBackend::kIpopt;
  SolverStats stats;
  for (auto _ : state) {
    Planner planner(pp, {{0, 0, 10}, {400, 0, 10}});
    core::NavState nav;
    nav.p_W = {0, 0, 10};
    nav.v_W = {5, 0, 0};
    for (int k = 0; k < 60; ++k) {
      const double t = 0.5 * k;
      planner.step(k, t, nav, &wall, {}, -1.0);
      const core::CommandSample c = planner.command(t + 0.5);
      if (c.valid) {
        nav.p_W = c.p_W;
        nav.v_W = c.v_W;
        nav.a_W = c.a_W;
      } else {
        nav.p_W += 0.5 * nav.v_W;
      }
    }
    stats = planner.stats();
  }
  state.counters["solves"] = stats.solves;
  state.counters["failures"] = stats.failures;
  state.counters["median_ms"] = stats.median_ms;
  state.counters["p95_ms"] = stats.p95_ms;
  state.counters["max_ms"] = stats.max_ms;
  state.counters["iterations"] = stats.mean_iterations;
  state.counters["ms_per_iter"] = stats.ms_per_iteration;
}
BENCHMARK(BM_RecedingHorizonLoop)
    ->ArgNames({"shifted", "exact", "sqp"})
    ->Args({0, 1, 0})
    ->Args({1, 1, 0})
    ->Args({0, 0, 0})
    ->Args({0, 1, 1})
    ->Args({1, 1, 1})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ofn::intoptoa

BENCHMARK_MAIN();
