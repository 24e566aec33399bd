// Trim and performance of the RMAX-class model: Newton on controls, attitude and TPP flapping for
// steady straight flight, and the power-required curve and climb limits derived from it.
//
// A trim is steady, wings-level-heading-zero straight flight in still air at horizontal speed V
// (along world x) and climb rate v_c: world velocity (V, 0, v_c), body rates zero, rotor at the
// governed speed. Unknowns: collective, both cyclics, pedal, roll, pitch, a1, b1 (8); equations:
// translational acceleration (3), angular acceleration (3), flapping rates (2). The engine is
// not an unknown: the required power is an output and is compared with the available power.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>

#include "vehicle/rmax.h"

namespace ofn::vehicle {

/// What to trim for.
struct TrimRequest {
  double speed = 0.0;                       ///< horizontal airspeed, forward [m/s]
  double climb = 0.0;                       ///< climb rate [m/s]
  std::optional<double> mass;               ///< flight mass [kg] (default: params)
  std::optional<double> available_power_W;  ///< available power [W] (default: params)
  double altitude = 100.0;                  ///< height of the trim point (no ground) [m]
};

/// Power required by components [W]; they sum to `total` (shaft power of both rotors).
struct PowerBreakdown {
  double induced = 0.0;   ///< main rotor induced power (kappa T v_i)
  double profile = 0.0;   ///< main rotor blade profile power
  double parasite = 0.0;  ///< main rotor work against fuselage, surface and rotor-wash drag
  double tail = 0.0;      ///< tail rotor shaft power
  double climb = 0.0;     ///< m g v_c
  double total = 0.0;
};

/// A solved (or failed) trim.
struct TrimResult {
  bool converged = false;
  int iterations = 0;
  RmaxControls controls{};   ///< trimmed actuator positions [rad]
  double roll = 0.0;         ///< [rad], right wing down positive
  double pitch = 0.0;        ///< [rad], nose up positive
  double a1 = 0.0;           ///< TPP forward tilt [rad]
  double b1 = 0.0;           ///< TPP left tilt [rad]
  double rotor_speed = 0.0;  ///< [rad/s]
  double mass = 0.0;         ///< [kg]
  PowerBreakdown power{};
  double available_power_W = 0.0;
  bool power_limited = false;          ///< required power above available
  bool controls_within_limits = true;  ///< every control inside its actuator's position limits
  double residual_accel = 0.0;         ///< |translational acceleration| [m/s^2]
  double residual_ang_accel = 0.0;     ///< |angular acceleration| [rad/s^2]
  double residual_flap = 0.0;          ///< |flapping rates| [rad/s]
  RmaxStateVector state = RmaxStateVector::Zero();  ///< trimmed state (governor set for the power)
  RmaxOutputs outputs{};
};

/// Solves the trim. `params` with `req.mass` replacing the mass. `warm` (optional) starts Newton
/// from a previous solution. Never throws; `converged` tells.
TrimResult trim_rmax(const RmaxParams& params, const TrimRequest& req,
                     const TrimResult* warm = nullptr);

/// The trimmed state moved to position `p_W` [m] and rotated about the vertical to heading `yaw`
/// [rad] (the trim is computed flying along world x; still air makes the result the same trim).
RmaxStateVector place_trim(const TrimResult& t, const Eigen::Vector3d& p_W, double yaw);

/// The trim as JSON (keys carry units): converged, iterations, speed_mps, climb_mps, mass_kg,
/// controls {collective_rad, lon_cyclic_rad, lat_cyclic_rad, pedal_rad, normalized {...}},
/// attitude_rad {roll, pitch, yaw}, flapping_rad {a1_forward, b1_left}, rotor_speed_rad_s,
/// power_required_W {induced, profile, parasite, tail, climb, total}, power_available_W,
/// power_limited, controls_within_limits, residual_accel_mps2, residual_ang_accel_radps2,
/// main_rotor_thrust_N, tail_rotor_thrust_N, appendix_a_power_W {...}.
nlohmann::json trim_json(const RmaxParams& params, const TrimRequest& req);

/// Steady vertical climb rate [m/s] at which the required power equals `available_power_W`, at
/// mass `mass` [kg]. 0 if the vehicle cannot hover; NaN if no trim converges.
double max_vertical_climb_rate(const RmaxParams& params, double mass, double available_power_W);

/// Best steady climb rate over forward speeds 0..max_speed and the speed where it is reached.
struct ForwardClimb {
  double climb_rate = 0.0;  ///< [m/s]
  double speed = 0.0;       ///< [m/s]
};
ForwardClimb max_forward_climb_rate(const RmaxParams& params, double mass, double available_power_W,
                                    double max_speed);

/// Power required [W] for a steady flight condition (total of PowerBreakdown); NaN if the trim
/// does not converge.
double power_required(const RmaxParams& params, double speed, double climb, double mass);

/// What the performance curve covers.
struct CurveRequest {
  std::optional<double> mass;               ///< [kg]
  std::optional<double> available_power_W;  ///< [W]
  double max_speed = 18.288;                ///< 60 ft/s
  double speed_step = 1.524;                ///< 5 ft/s
  double climb_search_max_speed = 25.0;     ///< forward speeds searched for the best climb [m/s]
};

/// Power-required curve from hover to `max_speed` with the Appendix A estimate beside it, plus
/// max_climb_rate_mps (vertical), max_climb_rate_forward_mps with max_climb_forward_speed_mps,
/// min_power_speed_mps, and power_fraction_for_18ftps_climb (the available-power fraction at
/// which the vertical climb saturates at 18 ft/s).
nlohmann::json performance_json(const RmaxParams& params, const CurveRequest& req);

}  // namespace ofn::vehicle
