#include "vehicle/rotor.h"

#include <cmath>

namespace ofn::vehicle {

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
  const double g0 = g(0.0, nullptr);
  double li = 0.0;
  int it = 0;
  if (g0 != 0.0) {
    // The root lies on the side where g changes sign (g(0) < 0 means positive thrust).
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
