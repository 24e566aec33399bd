#include "guidance/intoptoa/climb_limit.h"

#include <algorithm>
#include <cmath>

namespace ofn::intoptoa {

ClimbLimitDetector::ClimbLimitDetector(const ClimbLimitParams& params)
    : p_(params), limit_(params.nominal_limit) {}

void ClimbLimitDetector::reset(double z, double w) {
  z_rm_ = z;
  w_rm_ = w;
  a_hat_ = a_bar_ = 0.0;
  triggered_ = false;
  initialized_ = true;
}

double ClimbLimitDetector::update(double dt, double z_cmd, double w_cmd, double z, double w) {
  if (!(std::isfinite(dt) && std::isfinite(z_cmd) && std::isfinite(w_cmd) && std::isfinite(z) &&
        std::isfinite(w)) ||
      dt <= 0.0) {
    return limit_;
  }
  if (!initialized_) reset(z, w);
  propagate(dt, z_cmd, w_cmd, 0.0);
  return evaluate(dt, w_cmd, z, w);
}

void ClimbLimitDetector::propagate(double dt, double z_cmd, double w_cmd, double a_cmd) {
  if (!(std::isfinite(dt) && std::isfinite(z_cmd) && std::isfinite(w_cmd) &&
        std::isfinite(a_cmd)) ||
      dt <= 0.0 || !initialized_) {
    return;
  }
  // The controller's vertical reference model without the hedge (semi-implicit Euler, as the
  // controller integrates it).
  const double kp_rm = p_.omega * p_.omega, kd_rm = 2.0 * p_.zeta * p_.omega;
  double w_des = w_cmd + (kd_rm > 0.0 ? kp_rm / kd_rm : 0.0) * (z_cmd - z_rm_);
  w_des = std::clamp(w_des, -p_.max_descent_rate, p_.max_climb_rate);
  const double acc = std::clamp(a_cmd + kd_rm * (w_des - w_rm_), -p_.max_accel, p_.max_accel);
  w_rm_ += dt * acc;
  z_rm_ += dt * w_rm_;
}

double ClimbLimitDetector::evaluate(double dt, double w_cmd, double z, double w) {
  if (!(std::isfinite(dt) && std::isfinite(w_cmd) && std::isfinite(z) && std::isfinite(w)) ||
      dt <= 0.0) {
    return limit_;
  }
  if (!initialized_) reset(z, w);
  // Composite error and its first-order filter (backward Euler: stable for any dt).
  a_hat_ = p_.kp * (z_rm_ - z) + p_.kd * (w_rm_ - w);
  a_bar_ += dt / (p_.filter_tau + dt) * (a_hat_ - a_bar_);
  if (!p_.enabled) {
    triggered_ = false;
    limit_ = p_.nominal_limit;
    return limit_;
  }
  const bool climbing = w_cmd > p_.climb_rate_min;
  triggered_ = climbing && a_bar_ > p_.threshold;
  if (triggered_) {
    // Lower towards the current climb rate (never below min_limit), at lower_rate.
    const double target = std::max(w, p_.min_limit);
    if (limit_ > target) limit_ = std::max(target, limit_ - p_.lower_rate * dt);
  } else if (climbing || !p_.recover_only_when_climbing) {
    limit_ = std::min(p_.nominal_limit, limit_ + p_.raise_rate * dt);
  }
  return limit_;
}

}  // namespace ofn::intoptoa
