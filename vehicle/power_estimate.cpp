#include "vehicle/power_estimate.h"

#include <algorithm>
#include <cmath>

namespace ofn::vehicle {

AppendixAPower appendix_a_power(const RmaxParams& p, double speed, double climb, double mass) {
  AppendixAPower out;
  const double rho = p.air_density;
  const auto& r = p.main_rotor;
  const double area = r.area();
  const double weight = mass * p.gravity;
  const double kappa = r.induced_power_factor;
  // Eq. 95, 96.
  const double vh = std::sqrt(weight / (2.0 * rho * area));
  const double ph = weight * vh;
  out.v_hover = vh;
  out.power_hover = ph;
  // Eq. 98 with alpha = 0 (corrected): forward-flight induced velocity ratio.
  const double x = speed / vh;
  const double vi_ratio = std::sqrt(std::sqrt(0.25 * x * x * x * x + 1.0) - 0.5 * x * x);
  if (speed < p.appendix_a_airplane_speed) {
    // Eq. 103 (climb) or Eq. 102 (descent) give induced + climb power at low speed.
    const double c = climb / (2.0 * vh);
    double ind_plus_climb_ideal;
    if (climb >= 0.0) {
      ind_plus_climb_ideal = ph * (c + std::sqrt(c * c + 1.0));
    } else {
      ind_plus_climb_ideal = ph * (1.0 - climb / vh);
    }
    out.climb = weight * climb;
    out.induced = kappa * (ind_plus_climb_ideal - out.climb) * vi_ratio;
  } else {
    out.climb = weight * climb;
    out.induced = kappa * weight * vh * vi_ratio;  // Eq. 100 with |T| = W (Eq. 99)
  }
  // Eq. 101 (corrected): profile power.
  const double tip = p.rotor_speed * r.radius;
  const double mu = speed / tip;
  out.profile =
      r.solidity() * r.cd0 / 8.0 * (1.0 + r.profile_k * mu * mu) * rho * area * tip * tip * tip;
  // Parasite power of the fuselage drag area.
  out.parasite = 0.5 * rho * p.fuselage_drag_area.x() * speed * speed * speed;
  const double main = out.induced + out.profile + out.parasite + out.climb;
  out.tail = p.appendix_a_tail_fraction * main;
  out.total = main + out.tail;
  return out;
}

}  // namespace ofn::vehicle

namespace ofn::vehicle {

namespace {

// The factor that makes the Appendix A estimate equal the trimmed hover power (1 without one).
double hover_calibration(const RmaxParams& design, double hover_power_W) {
  const double a_hover = appendix_a_power(design, 0.0, 0.0, design.mass).total;
  return (hover_power_W > 0.0 && a_hover > 0.0) ? hover_power_W / a_hover : 1.0;
}

}  // namespace

AvailablePowerEstimator::AvailablePowerEstimator(const RmaxParams& design, double hover_power_W,
                                                 const PowerEstimatorParams& p)
    : design_(design),
      p_(p),
      calib_(hover_calibration(design, hover_power_W)),
      nominal_(design.initial_available_power()),
      omega_ref_(design.rotor_speed),
      inertia_(design.rotor_inertia),
      mass_(design.mass) {
  reset();
}

void AvailablePowerEstimator::reset() {
  estimate_ = nominal_;
  required_ = 0.0;
  ratio_ = 1.0;
  omega_prev_ = -1.0;
  omega_dot_ = 0.0;
  saturated_ = false;
}

double AvailablePowerEstimator::required_power(const Eigen::Vector3d& v_W,
                                               double specific_thrust) const {
  const double speed = v_W.head<2>().norm();
  const double m_eff = mass_ * std::max(specific_thrust, 1e-6 * design_.gravity) / design_.gravity;
  // Descent is taken as level flight (Eq. 102 makes a fast descent cost more than the hover,
  // which would tighten the bound as the vehicle sinks: a positive feedback).
  return calib_ * appendix_a_power(design_, speed, std::max(v_W.z(), 0.0), m_eff).total;
}

double AvailablePowerEstimator::max_specific_thrust(double power_W,
                                                    const Eigen::Vector3d& v_W) const {
  if (!(power_W > required_power(v_W, 0.0))) return 0.0;
  double lo = 0.0, hi = 2.0 * design_.gravity;
  while (required_power(v_W, hi) < power_W && hi < 100.0 * design_.gravity) hi *= 2.0;
  for (int i = 0; i < 32; ++i) {
    const double mid = 0.5 * (lo + hi);
    (required_power(v_W, mid) < power_W ? lo : hi) = mid;
  }
  return lo;
}

void AvailablePowerEstimator::update(double dt, const PowerSensing& s, const Eigen::Vector3d& v_W,
                                     const Eigen::Vector3d& a_W) {
  if (!(dt > 0.0) || !std::isfinite(s.rotor_speed_rad_s) || !v_W.allFinite() || !a_W.allFinite())
    return;
  const double omega = s.rotor_speed_rad_s;
  ratio_ = omega / omega_ref_;
  if (omega_prev_ >= 0.0) {
    const double raw = (omega - omega_prev_) / dt;
    omega_dot_ += dt / (p_.rotor_accel_tau + dt) * (raw - omega_dot_);
  }
  omega_prev_ = omega;
  const double f = (a_W + Eigen::Vector3d(0.0, 0.0, design_.gravity)).norm();  // Eq. 99
  required_ = required_power(v_W, f);
  saturated_ = s.throttle_saturated || ratio_ < 1.0 - p_.droop_threshold;
  if (saturated_) {
    // Delivered = required + I Omega Omega_dot; available at the governed speed (the engine's
    // torque limit below it: P_lim = P_avail min(1, Omega / Omega_ref)).
    const double delivered = required_ + inertia_ * omega * omega_dot_;
    const double avail = delivered / std::clamp(ratio_, 0.2, 1.0);
    estimate_ += dt / (p_.filter_tau + dt) * (avail - estimate_);
    estimate_ = std::clamp(estimate_, 0.0, nominal_);
  } else {
    estimate_ = std::min(nominal_, estimate_ + p_.recover_rate * nominal_ * dt);
  }
}

}  // namespace ofn::vehicle
