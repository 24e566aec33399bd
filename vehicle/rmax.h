// RMAX-class 6-DOF helicopter dynamics (a Gavrilets/Mettler-type component build-up, see
// docs/vehicle.md), integrated with SUNDIALS ARKODE ERKStep at a fixed step with the classical
// 4th-order Runge-Kutta table.
//
// Frames: world W right-handed, z up; body B x forward, y left, z up; `q_WB` rotates body vectors
// into the world frame. Attitude angles reported by this module: roll (right wing down
// positive), pitch (nose up positive), yaw (counter-clockwise from above), q_WB = Rz(yaw)
// Ry(-pitch) Rx(roll).
//
// State vector (RmaxStateVector, 21 entries, see `rmax_state`): position and velocity of the
// c.g. in W, attitude quaternion (w, x, y, z), body rates, main-rotor TPP tilts a1 (forward
// positive) and b1 (left positive), rotor speed, governor integrator, and the four actuator
// positions. Order inside `rmax_derivatives` (fixed): actuators, main rotor (inflow, thrust,
// torque, flapping), tail rotor, fuselage, stabiliser, fin, skids, engine and governor, rigid
// body.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/numeric.h"
#include "core/types.h"
#include "vehicle/rmax_params.h"
#include "vehicle/rotor.h"
#include "vehicle/wind.h"

namespace ofn::vehicle {

/// Actuator commands as physical blade-pitch angles [rad]. Commands outside the position limits
/// are clamped by the actuators; the actuators also limit rate and lag (first-order servo).
struct RmaxControls {
  double collective = 0.0;  ///< main-rotor collective theta0 [rad]
  double lon_cyclic = 0.0;  ///< longitudinal cyclic [rad]; + tilts the TPP forward (nose down)
  double lat_cyclic = 0.0;  ///< lateral cyclic [rad]; + tilts the TPP right (roll right)
  double pedal = 0.0;  ///< tail-rotor collective [rad]; + pushes the tail left (nose left, +yaw)
  std::array<double, 4> as_array() const { return {collective, lon_cyclic, lat_cyclic, pedal}; }
  static RmaxControls from_array(const std::array<double, 4>& a) {
    return {a[0], a[1], a[2], a[3]};
  }
};

/// Normalised commands in [-1, 1] (-1 = lower limit, +1 = upper limit of each actuator) to
/// physical angles. Values outside [-1, 1] extrapolate linearly (then the actuator clamps).
RmaxControls controls_from_normalized(const RmaxParams& p, const std::array<double, 4>& n);
/// Inverse of controls_from_normalized.
std::array<double, 4> normalized_from_controls(const RmaxParams& p, const RmaxControls& c);

/// Indices into the state vector.
namespace rmax_state {
inline constexpr int kP = 0;       ///< p_W [m], 3
inline constexpr int kV = 3;       ///< v_W [m/s], 3
inline constexpr int kQ = 6;       ///< q_WB (w, x, y, z), 4
inline constexpr int kW = 10;      ///< w_B [rad/s], 3
inline constexpr int kA1 = 13;     ///< TPP tilt forward [rad]
inline constexpr int kB1 = 14;     ///< TPP tilt left [rad]
inline constexpr int kOmega = 15;  ///< main rotor speed [rad/s]
inline constexpr int kGov = 16;    ///< governor integrator [s]
inline constexpr int kAct = 17;    ///< actuator positions (collective, lon, lat, pedal) [rad], 4
inline constexpr int kN = 21;
}  // namespace rmax_state

using RmaxStateVector = Eigen::Matrix<double, rmax_state::kN, 1>;

/// External inputs held constant over a step (zero-order hold).
struct RmaxInputs {
  RmaxControls cmd{};                                ///< actuator commands
  Eigen::Vector3d wind_W = Eigen::Vector3d::Zero();  ///< air velocity at the vehicle [m/s]
  double available_power_W = 0.0;                    ///< engine power available [W]
  double ground_height = -1e9;                       ///< height of flat ground under the skids [m]
};

/// Quantities computed alongside the derivatives (filled by rmax_derivatives when asked).
struct RmaxOutputs {
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();      ///< kinematic acceleration [m/s^2]
  Eigen::Vector3d w_dot_B = Eigen::Vector3d::Zero();  ///< angular acceleration [rad/s^2]
  Eigen::Vector3d force_B = Eigen::Vector3d::Zero();  ///< aerodynamic force (no gravity/ground) [N]
  Eigen::Vector3d moment_B = Eigen::Vector3d::Zero();  ///< total moment about the c.g. [N m]
  RotorSolution main{};                                ///< main rotor
  RotorSolution tail{};                                ///< tail rotor (power at the tail shaft)
  double shaft_power_W = 0.0;                          ///< power absorbed by both rotors [W]
  double engine_power_W = 0.0;                         ///< power delivered by the engine [W]
  double power_command_W = 0.0;                        ///< governor's power command [W]
  double power_limit_W = 0.0;          ///< available power at the current rotor speed [W]
  bool governor_saturated = false;     ///< power command above the limit (or below zero)
  double fuselage_drag_power_W = 0.0;  ///< -F_fuselage . v_air [W]
  double a1_steady = 0.0;              ///< steady-state TPP tilts for the current inputs [rad]
  double b1_steady = 0.0;
  int contacts = 0;             ///< skid points touching the ground
  double ground_force_N = 0.0;  ///< total normal ground force [N]
};

/// The model's right-hand side: xdot = f(x, inputs). Pure (no state), no allocation. Returns
/// false and sets `*failure` (if given) to the name of the offending quantity when a component
/// gives a non-finite value or the inflow iteration fails.
bool rmax_derivatives(const RmaxParams& p, const RmaxInputs& in, const double* x, double* xdot,
                      RmaxOutputs* out, const char** failure = nullptr);

/// Attitude from roll/pitch/yaw [rad] as defined in this header.
Eigen::Quaterniond rmax_attitude(double roll, double pitch, double yaw);
/// roll, pitch, yaw [rad] of an attitude (inverse of rmax_attitude for |pitch| < pi/2).
Eigen::Vector3d rmax_euler(const Eigen::Quaterniond& q_WB);

/// A state with the given pose and rates, the TPP at rest, the actuators at `c`, the rotor at
/// `omega` and the governor integrator at `gov`.
RmaxStateVector make_rmax_state(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W,
                                const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& w_B,
                                const RmaxControls& c, double omega, double gov);

/// Governor integrator value that makes the engine deliver `power_W` at the governed speed.
double governor_state_for_power(const RmaxParams& p, double power_W);

/// The helicopter model: owns its state, its inputs and the ARKODE integrator. Not copyable.
///
/// Use from a controller (one base step, in this order): `set_controls(c)` (held until changed),
/// `integrate(h)`, then read `state()`, `actuator_positions()`, `outputs()`. Timed events call
/// `set_available_power_W()` / `set_available_power_fraction()`, `set_ground_height()` and
/// `set_steady_wind()`; these change runtime(), never params().
class RmaxModel {
 public:
  /// `seed` seeds the turbulence (stream "vehicle.turbulence"). The initial state is at the
  /// origin, level, at rest, rotor at the governed speed, controls zero, no ground: call
  /// `set_state_vector()` (e.g. with `place_trim()`) or `reset_on_ground()` before flying.
  explicit RmaxModel(const RmaxParams& params, std::uint64_t seed = 0);
  ~RmaxModel();
  RmaxModel(const RmaxModel&) = delete;
  RmaxModel& operator=(const RmaxModel&) = delete;

  /// The parameters as loaded (constant: run-time changes go to runtime(), not these).
  const RmaxParams& params() const { return params_; }
  /// What timed events and resets change, initialised from the parameters.
  struct Runtime {
    double available_power_W = 0.0;  ///< engine power available [W]
    double ground_height = -1e9;     ///< flat ground under the skids [m] (none: very low)
    Eigen::Vector3d steady_wind_W = Eigen::Vector3d::Zero();  ///< steady wind [m/s], world
  };
  const Runtime& runtime() const { return rt_; }

  /// Sets the actuator commands (physical, rad); held until the next call.
  void set_controls(const RmaxControls& c) {
    cmd_ = c;
    outputs_valid_ = false;
  }
  /// Last commanded controls (before the actuator limits).
  const RmaxControls& controls() const { return cmd_; }
  /// Actual actuator positions after position limits, rate limits and servo lag (for pseudo-
  /// control hedging).
  RmaxControls actuator_positions() const;

  /// Advances the dynamics by h [s] with one fixed RK4 step. Fails (state unchanged in time,
  /// message naming the quantity) on a non-finite state or an ARKODE error.
  core::Status integrate(double h);

  /// Truth state after the last integrate() or reset, by value (the acceleration, power and
  /// contact fields come from a cache that the next input or step invalidates, so no reference
  /// into it is handed out). They need one right-hand-side evaluation, done on the first read
  /// after a step.
  core::VehicleState state() const;
  /// Copies the truth state into `s`.
  void fill_state(core::VehicleState& s) const { s = state(); }
  /// Full model state.
  const RmaxStateVector& state_vector() const { return x_; }
  /// Quantities computed with the current state and inputs (evaluated on first read).
  const RmaxOutputs& outputs() const;
  /// Time since the last reset [s].
  double time() const { return t_; }

  /// Replaces the full state (e.g. a trim); the time restarts at 0.
  void set_state_vector(const RmaxStateVector& x);
  /// Rests the vehicle on flat ground at height `ground_height` below horizontal position
  /// `p_xy_W`, heading `yaw`, rotor at the governed speed, actuators at `c`.
  void reset_on_ground(const Eigen::Vector2d& p_xy_W, double yaw, double ground_height,
                       const RmaxControls& c);

  /// Available engine power [W] (run-time parameter).
  void set_available_power_W(double w) {
    rt_.available_power_W = w;
    outputs_valid_ = false;
  }
  /// Available power as a fraction of `rated_power_W`.
  void set_available_power_fraction(double f) { set_available_power_W(f * params_.rated_power_W); }
  double available_power_W() const { return rt_.available_power_W; }
  /// Main rotor speed [rad/s].
  double rotor_speed() const { return x_[rmax_state::kOmega]; }
  /// Height of the flat ground under the vehicle [m] (no ground: a large negative number).
  void set_ground_height(double z) {
    rt_.ground_height = z;
    outputs_valid_ = false;
  }
  /// Steady wind [m/s] (world frame); turbulence, if enabled, is added on top.
  void set_steady_wind(const Eigen::Vector3d& w) {
    rt_.steady_wind_W = w;
    if (!params_.turbulence.enabled) wind_W_ = w;
    outputs_valid_ = false;
  }
  /// Current air velocity at the vehicle (steady + turbulence) [m/s].
  const Eigen::Vector3d& wind_W() const { return wind_W_; }

 private:
  friend struct RmaxModelAccess;
  void update_outputs() const;
  /// The inputs rmax_derivatives sees: the held commands and air velocity, and runtime().
  RmaxInputs held_inputs() const {
    return {cmd_, wind_W_, rt_.available_power_W, rt_.ground_height};
  }

  const RmaxParams params_;
  Runtime rt_;
  RmaxControls cmd_{};                                ///< held actuator commands
  Eigen::Vector3d wind_W_ = Eigen::Vector3d::Zero();  ///< steady + turbulence, this step
  DrydenTurbulence turbulence_{};
  RmaxStateVector x_ = RmaxStateVector::Zero();
  mutable RmaxOutputs out_{};
  mutable core::VehicleState vstate_{};
  mutable bool outputs_valid_ = false;
  mutable const char* output_failure_ = nullptr;
  double t_ = 0.0;
  double h_last_ = -1.0;
  const char* failure_ = nullptr;
  // SUNDIALS objects (opaque here to keep SUNDIALS headers private to the library).
  void* ctx_ = nullptr;
  void* y_ = nullptr;
  void* mem_ = nullptr;
};

/// Names (with units) of the model's extra log columns, in the order of rmax_log_values():
/// rotor_speed_rad_s, shaft_power_W, engine_power_W, power_limit_W, power_available_W,
/// governor_saturated, collective_rad, lon_cyclic_rad, lat_cyclic_rad, pedal_rad (actuator
/// positions), a1_rad, b1_rad, main_thrust_N, tail_thrust_N, wind_x_mps, wind_y_mps, wind_z_mps.
std::vector<std::string> rmax_log_columns();
/// Current values of those columns (resizes `out` only if its size differs).
void rmax_log_values(const RmaxModel& m, std::vector<double>& out);

}  // namespace ofn::vehicle
