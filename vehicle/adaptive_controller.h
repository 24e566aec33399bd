// Neural-network adaptive flight controller with pseudo-control hedging (thesis §4.3.1, Fig. 43;
// Johnson & Kannan, "Adaptive trajectory control for autonomous helicopters", JGCD 2005) for
// the RMAX-class model.
//
// Outer loop (world frame W, z up): reference model on the command trajectory (p, v, a) with
// acceleration and speed limits -> PD on the reference-model error -> desired acceleration
//   a_des = a_rm + a_pd - a_ad
// -> approximate inversion (thrust along the hover-trim thrust axis, linear collective
// effectiveness identified at the hover trim) -> desired attitude q_des and collective.
// Inner loop (body frame B): attitude reference model driven by q_des and the heading rate ->
//   alpha_des = alpha_rm + alpha_pd - alpha_ad
// -> inversion of the hover-linearised angular dynamics alpha = A_w w + B (delta - delta_trim)
// -> lateral and longitudinal cyclic and pedal.
// Pseudo-control hedging: an actuator model (position limits, rate limits, first-order servo,
// plus a power-based upper bound on the effective collective from momentum theory and the
// available power) gives the estimated actual actuator positions delta_hat; the hedges
//   a_h = a_des - a_hat(actual attitude, delta_hat),  alpha_h = alpha_des - alpha_hat(w, delta_hat)
// are subtracted from the reference-model dynamics. One single-hidden-layer network (vehicle/nn.h)
// with six outputs (outer three in the heading frame, inner three in B) is trained with
// r = (E^T P B)^T, P from the Lyapunov equation of each axis's PD error dynamics.
//
// Signs follow vehicle/rmax.h: collective + more thrust; lon_cyclic + nose down; lat_cyclic +
// roll right; pedal + nose left. Units SI; angles rad.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/numeric.h"
#include "core/types.h"
#include "vehicle/nn.h"
#include "vehicle/power_estimate.h"
#include "vehicle/rmax.h"

namespace ofn::vehicle {

/// Gains and limits of the controller (every key of the `controller` section).
struct ControllerParams {
  // Outer loop (x, y, z of W).
  Eigen::Vector3d rm_wn_outer{0.8, 0.8, 0.5};  ///< reference-model natural frequency [rad/s]
  double rm_zeta_outer = 1.0;                  ///< reference-model damping [-]
  Eigen::Vector3d pd_wn_outer{1.0, 1.0, 1.5};  ///< PD error-dynamics natural frequency [rad/s]
  double pd_zeta_outer = 1.0;                  ///< PD damping [-]
  double max_accel_horizontal = 3.048;         ///< reference-model |a_xy| limit [m/s^2] (10 ft/s^2)
  double max_accel_vertical = 3.048;           ///< reference-model |a_z| limit [m/s^2]
  double max_speed_horizontal = 15.24;         ///< reference-model speed limit [m/s] (50 ft/s)
  double max_climb_rate = 15.24;               ///< [m/s] (50 ft/s)
  double max_descent_rate = 6.0;               ///< [m/s] (positive number)
  double max_tilt = 0.5236;                    ///< thrust-axis tilt limit [rad] (30 deg)
  // Inner loop (roll, pitch, yaw axes of B).
  Eigen::Vector3d rm_wn_inner{6.0, 6.0, 3.0};  ///< [rad/s]
  double rm_zeta_inner = 0.9;                  ///< [-]
  Eigen::Vector3d pd_wn_inner{5.0, 5.0, 3.0};  ///< [rad/s]
  double pd_zeta_inner = 0.8;                  ///< [-]
  double max_yaw_rate = 1.5;                   ///< heading-rate limit of the command [rad/s]
  // Lyapunov weights Q = diag(q_e, q_edot) per axis.
  double lyap_q_e = 1.0;     ///< [-]
  double lyap_q_edot = 1.0;  ///< [-]
  // Network.
  bool nn_enabled = true;
  NnParams nn{};
  // Hedging.
  bool power_hedge = true;  ///< include the power-based bound on the effective collective
  /// Where the power bound's available power comes from: kEstimated (default: sensed rotor
  /// speed, throttle saturation and the Appendix A estimate from measured states; thesis
  /// §3.2.1: power is not measured) or kOracle (the model's true available power, for
  /// comparison only).
  enum class PowerSource { kEstimated, kOracle };
  PowerSource power_source = PowerSource::kEstimated;
  PowerEstimatorParams power_estimate{};  ///< the estimator (power_source estimated)
  bool rotor_speed_hedge = true;  ///< the hedge's thrust estimate scales with (Omega/Omega_ref)^2
  /// Droop the rotor-speed hedge ignores [-]: the thrust estimate scales with
  /// (Omega / ((1 - deadband) Omega_ref))^2 below (1 - deadband) Omega_ref, 1 above: the
  /// governor's own transients (below its correction) are not hedged, a power saturation is.
  double rotor_speed_hedge_deadband = 0.01;
  // Oscillatory yaw for the LIDAR sweep (thesis §7.3.4), added in tracking mode.
  bool yaw_osc_enabled = true;
  double yaw_sweep = 0.6981;   ///< peak-to-peak sweep [rad] (40 deg)
  double yaw_frequency = 0.2;  ///< [Hz]
  // Take-off, landing, hover.
  bool auto_takeoff = true;     ///< a start on the ground begins with a take-off
  double takeoff_height = 3.0;  ///< height above the ground at the end of take-off [m]
  double takeoff_speed = 1.0;   ///< climb rate of the take-off command [m/s]
  double landing_speed = 0.5;   ///< descent rate of the landing command [m/s]
  double nominal_dt = 0.01;     ///< controller period used for the first update [s]
};

/// Reads the `controller` section (units accepted, unknown keys rejected by the caller's
/// finish()). Throws core::ConfigError.
ControllerParams parse_controller_params(core::Section& s);

/// The simple model that the controller inverts, identified from the RMAX parameters at the
/// hover trim (central differences of rmax_derivatives with quasi-steady flapping).
struct InversionModel {
  RmaxControls trim{};  ///< hover-trim actuator positions [rad]
  Eigen::Quaterniond q_trim = Eigen::Quaterniond::Identity();  ///< hover-trim roll/pitch (yaw 0)
  double gravity = 9.80665;                                    ///< [m/s^2]
  double z_collective = 0.0;                      ///< specific thrust per collective [m/s^2/rad]
  Eigen::Matrix3d a_w = Eigen::Matrix3d::Zero();  ///< d(w_dot)/d(w) [1/s]
  Eigen::Matrix<double, 3, 4> b = Eigen::Matrix<double, 3, 4>::Zero();  ///< d(w_dot)/d(delta)
  Eigen::Matrix3d b3_inv = Eigen::Matrix3d::Identity();  ///< inverse of b's cyclic/pedal block
  std::array<ActuatorParams, 4> actuators{};             ///< position/rate limits, servo lag
  // Momentum-theory power model (power bound on the effective collective).
  double mass = 90.718;            ///< design mass [kg]
  double air_density = 1.225;      ///< [kg/m^3]
  double disk_area = 7.62;         ///< [m^2]
  double induced_factor = 1.15;    ///< kappa [-]
  double profile_power_W = 0.0;    ///< main-rotor profile power at hover [W]
  double tail_fraction = 0.08;     ///< tail-rotor power over main-rotor power at hover [-]
  double download = 1.0;           ///< hover thrust over weight [-]
  double hover_power_W = 0.0;      ///< trimmed hover shaft power [W]
  double skid_depth = 0.62;        ///< height of the c.g. above the lowest skid point [m]
  double rotor_speed_ref = 89.01;  ///< governed rotor speed of the design [rad/s]
  RmaxParams design{};             ///< the design parameters (the power estimator's model)
};

/// Identifies the inversion model from `design` (trims the hover). Throws core::ConfigError if
/// the hover does not trim or the control matrix is singular.
InversionModel design_inversion(const RmaxParams& design);

/// Largest main-rotor thrust [N] that `power_W` can sustain at axial climb speed `v_climb` [m/s]
/// (momentum theory with the model's profile and tail-rotor power). 0 if the power does not
/// cover the profile power.
double max_thrust_for_power(const InversionModel& m, double power_W, double v_climb);

/// Solution P of A^T P + P A = -diag(q_e, q_edot) for A = [0 1; -kp -kd]: returns (p11, p12,
/// p22). The training signal of an axis is r = p12 e + p22 e_dot.
Eigen::Vector3d lyapunov_2x2(double kp, double kd, double q_e, double q_edot);

/// Flight modes.
enum class FlightMode { kGround = 0, kTakeoff = 1, kHover = 2, kTrack = 3, kLanding = 4 };
const char* flight_mode_name(FlightMode m);

/// Every internal signal of one update (logged per axis).
struct ControllerSignals {
  Eigen::Vector3d p_rm = Eigen::Vector3d::Zero();     ///< outer reference position [m]
  Eigen::Vector3d v_rm = Eigen::Vector3d::Zero();     ///< [m/s]
  Eigen::Vector3d a_rm = Eigen::Vector3d::Zero();     ///< reference-model output [m/s^2]
  Eigen::Vector3d a_pd = Eigen::Vector3d::Zero();     ///< PD output [m/s^2]
  Eigen::Vector3d a_ad = Eigen::Vector3d::Zero();     ///< network output + robust term [m/s^2]
  Eigen::Vector3d a_h = Eigen::Vector3d::Zero();      ///< hedge [m/s^2]
  Eigen::Vector3d a_des = Eigen::Vector3d::Zero();    ///< pseudo-control [m/s^2]
  Eigen::Vector3d att_rm = Eigen::Vector3d::Zero();   ///< inner reference roll, pitch, yaw [rad]
  Eigen::Vector3d att_des = Eigen::Vector3d::Zero();  ///< commanded roll, pitch, yaw [rad]
  Eigen::Vector3d w_rm = Eigen::Vector3d::Zero();     ///< reference body rates [rad/s]
  Eigen::Vector3d al_rm = Eigen::Vector3d::Zero();    ///< [rad/s^2]
  Eigen::Vector3d al_pd = Eigen::Vector3d::Zero();    ///< [rad/s^2]
  Eigen::Vector3d al_ad = Eigen::Vector3d::Zero();    ///< [rad/s^2]
  Eigen::Vector3d al_h = Eigen::Vector3d::Zero();     ///< [rad/s^2]
  Eigen::Vector3d al_des = Eigen::Vector3d::Zero();   ///< [rad/s^2]
  std::array<double, 4> delta_cmd{};                  ///< commanded actuators [rad]
  std::array<double, 4> delta_hat{};                  ///< estimated actual actuators [rad]
  double collective_power_bound = 0.0;   ///< power bound on the effective collective [rad]
  bool power_limited = false;            ///< the bound is active
  double power_available_W = 0.0;        ///< available power the bound used [W]
  double power_required_W = 0.0;         ///< Appendix A required-power estimate [W]
  bool power_saturation_sensed = false;  ///< throttle at its maximum or rotor-speed droop
  double rotor_speed_ratio = 1.0;        ///< Omega / Omega_ref (sensed)
  double w_norm = 0.0;                   ///< |W|_F
  double v_norm = 0.0;                   ///< |V|_F
  double e_outer = 0.0;                  ///< |p_rm - p| [m]
  double e_inner = 0.0;                  ///< |attitude error to the reference| [rad]
  FlightMode mode = FlightMode::kGround;
};

/// The controller. Deterministic, no allocation per update.
class AdaptiveController {
 public:
  AdaptiveController(const ControllerParams& p, const InversionModel& m);

  /// Starts at the navigation state: reference models at the state, network weights reset,
  /// actuator estimate at `delta`; mode Ground (then Take-off if auto_takeoff) or Hover.
  void reset(const core::NavState& nav, const RmaxControls& delta, bool on_ground,
             double ground_height);
  /// One update at time t [s]. `weight_on_skids` freezes the network and the horizontal loop;
  /// `sensed` (rotor speed, throttle saturation) feeds the power estimator and the rotor-speed
  /// hedge. `oracle_available_power_W` (the model's true available power) is read only with
  /// power_source oracle; no other path reads it. Writes the actuator commands.
  core::Status update(double t_s, const core::CommandSample& cmd, const core::NavState& nav,
                      bool weight_on_skids, const PowerSensing& sensed,
                      double oracle_available_power_W, RmaxControls& out);

  /// Mode requests (from timed events): take-off (on the ground), land, hold the hover here.
  void request_takeoff() { rt_.takeoff_requested = true; }
  void request_landing() { rt_.landing_requested = true; }
  void request_hover() { rt_.hover_requested = true; }
  /// Leaves a requested hover hold and follows the command again.
  void request_track() { rt_.hold_requested = false; }
  void set_ground_height(double z) { rt_.ground_height = z; }
  /// Run-time key nn_enabled: the parameters stay as loaded, the switch is run-time state.
  void set_nn_enabled(bool on) { rt_.nn_enabled = on; }

  FlightMode mode() const { return sig_.mode; }
  const ControllerSignals& signals() const { return sig_; }
  /// The parameters as loaded (constant: run-time keys change runtime(), not these).
  const ControllerParams& params() const { return p_; }
  /// What timed events change (the rmax vehicle's keys nn_enabled, ground_height, takeoff,
  /// land, hover, track) and reset() sets, initialised from the parameters.
  struct Runtime {
    bool nn_enabled = true;       ///< network adaptation on (starts as params().nn_enabled)
    double ground_height = -1e9;  ///< ground under the vehicle [m]
    /// Pending mode requests, taken (and cleared) by the next update.
    bool takeoff_requested = false, landing_requested = false, hover_requested = false;
    /// A hover hold is in force: the command is ignored until take-off or track.
    bool hold_requested = false;
  };
  const Runtime& runtime() const { return rt_; }
  const InversionModel& model() const { return m_; }
  const AdaptiveNetwork& network() const { return nn_; }
  const AvailablePowerEstimator& power_estimator() const { return pe_; }

  /// Log column names (with units) and values in that order.
  static std::vector<std::string> log_columns();
  void append_log_values(std::vector<double>& out) const;

 private:
  // The parts of update(), in its order.
  struct EffectiveCommand {  ///< what the reference models follow in this update (W)
    Eigen::Vector3d p, v, a;
    double yaw = 0.0, yaw_rate = 0.0;
  };
  struct Tracking {  ///< reference-model errors and the network's output
    Eigen::Vector3d e_o, ed_o, e_i, ed_i;
    double e_norm = 0.0;
    Eigen::Vector3d a_ad, al_ad;
  };
  struct Outputs {  ///< the pseudo-control terms of both loops (W outer, B inner)
    Eigen::Vector3d a_rm, a_pd, a_ad, a_des, a_h;
    Eigen::Vector3d al_rm, al_pd, al_ad, al_des, al_h;
  };
  /// The mode (requests, take-off, landing; sig_.mode) and the command it gives.
  EffectiveCommand effective_command(double t, double dt, const core::CommandSample& cmd,
                                     const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                                     bool weight_on_skids);
  /// Mode Ground: collective down, the rest at trim, reference models at the state.
  void rest_on_ground(double dt, const core::NavState& nav, const Eigen::Quaterniond& q,
                      RmaxControls& out);
  /// The outer reference model's acceleration (speed- and acceleration-limited).
  Eigen::Vector3d outer_reference_acceleration(const EffectiveCommand& cmd) const;
  /// The errors, the training signal r, the network's inputs and its output.
  Tracking tracking_and_network(const core::NavState& nav, const Eigen::Quaterniond& q,
                                const Eigen::Matrix3d& R_H);
  /// The collective under the power bound (sets the power signals).
  double power_bounded_collective(double collective, const Eigen::Vector3d& v,
                                  const Eigen::Vector3d& a_ad, const Eigen::Vector3d& t_axis,
                                  double thrust_scale, double omega_ratio,
                                  double oracle_available_power_W);
  void publish_signals(const Outputs& o, const Eigen::Quaterniond& q_des,
                       const std::array<double, 4>& c, double e_o_norm, double e_i_norm);
  /// The first non-finite quantity of the update, named; or a weight norm over its limit.
  core::Status check_finite(double t, const core::NavState& nav, const Outputs& o,
                            const std::array<double, 4>& c) const;
  void propagate_actuators(const std::array<double, 4>& cmd, double dt);

  const ControllerParams p_;
  Runtime rt_;
  const InversionModel m_;
  AdaptiveNetwork nn_;
  AvailablePowerEstimator pe_;
  // Gains.
  Eigen::Vector3d rm_kp_o_, rm_kd_o_, pd_kp_o_, pd_kd_o_;
  Eigen::Vector3d rm_kp_i_, rm_kd_i_, pd_kp_i_, pd_kd_i_;
  Eigen::Matrix<double, 6, 1> p12_, p22_;
  // State.
  Eigen::Vector3d p_rm_, v_rm_;
  Eigen::Quaterniond q_rm_;
  Eigen::Vector3d w_rm_;
  std::array<double, 4> delta_hat_{};
  Eigen::Vector3d hold_p_;
  double hold_yaw_ = 0.0;
  double t_last_ = 0.0;
  bool started_ = false;
  double t_track_ = 0.0;  ///< start of tracking (phase of the yaw oscillation)
  double t_ground_contact_ = -1.0;
  Eigen::Vector3d a_des_prev_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d al_des_prev_ = Eigen::Vector3d::Zero();
  Eigen::VectorXd x_nn_, r_nn_, rob_;
  ControllerSignals sig_;
};

}  // namespace ofn::vehicle
