// The base waypoint planner of the chapter-3 flight modes (thesis §3.1, Fig. 7: "integrated with
// the existing base trajectory planner in parallel"): straight legs to the mission waypoints with
// the waypoint follower's trapezoidal speed profile (guidance::LegProfile), which can also start
// from any point at a given speed, so the optimiser can hand control back mid-leg.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "guidance/intoptoa/guidance_frame.h"
#include "guidance/intoptoa/modes/flight_mode.h"

namespace ofn::intoptoa::modes {

/// Legs of a mission; the guidance frame of a mission leg is the thesis's (Fig. 10): x from the
/// previous waypoint (or the start) to the target, origin at the previous one with z = 0.
class BaseLegs {
 public:
  BaseLegs(const guidance::WaypointParams& p, const Mission& m);
  /// Flies from `from` (time t, speed v0 along the new leg) to the current target.
  void start(const Eigen::Vector3d& from, double t, double v0);
  /// Waypoint switching and arrival at time t. Returns true once the last waypoint is reached
  /// (within tolerance, slow enough, profile done). `switched` is set when the target changed.
  bool step(double t, const core::NavState& nav, bool& switched);
  /// The command of the active leg at t (invalid before start()).
  core::CommandSample sample(double t) const;
  /// Index of the target waypoint and the mission leg's guidance frame.
  std::size_t target() const { return target_; }
  GuidanceFrame frame() const;
  /// Length of the mission leg in its frame's x [m].
  double leg_length() const;
  bool started() const { return leg_.has_value(); }
  bool arrived() const { return arrived_; }

 private:
  guidance::WaypointParams p_;
  Mission m_;
  std::optional<guidance::LegProfile> leg_;
  std::size_t target_ = 0;
  bool arrived_ = false;
};

}  // namespace ofn::intoptoa::modes
