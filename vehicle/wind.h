// Wind: steady plus seeded Dryden turbulence (MIL-F-8785C, low-altitude form).
//
// The three turbulence components are generated in the world frame (u along world x, v along
// world y, w vertical) with the Dryden spectra: u first order, v and w second order
// (1 + sqrt(3) T s) / (1 + T s)^2 with T = L / V. The spectra are evaluated once at the reference
// height and airspeed of TurbulenceParams (the process does not follow the vehicle's speed).
// Each step is an exact discretisation of the shaping filters driven by white noise, so the
// component variances equal sigma^2 for any step size; the initial state is drawn from the
// stationary distribution. Deterministic: the noise comes from a core::Rng owned by the object.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "core/rng.h"
#include "vehicle/rmax_params.h"

namespace ofn::vehicle {

/// Intensities and length scales of the Dryden model at one height.
struct DrydenScales {
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();   ///< sigma_u, sigma_v, sigma_w [m/s]
  Eigen::Vector3d length = Eigen::Vector3d::Ones();  ///< L_u, L_v, L_w [m]
};

/// MIL-F-8785C low-altitude scales for height `h` [m] and wind at 20 ft `w20` [m/s]:
/// L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2, sigma_w = 0.1 W20,
/// sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4 (h in feet inside the formulas).
DrydenScales dryden_low_altitude(double h, double w20);

/// Dryden turbulence generator. Call `step(h)` once per base step; `velocity_W()` is then held
/// constant over the step (zero-order hold).
class DrydenTurbulence {
 public:
  DrydenTurbulence() = default;
  /// `scales` intensities/lengths, `airspeed` [m/s] sets T = L / V, `seed` and the stream
  /// name "vehicle.turbulence" seed the generator.
  DrydenTurbulence(const DrydenScales& scales, double airspeed, std::uint64_t seed);
  /// Advances by `h` [s] (the discretisation is recomputed only when h changes).
  void step(double h);
  /// Current turbulence velocity (air velocity) [m/s], world frame.
  const Eigen::Vector3d& velocity_W() const { return vel_; }
  const DrydenScales& scales() const { return scales_; }

 private:
  void discretise(double h);
  DrydenScales scales_{};
  double airspeed_ = 10.0;
  core::Rng rng_{};
  double h_ = -1.0;
  // u: x <- phi x + q n.  v, w: z <- Phi z + L n2, y = c . z.
  double u_state_ = 0.0, u_phi_ = 0.0, u_q_ = 0.0;
  Eigen::Vector2d z_[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  Eigen::Matrix2d phi_[2] = {Eigen::Matrix2d::Zero(), Eigen::Matrix2d::Zero()};
  Eigen::Matrix2d chol_[2] = {Eigen::Matrix2d::Zero(), Eigen::Matrix2d::Zero()};
  Eigen::Vector2d out_[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  Eigen::Vector3d vel_ = Eigen::Vector3d::Zero();
};

}  // namespace ofn::vehicle
