// The flight modes' parameters (bad input names the key) and the base planner's legs.
#include <gtest/gtest.h>

#include <cmath>

#include "core/config.h"
#include "guidance/intoptoa/modes/base_legs.h"
#include "guidance/intoptoa/modes/flight_mode.h"

namespace ofn::intoptoa::modes {
namespace {

core::ConfigNode yaml(const std::string& text) {
  return core::parse_yaml(text, "modes.yaml");
}

ModeConfig parse(const std::string& text) {
  const core::ConfigNode n = yaml(text);
  core::Section s(&n, "guidance.intoptoa");
  ModeConfig c = parse_mode_config(s);
  s.finish();
  return c;
}

TEST(ModesParams, DefaultIsTheRecedingHorizonPlanner) {
  EXPECT_EQ(parse("{}").kind, ModeKind::kRecedingHorizon);
}

TEST(ModesParams, TimeOptimalReadsItsKeysInSi) {
  const ModeConfig c = parse(
      "mode: time_optimal\n"
      "time_optimal:\n"
      "  base: {cruise_speed: 30 ft/s}\n"
      "  limits: {accel_max: [0.3 g, 0.3 g, 0.5 g], w_max: 25 ft/s}\n"
      "  clearance: 10 ft\n"
      "  obstacles: [{base: [1550 ft, 0 ft, 0 ft], size: [100 ft, 400 ft, 350 ft], "
      "detect_range: 600 ft}]\n");
  EXPECT_EQ(c.kind, ModeKind::kTimeOptimal);
  EXPECT_NEAR(c.time_optimal.lim.u_max, 9.144, 1e-9);
  EXPECT_NEAR(c.time_optimal.lim.w_max, 7.62, 1e-9);
  EXPECT_NEAR(c.time_optimal.lim.accel_max[2], 0.5 * 9.80665, 1e-9);
  EXPECT_NEAR(c.time_optimal.clearance, 3.048, 1e-9);
  ASSERT_EQ(c.time_optimal.obstacles.size(), 1u);
  EXPECT_NEAR(c.time_optimal.obstacles[0].detect_range, 182.88, 1e-9);
  EXPECT_EQ(c.time_optimal.disc.transcription, studies::Transcription::kPhases);
}

TEST(ModesParams, BadInputNamesFileLineAndKey) {
  auto message = [](const std::string& text) {
    try {
      parse(text);
    } catch (const core::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // A virtual source without obstacles.
  EXPECT_NE(message("mode: time_optimal\n").find("time_optimal.obstacles"), std::string::npos);
  // A bad choice, an unknown key, a negative size.
  const std::string m1 = message("mode: time_optimal\ntime_optimal: {directions: up}\n");
  EXPECT_NE(m1.find("directions"), std::string::npos) << m1;
  EXPECT_NE(m1.find("modes.yaml:2"), std::string::npos) << m1;
  EXPECT_NE(message("terrain_following: {rang: 3 m}\n").find("rang"), std::string::npos);
  EXPECT_NE(message("mode: time_optimal\ntime_optimal: {obstacles: [{base: [0, 0, 0], size: "
                    "[1, -1, 1]}]}\n")
                .find("size"),
            std::string::npos);
  EXPECT_NE(message("mode: hover\n").find("mode"), std::string::npos);
}

// The base legs start from any point at a given speed and arrive at rest at the last waypoint.
TEST(ModesBaseLegs, StartsAtSpeedAndArrives) {
  guidance::WaypointParams p;
  p.cruise_speed = 9.0;
  p.max_climb_rate = 3.0;
  p.max_descent_rate = 3.0;
  p.max_accel = 2.0;
  p.stop_at_waypoints = false;
  Mission m;
  m.start = {0, 0, 30};
  m.waypoints = {{300, 0, 30}};
  m.arrival_tolerance = 1.0;
  m.arrival_speed = 0.5;
  BaseLegs b(p, m);
  b.start({100, 0, 50}, 10.0, 9.0);
  const core::CommandSample c0 = b.sample(10.0);
  EXPECT_NEAR(c0.p_W.x(), 100.0, 1e-9);
  EXPECT_NEAR(c0.v_W.norm(), 9.0, 1e-9);  // no drop to rest at the hand-back
  EXPECT_LE(c0.v_W.z(), 0.0);
  EXPECT_NEAR(b.frame().heading, 0.0, 1e-12);
  EXPECT_NEAR(b.leg_length(), 300.0, 1e-12);
  // Far in time the command is at the waypoint, at rest.
  const core::CommandSample c1 = b.sample(200.0);
  EXPECT_NEAR((c1.p_W - m.waypoints[0]).norm(), 0.0, 1e-9);
  EXPECT_NEAR(c1.v_W.norm(), 0.0, 1e-12);
  core::NavState nav;
  nav.t_s = 200.0;
  nav.p_W = c1.p_W;
  bool switched = false;
  EXPECT_TRUE(b.step(200.0, nav, switched));
  EXPECT_TRUE(b.arrived());
}

}  // namespace
}  // namespace ofn::intoptoa::modes
