#include "vehicle/wind.h"

#include <cmath>

namespace ofn::vehicle {

DrydenScales dryden_low_altitude(double h, double w20) {
  constexpr double kFt = 0.3048;
  const double h_ft = std::max(h, 3.0) / kFt;
  const double f = 0.177 + 0.000823 * h_ft;
  DrydenScales s;
  const double lw = h_ft * kFt;
  const double luv = h_ft / std::pow(f, 1.2) * kFt;
  s.length = Eigen::Vector3d(luv, luv, lw);
  const double sw = 0.1 * w20;
  const double suv = sw / std::pow(f, 0.4);
  s.sigma = Eigen::Vector3d(suv, suv, sw);
  return s;
}

namespace {

// Shaping filter x1' = (-x1 + n) / T, x2' = (-x2 + x1) / T driven by unit white noise n, output
// y = sqrt(3) x1 + (1 - sqrt(3)) x2 = x2 + sqrt(3) T x2'. Returns the exact one-step transition
// Phi and the Cholesky factor of the discrete noise covariance Qd.
void second_order(double T, double h, Eigen::Matrix2d& phi, Eigen::Matrix2d& qd) {
  const double e = std::exp(-h / T);
  phi << e, 0.0, e * h / T, e;
  // Qd = int_0^h e^{-2s/T} [[1/T^2, s/T^3], [s/T^3, s^2/T^4]] ds.
  const double a = 2.0 / T;
  const double ea = std::exp(-a * h);
  const double i0 = -std::expm1(-a * h) / a;
  const double i1 = (1.0 - ea * (1.0 + a * h)) / (a * a);
  const double i2 = (2.0 - ea * (a * a * h * h + 2.0 * a * h + 2.0)) / (a * a * a);
  qd << i0 / (T * T), i1 / (T * T * T), i1 / (T * T * T), i2 / (T * T * T * T);
}

Eigen::Matrix2d chol2(const Eigen::Matrix2d& q) {
  Eigen::Matrix2d l = Eigen::Matrix2d::Zero();
  l(0, 0) = std::sqrt(std::max(q(0, 0), 0.0));
  l(1, 0) = l(0, 0) > 0.0 ? q(1, 0) / l(0, 0) : 0.0;
  l(1, 1) = std::sqrt(std::max(q(1, 1) - l(1, 0) * l(1, 0), 0.0));
  return l;
}

// Stationary covariance of z <- Phi z + w, cov(w) = Qd, by the doubling algorithm.
Eigen::Matrix2d stationary(const Eigen::Matrix2d& phi, const Eigen::Matrix2d& qd) {
  Eigen::Matrix2d p = qd;
  Eigen::Matrix2d a = phi;
  for (int k = 0; k < 64; ++k) {
    p = p + a * p * a.transpose();
    a = a * a;
    if (a.cwiseAbs().maxCoeff() < 1e-18) break;
  }
  return p;
}

}  // namespace

DrydenTurbulence::DrydenTurbulence(const DrydenScales& scales, double airspeed, std::uint64_t seed)
    : scales_(scales), airspeed_(airspeed), rng_(seed, "vehicle.turbulence") {}

void DrydenTurbulence::discretise(double h) {
  h_ = h;
  const double tu = scales_.length.x() / airspeed_;
  u_phi_ = std::exp(-h / tu);
  u_q_ = scales_.sigma.x() * std::sqrt(std::max(0.0, -std::expm1(-2.0 * h / tu)));
  const double r3 = std::sqrt(3.0);
  for (int k = 0; k < 2; ++k) {
    const double T = scales_.length[k + 1] / airspeed_;
    Eigen::Matrix2d qd;
    second_order(T, h, phi_[k], qd);
    const Eigen::Matrix2d p = stationary(phi_[k], qd);
    const Eigen::Vector2d c(r3, 1.0 - r3);
    const double var = c.dot(p * c);
    const double gain = var > 0.0 ? scales_.sigma[k + 1] / std::sqrt(var) : 0.0;
    chol_[k] = chol2(qd);
    out_[k] = gain * c;
  }
}

void DrydenTurbulence::step(double h) {
  if (h != h_) {
    const bool first = h_ < 0.0;
    discretise(h);
    if (first) {
      // Start from the stationary distribution.
      u_state_ = scales_.sigma.x() * rng_.normal();
      for (int k = 0; k < 2; ++k) {
        Eigen::Matrix2d qd;
        Eigen::Matrix2d phi;
        second_order(scales_.length[k + 1] / airspeed_, h, phi, qd);
        const Eigen::Matrix2d l = chol2(stationary(phi, qd));
        const double n1 = rng_.normal();
        const double n2 = rng_.normal();
        z_[k] = l * Eigen::Vector2d(n1, n2);
      }
    }
  }
  u_state_ = u_phi_ * u_state_ + u_q_ * rng_.normal();
  for (int k = 0; k < 2; ++k) {
    const double n1 = rng_.normal();
    const double n2 = rng_.normal();
    z_[k] = phi_[k] * z_[k] + chol_[k] * Eigen::Vector2d(n1, n2);
  }
  vel_ = Eigen::Vector3d(u_state_, out_[0].dot(z_[0]), out_[1].dot(z_[1]));
}

}  // namespace ofn::vehicle
