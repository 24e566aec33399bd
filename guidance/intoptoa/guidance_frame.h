// The guidance frame G of one leg (thesis Fig. 10): an inertial frame whose x axis points
// horizontally from the previous to the next waypoint, z up (as the world), y = z × x (left).
// The thesis puts its origin at the world origin; here it is at `origin_W` (the leg's start),
// which is only a translation (the cost and constraints are invariant) and keeps the numbers
// small. Keep origin_W.z() = 0 so that G's z is the world height (the waypoint manager does);
// the horizon problem adds origin_W.z() back when it compares with the height map.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace ofn::intoptoa {

/// Rotation about world z by `heading` [rad] plus a translation `origin_W` [m].
struct GuidanceFrame {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();
  double heading = 0.0;  ///< angle of G's x axis from world x, counter-clockwise [rad]

  /// Rotates a guidance-frame vector into the world frame.
  Eigen::Vector3d vec_to_world(const Eigen::Vector3d& v_G) const {
    const double c = std::cos(heading), s = std::sin(heading);
    return {c * v_G.x() - s * v_G.y(), s * v_G.x() + c * v_G.y(), v_G.z()};
  }
  /// Rotates a world-frame vector into the guidance frame.
  Eigen::Vector3d vec_to_guidance(const Eigen::Vector3d& v_W) const {
    const double c = std::cos(heading), s = std::sin(heading);
    return {c * v_W.x() + s * v_W.y(), -s * v_W.x() + c * v_W.y(), v_W.z()};
  }
  /// Position in G to W.
  Eigen::Vector3d to_world(const Eigen::Vector3d& p_G) const {
    return origin_W + vec_to_world(p_G);
  }
  /// Position in W to G.
  Eigen::Vector3d to_guidance(const Eigen::Vector3d& p_W) const {
    return vec_to_guidance(p_W - origin_W);
  }
};

}  // namespace ofn::intoptoa
