#include <gtest/gtest.h>

#include "core/config.h"
#include "guidance/intoptoa/planner.h"

namespace ofn::intoptoa {
namespace {

PlannerParams parse(const std::string& yaml) {
  const core::ConfigNode root = core::parse_yaml(yaml, "test.yaml");
  core::Section s(&root, "");
  PlannerParams p = parse_planner_params(s);
  s.finish();
  return p;
}

TEST(IntoptoaParams, DefaultsWhenEmpty) {
  const PlannerParams p = parse("{}");
  EXPECT_EQ(p.horizon.spline.order, 6);
  EXPECT_EQ(p.horizon.spline.smoothness, 4);
  EXPECT_EQ(p.horizon.collocation_points, 30);
  EXPECT_TRUE(p.solver.exact_hessian);
  EXPECT_EQ(p.guess, GuessKind::kPath);  // the global path first (issue 19)
  EXPECT_DOUBLE_EQ(p.path_speed, 0.0);   // the horizon's cruise speed
  EXPECT_DOUBLE_EQ(p.travel_speed_min, 0.0);
  EXPECT_DOUBLE_EQ(p.latency_per_iteration, 0.0);
  EXPECT_EQ(p.horizon.clearance_subdivisions, 0);
  EXPECT_DOUBLE_EQ(p.horizon.spline.grading, 1.0);  // uniform, the thesis's
}

TEST(IntoptoaParams, ReadsUnitsAndChoices) {
  const PlannerParams p = parse(
      "horizon:\n"
      "  clearance: 19.8 ft\n"
      "  w_max: 5 ft/s\n"
      "  accel_max: [1.64 ft/s^2, 1.64 ft/s^2, 1.64 ft/s^2]\n"
      "  cost: time\n"
      "  terminal_accel: zero\n"
      "solver:\n"
      "  hessian: limited-memory\n"
      "  max_iter: 50\n"
      "  ipopt:\n"
      "    mu_linear_decrease_factor: 0.1\n"
      "climb_limit:\n"
      "  threshold: 15 ft/s^2\n"
      "latency_steps: 3\n"
      "initial_guess: shifted\n");
  EXPECT_NEAR(p.horizon.clearance, 19.8 * 0.3048, 1e-9);
  EXPECT_NEAR(p.horizon.w_max, 5 * 0.3048, 1e-9);
  EXPECT_NEAR(p.horizon.accel_max.x(), 1.64 * 0.3048, 1e-9);
  EXPECT_EQ(p.horizon.cost, CostKind::kTime);
  EXPECT_TRUE(p.horizon.terminal_accel_zero);
  EXPECT_FALSE(p.solver.exact_hessian);
  EXPECT_EQ(p.solver.max_iter, 50);
  ASSERT_EQ(p.solver.extra.size(), 1u);
  EXPECT_EQ(p.solver.extra[0].first, "mu_linear_decrease_factor");
  EXPECT_EQ(p.solver.extra[0].second, "0.1");
  EXPECT_NEAR(p.climb.threshold, 4.572, 1e-9);
  EXPECT_EQ(p.latency_steps, 3);
  EXPECT_EQ(p.guess, GuessKind::kShifted);
}

TEST(IntoptoaParams, RejectsBadInput) {
  EXPECT_THROW(parse("horizon:\n  u_min: 5\n  u_max: 1\n"), core::ConfigError);
  EXPECT_THROW(parse("horizon:\n  spline_smoothness: 6\n"), core::ConfigError);
  EXPECT_THROW(parse("horizon:\n  accel_max: [1, 0, 1]\n"), core::ConfigError);
  EXPECT_THROW(parse("horizon:\n  clearence: 5\n"), core::ConfigError);  // unknown key
  EXPECT_THROW(parse("solver:\n  hessian: bfgs\n"), core::ConfigError);
  EXPECT_THROW(parse("horizon:\n  clearance: 5 s\n"), core::ConfigError);  // wrong unit
  EXPECT_THROW(parse("horizon:\n  grading: 0.9\n"), core::ConfigError);    // below uniform
  EXPECT_THROW(parse("horizon:\n  grading: 5\n"), core::ConfigError);
  EXPECT_DOUBLE_EQ(parse("horizon:\n  grading: 1.5\n").horizon.spline.grading, 1.5);
}

}  // namespace
}  // namespace ofn::intoptoa

namespace ofn::intoptoa {
namespace {

TEST(IntoptoaParams, SchemaModeDocumentsEveryKey) {
  core::SchemaRecorder rec;
  core::Section s = core::Section::schema(&rec, "guidance.intoptoa");
  const PlannerParams p = parse_planner_params(s);
  EXPECT_EQ(p.horizon.collocation_points, 30);  // defaults in schema mode
  bool has_clearance = false, has_threshold = false, has_latency = false;
  for (const core::SchemaEntry& e : rec.entries()) {
    has_clearance |= e.key.find("horizon.clearance") != std::string::npos;
    has_threshold |= e.key.find("climb_limit.threshold") != std::string::npos;
    has_latency |= e.key.find("latency_steps") != std::string::npos;
    EXPECT_FALSE(e.doc.empty()) << e.key;
  }
  EXPECT_TRUE(has_clearance && has_threshold && has_latency);
}

}  // namespace
}  // namespace ofn::intoptoa
