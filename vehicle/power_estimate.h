// Required-power estimate of the thesis's Appendix A (Eq. 95-103, after Kong et al.), written
// independently of the blade-element model so that the two can be compared.
//
// Two corrections to the printed text (see docs/vehicle.md):
//  - profile power P_0 = sigma C_d0 / 8 (1 + K mu^2) rho A (Omega R)^3 (the text multiplies by
//    P_h, which makes the term negligible);
//  - forward-flight induced velocity (Eq. 98, alpha = 0):
//    v_i = v_h sqrt( sqrt(1/4 (V/v_h)^4 + 1) - 1/2 (V/v_h)^2 ) (the "+ 1" is missing in the text).
// Below the "airplane" speed (15 ft/s) the climb power follows Eq. 103, scaled by the
// forward-flight induced-velocity ratio so that it equals Eq. 98 at zero climb; above it the
// climb power is W v_c. Induced power carries the induced-power factor kappa. Tail rotor power is
// a fixed fraction (3-5 % in the text) of the main-rotor power. Parasite power 1/2 rho f V^3 with
// f the fuselage's longitudinal drag area.
#pragma once

#include "vehicle/rmax_params.h"

namespace ofn::vehicle {

/// Power components of the Appendix A estimate [W] and the hover reference values.
struct AppendixAPower {
  double induced = 0.0;
  double profile = 0.0;
  double parasite = 0.0;
  double tail = 0.0;
  double climb = 0.0;
  double total = 0.0;
  double v_hover = 0.0;      ///< ideal hover induced velocity v_h [m/s] (Eq. 95)
  double power_hover = 0.0;  ///< ideal hover power P_h = W v_h [W] (Eq. 96)
};

/// Appendix A estimate at horizontal speed `speed` [m/s], climb rate `climb` [m/s] and mass
/// `mass` [kg], using the rotor, fuselage and atmosphere data of `p`.
AppendixAPower appendix_a_power(const RmaxParams& p, double speed, double climb, double mass);

}  // namespace ofn::vehicle
