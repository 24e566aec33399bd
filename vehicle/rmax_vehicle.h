// The `rmax` vehicle: the RMAX-class 6-DOF model (vehicle/rmax.h) flown by the neural-network
// adaptive controller with pseudo-control hedging (vehicle/adaptive_controller.h).
//
// Scenario keys (section `vehicle`, model rmax): every RMAX parameter key (vehicle/rmax_params.h;
// they describe the flown vehicle), plus
//   controller: {...}        gains and limits (parse_controller_params)
//   design_params: nominal   the controller's inversion is identified from the nominal
//                            parameters (vehicle/data/rmax.yaml) or from the flown ones (vehicle)
//   actuator_delay: 0 s      extra transport delay between the controller and the actuators
//   cg_offset: [0, 0, 0] m   c.g. displacement in B applied to the flown vehicle (the
//                            component positions move by -offset)
// Run-time keys: available_power_fraction, available_power [W], takeoff, land, hover, track
// (any value triggers), nn_enabled (0/1), ground_height [m].
#pragma once

#include <memory>
#include <vector>

#include "vehicle/adaptive_controller.h"
#include "vehicle/rmax.h"
#include "vehicle/vehicle.h"

namespace ofn::vehicle {

/// Everything the rmax vehicle is built from.
struct RmaxVehicleConfig {
  RmaxParams flown{};   ///< parameters of the flown model
  RmaxParams design{};  ///< parameters the controller is designed on
  ControllerParams controller{};
  double actuator_delay = 0.0;                          ///< extra command delay [s]
  Eigen::Vector3d cg_offset = Eigen::Vector3d::Zero();  ///< [m], body frame
};

/// Moves the c.g. by `offset` [m] (body frame): every component position shifts by -offset.
void apply_cg_offset(RmaxParams& p, const Eigen::Vector3d& offset);

/// Reads the `vehicle` section for model rmax (calls finish()). Throws core::ConfigError.
RmaxVehicleConfig parse_rmax_vehicle(core::Section& s);

/// Model + controller. The controller runs at the kernel's control rate; the model integrates
/// every tick with the last (possibly delayed) commands.
class RmaxVehicle final : public Vehicle {
 public:
  RmaxVehicle(const RmaxVehicleConfig& cfg, std::uint64_t seed);
  std::string model() const override { return "rmax"; }
  core::Status reset(const InitialCondition& ic) override;
  core::Status control(double t_s, const core::CommandSample& cmd,
                       const core::NavState& nav) override;
  core::Status integrate(double h_s) override;
  core::VehicleState state() const override { return model_.state(); }
  double collision_radius() const override { return cfg_.flown.collision_radius; }
  std::vector<std::string> runtime_keys() const override;
  core::Status check_runtime(const std::string& key, double value) const override;
  core::Status set_runtime(const std::string& key, double value) override;
  std::vector<std::string> log_columns() const override;
  void log_values(std::vector<double>& out) const override;

  RmaxModel& rmax() { return model_; }
  const RmaxModel& rmax() const { return model_; }
  AdaptiveController& controller() { return ctrl_; }
  const AdaptiveController& controller() const { return ctrl_; }
  const RmaxVehicleConfig& config() const { return cfg_; }
  /// A navigation solution equal to the truth (for tests and the benchmark).
  core::NavState truth_nav() const;

 private:
  const RmaxVehicleConfig cfg_;
  RmaxModel model_;
  AdaptiveController ctrl_;
  // Delay line of (time, command), fixed capacity.
  std::vector<std::pair<double, RmaxControls>> delay_;
  std::size_t head_ = 0, count_ = 0;
  RmaxControls applied_{};
  double t_ = 0.0;
  // Fault injection for the numerical-guard tests (run-time keys debug_nan_*; docs/reliability.md).
  bool debug_nan_controller_ = false;
};

}  // namespace ofn::vehicle
