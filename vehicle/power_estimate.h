// Required-power estimate of the thesis's Appendix A (Eq. 95-103, after Kong et al.), written
// independently of the blade-element model so that the two can be compared.
//
// Two corrections to the printed text (see docs/vehicle.md):
//  - profile power P_0 = sigma C_d0 / 8 (1 + K mu^2) rho A (Omega R)^3 (the text multiplies by
//    P_h, which makes the term negligible);
//  - forward-flight induced velocity (Eq. 98, alpha = 0):
//    v_i = v_h sqrt( sqrt(1/4 (V/v_h)^4 + 1) - 1/2 (V/v_h)^2 ) (the "+ 1" is missing in the text).
// Below the "airplane" speed (15 ft/s) the climb power follows Eq. 103, scaled by the
// forward-flight induced-velocity ratio so that it equals Eq. 98 at zero climb; above it the
// climb power is W v_c. Induced power carries the induced-power factor kappa. Tail rotor power is
// a fixed fraction (3-5 % in the text) of the main-rotor power. Parasite power 1/2 rho f V^3 with
// f the fuselage's longitudinal drag area.
#pragma once

#include <Eigen/Core>

#include "vehicle/rmax_params.h"

namespace ofn::vehicle {

/// Power components of the Appendix A estimate [W] and the hover reference values.
struct AppendixAPower {
  double induced = 0.0;
  double profile = 0.0;
  double parasite = 0.0;
  double tail = 0.0;
  double climb = 0.0;
  double total = 0.0;
  double v_hover = 0.0;      ///< ideal hover induced velocity v_h [m/s] (Eq. 95)
  double power_hover = 0.0;  ///< ideal hover power P_h = W v_h [W] (Eq. 96)
};

/// Appendix A estimate at horizontal speed `speed` [m/s], climb rate `climb` [m/s] and mass
/// `mass` [kg], using the rotor, fuselage and atmosphere data of `p`.
AppendixAPower appendix_a_power(const RmaxParams& p, double speed, double climb, double mass);

/// Parameters of the available-power estimator (`vehicle.controller.power_estimate`).
struct PowerEstimatorParams {
  double droop_threshold = 0.03;  ///< relative rotor-speed droop read as power saturation [-]
  double filter_tau = 0.3;        ///< time constant of the estimate while saturated [s]
  double recover_rate = 0.02;     ///< rise of the estimate while not saturated [nominal/s]
  double margin = 0.02;           ///< the thrust bound uses (1 - margin) of the estimate [-]
  double rotor_accel_tau = 0.05;  ///< filter of the rotor-speed derivative [s]
};

/// What the vehicle senses about its engine: no power measurement (thesis §3.2.1).
struct PowerSensing {
  double rotor_speed_rad_s = 0.0;   ///< tachometer [rad/s]
  bool throttle_saturated = false;  ///< the governor's throttle command is at its maximum
};

/// Estimates the available engine power from sensed and measured signals only: the required
/// power of Appendix A (Eq. 95-103, |T| = m |a - g| of Eq. 99) at the measured velocity and
/// acceleration, calibrated once on the design model's hover power, plus the drive train's
/// I Omega Omega_dot, read as the available power while the power is saturated (throttle at its
/// maximum or the rotor speed drooping below the governed speed). Otherwise the estimate rises
/// at `recover_rate` back to the nominal (design) power. Deterministic, allocation-free.
class AvailablePowerEstimator {
 public:
  AvailablePowerEstimator() = default;
  /// `design`: the parameters the controller is designed on; `hover_power_W`: their trimmed
  /// hover power (the calibration of the Appendix A estimate).
  AvailablePowerEstimator(const RmaxParams& design, double hover_power_W,
                          const PowerEstimatorParams& p);
  void reset();
  /// One update of dt [s] with the sensed engine signals and the measured velocity and
  /// acceleration [m/s, m/s^2] (world frame, z up).
  void update(double dt, const PowerSensing& s, const Eigen::Vector3d& v_W,
              const Eigen::Vector3d& a_W);
  /// Calibrated Appendix A power [W] at velocity v_W for a thrust of `specific_thrust` [m/s^2]
  /// (thrust per design mass); a descent counts as level flight.
  double required_power(const Eigen::Vector3d& v_W, double specific_thrust) const;
  /// Largest specific thrust [m/s^2] that `power_W` sustains at velocity v_W (inverse of
  /// required_power; 0 if the power does not cover the zero-thrust power).
  double max_specific_thrust(double power_W, const Eigen::Vector3d& v_W) const;

  double estimate_W() const { return estimate_; }      ///< available power estimate [W]
  double required_W() const { return required_; }      ///< last required-power estimate [W]
  double nominal_W() const { return nominal_; }        ///< the design's available power [W]
  bool saturated() const { return saturated_; }        ///< power saturation sensed
  double rotor_speed_ratio() const { return ratio_; }  ///< Omega / Omega_ref
  double calibration() const { return calib_; }
  const PowerEstimatorParams& params() const { return p_; }

 private:
  // Constant after construction: the parameters and what is derived from them.
  const RmaxParams design_{};
  const PowerEstimatorParams p_{};
  const double calib_ = 1.0, nominal_ = 0.0, omega_ref_ = 1.0, inertia_ = 0.0, mass_ = 1.0;
  // State.
  double estimate_ = 0.0, required_ = 0.0, ratio_ = 1.0;
  double omega_prev_ = -1.0, omega_dot_ = 0.0;
  bool saturated_ = false;
};

}  // namespace ofn::vehicle
