// Analytic height maps for the intoptoa tests.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "core/types.h"
#include "guidance/intoptoa/height_map.h"

namespace ofn::intoptoa::testing {

/// h = height * exp(-((x - xc)^2 / (2 sx^2) + (y - yc)^2 / (2 sy^2))): a smooth bump (a
/// "wall" when sy is large), world frame.
class BumpMap final : public HeightMap {
 public:
  BumpMap(double height, double xc, double yc, double sx, double sy)
      : height_(height), xc_(xc), yc_(yc), sx_(sx), sy_(sy) {}
  HeightSample sample(double x, double y) const override {
    const double dx = x - xc_, dy = y - yc_;
    const double h = height_ * std::exp(-(dx * dx / (2 * sx_ * sx_) + dy * dy / (2 * sy_ * sy_)));
    return {h, -h * dx / (sx_ * sx_), -h * dy / (sy_ * sy_)};
  }

 private:
  double height_, xc_, yc_, sx_, sy_;
};

/// h = lo below x0, hi above x0 + width, a smoothstep between (C1), whatever y: a step in the
/// ground across the leg, world frame.
class RampMap final : public HeightMap {
 public:
  RampMap(double lo, double hi, double x0, double width)
      : lo_(lo), hi_(hi), x0_(x0), width_(width) {}
  HeightSample sample(double x, double) const override {
    const double u = std::clamp((x - x0_) / width_, 0.0, 1.0);
    return {lo_ + (hi_ - lo_) * u * u * (3.0 - 2.0 * u), (hi_ - lo_) * 6.0 * u * (1.0 - u) / width_,
            0.0};
  }

 private:
  double lo_, hi_, x0_, width_;
};

/// h = const.
class FlatMap final : public HeightMap {
 public:
  explicit FlatMap(double h) : h_(h) {}
  HeightSample sample(double, double) const override { return {h_, 0.0, 0.0}; }

 private:
  double h_;
};

/// Perfect tracking: the vehicle state is the command of the active trajectory (a guidance-only
/// closed loop, like the thesis's planning studies before the controller is in the loop).
inline core::NavState nav_from(const core::CommandSample& c, double t) {
  core::NavState n;
  n.t_s = t;
  n.p_W = c.p_W;
  n.v_W = c.v_W;
  n.a_W = c.a_W;
  n.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(c.yaw, Eigen::Vector3d::UnitZ()));
  return n;
}

}  // namespace ofn::intoptoa::testing
