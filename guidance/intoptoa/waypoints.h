// Waypoint manager of INTOPTOA (thesis §5.2, Fig. 10): the guidance frame of the current leg
// (x from the previous to the next waypoint, horizontal), the target of the tracking cost (the
// next waypoint, or a moving point such as another vehicle), switching to the next leg on
// arrival or on passing the leg's end, and the terminal x of the horizon (Eq. 87).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "guidance/intoptoa/guidance_frame.h"

namespace ofn::core {
class Section;
}

namespace ofn::intoptoa {

/// Constant parameters of the waypoint manager (SI).
struct WaypointParams {
  double arrival_radius = 10.0;   ///< switch when closer than this to the target waypoint [m]
  double sensor_range = 100.0;    ///< R_sensor of Eq. 87 [m]
  double obstacle_margin = 10.0;  ///< added beyond the farthest detected obstacle [m]
  double min_horizon = 20.0;      ///< the horizon is never shorter than this [m]
  /// On the final leg, once the horizon reaches the last waypoint, end it there at rest (the
  /// benchmark's rest-to-rest missions); false: fly through it (min_horizon beyond it).
  bool stop_at_goal = true;
  /// An intermediate waypoint where the course turns by more than this is a stop: the horizon
  /// ends there at rest and the next leg starts from rest. Default 90 deg: beyond it the
  /// velocity kept through the turn points backwards in the next leg's frame, where u >= u_min
  /// (0) cannot hold (an out-and-back course, benchmark case 1). [rad]
  double stop_turn_angle = 1.5707963267948966;
  /// A stop is left (next leg) within arrival_radius once slower than this [m/s].
  double stop_speed = 0.5;
};

/// Reads WaypointParams (keys as the field names); the caller calls finish().
WaypointParams parse_waypoint_params(core::Section& s);

/// Mutable leg state over a fixed list of world-frame waypoints.
class WaypointManager {
 public:
  /// Throws core::ConfigError with fewer than 2 waypoints or a leg without horizontal length.
  WaypointManager(std::vector<Eigen::Vector3d> waypoints_W, const WaypointParams& params = {});

  /// Advances the leg for the current position [m, world] and velocity [m/s, world]; returns
  /// true if it switched. Switches when within arrival_radius of the leg's end waypoint or past
  /// it along the leg; at a stop (stop_leg()) only once slower than stop_speed as well.
  bool update(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W = Eigen::Vector3d::Zero());
  /// The current leg ends at rest: the final leg with stop_at_goal, or a turn sharper than
  /// stop_turn_angle (without a moving target).
  bool stop_leg() const;
  /// Within arrival_radius of the end of a stop leg (not yet switched): the planner holds the
  /// trajectory that ends at rest there instead of solving again.
  bool holding(const Eigen::Vector3d& p_W) const;

  int leg() const { return leg_; }  ///< current leg: from waypoint leg() to leg() + 1
  int num_legs() const { return static_cast<int>(wp_.size()) - 1; }
  bool final_leg() const { return leg_ == num_legs() - 1; }
  /// True once the last waypoint has been reached.
  bool finished() const { return finished_; }
  const GuidanceFrame& frame() const { return frame_; }
  const std::vector<Eigen::Vector3d>& waypoints() const { return wp_; }

  /// The cost's target: the leg's end waypoint, or the moving target if one is set [m, world].
  Eigen::Vector3d target_W() const;
  Eigen::Vector3d target_velocity_W() const;  ///< [m/s, world], zero for a waypoint
  /// Tracks a moving point instead of the waypoint (e.g. another vehicle), world frame.
  void set_moving_target(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W);
  void clear_moving_target() { moving_ = false; }

  /// Terminal x in the guidance frame (Eq. 87): x0 + (farthest detected obstacle range + margin)
  /// if `detected_obstacle_range` >= 0, else x0 + sensor_range; at least x0 + min_horizon; on the
  /// final leg (without a moving target) not beyond the last waypoint: with stop_at_goal it is
  /// then exactly the last waypoint (even closer than min_horizon), else at least min_horizon.
  /// `p_W` is the current position.
  double terminal_x(const Eigen::Vector3d& p_W, double detected_obstacle_range) const;
  /// True if a horizon ending at `x_final` (guidance frame) ends at the leg's end waypoint and
  /// must end there at rest (stop_leg()).
  bool terminal_at_goal(double x_final) const;

 private:
  void set_leg(int leg);
  std::vector<Eigen::Vector3d> wp_;
  WaypointParams params_;
  int leg_ = 0;
  bool finished_ = false;
  GuidanceFrame frame_;
  double leg_length_ = 0.0;
  bool stop_leg_ = false;
  bool moving_ = false;
  Eigen::Vector3d moving_p_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d moving_v_ = Eigen::Vector3d::Zero();
};

}  // namespace ofn::intoptoa
