#include "core/types.h"

#include <cmath>

namespace ofn::core {

double yaw_of(const Eigen::Quaterniond& q) {
  // Heading of the body x axis projected on the horizontal plane.
  const Eigen::Vector3d x_W = q * Eigen::Vector3d::UnitX();
  return std::atan2(x_W.y(), x_W.x());
}

Eigen::Vector3d direction_from_azimuth_elevation(double az, double el) {
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

}  // namespace ofn::core
