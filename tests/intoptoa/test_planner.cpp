#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "guidance/intoptoa/planner.h"
#include "test_maps.h"

namespace ofn::intoptoa {
namespace {

using testing::BumpMap;
using testing::FlatMap;

using testing::nav_from;

struct RunResult {
  double min_clearance = 1e9;
  double final_x = 0.0;
  int fallbacks = 0;
  std::vector<double> xs;
  SolverStats stats;
};

RunResult fly(const PlannerParams& pp, const HeightMap& map, int steps, double dt) {
  Planner planner(pp, {{0, 0, 10}, {400, 0, 10}});
  core::NavState nav;
  nav.p_W = {0, 0, 10};
  nav.v_W = {5, 0, 0};
  RunResult r;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    planner.step(k, t, nav, &map, {}, -1.0);
    const core::CommandSample c = planner.command(t + dt);
    if (c.valid) {
      nav = nav_from(c, t + dt);
    } else {
      // Before the first solution arrives (latency): the vehicle holds its velocity.
      EXPECT_LT(k, pp.latency_steps);
      nav.p_W += nav.v_W * dt;
      nav.t_s = t + dt;
    }
    r.min_clearance =
        std::min(r.min_clearance, nav.p_W.z() - map.sample(nav.p_W.x(), nav.p_W.y()).h);
    r.xs.push_back(nav.p_W.x());
  }
  for (const PlannerEvent& e : planner.events()) r.fallbacks += e.kind == "fallback";
  r.final_x = nav.p_W.x();
  r.stats = planner.stats();
  std::printf("solves %d failures %d median %.2f ms p95 %.2f max %.2f it %.1f ms/it %.3f\n",
              r.stats.solves, r.stats.failures, r.stats.median_ms, r.stats.p95_ms, r.stats.max_ms,
              r.stats.mean_iterations, r.stats.ms_per_iteration);
  return r;
}

// Every planner test runs with each solver backend.
class PlannerBackends : public ::testing::TestWithParam<SolverBackend> {};

TEST_P(PlannerBackends, FliesOverWallWithLatencyAndKeepsClearance) {
  BumpMap wall(25.0, 120.0, 0.0, 10.0, 1e4);
  PlannerParams pp;
  pp.backend = GetParam();
  pp.horizon.w_max = 4.0;
  pp.latency_steps = 1;
  const RunResult r = fly(pp, wall, 60, 0.5);  // 30 s at 2 Hz
  EXPECT_EQ(r.fallbacks, 0);
  EXPECT_EQ(r.stats.failures, 0);
  EXPECT_GT(r.stats.solves, 20);
  // Clearance 6 m; between collocation nodes up to 0.3 m less (see the solve tests).
  EXPECT_GT(r.min_clearance, 6.0 - 0.3);
  EXPECT_GT(r.final_x, 160.0);  // well past the wall
  EXPECT_GT(r.stats.median_ms, 0.0);
  EXPECT_GE(r.stats.max_ms, r.stats.p95_ms);
  EXPECT_GE(r.stats.p95_ms, r.stats.median_ms);
}

TEST_P(PlannerBackends, BlockingExecutionFreezesTheCommandWhileASolveIsPending) {
  // Latency 3 steps (1.5 s at 2 Hz): async flies the previous trajectory meanwhile, blocking
  // holds the command it had when the solve started (thesis Fig. 63, single-threaded).
  FlatMap ground(0.0);
  PlannerParams pp;
  pp.backend = GetParam();
  pp.latency_steps = 3;
  for (bool blocking : {false, true}) {
    pp.blocking = blocking;
    Planner planner(pp, {{0, 0, 10}, {400, 0, 10}});
    core::NavState nav;
    nav.p_W = {0, 0, 10};
    nav.v_W = {5, 0, 0};
    int frozen_steps = 0, moving_steps = 0;
    for (int k = 0; k < 12; ++k) {
      const double t = 0.5 * k;
      planner.step(k, t, nav, &ground, {}, -1.0);
      const core::CommandSample a = planner.command(t + 0.1), b = planner.command(t + 0.4);
      if (a.valid && b.valid) ((a.p_W - b.p_W).norm() == 0.0 ? frozen_steps : moving_steps)++;
      if (b.valid)
        nav = nav_from(planner.command(t + 0.5), t + 0.5);
      else
        nav.p_W += nav.v_W * 0.5;
    }
    if (blocking) {
      EXPECT_GT(frozen_steps, 4) << "the command did not freeze while solving";
    } else {
      EXPECT_EQ(frozen_steps, 0);
      EXPECT_GT(moving_steps, 6);
    }
  }
}

TEST_P(PlannerBackends, ThreadedSolvesRunBesideTheLoopAndFlyOverTheWall) {
  // Real-time mode: each solve in its own thread; the loop keeps flying the previous
  // trajectory. Steps are 0.5 s of simulated time, with a short wall-clock pause so that most
  // solves finish between steps (the result order is timing-dependent, so only the outcome is
  // checked).
  BumpMap wall(25.0, 120.0, 0.0, 10.0, 1e4);
  PlannerParams pp;
  pp.backend = GetParam();
  pp.horizon.w_max = 4.0;
  pp.threaded = true;
  Planner planner(pp, {{0, 0, 10}, {400, 0, 10}});
  core::NavState nav;
  nav.p_W = {0, 0, 10};
  nav.v_W = {5, 0, 0};
  double min_clearance = 1e9;
  bool saw_solving = false;
  for (int k = 0; k < 60; ++k) {
    const double t = 0.5 * k;
    planner.step(k, t, nav, &wall, {}, -1.0);
    saw_solving = saw_solving || planner.solving();
    for (int w = 0; w < 200 && planner.solving(); ++w)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const core::CommandSample c = planner.command(t + 0.5);
    if (c.valid) {
      nav = nav_from(c, t + 0.5);
    } else {
      nav.p_W += nav.v_W * 0.5;
    }
    min_clearance = std::min(min_clearance, nav.p_W.z() - wall.sample(nav.p_W.x(), 0).h);
  }
  EXPECT_TRUE(saw_solving);
  EXPECT_GT(planner.stats().solves, 20);
  EXPECT_EQ(planner.stats().failures, 0);
  EXPECT_GT(min_clearance, 6.0 - 0.3);
  EXPECT_GT(nav.p_W.x(), 160.0);
}

TEST_P(PlannerBackends, RunsAreDeterministic) {
  BumpMap wall(25.0, 120.0, 0.0, 10.0, 1e4);
  PlannerParams pp;
  pp.backend = GetParam();
  pp.horizon.w_max = 4.0;
  const RunResult a = fly(pp, wall, 20, 0.5);
  const RunResult b = fly(pp, wall, 20, 0.5);
  EXPECT_EQ(a.xs, b.xs);
}

TEST_P(PlannerBackends, FailingSolverFallsBackToHoverAndClimbs) {
  // max_iter = 1: every solve fails, no trajectory ever exists; the fallback decelerates to
  // hover at 1 m/s^2 and, being 4 m above a 10 m high plateau (clearance 6 m), climbs at 1 m/s to
  // 16 m.
  FlatMap plateau(10.0);
  PlannerParams pp;
  pp.backend = GetParam();
  pp.solver.max_iter = 1;
  pp.sqp.max_iterations = 1;
  pp.retry_cold = false;
  Planner planner(pp, {{0, 0, 14}, {400, 0, 14}});
  core::NavState nav;
  nav.p_W = {0, 0, 14};
  nav.v_W = {5, 0, 0};
  planner.step(0, 0.0, nav, &plateau, {}, -1.0);
  ASSERT_TRUE(planner.in_fallback());
  EXPECT_EQ(planner.stats().failures, 1);
  ASSERT_FALSE(planner.events().empty());
  EXPECT_EQ(planner.events().front().kind, "solve_failed");
  EXPECT_EQ(planner.events().back().kind, "fallback");
  const core::CommandSample c1 = planner.command(1.0);
  EXPECT_NEAR(c1.v_W.x(), 4.0, 1e-12);
  EXPECT_NEAR(c1.p_W.z(), 15.0, 1e-12);
  const core::CommandSample c10 = planner.command(10.0);
  EXPECT_NEAR(c10.v_W.norm(), 0.0, 1e-12);
  EXPECT_NEAR(c10.p_W.x(), 12.5, 1e-12);  // v^2 / (2 a)
  EXPECT_NEAR(c10.p_W.z(), 16.0, 1e-12);
}

TEST_P(PlannerBackends, FailedSolveKeepsPreviousTrajectory) {
  BumpMap wall(25.0, 120.0, 0.0, 10.0, 1e4);
  PlannerParams pp;
  pp.backend = GetParam();
  pp.latency_steps = 0;
  Planner planner(pp, {{0, 0, 10}, {400, 0, 10}});
  core::NavState nav;
  nav.p_W = {0, 0, 10};
  nav.v_W = {5, 0, 0};
  planner.step(0, 0.0, nav, &wall, {}, -1.0);
  ASSERT_TRUE(planner.active().valid());
  const double t_end = planner.active().t_end();
  // A NaN state makes the next solve fail; the previous trajectory stays active.
  core::NavState bad = nav;
  bad.p_W.x() = NAN;
  planner.step(1, 0.5, bad, &wall, {}, -1.0);
  EXPECT_EQ(planner.stats().failures, 1);
  EXPECT_FALSE(planner.in_fallback());
  EXPECT_DOUBLE_EQ(planner.active().t_end(), t_end);
  EXPECT_TRUE(planner.command(1.0).valid);
}

INSTANTIATE_TEST_SUITE_P(Backends, PlannerBackends,
                         ::testing::Values(SolverBackend::kIpopt, SolverBackend::kSqp),
                         [](const ::testing::TestParamInfo<SolverBackend>& i) {
                           return std::string(to_string(i.param));
                         });

}  // namespace
}  // namespace ofn::intoptoa
