// The boundary between the kernel and a vehicle: a flight controller plus its dynamics.
//
// The kernel calls, in its fixed step order: `control()` at the control rate (after the guidance
// has updated the command), then `integrate(h)` every tick. Timed events change run-time
// parameters through `set_runtime()`. Models: `point_mass` (thesis Eq. 69-71 with limits and a
// tracking law) and `rmax` (6-DOF helicopter under the adaptive controller).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/numeric.h"
#include "core/types.h"

namespace ofn::vehicle {

/// Initial condition from the scenario's mission.
struct InitialCondition {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< [m/s]
  double yaw = 0.0;                               ///< [rad]
  bool on_ground = false;                         ///< start resting on the ground
};

/// A flown vehicle: controller + dynamics. Not copyable; owned by the runner.
class Vehicle {
 public:
  virtual ~Vehicle() = default;
  /// Model name as in the scenario ("point_mass", "rmax").
  virtual std::string model() const = 0;
  /// Puts the vehicle at the initial condition (trimmed if airborne).
  virtual core::Status reset(const InitialCondition& ic) = 0;
  /// Controller update at time t with the latest command and navigation solution.
  virtual core::Status control(double t_s, const core::CommandSample& cmd,
                               const core::NavState& nav) = 0;
  /// Advances the dynamics by one base step h [s]; the controls stay as last set.
  virtual core::Status integrate(double h_s) = 0;
  /// Truth state after the last integrate(), by value: a model may compute parts of it from a
  /// cache that control() or a run-time key invalidates, so no reference into it outlives the
  /// call.
  virtual core::VehicleState state() const = 0;
  /// Collision size: radius of the sphere that contains the vehicle [m].
  virtual double collision_radius() const = 0;
  /// Keys that timed events may change (e.g. "available_power_fraction").
  virtual std::vector<std::string> runtime_keys() const = 0;
  /// Checks a timed event's value without applying it: good if `key` is a runtime key and
  /// `value` is acceptable, else a failure whose text says what is expected ("expected ...";
  /// the kernel checks every event this way at load). The same status type as the sensors'
  /// set_runtime and every step.
  virtual core::Status check_runtime(const std::string& key, double value) const = 0;
  /// Applies a timed event's value; fails, changing nothing, where check_runtime() refuses it.
  virtual core::Status set_runtime(const std::string& key, double value) = 0;
  /// Names (with units, e.g. "rotor_speed_rad_s") and current values of extra log columns.
  virtual std::vector<std::string> log_columns() const = 0;
  virtual void log_values(std::vector<double>& out) const = 0;
};

/// Builds the vehicle selected by `vehicle.model` from the `vehicle` section.
/// Throws core::ConfigError on bad parameters.
std::unique_ptr<Vehicle> make_vehicle(core::Section& vehicle_section, std::uint64_t seed);

}  // namespace ofn::vehicle
