// End to end: the time_optimal flight mode (scenes/modes/to_*.yaml) flown by the RMAX under the
// adaptive controller: it switches base -> cruise -> maneuver -> pass -> base (thesis §3.1), the
// planned t_f is the closed form where one exists, the command holds the limits, and the flown
// result is the one measured (docs/intoptoa.md "Chapter-3 flight modes").
#include <gtest/gtest.h>
#include "tests/test_tmp.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "guidance/studies/reference.h"
#include "guidance/studies/studies.h"
#include "tests/modes/run_util.h"

namespace ofn::modes_test {
namespace {

namespace fs = std::filesystem;
constexpr double kFt = 0.3048, kG = 9.80665;

std::vector<std::string> states(const nlohmann::json& sum) {
  std::vector<std::string> s = {"base"};
  for (const auto& w : sum["guidance"]["mode"]["switches"]) s.push_back(w["to"]);
  return s;
}

// Fig. 26: case 0 with the 20 ft/s climb limit, the case the thesis's vehicle followed.
TEST(ModesRun, TimeOptimalFig26SwitchesArrivesAndHoldsTheClimbLimit) {
  const fs::path out = ofn::test::process_tmp() / "modes_fig26";
  const auto sum = fly("to_fig26_case0_20ftps", out);
  EXPECT_EQ(sum["status"], "arrived");
  EXPECT_EQ(sum["collisions"], 0);
  const auto& m = sum["guidance"]["mode"];
  EXPECT_EQ(m["kind"], "time_optimal");
  EXPECT_EQ(states(sum), (std::vector<std::string>{"base", "cruise", "maneuver", "pass", "base"}));
  ASSERT_EQ(m["avoidances"].size(), 1u);
  const auto& a = m["avoidances"][0];
  EXPECT_EQ(a["direction"], "vertical");
  EXPECT_TRUE(a["free_start"].get<bool>());
  // Climb 100 -> 360 ft at 20 ft/s and 0.5 g: the closed form.
  const double tc = studies::bang_coast_bang_time(260 * kFt, 0.5 * kG, 0.5 * kG, 20 * kFt);
  EXPECT_NEAR(a["t_f_s"].get<double>(), tc, 1e-5 * tc);
  EXPECT_NEAR(a["safe_waypoint_W_m"][0].get<double>(), 1400 * kFt, 1e-6);
  EXPECT_NEAR(a["safe_waypoint_W_m"][2].get<double>(), 360 * kFt, 1e-6);
  // The command holds the limits: climb <= 20 ft/s, descent (after) <= 30 ft/s.
  const auto cvz = column(out, "cmd_vz_mps");
  EXPECT_LE(*std::max_element(cvz.begin(), cvz.end()), 20 * kFt + 1e-6);
  EXPECT_GE(*std::min_element(cvz.begin(), cvz.end()), -30 * kFt - 1e-6);
  // Flown: the climb overshoots the command by less than 10 % (measured 21.7 ft/s), and the
  // vehicle stays above the collision sphere's distance (measured 11.4 ft).
  EXPECT_LT(sum["max_climb_rate_mps"].get<double>(), 22 * kFt);
  EXPECT_GT(sum["min_clearance_m"].get<double>(), 8 * kFt);
  EXPECT_TRUE(fs::exists(out / "guidance/mode_plan.csv"));
  const auto ev = events(out, "mode_switch");
  EXPECT_EQ(ev.size(), 4u);
  fs::remove_all(out);
}

// Fig. 26 with the lag of Eq. 71 in the plan (tau 0.15 s, Eq. 75 on the command too): the
// one-shot solve is within 0.1 % above the lagged optimum (the shooting reference), and the
// flight arrives within the limits.
TEST(ModesRun, TimeOptimalFig26WithTheLagInThePlanArrives) {
  const fs::path out = ofn::test::process_tmp() / "modes_fig26_lag";
  const auto sum = fly("to_fig26_case0_20ftps_lag", out);
  EXPECT_EQ(sum["status"], "arrived");
  EXPECT_EQ(sum["collisions"], 0);
  const auto& m = sum["guidance"]["mode"];
  EXPECT_TRUE(m["failures"].empty());
  ASSERT_EQ(m["avoidances"].size(), 1u);
  const auto& a = m["avoidances"][0];
  EXPECT_EQ(a["direction"], "vertical");
  const studies::ShootingResult ref =
      studies::lag_climb_shooting({260 * kFt, 0.5 * kG, 20 * kFt, 0.15});
  ASSERT_TRUE(ref.ok);
  const double t_f = a["t_f_s"].get<double>();
  EXPECT_GT(t_f, ref.t_f * (1.0 - 1e-7));  // rows on control points: never below the optimum
  EXPECT_LT(t_f / ref.t_f - 1.0, 1e-3);    // measured +0.023 %
  const auto cvz = column(out, "cmd_vz_mps");
  EXPECT_LE(*std::max_element(cvz.begin(), cvz.end()), 20 * kFt + 1e-6);
  EXPECT_LT(sum["max_climb_rate_mps"].get<double>(), 22 * kFt);  // measured 20.8 ft/s
  EXPECT_GT(sum["min_clearance_m"].get<double>(), 8 * kFt);      // measured 11.3 ft
  fs::remove_all(out);
}

// Fig. 23: case 2, the horizontal avoidance.
TEST(ModesRun, TimeOptimalFig23AvoidsSidewaysAndArrives) {
  const fs::path out = ofn::test::process_tmp() / "modes_fig23";
  const auto sum = fly("to_fig20_case2", out);
  EXPECT_EQ(sum["status"], "arrived");
  EXPECT_EQ(sum["collisions"], 0);
  const auto& a = sum["guidance"]["mode"]["avoidances"][0];
  EXPECT_EQ(a["direction"], "horizontal");
  // Side step 75 + 10 ft at 30 ft/s and 0.3 g: the closed form.
  const double tc = studies::bang_coast_bang_time(85 * kFt, 0.3 * kG, 0.3 * kG, 30 * kFt);
  EXPECT_NEAR(a["t_f_s"].get<double>(), tc, 1e-5 * tc);
  const auto cy = column(out, "cmd_y_m"), cvy = column(out, "cmd_vy_mps");
  EXPECT_NEAR(*std::min_element(cy.begin(), cy.end()), -85 * kFt, 1e-3);
  for (double v : cvy) EXPECT_LE(std::abs(v), 30 * kFt + 1e-6);
  fs::remove_all(out);
}

// Fig. 23 with the obstacle found by the LIDAR (source perception): detected within 600 ft,
// avoided sideways, arrived.
TEST(ModesRun, TimeOptimalFindsTheObstacleWithTheLidar) {
  const fs::path out = ofn::test::process_tmp() / "modes_fig23_lidar";
  const auto sum = fly("to_fig23_case2_lidar", out);
  EXPECT_EQ(sum["status"], "arrived");
  EXPECT_EQ(sum["collisions"], 0);
  ASSERT_EQ(sum["guidance"]["mode"]["avoidances"].size(), 1u);
  const auto& a = sum["guidance"]["mode"]["avoidances"][0];
  EXPECT_EQ(a["direction"], "horizontal");
  EXPECT_LE(a["obstacle_face_distance_m"].get<double>(), 600 * kFt);
  EXPECT_GT(a["obstacle_face_distance_m"].get<double>(), 500 * kFt);
  // The seen cuboid is at least as wide as the obstacle: the side step is >= 85 ft.
  EXPECT_LE(a["safe_waypoint_W_m"][1].get<double>(), -85 * kFt);
  EXPECT_GT(sum["guidance"]["perception"]["cuboids"].get<int>(), 0);
  fs::remove_all(out);
}

// Fig. 24: case 3 (detected at 300 ft) with the 30 ft/s limit: the command is feasible for the
// planning model but this RMAX model climbs more slowly (at most 27.5 ft/s) and hits the obstacle,
// as the thesis's vehicle did in the flight test (measured here: collision at the face).
TEST(ModesRun, TimeOptimalFig24CannotFollowTheThirtyFootPerSecondClimb) {
  const fs::path out = ofn::test::process_tmp() / "modes_fig24";
  const auto sum = fly("to_fig20_case3", out);
  EXPECT_EQ(sum["status"], "collision");
  const auto cvz = column(out, "cmd_vz_mps"), vz = column(out, "climb_rate_mps");
  const double cmd = *std::max_element(cvz.begin(), cvz.end());
  EXPECT_NEAR(cmd, 30 * kFt, 1e-6);
  // The vehicle cannot follow it: its climb rate never reaches the command, and it collides.
  // (Until issue 20 the oracle power bound held the climb at ~22 ft/s, and this test asked for
  // less than 0.8 of the command; with the bound from a sensed saturation the RMAX climbs at up
  // to 27.5 ft/s, 26.4 ft/s over 2 s (measured), still short of the 30 ft/s plan.)
  EXPECT_LT(*std::max_element(vz.begin(), vz.end()), cmd);
  fs::remove_all(out);
}

}  // namespace
}  // namespace ofn::modes_test
