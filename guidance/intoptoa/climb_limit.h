// Climb-rate limit detection (thesis §4.3.2, Fig. 44). The commanded height, climb rate and
// vertical acceleration are shaped by the adaptive controller's vertical reference model without
// its hedge (vehicle/adaptive_controller.h: velocity-limited second order,
//   w_des = w_c + (wn/(2 zeta)) (z_c - z_rm) limited to [-max_descent_rate, max_climb_rate],
//   a_rm  = a_c + 2 zeta wn (w_des - w_rm) limited to +-max_accel),
// propagated at the controller's period (`step`); the vehicle's height and climb-rate errors
// against it form the composite error of the controller's vertical PD (thesis Eq. 83)
//   a_pd_hat = kp (z_rm - z) + kd (w_rm - w)            [m/s^2]
// (kp = pd_wn^2, kd = 2 pd_zeta pd_wn of the controller's vertical channel). The defaults equal
// the controller's defaults (vehicle.controller: rm_wn_outer z 0.5 rad/s, rm_zeta_outer 1,
// pd_wn_outer z 1.5 rad/s, pd_zeta_outer 1, max_accel_vertical 10 ft/s^2, max_climb_rate 50 ft/s,
// max_descent_rate 6 m/s; a test holds them equal); a scenario that changes those must change
// these too (the guidance is not given the vehicle's configuration).
// which a first-order filter (tau = 0.1 s) smooths into a_pd_bar. When a_pd_bar exceeds the
// threshold (15 ft/s^2) while climbing, the climb-rate limit used by the next solves is lowered
// at `lower_rate` towards the vehicle's current climb rate; otherwise (while climbing, or always
// if `recover_only_when_climbing` is false) it recovers at `raise_rate` to the nominal value.
#pragma once

namespace ofn::core {
class Section;
}

namespace ofn::intoptoa {

/// Constant parameters of the detector (SI; z up, climb rate w > 0 up).
struct ClimbLimitParams {
  bool enabled = true;
  double nominal_limit = 3.0;     ///< climb-rate limit when nothing is detected [m/s]
  double min_limit = 0.5;         ///< the limit is never lowered below this [m/s]
  double omega = 0.5;             ///< reference model natural frequency [rad/s] (rm_wn_outer z)
  double zeta = 1.0;              ///< reference model damping [-] (rm_zeta_outer)
  double kp = 2.25;               ///< height error gain [1/s^2] (pd_wn_outer z squared)
  double kd = 3.0;                ///< climb-rate error gain [1/s] (2 pd_zeta_outer pd_wn_outer z)
  double max_accel = 3.048;       ///< reference model |a| limit [m/s^2] (max_accel_vertical)
  double max_climb_rate = 15.24;  ///< reference model climb limit [m/s] (max_climb_rate)
  double max_descent_rate = 6.0;  ///< reference model descent limit [m/s] (max_descent_rate)
  double step = 0.0;              ///< reference model step [s]; 0: the run's control period
  double filter_tau = 0.1;        ///< first-order filter time constant [s]
  double threshold = 4.572;       ///< trigger level of the filtered error (15 ft/s^2) [m/s^2]
  double lower_rate = 1.0;        ///< rate of lowering the limit [m/s per s]
  double raise_rate = 0.1;        ///< rate of recovering the limit [m/s per s]
  double climb_rate_min =
      0.3;  ///< commanded climb rate above which the vehicle is "climbing" [m/s]
  bool recover_only_when_climbing = true;  ///< thesis: recovery during un-triggered climbs
};

/// Reads ClimbLimitParams (keys as the field names; units accepted); caller calls finish().
/// `defaults`: the values of keys not given.
ClimbLimitParams parse_climb_limit_params(core::Section& s, const ClimbLimitParams& defaults = {});

/// The detector's mutable state; `update` is allocation-free.
class ClimbLimitDetector {
 public:
  explicit ClimbLimitDetector(const ClimbLimitParams& params = {});
  /// Starts the reference model at the vehicle's height z [m] and climb rate w [m/s].
  void reset(double z, double w);
  /// One step of dt [s]: commanded height and climb rate (from the active trajectory) and the
  /// measured ones. Returns the current limit [m/s]. Non-finite inputs leave the state unchanged.
  /// (propagate(dt, z_cmd, w_cmd, 0) then evaluate(dt, w_cmd, z, w).)
  double update(double dt, double z_cmd, double w_cmd, double z, double w);
  /// Propagates the reference model by dt [s] on the command (height [m], climb rate [m/s],
  /// vertical acceleration [m/s^2]). Non-finite inputs are ignored.
  void propagate(double dt, double z_cmd, double w_cmd, double a_cmd);
  /// The composite error against the measured height z and climb rate w, its filter over dt [s],
  /// and the limit logic (w_cmd: the commanded climb rate, "climbing" if above climb_rate_min).
  double evaluate(double dt, double w_cmd, double z, double w);

  double limit() const { return limit_; }
  double filtered_error() const { return a_bar_; }   ///< a_pd_bar [m/s^2]
  double composite_error() const { return a_hat_; }  ///< a_pd_hat [m/s^2]
  bool triggered() const { return triggered_; }
  double z_ref() const { return z_rm_; }
  double w_ref() const { return w_rm_; }

 private:
  ClimbLimitParams p_;
  double z_rm_ = 0.0, w_rm_ = 0.0;
  double a_hat_ = 0.0, a_bar_ = 0.0;
  double limit_ = 0.0;
  bool triggered_ = false;
  bool initialized_ = false;
};

}  // namespace ofn::intoptoa
