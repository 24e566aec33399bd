// Climb-rate limit detection (thesis §4.3.2, Fig. 44). The commanded height and climb rate are
// shaped by a second-order reference model (like the adaptive controller's, without hedging);
// the vehicle's height and climb-rate errors against it form a composite error
//   a_pd_hat = kp (z_rm - z) + kd (w_rm - w)            [m/s^2]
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
  double nominal_limit = 3.0;  ///< climb-rate limit when nothing is detected [m/s]
  double min_limit = 0.5;      ///< the limit is never lowered below this [m/s]
  double omega = 1.0;          ///< reference model natural frequency [rad/s]
  double zeta = 1.0;           ///< reference model damping [-]
  double kp = 1.0;             ///< composite error gain on the height error [1/s^2]
  double kd = 2.0;             ///< composite error gain on the climb-rate error [1/s]
  double filter_tau = 0.1;     ///< first-order filter time constant [s]
  double threshold = 4.572;    ///< trigger level of the filtered error (15 ft/s^2) [m/s^2]
  double lower_rate = 1.0;     ///< rate of lowering the limit [m/s per s]
  double raise_rate = 0.1;     ///< rate of recovering the limit [m/s per s]
  double climb_rate_min =
      0.3;  ///< commanded climb rate above which the vehicle is "climbing" [m/s]
  bool recover_only_when_climbing = true;  ///< thesis: recovery during un-triggered climbs
};

/// Reads ClimbLimitParams (keys as the field names; units accepted); caller calls finish().
ClimbLimitParams parse_climb_limit_params(core::Section& s);

/// The detector's mutable state; `update` is allocation-free.
class ClimbLimitDetector {
 public:
  explicit ClimbLimitDetector(const ClimbLimitParams& params = {});
  /// Starts the reference model at the vehicle's height z [m] and climb rate w [m/s].
  void reset(double z, double w);
  /// One step of dt [s]: commanded height and climb rate (from the active trajectory) and the
  /// measured ones. Returns the current limit [m/s]. Non-finite inputs leave the state unchanged.
  double update(double dt, double z_cmd, double w_cmd, double z, double w);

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
