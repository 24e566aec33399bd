// Two SQP solves at once in one process: each thread its own HorizonProblem and SqpSolver (the SQP
// has no global state and takes no lock). Run by the TSan job (label tsan); the results must equal
// those of the same solves one after the other.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "../intoptoa/test_maps.h"
#include "guidance/intoptoa/horizon_problem.h"
#include "guidance/intoptoa/planner.h"
#include "guidance/sqp/sqp_solver.h"

namespace ofn::sqp {
namespace {

std::vector<std::vector<double>> solve_series(double wall_x) {
  intoptoa::testing::BumpMap wall(25.0, wall_x, 0.0, 10.0, 1e4);
  intoptoa::HorizonParams p;
  p.w_max = 4.0;
  intoptoa::HorizonProblem prob(p);
  SqpSolver solver;
  std::vector<std::vector<double>> out;
  for (int k = 0; k < 8; ++k) {
    intoptoa::HorizonInput in;
    in.p0_G = {2.0 * k, 0.0, 10.0};
    in.v0_G = {5.0, 0.0, 0.0};
    in.target_G = {300.0, 0.0, 10.0};
    in.x_final_G = 100.0 + 2.0 * k;
    in.map = &wall;
    prob.set_input(in);
    const SqpResult r = solver.solve(prob, prob.straight_guess());
    EXPECT_TRUE(r.solved()) << to_string(r.status);
    out.push_back(r.x);
  }
  return out;
}

TEST(SqpParallel, TwoSolvesAtOnceGiveTheSequentialResults) {
  const auto a_seq = solve_series(60.0), b_seq = solve_series(70.0);
  std::vector<std::vector<double>> a_par, b_par;
  std::thread ta([&] { a_par = solve_series(60.0); });
  std::thread tb([&] { b_par = solve_series(70.0); });
  ta.join();
  tb.join();
  EXPECT_EQ(a_par, a_seq);
  EXPECT_EQ(b_par, b_seq);
}

}  // namespace
}  // namespace ofn::sqp

namespace ofn::intoptoa {
namespace {

// The plug-in's real-time mode: each planner solves in its own thread (std::async) with the SQP;
// two such planners at once in one process (as `ofnsim bench --jobs 2 --realtime` would have).
TEST(SqpParallel, TwoThreadedPlannersSolveAtOnce) {
  auto fly = [](double wall_x, int* solves, int* failures) {
    testing::BumpMap wall(25.0, wall_x, 0.0, 10.0, 1e4);
    PlannerParams pp;
    pp.backend = SolverBackend::kSqp;
    pp.horizon.w_max = 4.0;
    pp.threaded = true;
    Planner planner(pp, {{0, 0, 10}, {400, 0, 10}});
    core::NavState nav;
    nav.p_W = {0, 0, 10};
    nav.v_W = {5, 0, 0};
    for (int k = 0; k < 30; ++k) {
      const double t = 0.5 * k;
      planner.step(k, t, nav, &wall, {}, -1.0);
      planner.wait_idle();
      const core::CommandSample c = planner.command(t + 0.5);
      if (c.valid) {
        nav.p_W = c.p_W;
        nav.v_W = c.v_W;
        nav.a_W = c.a_W;
      } else {
        nav.p_W += 0.5 * nav.v_W;
      }
    }
    planner.wait_idle();
    *solves = planner.stats().solves;
    *failures = planner.stats().failures;
  };
  int sa = 0, fa = 0, sb = 0, fb = 0;
  std::thread ta([&] { fly(90.0, &sa, &fa); });
  std::thread tb([&] { fly(110.0, &sb, &fb); });
  ta.join();
  tb.join();
  EXPECT_GT(sa, 10);
  EXPECT_GT(sb, 10);
  EXPECT_EQ(fa, 0);
  EXPECT_EQ(fb, 0);
}

}  // namespace
}  // namespace ofn::intoptoa
