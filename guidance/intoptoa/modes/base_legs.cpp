#include "guidance/intoptoa/modes/base_legs.h"

#include <cmath>

namespace ofn::intoptoa::modes {

BaseLegs::BaseLegs(const guidance::WaypointParams& p, const Mission& m) : p_(p), m_(m) {}

GuidanceFrame BaseLegs::frame() const {
  const std::size_t k = std::min(target_, m_.waypoints.size() - 1);
  const Eigen::Vector3d from = k == 0 ? m_.start : m_.waypoints[k - 1];
  const Eigen::Vector3d to = m_.waypoints[k];
  GuidanceFrame f;
  f.origin_W = {from.x(), from.y(), 0.0};
  const Eigen::Vector2d d = (to - from).head<2>();
  f.heading = d.norm() > 1e-9 ? std::atan2(d.y(), d.x()) : 0.0;
  return f;
}

double BaseLegs::leg_length() const {
  const std::size_t k = std::min(target_, m_.waypoints.size() - 1);
  const Eigen::Vector3d from = k == 0 ? m_.start : m_.waypoints[k - 1];
  return (m_.waypoints[k] - from).head<2>().norm();
}

void BaseLegs::start(const Eigen::Vector3d& from, double t, double v0) {
  leg_ = guidance::LegProfile::plan(from, m_.waypoints[target_], t, v0, p_);
}

bool BaseLegs::step(double t, const core::NavState& nav, bool& switched) {
  switched = false;
  if (arrived_) return true;
  if (!leg_) start(nav.p_W, t, 0.0);
  const Eigen::Vector3d& target = m_.waypoints[target_];
  const double dist = (nav.p_W - target).norm();
  const bool last = target_ + 1 == m_.waypoints.size();
  const bool done = t >= leg_->t3;
  if (last) {
    if (done && dist <= m_.arrival_tolerance && nav.v_W.norm() <= m_.arrival_speed) {
      arrived_ = true;
    }
    return arrived_;
  }
  if (dist <= std::max(m_.arrival_tolerance, 1.0) && (done || !p_.stop_at_waypoints)) {
    double s = 0, s_dot = 0, s_ddot = 0;
    leg_->eval(t, s, s_dot, s_ddot);
    const Eigen::Vector3d& next = m_.waypoints[target_ + 1];
    const Eigen::Vector3d dir = (next - target).normalized();
    const double v0 = p_.stop_at_waypoints ? 0.0 : std::max(0.0, (s_dot * leg_->u).dot(dir));
    ++target_;
    leg_ = guidance::LegProfile::plan(target, next, t, v0, p_);
    switched = true;
  }
  return false;
}

core::CommandSample BaseLegs::sample(double t) const {
  core::CommandSample c;
  if (!leg_) return c;
  double s = 0, s_dot = 0, s_ddot = 0;
  leg_->eval(t, s, s_dot, s_ddot);
  c.p_W = leg_->a + s * leg_->u;
  c.v_W = s_dot * leg_->u;
  c.a_W = s_ddot * leg_->u;
  c.yaw = frame().heading;
  c.yaw_rate = 0.0;
  c.valid = true;
  return c;
}

}  // namespace ofn::intoptoa::modes
