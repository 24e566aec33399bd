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
  // Second-order command shaping (semi-implicit Euler).
  const double acc =
      p_.omega * p_.omega * (z_cmd - z_rm_) + 2.0 * p_.zeta * p_.omega * (w_cmd - w_rm_);
  w_rm_ += dt * acc;
  z_rm_ += dt * w_rm_;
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
