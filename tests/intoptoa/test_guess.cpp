// The initial guesses of the horizon solves (issue 19): the global path time-parametrised at the
// mission speed, the line lifted over the map, the planner's choice of guess source and its
// counts, V_tL (Eq. 86) and the latency that follows a solve's iterations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "guidance/intoptoa/horizon_problem.h"
#include "guidance/intoptoa/ipopt/ipopt_solver.h"
#include "guidance/intoptoa/perception/global_path.h"
#include "guidance/intoptoa/planner.h"
#include "guidance/intoptoa/trajectory.h"
#include "test_maps.h"

namespace ofn::intoptoa {
namespace {

using testing::BumpMap;
using testing::FlatMap;

HorizonParams bench_like() {
  HorizonParams p;
  p.u_max = 3.0;
  p.speed_max = 3.4;
  p.speed_max_horizontal = 3.0;
  p.v_min = -3.0;
  p.v_max = 3.0;
  p.w_min = -1.5;
  p.w_max = 1.5;
  p.accel_max = {0.5, 0.5, 0.5};
  p.clearance = 6.0;
  return p;
}

HorizonInput input_at(double x0, double v0, double x_f, const HeightMap* map) {
  HorizonInput in;
  in.p0_G = {x0, 0.0, 10.0};
  in.v0_G = {v0, 0.0, 0.0};
  in.target_G = {x_f + 50.0, 0.0, 10.0};
  in.x_final_G = x_f;
  in.map = map;
  return in;
}

TEST(TimedPathGuess, FollowsThePathAtTheCruiseSpeedAndClimbsAtTheRateLimit) {
  HorizonProblem prob(bench_like());
  prob.set_input(input_at(0.0, 3.0, 60.0, nullptr));
  // Level to x = 20, a climb of 10 m over 20 m, level at 20 m beyond.
  const std::vector<Eigen::Vector3d> path{{0, 0, 10}, {20, 0, 10}, {40, 0, 20}, {90, 0, 20}};
  const std::vector<double> x = timed_path_guess(prob, path, 0.0);
  ASSERT_EQ(static_cast<int>(x.size()), prob.num_variables());
  const Trajectory g = make_trajectory(prob, x, 0.0, YawPolicy{});
  // Time: 20 m level at 3 m/s, the 22.4 m climb no faster than 1.5 m/s up (3.35 m/s along it
  // would climb at 1.5 m/s: capped by the cruise speed 3 m/s, i.e. 1.34 m/s up), 20 m level.
  const double expect = 20.0 / 3.0 + std::hypot(20.0, 10.0) / 3.0 + 20.0 / 3.0;
  EXPECT_NEAR(g.duration(), expect, 0.05 * expect);
  // Samples near the path: level at 10 m before x = 15, at 20 m after x = 45.
  for (double t = 0.0; t <= g.duration(); t += 0.25) {
    const Eigen::Vector3d p = g.sample(t).p_W;
    if (p.x() < 15.0) {
      EXPECT_NEAR(p.z(), 10.0, 1.0) << "t " << t;
    }
    if (p.x() > 45.0 && p.x() < 58.0) {
      EXPECT_NEAR(p.z(), 20.0, 1.0) << "t " << t;
    }
    EXPECT_NEAR(p.y(), 0.0, 0.5);
  }
  // A slower climb limit stretches the climb: 10 m at 0.5 m/s takes at least 20 s.
  HorizonInput in = prob.input();
  in.w_max = 0.5;
  prob.set_input(in);
  const Trajectory slow = make_trajectory(prob, timed_path_guess(prob, path, 0.0), 0.0, {});
  EXPECT_GT(slow.duration(), 40.0 / 3.0 + 20.0 - 1.0);
}

TEST(TimedPathGuess, StartsFromRestAndEndsAtRestOnTheGoal) {
  HorizonProblem prob(bench_like());
  HorizonInput in = input_at(0.0, 0.0, 40.0, nullptr);
  in.terminal_rest = true;
  prob.set_input(in);
  const std::vector<Eigen::Vector3d> path{{0, 0, 10}, {40, 0, 10}};
  const Trajectory g = make_trajectory(prob, timed_path_guess(prob, path, 0.0), 0.0, {});
  // Accelerating at 0.4 m/s^2 (0.8 of the limit) to 3 m/s, cruising, braking to rest:
  // 40 / 3 + 3 / 0.4 = 20.8 s.
  EXPECT_NEAR(g.duration(), 40.0 / 3.0 + 3.0 / 0.4, 1.0);
  EXPECT_LT(g.sample(0.5).v_W.norm(), 0.6);
  EXPECT_LT(g.sample(g.t_end()).v_W.norm(), 0.3);
}

TEST(TimedPathGuess, IsEmptyWithoutAPathReachingTheHorizon) {
  HorizonProblem prob(bench_like());
  prob.set_input(input_at(0.0, 3.0, 60.0, nullptr));
  EXPECT_TRUE(timed_path_guess(prob, {}, 0.0).empty());
  EXPECT_TRUE(timed_path_guess(prob, {{0, 0, 10}, {30, 0, 10}}, 0.0).empty());    // ends short
  EXPECT_TRUE(timed_path_guess(prob, {{-20, 0, 10}, {-5, 0, 10}}, 0.0).empty());  // behind
  EXPECT_FALSE(timed_path_guess(prob, {{0, 0, 10}, {80, 0, 10}}, 0.0).empty());
}

TEST(LiftedGuess, ClearsTheMapBeneathTheLineAndEqualsTheStraightGuessOverOpenGround) {
  HorizonProblem prob(bench_like());
  BumpMap wall(20.0, 40.0, 0.0, 5.0, 1e4);
  prob.set_input(input_at(0.0, 3.0, 80.0, &wall));
  const Trajectory lifted = make_trajectory(prob, lifted_guess(prob), 0.0, {});
  const Trajectory straight = make_trajectory(prob, prob.straight_guess(), 0.0, {});
  double lifted_min = 1e9, straight_min = 1e9;
  for (double t = 0.0; t <= lifted.duration(); t += 0.1) {
    const Eigen::Vector3d p = lifted.sample(t).p_W;
    if (std::abs(p.x() - 40.0) < 3.0)
      lifted_min = std::min(lifted_min, p.z() - wall.sample(p.x(), 0).h);
  }
  for (double t = 0.0; t <= straight.duration(); t += 0.1) {
    const Eigen::Vector3d p = straight.sample(t).p_W;
    if (std::abs(p.x() - 40.0) < 3.0)
      straight_min = std::min(straight_min, p.z() - wall.sample(p.x(), 0).h);
  }
  EXPECT_LT(straight_min, 0.0);      // the level line goes through the wall
  EXPECT_GT(lifted_min, 6.0 - 1.5);  // the lifted one clears it (fit error of 14 coefficients)
  // The climb of 26 m at 1.5 m/s takes at least 17 s: the guess is stretched.
  EXPECT_GT(lifted.duration(), 26.0 / 1.5);
  FlatMap ground(0.0);
  prob.set_input(input_at(0.0, 3.0, 80.0, &ground));
  EXPECT_EQ(lifted_guess(prob), prob.straight_guess());
}

// A start below the raised line (inside the clearance of an obstacle just ahead, from hover):
// the guess climbs from the start's height at about the climb limit with little horizontal
// progress until it is high enough, instead of jumping to the raised height between two samples
// (the uniform timing before session 36 rose 7.9 m in 0.094 s at gen11_boxes's start). The fit
// of the samples does not hold the start's zero climb rate, so the first second keeps a
// transient (measured: w 3.2 m/s and |a| 6.4 m/s^2 at t = 0, gone by 1 s).
TEST(LiftedGuess, FromAStartBelowTheClearanceClimbsAtTheRateLimitWithoutAJump) {
  HorizonProblem prob(bench_like());
  BumpMap hill(15.0, 10.0, 0.0, 8.0, 1e4);  // h(0) = 6.9 m: the start at 10 m is 2.9 m low
  prob.set_input(input_at(0.0, 0.0, 60.0, &hill));
  ASSERT_LT(10.0, hill.sample(0, 0).h + 6.0);
  const Trajectory g = make_trajectory(prob, lifted_guess(prob), 0.0, {});
  double w_max = 0.0, a_max = 0.0, a_start = 0.0, clear_min = 1e9, z_at_1m = 0.0;
  for (double t = 0.0; t <= g.duration(); t += 0.05) {
    const TrajectorySample q = g.sample(t);
    if (t < 1.0) {
      a_start = std::max(a_start, q.a_W.norm());
    } else {
      w_max = std::max(w_max, q.v_W.z());
      a_max = std::max(a_max, q.a_W.norm());
    }
    if (q.p_W.x() < 1.0) z_at_1m = std::max(z_at_1m, q.p_W.z());
    if (q.p_W.x() > 5.0) clear_min = std::min(clear_min, q.p_W.z() - hill.sample(q.p_W.x(), 0).h);
  }
  EXPECT_LT(a_start, 10.0);
  EXPECT_LT(w_max, 1.5 * 1.3);  // the climb limit, within the fit's error (measured 1.87 m/s)
  EXPECT_LT(a_max, 1.5);        // measured 1.49 m/s^2: close to this bound
  EXPECT_GT(z_at_1m, 16.0);     // 6 m of the climb within the first metre (measured 17.0 m)
  EXPECT_GT(clear_min, 6.0 - 1.5);
  // About 11 m of climb to 21 m at 1.5 m/s: the guess takes at least 7 s.
  EXPECT_GT(g.duration(), 11.0 / 1.5);
}

// The saturation logic widens a laterally saturated cuboid (extends_lateral); the global path
// then goes over it and the guess built from that path climbs over it (thesis §6.3: "assume a
// bigger obstacle" in the initial solution).
TEST(TimedPathGuess, SaturatedWallWidenedInTheGlobalPathPutsTheGuessOverIt) {
  perception::Cuboid wall;
  wall.center_W = {50.0, 12.0};  // a 20 m tall wall, its seen part off to the side of the line
  wall.half_size = {1.0, 15.0};
  wall.z_min = 0.0;
  wall.z_max = 20.0;
  perception::GlobalPathParams gp;
  gp.objective = perception::PathObjective::kShortest;
  HorizonProblem prob(bench_like());
  prob.set_input(input_at(0.0, 3.0, 100.0, nullptr));
  auto peak_and_side = [&](bool saturated) {
    perception::Cuboid c = wall;
    c.extends_lateral = saturated;
    const perception::GlobalPath path =
        perception::plan_global_path({0, 0, 10}, {150, 0, 10}, 0.0, {c}, gp);
    EXPECT_NE(path.status, perception::PathStatus::kNoPath);
    const Trajectory g =
        make_trajectory(prob, timed_path_guess(prob, path.waypoints_W, 0.0), 0.0, {});
    double z = 0.0, y = 0.0;
    for (double t = 0.0; t <= g.duration(); t += 0.1) {
      const Eigen::Vector3d p = g.sample(t).p_W;
      if (std::abs(p.x() - 50.0) < 2.0) {
        z = std::max(z, p.z());
        y = std::max(y, std::abs(p.y()));
      }
    }
    return std::pair<double, double>{z, y};
  };
  const auto [z_seen, y_seen] = peak_and_side(false);
  const auto [z_sat, y_sat] = peak_and_side(true);
  EXPECT_LT(z_seen, 20.0);  // round the seen part, low
  EXPECT_GT(y_seen, 3.0);
  EXPECT_GT(z_sat, 20.0 + 3.0);  // over the widened wall (at its seen centre, y = 12 m)
  EXPECT_LT(y_sat, 27.0);
}

using testing::nav_from;

TEST(PlannerGuess, GlobalPathFirstThenShiftedThenLiftedAndTheCountsSaySo) {
  BumpMap wall(20.0, 120.0, 0.0, 10.0, 1e4);
  PlannerParams pp;  // defaults: initial_guess path
  ASSERT_EQ(pp.guess, GuessKind::kPath);
  pp.horizon.w_max = 4.0;
  pp.latency_steps = 0;
  Planner planner(pp, {{0, 0, 10}, {400, 0, 10}});
  core::NavState nav;
  nav.p_W = {0, 0, 10};
  nav.v_W = {5, 0, 0};
  const std::vector<Eigen::Vector3d> path{{0, 0, 10}, {100, 0, 36}, {140, 0, 36}, {400, 0, 10}};
  auto accepted = [&](GuessSource g) {
    return planner.stats().accepted_by_guess[static_cast<int>(g)];
  };
  // No path and no previous trajectory: the lifted line.
  planner.step(0, 0.0, nav, &wall, {}, -1.0);
  EXPECT_EQ(accepted(GuessSource::kLifted), 1);
  // A previous trajectory, no path: shifted.
  nav = nav_from(planner.command(0.5), 0.5);
  planner.step(1, 0.5, nav, &wall, {}, -1.0);
  EXPECT_EQ(accepted(GuessSource::kShifted), 1);
  // A global path: it is the guess.
  nav = nav_from(planner.command(1.0), 1.0);
  planner.step(2, 1.0, nav, &wall, path, -1.0);
  EXPECT_EQ(accepted(GuessSource::kPath), 1);
  EXPECT_EQ(planner.stats().solves, 3);
  EXPECT_EQ(accepted(GuessSource::kStraight), 0);
  // initial_guess straight: always the level line.
  pp.guess = GuessKind::kStraight;
  Planner straight(pp, {{0, 0, 10}, {400, 0, 10}});
  straight.step(0, 0.0, nav, &wall, path, -1.0);
  EXPECT_EQ(straight.stats().accepted_by_guess[static_cast<int>(GuessSource::kStraight)], 1);
}

TEST(PlannerGuess, AGuessUnderTheSurfaceGoesAfterOneThatIsNot) {
  // A global path planned before the wall was seen runs through it at the start's height. With
  // screen_guesses (the default) the lifted line, which clears it, starts the solve and no retry
  // is needed; without, the path's guess starts it.
  BumpMap wall(20.0, 60.0, 0.0, 10.0, 1e4);
  const std::vector<Eigen::Vector3d> stale{{0, 0, 10}, {400, 0, 10}};
  core::NavState nav;
  nav.p_W = {0, 0, 10};
  nav.v_W = {5, 0, 0};
  const auto first_solve = [&](bool screen) {
    PlannerParams pp;
    pp.horizon.w_max = 4.0;
    pp.latency_steps = 0;
    pp.screen_guesses = screen;
    Planner planner(pp, {{0, 0, 10}, {400, 0, 10}});
    planner.step(0, 0.0, nav, &wall, stale, -1.0);
    return planner.stats();
  };
  const SolverStats on = first_solve(true);
  EXPECT_EQ(on.guesses_screened, 1);
  EXPECT_EQ(on.accepted_by_guess[static_cast<int>(GuessSource::kLifted)], 1);
  EXPECT_EQ(on.retries, 0);
  const SolverStats off = first_solve(false);
  EXPECT_EQ(off.guesses_screened, 0);
  EXPECT_EQ(off.accepted_by_guess[static_cast<int>(GuessSource::kPath)] + off.retries, 1);
  // Over open ground nothing is screened: the path stays first.
  FlatMap ground(0.0);
  PlannerParams pp;
  pp.latency_steps = 0;
  Planner open(pp, {{0, 0, 10}, {400, 0, 10}});
  open.step(0, 0.0, nav, &ground, stale, -1.0);
  EXPECT_EQ(open.stats().guesses_screened, 0);
  EXPECT_EQ(open.stats().accepted_by_guess[static_cast<int>(GuessSource::kPath)], 1);
}

TEST(PlannerGuess, FliesOverTheWallFromTheGlobalPathGuess) {
  BumpMap wall(25.0, 120.0, 0.0, 10.0, 1e4);
  PlannerParams pp;
  pp.horizon.w_max = 4.0;
  pp.latency_steps = 1;
  Planner planner(pp, {{0, 0, 10}, {400, 0, 10}});
  core::NavState nav;
  nav.p_W = {0, 0, 10};
  nav.v_W = {5, 0, 0};
  double min_clear = 1e9;
  for (int k = 0; k < 60; ++k) {
    const double t = 0.5 * k;
    // A global path over the wall from the current position, as perception's every second.
    const std::vector<Eigen::Vector3d> path{nav.p_W, {95, 0, 33}, {145, 0, 33}, {400, 0, 10}};
    planner.step(k, t, nav, &wall, nav.p_W.x() < 95 ? path : std::vector<Eigen::Vector3d>{}, -1.0);
    const core::CommandSample c = planner.command(t + 0.5);
    if (c.valid) {
      nav = nav_from(c, t + 0.5);
    } else {
      nav.p_W += nav.v_W * 0.5;
    }
    min_clear = std::min(min_clear, nav.p_W.z() - wall.sample(nav.p_W.x(), 0).h);
  }
  EXPECT_GT(nav.p_W.x(), 140.0);
  EXPECT_GT(min_clear, 6.0 - 0.3);
  EXPECT_EQ(planner.stats().failures, 0);
  EXPECT_GT(planner.stats().accepted_by_guess[static_cast<int>(GuessSource::kPath)], 10);
}

TEST(TravelSpeedMin, BoundsTheSpeedFromItsNodeOnAndIsReleasedAtRest) {
  HorizonProblem prob(bench_like());
  // A 14 m bump 25 m ahead: climbing 10 m at 1.5 m/s over it makes the free optimum slow
  // down in front of it.
  BumpMap ground(14.0, 25.0, 0.0, 4.0, 1e4);
  HorizonInput in = input_at(0.0, 3.0, 60.0, &ground);
  prob.set_input(in);
  SolverOptions o;
  IpoptSolver solver(o);
  auto min_speed_after = [&](double t0) {
    const SolveResult r = solver.solve(prob, prob.straight_guess());
    EXPECT_TRUE(r.usable()) << to_string(r.status);
    const Trajectory tr = make_trajectory(prob, r.x, 0.0, {});
    double m = 1e9;
    for (double t = t0; t <= tr.duration(); t += 0.05) m = std::min(m, tr.sample(t).v_W.norm());
    return m;
  };
  const double free_min = min_speed_after(0.0);
  std::printf("free optimum: min speed %.3f m/s\n", free_min);
  EXPECT_LT(free_min, 2.9 - 0.1);
  in.speed_min = 2.9;
  in.speed_min_node = 1;
  prob.set_input(in);
  std::vector<double> lo(prob.num_constraints()), hi(prob.num_constraints());
  prob.constraint_bounds(lo.data(), hi.data());
  int bounded = 0;
  for (int r = 0; r < prob.num_constraints(); ++r) {
    if (prob.rows()[r].kind != RowKind::kSpeedSq) continue;
    EXPECT_DOUBLE_EQ(lo[r], 2.9 * 2.9);
    EXPECT_DOUBLE_EQ(hi[r], 3.4 * 3.4);
    ++bounded;
  }
  EXPECT_EQ(bounded, prob.num_nodes() - 1);
  EXPECT_GT(min_speed_after(0.0), 2.9 - 0.05);  // between nodes within 2 %
  // From node 10 on only.
  in.speed_min_node = 10;
  prob.set_input(in);
  prob.constraint_bounds(lo.data(), hi.data());
  for (int r = 0; r < prob.num_constraints(); ++r) {
    if (prob.rows()[r].kind != RowKind::kSpeedSq) continue;
    EXPECT_EQ(lo[r] > 0.0, prob.rows()[r].node >= 10);
  }
}

TEST(TravelSpeedMin, PlannerAppliesItOnceReachableAndReleasesItAtTheGoal) {
  FlatMap ground(0.0);
  PlannerParams pp;
  pp.horizon = bench_like();
  pp.travel_speed_min = 2.5;
  pp.latency_steps = 0;
  Planner planner(pp, {{0, 0, 10}, {300, 0, 10}});
  core::NavState nav;
  nav.p_W = {0, 0, 10};
  nav.v_W = {3, 0, 0};
  planner.step(0, 0.0, nav, &ground, {}, -1.0);
  EXPECT_DOUBLE_EQ(planner.last_input().speed_min, 2.5);
  EXPECT_EQ(planner.last_input().speed_min_node, 1);  // at speed already: from node 1 (+1 s)
  // From rest: only from the node the vehicle can reach 2.5 m/s at (0.25 m/s^2 -> 10 s + 1 s).
  Planner from_rest(pp, {{0, 0, 10}, {300, 0, 10}});
  nav.v_W = {0, 0, 0};
  from_rest.step(0, 0.0, nav, &ground, {}, -1.0);
  EXPECT_DOUBLE_EQ(from_rest.last_input().speed_min, 2.5);
  EXPECT_GT(from_rest.last_input().speed_min_node, 5);
  // Near the goal the horizon ends at rest: released.
  Planner near_goal(pp, {{0, 0, 10}, {300, 0, 10}});
  nav.p_W = {280, 0, 10};
  nav.v_W = {3, 0, 0};
  near_goal.step(0, 0.0, nav, &ground, {}, -1.0);
  EXPECT_TRUE(near_goal.last_input().terminal_rest);
  EXPECT_LT(near_goal.last_input().speed_min, 0.0);
}

TEST(PlannerLatency, FollowsTheSolveIterationsRoundedUpToGuidanceSteps) {
  FlatMap ground(0.0);
  PlannerParams pp;
  pp.latency_steps = 1;
  pp.latency_per_iteration = 0.01;  // 10 ms per iteration, 0.1 s steps: iterations / 10 steps
  pp.period_s = 0.1;
  Planner planner(pp, {{0, 0, 10}, {400, 0, 10}});
  core::NavState nav;
  nav.p_W = {0, 0, 10};
  nav.v_W = {5, 0, 0};
  planner.step(0, 0.0, nav, &ground, {}, -1.0);
  ASSERT_EQ(planner.stats().solves, 1);
  const int it = static_cast<int>(std::lround(planner.stats().mean_iterations));
  const int expect = std::max(1, (it + 9) / 10);
  int became_active = -1, solves_before = -1;
  for (int k = 1; k <= 50 && became_active < 0; ++k) {
    solves_before = planner.stats().solves;
    planner.step(k, 0.1 * k, nav, &ground, {}, -1.0);
    if (planner.activations() > 0) became_active = k;
  }
  EXPECT_EQ(became_active, expect) << it << " iterations";
  EXPECT_EQ(solves_before, 1);  // no new solve while one is pending
}

}  // namespace
}  // namespace ofn::intoptoa

namespace ofn::intoptoa {
namespace {

// Clearance between the nodes (issue 19 item 5): over a narrow bump (sigma 3 m, node spacing
// ~3 m) the solution with rows at the 30 nodes only dips below the clearance between them; with
// clearance points between the nodes the fine-grid check finds (much) less.
TEST(ClearanceBetweenNodes, RowsAtTheMidpointsReduceTheDipBetweenNodes) {
  testing::BumpMap bump(12.0, 45.0, 0.0, 3.0, 1e4);
  auto dip = [&](int subdivisions) {
    HorizonParams p = bench_like();
    p.clearance_subdivisions = subdivisions;
    HorizonProblem prob(p);
    EXPECT_EQ(prob.num_points(), 30 + 29 * subdivisions);
    prob.set_input(input_at(0.0, 3.0, 90.0, &bump));
    IpoptSolver solver(SolverOptions{});
    const SolveResult r = solver.solve(prob, lifted_guess(prob));
    EXPECT_TRUE(r.usable()) << to_string(r.status);
    const Trajectory tr = make_trajectory(prob, r.x, 0.0, {});
    const FeasibilityReport f = check_feasibility(tr, p, prob.input(), 3000);
    std::printf("subdivisions %d: clearance violated by %.3f m between nodes\n", subdivisions,
                f.clearance_m);
    return f.clearance_m;
  };
  const double nodes_only = dip(0);
  const double midpoints = dip(1);
  const double thirds = dip(3);
  EXPECT_GT(nodes_only, 0.05);  // the case this is for: a real dip at the nodes-only rows
  EXPECT_LT(midpoints, nodes_only);
  EXPECT_LT(thirds, 0.5 * nodes_only);
  EXPECT_LT(thirds, 0.05);
}

}  // namespace
}  // namespace ofn::intoptoa

namespace ofn::intoptoa {
namespace {

// A trajectory planned on an older map is not flown on when every solve since has failed
// (found on a generated scene, issue 19: the vehicle flew its first trajectory into a box seen
// after it, every later solve failing). After max_plan_age the planner falls back.
std::vector<PlannerEvent> fly_into_a_map_it_cannot_solve(double max_plan_age) {
  FlatMap ground(0.0);
  BumpMap tower(500.0, 10.0, 0.0, 200.0, 200.0);  // seen at t = 1 s: the vehicle deep inside
  PlannerParams pp;
  pp.latency_steps = 0;
  pp.max_plan_age = max_plan_age;
  Planner planner(pp, {{0, 0, 10}, {400, 0, 10}});
  core::NavState nav;
  nav.p_W = {0, 0, 10};
  nav.v_W = {3, 0, 0};
  // To tick 7: one step past the fallback's tick (6). Each step's solves all fail, which is
  // what makes a step slow (every guess to its iteration limit).
  for (int k = 0; k <= 7; ++k) {
    const double t = 0.5 * k;
    planner.step(k, t, nav, k < 2 ? static_cast<const HeightMap*>(&ground) : &tower, {}, -1.0);
    const core::CommandSample c = planner.command(t + 0.5);
    if (c.valid) nav = nav_from(c, t + 0.5);
  }
  EXPECT_GE(planner.stats().solves, 3);
  EXPECT_EQ(planner.stats().failures, planner.stats().solves - 2) << "only the first two solve";
  return planner.events();
}

TEST(PlannerFallback, EverySolveFailingForMaxPlanAgeEndsTheOldTrajectory) {
  const auto ev = fly_into_a_map_it_cannot_solve(2.0);
  const auto it = std::find_if(ev.begin(), ev.end(), [](const PlannerEvent& e) {
    return e.kind == "fallback" && e.detail.find("every solve failed") != std::string::npos;
  });
  ASSERT_NE(it, ev.end());
  // The last good trajectory was planned at t = 0.5 s (tick 1): the fallback starts at the
  // first step more than 2 s later, t = 3 s (tick 6).
  EXPECT_EQ(it->tick, 6);
}

TEST(PlannerFallback, MaxPlanAgeZeroKeepsTheOldBehaviour) {
  const auto ev = fly_into_a_map_it_cannot_solve(0.0);
  for (const auto& e : ev)
    EXPECT_EQ(e.detail.find("every solve failed"), std::string::npos) << e.detail;
}

}  // namespace
}  // namespace ofn::intoptoa
