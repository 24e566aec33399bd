#include "vehicle/rotor.h"

#include <algorithm>
#include <cmath>

namespace ofn::vehicle {

namespace {

// Blend weights of the descent inflow model (docs/vehicle.md, "Descent and vortex ring").
constexpr double kVrsBlendX = 0.6;  // axial: momentum theory at x = 0, empirical by x = -0.6
constexpr double kVrsMuLow = 0.5;   // edgewise: axial model below mu / lambda_h = 0.5 ...
constexpr double kVrsMuHigh = 1.5;  // ... Glauert above 1.5

double smoothstep01(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Hover induced-velocity ratio at edgewise speed ratio m = mu / lambda_h: i^4 + m^2 i^2 = 1.
double edgewise_ratio(double m) {
  const double m2 = m * m;
  return std::sqrt(0.5 * (-m2 + std::sqrt(m2 * m2 + 4.0)));
}

}  // namespace

double axial_descent_ratio(double x) {
  const double normal = 0.5 * (-x + std::sqrt(x * x + 4.0));
  double empirical;
  if (x >= -2.0) {
    empirical = 1.0 + x * (-1.125 + 0.013 + x * (-1.372 + x * (-1.718 + x * (-0.655))));
  } else {
    empirical = -0.5 * x - std::sqrt(0.25 * x * x - 1.0);
  }
  const double s = smoothstep01(-x / kVrsBlendX);
  return normal + s * (empirical - normal);
}

RotorSolution solve_rotor(const RotorParams& r, double rho, double omega, double theta0, double mu,
                          double lambda_c) {
  RotorSolution out;
  const double tip = omega * r.radius;
  if (!(std::abs(tip) >= 1.0)) {
    out.ok = std::isfinite(tip) && std::isfinite(theta0);
    return out;
  }
  const double sigma = r.solidity();
  const double a = r.lift_slope;
  const double mu2 = mu * mu;
  // C_T(lambda) = c0 - c1 lambda.
  const double c0 =
      0.5 * a * sigma * (theta0 * (1.0 / 3.0 + 0.5 * mu2) + r.twist * (0.25 + 0.25 * mu2));
  const double c1 = 0.25 * a * sigma;
  // g(li) = 2 li sqrt(mu^2 + (lc + li)^2) - C_T(lc + li); increasing for large |li|.
  auto g = [&](double li, double* dg) {
    const double lam = lambda_c + li;
    const double s = std::sqrt(mu2 + lam * lam + 1e-14);
    if (dg) *dg = 2.0 * s + 2.0 * li * lam / s + c1;
    return 2.0 * li * s - (c0 - c1 * lam);
  };
  // Glauert: root of g on the side where it changes sign (g(0) < 0 means positive thrust).
  auto glauert = [&](int& it) {
    double li = 0.0;
    const double g0 = g(0.0, nullptr);
    if (g0 == 0.0) return li;
    const double dir = g0 < 0.0 ? 1.0 : -1.0;
    const double ct_guess = c0 - c1 * lambda_c;
    const double s_guess = std::sqrt(mu2 + lambda_c * lambda_c);
    // Momentum-theory guess, then plain Newton (fast path).
    li = ct_guess / (2.0 * std::max(s_guess, std::sqrt(std::abs(ct_guess) * 0.5)));
    bool converged = false;
    for (it = 1; it <= 8; ++it) {
      double dg = 0.0;
      const double gv = g(li, &dg);
      if (!(dg > 0.0)) break;
      const double next = li - gv / dg;
      if (!(dir * next > 0.0)) break;
      const double step = next - li;
      li = next;
      if (std::abs(step) <= 1e-12 * (1.0 + std::abs(li))) {
        converged = true;
        break;
      }
    }
    if (!converged) {
      // Safeguarded Newton inside a bracket [lo, hi] (bisection when Newton leaves it).
      double lo = 0.0;
      double hi = dir * std::max(std::sqrt(std::abs(ct_guess) * 0.5), 1e-4);
      int expand = 0;
      while (dir * g(hi, nullptr) < 0.0 && expand < 60) {
        lo = hi;
        hi *= 2.0;
        ++expand;
      }
      li = 0.5 * (lo + hi);
      for (it = 1; it <= 100; ++it) {
        double dg = 0.0;
        const double gv = g(li, &dg);
        if (dir * gv < 0.0)
          lo = li;
        else
          hi = li;
        double next = (dg > 0.0) ? li - gv / dg : 0.5 * (lo + hi);
        if ((next - lo) * (next - hi) >= 0.0) next = 0.5 * (lo + hi);
        const double step = next - li;
        li = next;
        if (std::abs(step) <= 1e-13 * (1.0 + std::abs(li))) {
          converged = true;
          break;
        }
      }
      it += 8;
    }
    if (!converged) out.ok = false;
    return li;
  };
  double li = 0.0;
  int it = 0;
  // Descent with positive thrust at low edgewise speed: solve for lambda_h = y = sqrt(C_T / 2),
  // H(y) = 2 y^2 - C_T(lambda_c + y F(lambda_c / y) E(mu / y)) = 0 on (0, y_hi], Illinois method
  // (H(0+) < 0 < H(y_hi), H increasing); then blend with Glauert's inflow as mu / lambda_h rises.
  const double ct_free = c0 - c1 * lambda_c;
  const bool descent = r.vortex_ring_model && lambda_c < 0.0 && ct_free > 0.0 &&
                       mu < kVrsMuHigh * std::sqrt(0.5 * ct_free);
  if (descent) {
    auto ratio = [&](double y) {
      return axial_descent_ratio(lambda_c / y) * edgewise_ratio(mu / y);
    };
    auto H = [&](double y) { return 2.0 * y * y - ct_free + c1 * y * ratio(y); };
    double ya = 0.0, fya = -ct_free;
    double yb = std::sqrt(0.5 * ct_free), fyb = H(yb);
    int side = 0;
    double y = yb;
    bool converged = false;
    for (it = 1; it <= 200; ++it) {
      y = (ya * fyb - yb * fya) / (fyb - fya);
      if (!(y > ya && y < yb)) y = 0.5 * (ya + yb);
      const double fy = H(y);
      if (std::abs(fy) <= 1e-14 * ct_free || (yb - ya) <= 1e-14 * yb) {
        converged = true;
        break;
      }
      if ((fy < 0.0) == (fya < 0.0)) {
        ya = y;
        fya = fy;
        if (side == -1) fyb *= 0.5;
        side = -1;
      } else {
        yb = y;
        fyb = fy;
        if (side == 1) fya *= 0.5;
        side = 1;
      }
    }
    if (!converged) out.ok = false;
    li = y * ratio(y);
    const double w = 1.0 - smoothstep01((mu / y - kVrsMuLow) / (kVrsMuHigh - kVrsMuLow));
    if (w < 1.0) {
      int it_g = 0;
      li = w * li + (1.0 - w) * glauert(it_g);
      it += it_g;
    }
  } else {
    li = glauert(it);
  }
  const double lam = lambda_c + li;
  out.lambda_i = li;
  out.lambda = lam;
  out.ct = c0 - c1 * lam;
  out.iterations = it;
  const double area = r.area();
  const double dyn = rho * area * tip * tip;  // rho A (Omega R)^2
  out.thrust = dyn * out.ct;
  const double cq_ind = r.induced_power_factor * out.ct * li;
  const double cq_ax = out.ct * lambda_c;
  const double cq_prof = sigma * r.cd0 / 8.0 * (1.0 + r.profile_k * mu2);
  const double pscale = dyn * std::abs(tip);  // rho A (Omega R)^3
  out.power_induced = pscale * cq_ind;
  out.power_axial = pscale * cq_ax;
  out.power_profile = pscale * cq_prof;
  out.power = out.power_induced + out.power_axial + out.power_profile;
  out.torque = out.power / omega;
  out.v_induced = li * tip;
  if (!std::isfinite(out.thrust) || !std::isfinite(out.torque)) out.ok = false;
  return out;
}

RotorSolution solve_rotor_speeds(const RotorParams& r, double rho, double omega, double theta0,
                                 double v_inplane, double v_axial) {
  const double tip = omega * r.radius;
  if (!(std::abs(tip) >= 1.0)) return solve_rotor(r, rho, omega, theta0, 0.0, 0.0);
  return solve_rotor(r, rho, omega, theta0, v_inplane / tip, v_axial / tip);
}

}  // namespace ofn::vehicle
