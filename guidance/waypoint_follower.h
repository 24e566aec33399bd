// The plain waypoint follower: straight legs flown with a time-optimal trapezoidal speed profile
// under speed (horizontal, climb, descent) and acceleration limits, with arrival tolerance and
// waypoint switching, and no obstacle avoidance. Built-in guidance `builtin:waypoints`.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <vector>

#include "guidance/plugin_host.h"

namespace ofn::guidance {

/// Parameters of the waypoint follower (SI).
struct WaypointParams {
  double cruise_speed = 3.048;      ///< horizontal speed limit [m/s]
  double max_climb_rate = 1.524;    ///< [m/s]
  double max_descent_rate = 1.524;  ///< [m/s], positive
  double max_accel = 0.5;           ///< along-leg acceleration limit [m/s^2]
  bool stop_at_waypoints = true;    ///< rest-to-rest legs; false: fly through within tolerance
};

/// One straight leg flown with a trapezoidal (or triangular) speed profile, starting at speed
/// v0 and ending at rest. Times are absolute [s].
struct LegProfile {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();  ///< ends [m]
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();                              ///< unit direction
  double length = 0.0;
  double t0 = 0.0, t1 = 0.0, t2 = 0.0, t3 = 0.0;  ///< start, end of accel, of cruise, end
  double v0 = 0.0, v_peak = 0.0, accel = 0.0, decel = 0.0;
  /// Plans the leg from a to b with the limits in `p`.
  static LegProfile plan(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t0, double v0,
                         const WaypointParams& p);
  /// Arc length, speed and acceleration along the leg at time t (clamped to [t0, t3]).
  void eval(double t, double& s, double& s_dot, double& s_ddot) const;
};

/// The follower's state machine (the C interface in waypoint_follower.cpp wraps it).
class WaypointFollower {
 public:
  WaypointFollower(const WaypointParams& p, std::vector<Eigen::Vector3d> waypoints,
                   double arrival_tolerance, double arrival_speed, const ofn_guidance_host* host);
  int step(const ofn_guidance_inputs& in);
  ofn_command_sample sample(double t) const;
  std::size_t target_index() const { return target_; }
  std::size_t reached() const { return reached_; }

 private:
  void event(const nlohmann::json& e) const;
  WaypointParams p_;
  std::vector<Eigen::Vector3d> wps_;
  double tol_, arrival_speed_;
  const ofn_guidance_host* host_;
  std::optional<LegProfile> leg_;
  std::size_t target_ = 0;
  std::size_t reached_ = 0;
  double yaw_ = 0.0;
  bool arrived_ = false;
};

/// Validates `guidance` keys of the waypoint follower and returns them as SI JSON.
nlohmann::json parse_waypoint_guidance(core::Section& s);
/// The built-in entry for `builtin:waypoints`.
BuiltinGuidance waypoint_guidance_builtin();

}  // namespace ofn::guidance
