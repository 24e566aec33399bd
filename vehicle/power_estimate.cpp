#include "vehicle/power_estimate.h"

#include <cmath>

namespace ofn::vehicle {

AppendixAPower appendix_a_power(const RmaxParams& p, double speed, double climb, double mass) {
  AppendixAPower out;
  const double rho = p.air_density;
  const auto& r = p.main_rotor;
  const double area = r.area();
  const double weight = mass * p.gravity;
  const double kappa = r.induced_power_factor;
  // Eq. 95, 96.
  const double vh = std::sqrt(weight / (2.0 * rho * area));
  const double ph = weight * vh;
  out.v_hover = vh;
  out.power_hover = ph;
  // Eq. 98 with alpha = 0 (corrected): forward-flight induced velocity ratio.
  const double x = speed / vh;
  const double vi_ratio = std::sqrt(std::sqrt(0.25 * x * x * x * x + 1.0) - 0.5 * x * x);
  if (speed < p.appendix_a_airplane_speed) {
    // Eq. 103 (climb) or Eq. 102 (descent) give induced + climb power at low speed.
    const double c = climb / (2.0 * vh);
    double ind_plus_climb_ideal;
    if (climb >= 0.0) {
      ind_plus_climb_ideal = ph * (c + std::sqrt(c * c + 1.0));
    } else {
      ind_plus_climb_ideal = ph * (1.0 - climb / vh);
    }
    out.climb = weight * climb;
    out.induced = kappa * (ind_plus_climb_ideal - out.climb) * vi_ratio;
  } else {
    out.climb = weight * climb;
    out.induced = kappa * weight * vh * vi_ratio;  // Eq. 100 with |T| = W (Eq. 99)
  }
  // Eq. 101 (corrected): profile power.
  const double tip = p.rotor_speed * r.radius;
  const double mu = speed / tip;
  out.profile =
      r.solidity() * r.cd0 / 8.0 * (1.0 + r.profile_k * mu * mu) * rho * area * tip * tip * tip;
  // Parasite power of the fuselage drag area.
  out.parasite = 0.5 * rho * p.fuselage_drag_area.x() * speed * speed * speed;
  const double main = out.induced + out.profile + out.parasite + out.climb;
  out.tail = p.appendix_a_tail_fraction * main;
  out.total = main + out.tail;
  return out;
}

}  // namespace ofn::vehicle
