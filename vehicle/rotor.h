// Rotor thrust, inflow and torque from blade-element and momentum theory (free functions).
//
// Non-dimensional quantities follow the usual convention: mu = in-plane airspeed / (Omega R),
// lambda_c = airspeed along the rotor axis / (Omega R), positive when the rotor moves along its
// thrust direction (climb: the air passes through the disk in the direction opposite to thrust),
// lambda_i = induced inflow / (Omega R), lambda = lambda_c + lambda_i.
//
// Thrust (uniform inflow, linear twist, no tip loss):
//   C_T = (a sigma / 2) [theta0 (1/3 + mu^2/2) + theta_tw (1/4 + mu^2/4) - lambda / 2]
// Inflow (Glauert): lambda_i = C_T / (2 sqrt(mu^2 + lambda^2)), solved for lambda_i by Newton
// (bracketed fallback) in hover, climb and forward flight. In descent with an edgewise speed below
// 1.5 lambda_h (and `vortex_ring_model` on) the induced inflow is instead
// lambda_i = lambda_h F(lambda_c / lambda_h, mu / lambda_h), lambda_h = sqrt(C_T / 2), with F the
// axial_descent_ratio() scaled by the hover edgewise ratio, blended into Glauert's solution
// between mu / lambda_h = 0.5 and 1.5; the thrust equation is then solved for lambda_h (unique
// root, Illinois method). This is continuous everywhere and follows the empirical vortex-ring data
// in slow axial descent (docs/vehicle.md).
// Torque: C_Q = kappa C_T lambda_i + C_T lambda_c + (sigma C_d0 / 8) (1 + K mu^2).
#pragma once

#include "vehicle/rmax_params.h"

namespace ofn::vehicle {

/// Empirical axial induced-velocity ratio v_i / v_h for x = V_c / v_h <= 0 (descent): the momentum
/// normal working state near hover (same value and slope at x = 0 as the climb solution), blended
/// by x = -0.6 into the vortex-ring polynomial 1 - 1.112 x - 1.372 x^2 - 1.718 x^3 - 0.655 x^4
/// (the fit quoted by Johnson and Leishman with constant term 1 and the linear term changed from
/// -1.125 so that it meets the windmill-brake momentum solution at x = -2), and the windmill-brake
/// solution -x/2 - sqrt(x^2/4 - 1) below x = -2.
double axial_descent_ratio(double x);

/// Result of one rotor evaluation. Forces along the rotor axis, SI units.
struct RotorSolution {
  double ct = 0.0;             ///< thrust coefficient C_T [-]
  double lambda_i = 0.0;       ///< induced inflow ratio [-]
  double lambda = 0.0;         ///< total inflow ratio lambda_c + lambda_i [-]
  double thrust = 0.0;         ///< [N], along the thrust axis
  double torque = 0.0;         ///< shaft torque [N m] (absorbed)
  double power = 0.0;          ///< torque * Omega [W]
  double power_induced = 0.0;  ///< kappa T v_i [W]
  double power_profile = 0.0;  ///< blade profile power [W]
  double power_axial = 0.0;    ///< T V_axial: work on the vehicle along the axis [W]
  double v_induced = 0.0;      ///< induced velocity lambda_i Omega R [m/s]
  int iterations = 0;          ///< inflow iterations used
  bool ok = true;              ///< false if the inflow iteration did not converge or non-finite
};

/// Evaluates a rotor of data `r` in air of density `rho` [kg/m^3] turning at `omega` [rad/s] with
/// collective `theta0` [rad], in-plane speed ratio `mu` (>= 0) and axial speed ratio `lambda_c`.
/// Below 1 m/s tip speed the rotor produces nothing (returns zeros, ok).
RotorSolution solve_rotor(const RotorParams& r, double rho, double omega, double theta0, double mu,
                          double lambda_c);

/// Convenience: the same with dimensional speeds: in-plane airspeed `v_inplane` [m/s] and axial
/// airspeed `v_axial` [m/s] (positive along the thrust direction).
RotorSolution solve_rotor_speeds(const RotorParams& r, double rho, double omega, double theta0,
                                 double v_inplane, double v_axial);

}  // namespace ofn::vehicle
