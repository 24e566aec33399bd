// The thesis's planning model as a flown vehicle (Eq. 69-71): position, velocity and an
// acceleration that follows its command through a first-order lag per axis, with speed and
// acceleration limits, under a PD tracking law on the command trajectory. For guidance-only
// studies: it isolates guidance from vehicle effects (ideal tracking up to the lag).
#pragma once

#include "vehicle/vehicle.h"

namespace ofn::vehicle {

/// Constant parameters of the point-mass vehicle (SI).
struct PointMassParams {
  Eigen::Vector3d tau = Eigen::Vector3d::Constant(0.3);  ///< acceleration lag per axis [s]
  double max_speed_horizontal = 30.0;                    ///< [m/s]
  double max_climb_rate = 9.0;                           ///< [m/s]
  double max_descent_rate = 6.0;                         ///< [m/s] (positive number)
  double max_accel = 5.0;                                ///< norm of the commanded acceleration
  double max_yaw_rate = 1.0;                             ///< [rad/s]
  double kp = 1.0;                                       ///< position gain [1/s^2]
  double kd = 1.8;                                       ///< velocity gain [1/s]
  double radius = 1.8;                                   ///< collision radius [m]
};

/// Reads `vehicle` keys of the point-mass model (`tau`, limits, gains). Leaves finish() to the
/// caller.
PointMassParams parse_point_mass(core::Section& s);

/// Exact solution of Eq. 69-71 over one step of length h with a constant command a_c:
/// a' = (a_c - a)/tau. Updates p, v, a per axis. Exposed for tests.
void point_mass_propagate(const Eigen::Vector3d& tau, const Eigen::Vector3d& a_c, double h,
                          Eigen::Vector3d& p, Eigen::Vector3d& v, Eigen::Vector3d& a);

/// The point-mass vehicle (model "point_mass").
class PointMassVehicle final : public Vehicle {
 public:
  explicit PointMassVehicle(const PointMassParams& p)
      : params_(p),
        rt_{p.max_speed_horizontal, p.max_climb_rate, p.max_descent_rate, p.max_accel} {}
  std::string model() const override { return "point_mass"; }
  core::Status reset(const InitialCondition& ic) override;
  core::Status control(double t_s, const core::CommandSample& cmd,
                       const core::NavState& nav) override;
  core::Status integrate(double h_s) override;
  core::VehicleState state() const override { return state_; }
  double collision_radius() const override { return params_.radius; }
  std::vector<std::string> runtime_keys() const override;
  core::Status check_runtime(const std::string& key, double value) const override;
  core::Status set_runtime(const std::string& key, double value) override;
  std::vector<std::string> log_columns() const override;
  void log_values(std::vector<double>& out) const override;

  /// The parameters as loaded (constant: run-time keys change runtime(), not these).
  const PointMassParams& params() const { return params_; }
  /// The limits timed events change (runtime_keys()), initialised from the parameters.
  struct Runtime {
    double max_speed_horizontal = 0.0;  ///< [m/s]
    double max_climb_rate = 0.0;        ///< [m/s]
    double max_descent_rate = 0.0;      ///< [m/s]
    double max_accel = 0.0;             ///< [m/s^2]
  };
  const Runtime& runtime() const { return rt_; }
  const Eigen::Vector3d& accel_command() const { return a_cmd_; }

 private:
  const PointMassParams params_;
  Runtime rt_;
  core::VehicleState state_;
  Eigen::Vector3d a_cmd_ = Eigen::Vector3d::Zero();
  double yaw_ = 0.0;
  double yaw_cmd_ = 0.0;
  // Fault injection for the numerical-guard tests (run-time keys debug_nan_*; docs/reliability.md).
  bool debug_nan_dynamics_ = false;
  bool debug_nan_controller_ = false;
};

}  // namespace ofn::vehicle
