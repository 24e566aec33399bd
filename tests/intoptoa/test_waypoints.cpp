#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/config.h"
#include "guidance/intoptoa/waypoints.h"

namespace ofn::intoptoa {
namespace {

TEST(Waypoints, GuidanceFrameAlignsWithLeg) {
  WaypointManager wm({{0, 0, 10}, {100, 100, 20}, {100, 300, 20}});
  EXPECT_NEAR(wm.frame().heading, std::numbers::pi / 4, 1e-12);
  // The next waypoint lies on the guidance x axis at the leg's horizontal length.
  const Eigen::Vector3d g = wm.frame().to_guidance({100, 100, 20});
  EXPECT_NEAR(g.x(), 100 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(g.y(), 0.0, 1e-9);
  EXPECT_NEAR(g.z(), 20.0, 1e-12);
  // Round trip of positions and vectors.
  const Eigen::Vector3d p(12.0, -7.0, 3.0);
  EXPECT_NEAR((wm.frame().to_world(wm.frame().to_guidance(p)) - p).norm(), 0.0, 1e-12);
  // y is to the left of x (z up): a point left of the leg has y > 0.
  EXPECT_GT(wm.frame().to_guidance({0, 10, 10}).y(), 0.0);
}

TEST(Waypoints, SwitchesOnArrivalAndOnPassing) {
  WaypointParams p;
  p.arrival_radius = 5.0;
  WaypointManager wm({{0, 0, 10}, {100, 0, 10}, {100, 100, 10}, {0, 100, 10}}, p);
  EXPECT_FALSE(wm.update({50, 0, 10}));
  EXPECT_EQ(wm.leg(), 0);
  EXPECT_TRUE(wm.update({97, 1, 10}));  // within 5 m of waypoint 1
  EXPECT_EQ(wm.leg(), 1);
  EXPECT_NEAR(wm.frame().heading, std::numbers::pi / 2, 1e-12);
  EXPECT_TRUE(wm.update({120, 101, 10}));  // 20 m off, but past the end of leg 1 along it
  EXPECT_EQ(wm.leg(), 2);
  EXPECT_TRUE(wm.final_leg());
  EXPECT_FALSE(wm.finished());
  wm.update({2, 100, 10});
  EXPECT_TRUE(wm.finished());
  EXPECT_EQ((wm.target_W() - Eigen::Vector3d(0, 100, 10)).norm(), 0.0);
}

TEST(Waypoints, TerminalXFollowsEq87) {
  WaypointParams p;
  p.sensor_range = 100.0;
  p.obstacle_margin = 10.0;
  p.min_horizon = 20.0;
  WaypointManager wm({{0, 0, 10}, {500, 0, 10}, {500, 500, 10}}, p);
  EXPECT_DOUBLE_EQ(wm.terminal_x({30, 0, 10}, -1.0), 130.0);  // nothing seen: sensor range
  EXPECT_DOUBLE_EQ(wm.terminal_x({30, 0, 10}, 45.0), 85.0);   // obstacle horizon + margin
  EXPECT_DOUBLE_EQ(wm.terminal_x({30, 0, 10}, 2.0), 50.0);    // at least min_horizon
  wm.update({500, 2, 10});
  ASSERT_TRUE(wm.final_leg());
  // Final leg: the horizon stops at the last waypoint (leg length 500).
  EXPECT_DOUBLE_EQ(wm.terminal_x({500, 450, 10}, -1.0), 500.0);
  // Closer than min_horizon: with stop_at_goal (default) still the last waypoint, where the
  // horizon ends at rest; without it, min_horizon beyond (fly through).
  EXPECT_DOUBLE_EQ(wm.terminal_x({500, 490, 10}, -1.0), 500.0);
  EXPECT_TRUE(wm.terminal_at_goal(500.0));
  EXPECT_FALSE(wm.terminal_at_goal(480.0));
  p.stop_at_goal = false;
  WaypointManager through({{0, 0, 10}, {500, 0, 10}, {500, 500, 10}}, p);
  through.update({500, 2, 10});
  EXPECT_DOUBLE_EQ(through.terminal_x({500, 490, 10}, -1.0), 510.0);
  EXPECT_FALSE(through.terminal_at_goal(510.0));
}

TEST(Waypoints, SharpTurnIsAStopLeftOnlyWhenSlow) {
  // Out and back (benchmark case 1): the turn point is a stop; a 90 deg corner is not.
  WaypointManager wm({{0, 0, 10}, {100, 0, 10}, {0, 0, 10}});
  EXPECT_TRUE(wm.stop_leg());
  EXPECT_DOUBLE_EQ(wm.terminal_x({50, 0, 10}, -1.0), 100.0);  // capped at the stop
  EXPECT_TRUE(wm.terminal_at_goal(100.0));
  EXPECT_FALSE(wm.holding({80, 0, 10}));
  EXPECT_TRUE(wm.holding({95, 0, 10}));
  EXPECT_FALSE(wm.update({97, 0, 10}, {2.0, 0, 0}));  // arrived but still fast: no switch
  EXPECT_EQ(wm.leg(), 0);
  EXPECT_TRUE(wm.update({99.5, 0, 10}, {0.1, 0, 0}));
  EXPECT_EQ(wm.leg(), 1);
  EXPECT_TRUE(wm.stop_leg());  // the final leg, stop_at_goal
  WaypointManager corner({{0, 0, 10}, {100, 0, 10}, {100, 100, 10}});
  EXPECT_FALSE(corner.stop_leg());
  EXPECT_TRUE(corner.update({97, 0, 10}, {5.0, 0, 0}));  // flown through at speed
}

TEST(Waypoints, MovingTargetReplacesWaypoint) {
  WaypointManager wm({{0, 0, 10}, {100, 0, 10}});
  wm.set_moving_target({50, 20, 15}, {3, 0, 0});
  EXPECT_EQ((wm.target_W() - Eigen::Vector3d(50, 20, 15)).norm(), 0.0);
  EXPECT_EQ((wm.target_velocity_W() - Eigen::Vector3d(3, 0, 0)).norm(), 0.0);
  // Not capped at the last waypoint while tracking a moving point.
  EXPECT_DOUBLE_EQ(wm.terminal_x({90, 0, 10}, -1.0), 190.0);
  wm.clear_moving_target();
  EXPECT_EQ((wm.target_W() - Eigen::Vector3d(100, 0, 10)).norm(), 0.0);
}

TEST(Waypoints, RejectsDegenerateLists) {
  EXPECT_THROW(WaypointManager({{0, 0, 0}}), ofn::core::ConfigError);
  EXPECT_THROW(WaypointManager({{0, 0, 0}, {0, 0, 50}}), ofn::core::ConfigError);
}

}  // namespace
}  // namespace ofn::intoptoa
