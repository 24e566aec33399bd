// Offline time-optimal baseline: derivatives, closed-form free-space time, a wall it goes over,
// and the independent check catching infeasible trajectories.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/config.h"
#include "guidance/baseline/baseline_problem.h"
#include "guidance/baseline/baseline_solver.h"
#include "scenes/scene.h"
#include "scenes/scene_world.h"
#include "tests/nlp_check.h"

namespace ofn::baseline {
namespace {

constexpr double kFt = 0.3048;

scenes::SceneDesc scene_from(const std::string& yaml) {
  const core::ConfigNode root = core::parse_yaml(yaml, "test.yaml");
  core::Section s(&root, "");
  return scenes::parse_scene(s);
}

// 330 ft leg at 33 ft, optional objects.
std::string scene_text(const std::string& objects) {
  return "name: t\nground: {height: 0 m}\n" + objects +
         "benchmark: {start: [0 ft, 0 ft, 33 ft], goal: [330 ft, 0 ft, 33 ft], "
         "clearance_horizontal: 25 ft, clearance_vertical: 19.8 ft}\n";
}

const char* kWall =
    "objects:\n  - {name: wall, shape: wall, class: wall, from: [165 ft, -500 ft, 0 ft], to: "
    "[165 ft, 500 ft, 0 ft], height: 66 ft, thickness: 3 ft}\n";

// Bang-coast-bang time of a rest-to-rest straight line of length L.
double closed_form_time(double L, double v, double a) {
  return L >= v * v / a ? L / v + v / a : 2.0 * std::sqrt(L / a);
}

TEST(BaselineClearance, MeasureGradientMatchesFiniteDifferences) {
  Obstacle box;
  box.center_W = {3.0, -2.0};
  box.half_size = {4.0, 1.5};
  box.yaw = 0.4;
  box.z_max = 12.0;
  Obstacle disc = box;
  disc.footprint = Obstacle::Footprint::kDisc;
  disc.radius = 0.5;
  Obstacle floating = box;
  floating.z_min = 5.0;
  floating.grounded = false;
  const Eigen::Vector3d pts[] = {
      {12.0, 3.0, 8.0}, {3.5, -9.0, 15.0}, {-4.0, 6.0, 19.0}, {2.0, -1.0, 20.0}, {9.0, 1.0, 1.0}};
  for (const Obstacle* o : {&box, &disc, &floating})
    for (const auto& p : pts) {
      Eigen::Vector3d g;
      clearance_measure(*o, p, 7.62, 6.0, 40.0, &g);
      for (int a = 0; a < 3; ++a) {
        Eigen::Vector3d pp = p, pm = p;
        pp[a] += 1e-6;
        pm[a] -= 1e-6;
        const double fd = (clearance_measure(*o, pp, 7.62, 6.0, 40.0, nullptr) -
                           clearance_measure(*o, pm, 7.62, 6.0, 40.0, nullptr)) /
                          2e-6;
        EXPECT_NEAR(g[a], fd, 1e-6 * (1.0 + std::abs(fd))) << "axis " << a;
      }
    }
  // Outside the box on a face: exactly the distance ratio (up to the smooth max).
  Obstacle o;
  o.half_size = {1.0, 1.0};
  o.z_max = 10.0;
  EXPECT_NEAR(clearance_measure(o, {9.0, 0.0, 0.0}, 8.0, 6.0, 40.0, nullptr), 1.0, 1e-6);
}

TEST(BaselineProblem, JacobianAndHessianMatchFiniteDifferences) {
  Obstacle wall;
  wall.center_W = {50.0, 0.0};
  wall.half_size = {0.5, 30.0};
  wall.yaw = 0.1;
  wall.z_max = 20.0;
  Obstacle pole;
  pole.footprint = Obstacle::Footprint::kDisc;
  pole.center_W = {70.0, 5.0};
  pole.radius = 0.5;
  pole.z_max = 20.0;
  ProblemSettings ps;
  ps.spline.intervals = 12;
  ps.clearance_points = 3;
  const BaselineProblem prob({0, 0, 10}, {100, 0, 10}, {wall, pole}, Limits{}, ps);
  std::vector<double> x =
      guess_variables(prob, {{0, 0, 10}, {40, 10, 30}, {60, 20, 28}, {100, 0, 10}});
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += 0.3 * std::sin(1.7 * i);  // generic point
  const int m = prob.num_constraints();
  std::vector<double> lambda(m);
  for (int r = 0; r < m; ++r) lambda[r] = 0.5 + 0.25 * std::cos(0.9 * r);
  // The one finite-difference harness (tests/nlp_check.h): the cost gradient, the Jacobian and
  // the Hessian of the Lagrangian, now exact for the clearance rows too.
  test::expect_nlp_derivatives(prob, x, lambda, 1.0, "baseline leg");
  std::vector<double> gf(prob.num_variables());
  ASSERT_TRUE(prob.eval_grad_f(x.data(), gf.data()));
  EXPECT_EQ(gf[prob.t_index()], 1.0);
}

// Coarser than the default (80 intervals) to keep the tests fast; the shipped scenes are
// re-solved at the defaults in slow_benchmark_scenes.cpp.
BaselineSettings test_settings() {
  BaselineSettings st;
  st.problem.spline.intervals = 50;
  return st;
}

TEST(Baseline, FreeSpaceStraightLineMatchesBangCoastBang) {
  const scenes::SceneDesc scene = scene_from(scene_text(""));
  const BaselineSettings st = test_settings();
  const BaselineResult r = solve_baseline(scene, st);
  ASSERT_TRUE(r.ok) << r.message;
  const double T = closed_form_time(330 * kFt, st.limits.speed_horizontal, st.limits.accel);
  EXPECT_NEAR(T, 39.0976, 1e-3);  // 33 s + 6.098 s
  // The transcription is a restriction of the continuous problem: never faster, and close.
  EXPECT_GE(r.time_s, T - 1e-3);
  EXPECT_LE(r.time_s, T * 1.005);
  EXPECT_TRUE(r.check.passed);
  EXPECT_LE(std::abs(r.trajectory.sample(20.0).p.y()), 1e-3);
  // Out and back through a turn point: two rest-to-rest legs (the x motion alone needs it).
  scenes::SceneDesc back = scene;
  back.benchmark->turn_W = back.benchmark->goal_W;
  back.benchmark->goal_W = back.benchmark->start_W;
  const BaselineResult r2 = solve_baseline(back, st);
  ASSERT_TRUE(r2.ok);
  EXPECT_NEAR(r2.time_s, 2 * r.time_s, 1e-3);
  EXPECT_TRUE(r2.check.passed);
}

TEST(Baseline, SingleWideWallGoesOver) {
  const scenes::SceneDesc scene = scene_from(scene_text(kWall));
  const BaselineSettings st = test_settings();
  const BaselineResult r = solve_baseline(scene, st);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_TRUE(r.check.passed);
  // Over the 66 ft wall at its face: at least 66 + 19.8 ft, and no lateral detour.
  double z_at_wall = 0.0, y_max = 0.0;
  for (double t = 0; t <= r.time_s; t += 0.05) {
    const TrajState s = r.trajectory.sample(t);
    if (std::abs(s.p.x() - 165 * kFt) < 1.0) z_at_wall = std::max(z_at_wall, s.p.z());
    y_max = std::max(y_max, std::abs(s.p.y()));
  }
  EXPECT_GE(z_at_wall, (66 + 19.8) * kFt);
  EXPECT_LT(y_max, 1.0);
  const double T = closed_form_time(330 * kFt, st.limits.speed_horizontal, st.limits.accel);
  EXPECT_GT(r.time_s, T);
  EXPECT_LT(r.time_s, 1.03 * T);  // a 52.8 ft climb fits the approach almost for free
}

// The active set of clearance rows (issue 19 item 9): a row of poles and boxes, some far off the
// line. Solved with every row and over the active set (forced on: active_set_min_rows 0), both
// pass the independent check; the active set carries fewer rows, every kept solution satisfies
// every row (the attempt's violation is measured on the full problem), and it reaches the same
// time within 0.5 %.
const char* kActiveSetObjects =
    "objects:\n"
    "  - {name: a, shape: box, class: building, base: [120 ft, 10 ft, 0 ft], size: [30 ft, 30 "
    "ft, "
    "50 ft]}\n"
    "  - {name: b, shape: cylinder, class: pole, base: [220 ft, -15 ft, 0 ft], radius: 3 ft, "
    "height: 60 ft}\n"
    "  - {name: far1, shape: box, class: building, base: [100 ft, 150 ft, 0 ft], size: [30 ft, "
    "30 ft, 40 ft]}\n"
    "  - {name: far2, shape: box, class: building, base: [250 ft, -170 ft, 0 ft], size: [30 ft, "
    "30 ft, 40 ft]}\n"
    "  - {name: far3, shape: cylinder, class: pole, base: [180 ft, 160 ft, 0 ft], radius: 3 ft, "
    "height: 60 ft}\n";

TEST(Baseline, ActiveSetOfClearanceRowsReachesTheFullProblemsOptimum) {
  const scenes::SceneDesc scene = scene_from(scene_text(kActiveSetObjects));
  // The default transcription (80 intervals): with test_settings()'s 50 the independent check
  // finds the path 25 ms inside the box between clearance points, with every row as well.
  BaselineSettings full;
  full.active_set_measure = 0.0;
  BaselineSettings as;
  as.active_set_min_rows = 0;
  const BaselineResult rf = solve_baseline(scene, full);
  const BaselineResult ra = solve_baseline(scene, as);
  ASSERT_TRUE(rf.ok) << rf.message;
  ASSERT_TRUE(ra.ok) << ra.message;
  for (const BaselineResult* r : {&rf, &ra}) {
    EXPECT_TRUE(r->check.passed);
    for (const std::string& f : r->check.failures) ADD_FAILURE() << f;
  }
  const int all_rows = 5 * (as.problem.spline.intervals * as.problem.clearance_points - 1);
  for (const Attempt& a : rf.attempts) EXPECT_EQ(a.clearance_rows, all_rows) << a.guess;
  int fewer = 0;
  for (const Attempt& a : ra.attempts) {
    SCOPED_TRACE(a.guess);
    EXPECT_GE(a.rounds, 1);
    if (a.clearance_rows < all_rows) ++fewer;
    if (a.kept) {
      EXPECT_LE(a.violation, 1e-6);
    }
  }
  EXPECT_GT(fewer, 0);
  std::printf("[active set] every row %.3f s, active set %.3f s, solver CPU %.2f / %.2f s\n",
              rf.time_s, ra.time_s, rf.cpu_s, ra.cpu_s);
  EXPECT_NEAR(ra.time_s, rf.time_s, 0.005 * rf.time_s);
}

// The active set's repeated rounds (issue 19 item 9): from the previous round's solution with a
// small barrier parameter, and only while a left-out pair is below active_set_resolve_below;
// MUMPS's pivot tolerance 1e-8 there. Against the rounds as they were (each from the guess,
// repeated while any pair below the measure was left out, pivot tolerance 1e-6) on the scene
// above: both
// pass the independent check, every kept solution satisfies every row, the times agree within 0.5
// %, the new rounds repeat no more often, and the result is the same bit for bit when solved again.
TEST(Baseline, ActiveSetRoundsStartFromTheLastSolutionAndStopWhenTheLeftOutRowsHold) {
  const scenes::SceneDesc scene = scene_from(scene_text(kActiveSetObjects));
  BaselineSettings cold;
  cold.active_set_min_rows = 0;
  cold.active_set_warm_mu = 0.0;
  cold.active_set_resolve_below = cold.active_set_measure;
  cold.active_set_mumps_pivtol = 1e-6;  // Ipopt's default, as the legs solved whole
  BaselineSettings warm;
  warm.active_set_min_rows = 0;
  ASSERT_GT(warm.active_set_warm_mu, 0.0);
  ASSERT_LT(warm.active_set_resolve_below, warm.active_set_measure);
  const BaselineResult rc = solve_baseline(scene, cold);
  const BaselineResult rw = solve_baseline(scene, warm);
  ASSERT_TRUE(rc.ok) << rc.message;
  ASSERT_TRUE(rw.ok) << rw.message;
  for (const BaselineResult* r : {&rc, &rw}) {
    EXPECT_TRUE(r->check.passed);
    for (const std::string& f : r->check.failures) ADD_FAILURE() << f;
    for (const Attempt& a : r->attempts) {
      if (a.kept) {
        EXPECT_LE(a.violation, 1e-6) << a.guess;
      }
    }
  }
  ASSERT_EQ(rc.attempts.size(), rw.attempts.size());
  int rounds_cold = 0, rounds_warm = 0, repeated = 0;
  for (std::size_t i = 0; i < rw.attempts.size(); ++i) {
    EXPECT_EQ(rc.attempts[i].warm_failed, 0);  // no warm start without active_set_warm_mu
    EXPECT_LT(rw.attempts[i].warm_failed, rw.attempts[i].rounds);
    rounds_cold += rc.attempts[i].rounds;
    rounds_warm += rw.attempts[i].rounds;
    if (rw.attempts[i].rounds > 1) ++repeated;
    std::printf("[rounds] %-14s from the guess %d rounds %4d it, warm %d rounds %4d it\n",
                rw.attempts[i].guess.c_str(), rc.attempts[i].rounds, rc.attempts[i].iterations,
                rw.attempts[i].rounds, rw.attempts[i].iterations);
  }
  EXPECT_LE(rounds_warm, rounds_cold);
  EXPECT_GT(repeated, 0);  // the warm start is exercised
  EXPECT_NEAR(rw.time_s, rc.time_s, 0.005 * rc.time_s);
  // Deterministic: the same result again.
  const BaselineResult again = solve_baseline(scene, warm);
  ASSERT_EQ(again.attempts.size(), rw.attempts.size());
  EXPECT_EQ(again.time_s, rw.time_s);
  for (std::size_t i = 0; i < rw.attempts.size(); ++i) {
    EXPECT_EQ(again.attempts[i].iterations, rw.attempts[i].iterations);
    EXPECT_EQ(again.attempts[i].time_s, rw.attempts[i].time_s);
  }
}

TEST(BaselineCheck, CatchesInfeasibleTrajectories) {
  const scenes::SceneDesc free = scene_from(scene_text(""));
  const BaselineSettings st = test_settings();
  const BaselineResult r = solve_baseline(free, st);
  ASSERT_TRUE(r.ok);
  const Eigen::Vector3d a = free.benchmark->start_W, b = free.benchmark->goal_W;
  // The straight line through the wall violates the clearance box.
  const scenes::SceneDesc walled = scene_from(scene_text(kWall));
  const scenes::SceneWorld world(walled);
  CheckReport c = check_trajectory(world, r.trajectory, a, b, st.limits, st.check);
  EXPECT_FALSE(c.passed);
  EXPECT_GT(c.time_in_tolerance_box_s, 5.0);
  // The same path flown 10 % faster breaks the speed and acceleration limits.
  BaselineTrajectory fast = r.trajectory;
  fast.legs[0].duration *= 0.9;
  const scenes::SceneWorld empty(free);
  c = check_trajectory(empty, fast, a, b, st.limits, st.check);
  EXPECT_FALSE(c.passed);
  EXPECT_GT(c.max_speed_horizontal, 1.1 * st.limits.speed_horizontal - 1e-3);
  EXPECT_GT(c.max_accel, 1.2 * st.limits.accel - 1e-3);
  ASSERT_GE(c.failures.size(), 2u);
  // Unchanged, it passes.
  EXPECT_TRUE(check_trajectory(empty, r.trajectory, a, b, st.limits, st.check).passed);
}

TEST(BaselineSettings, BadKeyIsAConfigError) {
  const core::ConfigNode root = core::parse_yaml("{spline_intervalz: 3}", "x.yaml");
  core::Section s(&root, "baseline");
  EXPECT_THROW(parse_baseline_settings(s), core::ConfigError);
  const core::ConfigNode ok = core::parse_yaml("{speed_horizontal: 20 ft/s}", "x.yaml");
  core::Section s2(&ok, "baseline");
  EXPECT_NEAR(parse_baseline_settings(s2).limits.speed_horizontal, 6.096, 1e-12);
  const core::ConfigNode as = core::parse_yaml(
      "{active_set_warm_mu: 0, active_set_resolve_below: 2, active_set_mumps_pivtol: 1e-6}",
      "x.yaml");
  core::Section s3(&as, "baseline");
  const BaselineSettings b = parse_baseline_settings(s3);
  EXPECT_EQ(b.active_set_warm_mu, 0.0);
  EXPECT_EQ(b.active_set_resolve_below, 2.0);
  EXPECT_EQ(b.active_set_mumps_pivtol, 1e-6);
}

}  // namespace
}  // namespace ofn::baseline

namespace ofn::baseline {
namespace {

// The reconstruction rule (reproduction.md §1): each shipped case records an offline baseline
// within +/-1.5 % of the published one (the re-solve is in slow_benchmark_scenes.cpp).
TEST(BaselineScenes, ShippedCasesRecordABaselineWithinTheRule) {
  for (int k = 1; k <= 6; ++k) {
    const std::string path =
        std::string(OFN_SOURCE_DIR) + "/scenes/benchmark/case" + std::to_string(k) + ".yaml";
    SCOPED_TRACE(path);
    const scenes::SceneDesc d = scenes::load_scene_file(path);
    ASSERT_TRUE(d.benchmark.has_value());
    ASSERT_TRUE(d.benchmark->offline_baseline_s.has_value());
    ASSERT_TRUE(d.benchmark->published_baseline_s.has_value());
    EXPECT_NEAR(*d.benchmark->offline_baseline_s / *d.benchmark->published_baseline_s, 1.0, 0.015);
  }
}

}  // namespace
}  // namespace ofn::baseline
