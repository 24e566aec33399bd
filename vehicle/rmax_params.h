// Parameters of the RMAX-class helicopter model (constant after load). SI units throughout.
//
// Frames: body B is x forward, y left, z up, origin at the centre of gravity. Positions of
// components (`r_*_B`) are body-frame vectors from the c.g. [m]. The main rotor turns
// counter-clockwise seen from above (angular velocity +z_B); its reaction torque on the fuselage
// is therefore -z_B (nose right) and the tail rotor pushes to the right (-y_B) to balance it.
//
// The in-class defaults are the values of vehicle/data/rmax.yaml (that file gives the source or
// reasoning of each); `parse_rmax_params` reads every key through core::Section, so a scenario can
// override any of them and a value may be written with a unit ("209 lb", "850 rpm").
#pragma once

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/config.h"

namespace ofn::vehicle {

/// One rotor: blade-element / momentum-theory data.
struct RotorParams {
  double radius = 1.5575;              ///< R [m]
  double chord = 0.13;                 ///< blade chord [m]
  int blades = 2;                      ///< number of blades
  double lift_slope = 5.7;             ///< blade section lift-curve slope a [1/rad]
  double cd0 = 0.010;                  ///< blade profile drag coefficient C_d0 [-]
  double twist = 0.0;                  ///< linear twist root to tip [rad] (negative = washout)
  double induced_power_factor = 1.15;  ///< kappa: induced power / ideal induced power [-]
  double profile_k = 4.65;             ///< K in P_0 ~ (1 + K mu^2) [-]
  bool vortex_ring_model = true;       ///< empirical induced velocity in slow descent
  /// Solidity sigma = blades * chord / (pi R) [-].
  double solidity() const;
  /// Disk area pi R^2 [m^2].
  double area() const;
};

/// One actuator channel: position limits, rate limit and first-order servo lag.
struct ActuatorParams {
  double min = -0.1;            ///< lower position limit [rad]
  double max = 0.1;             ///< upper position limit [rad]
  double rate_max = 2.0;        ///< rate limit [rad/s]
  double time_constant = 0.04;  ///< first-order servo time constant [s]
};

/// Dryden turbulence (MIL-F-8785C low-altitude form), evaluated at a fixed reference altitude and
/// airspeed (the process does not change its spectrum as the vehicle flies).
struct TurbulenceParams {
  bool enabled = false;
  double wind_speed_20ft = 0.0;  ///< W20, mean wind at 20 ft that sets the intensity [m/s]
  double altitude = 30.0;        ///< reference height above ground [m] (>= 3 m)
  double airspeed = 10.0;        ///< reference airspeed for the time scales [m/s]
};

/// Every parameter of the RMAX-class model.
struct RmaxParams {
  // Mass properties.
  double mass = 90.718;                           ///< [kg] (200 lb = 90.718474 kg, to the gram)
  Eigen::Vector3d inertia_diag{7.0, 13.0, 11.0};  ///< Ixx, Iyy, Izz [kg m^2]
  double ixz = 0.0;                               ///< product of inertia [kg m^2]
  double gravity = 9.80665;                       ///< [m/s^2]
  double air_density = 1.225;                     ///< [kg/m^3]

  // Main rotor.
  RotorParams main_rotor{};
  /// nominal (governed) rotor speed Omega [rad/s] (850 rpm = 89.0118 rad/s, to 0.01)
  double rotor_speed = 89.01;
  Eigen::Vector3d r_hub_B{0.0, 0.0, 0.48};  ///< hub position [m]
  double hub_stiffness = 300.0;             ///< K_beta, hub moment per TPP tilt [N m/rad]
  double flap_time_constant = 0.10;         ///< tau_f of the TPP flapping [s]
  double lon_cyclic_gain = 1.0;             ///< steady TPP tilt per longitudinal cyclic [rad/rad]
  double lat_cyclic_gain = 1.0;             ///< steady TPP tilt per lateral cyclic [rad/rad]
  double flapback_factor = 1.0;             ///< scale on the blade-element flap-back [-]

  // Tail rotor.
  RotorParams tail_rotor{0.2725, 0.055, 2, 5.0, 0.012, 0.0, 1.15, 4.65, false};
  double tail_gear_ratio = 5.0;                ///< Omega_tr / Omega [-]
  Eigen::Vector3d r_tail_B{-1.80, 0.0, 0.20};  ///< tail-rotor hub position [m]

  // Fuselage, horizontal stabiliser, vertical fin.
  Eigen::Vector3d fuselage_drag_area{0.60, 1.60, 0.55};  ///< S_x, S_y, S_z (C_D * area) [m^2]
  double fuselage_downwash_factor = 1.0;  ///< share of the rotor induced velocity on the fuselage
  double stab_area = 0.05;                ///< horizontal stabiliser area [m^2]
  double stab_lift_slope = 3.0;           ///< [1/rad]
  Eigen::Vector3d r_stab_B{-1.10, 0.0, 0.0};  ///< [m]
  double stab_downwash_factor = 1.0;          ///< share of main-rotor induced velocity at the stab
  double fin_area = 0.06;                     ///< vertical fin area [m^2]
  double fin_lift_slope = 3.0;                ///< [1/rad]
  Eigen::Vector3d r_fin_B{-1.75, 0.0, 0.05};  ///< [m]
  double fin_wash_factor = 0.0;               ///< share of tail-rotor induced velocity on the fin
  double surface_cd90 = 1.2;                  ///< normal-force coefficient of stab/fin at 90 deg

  // Engine, governor, drive train.
  double rated_power_W = 15591.9;  ///< at 100 % [W] (11,500 lbf ft/s = 15591.906 W, to 0.1 W)
  double available_power_fraction = 1.0;  ///< initial fraction of rated power available [-]
  double available_power_W = -1.0;        ///< if >= 0: available power [W], overrides the fraction
  double rotor_inertia = 3.0;  ///< drive train inertia referred to the main rotor [kg m^2]
  double governor_kp = 8.0;    ///< power command per relative speed error [-]
  double governor_ki = 20.0;   ///< integral gain [1/s]

  // Actuators: collective, longitudinal cyclic, lateral cyclic, pedal (tail collective).
  std::array<ActuatorParams, 4> actuators{
      ActuatorParams{-0.05, 0.30, 1.5, 0.04}, ActuatorParams{-0.15, 0.15, 2.0, 0.04},
      ActuatorParams{-0.15, 0.15, 2.0, 0.04}, ActuatorParams{-0.20, 0.50, 3.0, 0.04}};

  // Skid ground contact: four contact points.
  std::array<Eigen::Vector3d, 4> skid_points_B{
      Eigen::Vector3d{0.60, 0.40, -0.62}, Eigen::Vector3d{0.60, -0.40, -0.62},
      Eigen::Vector3d{-0.60, 0.40, -0.62}, Eigen::Vector3d{-0.60, -0.40, -0.62}};
  double ground_stiffness = 20000.0;  ///< per contact point [N/m]
  double ground_damping = 700.0;      ///< per contact point [N s/m]
  double ground_friction = 0.5;       ///< Coulomb friction coefficient [-]
  double friction_speed = 0.2;        ///< regularisation speed of the friction law [m/s]

  // Wind.
  Eigen::Vector3d wind_W = Eigen::Vector3d::Zero();  ///< steady wind (air velocity) [m/s]
  TurbulenceParams turbulence{};

  // Appendix A comparison.
  double appendix_a_tail_fraction = 0.05;    ///< tail-rotor share of main-rotor power [-]
  double appendix_a_airplane_speed = 4.572;  ///< speed above which climb power = W v_c [m/s]

  // Model switches.
  bool aerodynamics = true;       ///< false: no rotor, fuselage, surface or ground forces (tests)
  double collision_radius = 1.9;  ///< sphere containing the vehicle [m]

  /// Power available now [W] from the fraction or the absolute value.
  double initial_available_power() const;
};

/// Reads an RmaxParams from a section (the root of a vehicle file, or the `vehicle` section of a
/// scenario). Unknown keys are rejected by `s.finish()`; the keys `model` and `file` are accepted
/// and ignored (the factory reads them). Throws core::ConfigError on bad values.
RmaxParams parse_rmax_params(core::Section& s);

/// Loads a vehicle file, applies `--set`-style overrides (`"main_rotor.chord=0.14"`) and parses
/// it. Throws core::ConfigError.
RmaxParams load_rmax_params(const std::filesystem::path& file,
                            const std::vector<std::string>& overrides = {});

/// Path of the default vehicle file in the source tree (vehicle/data/rmax.yaml).
std::filesystem::path default_rmax_file(const std::filesystem::path& source_root);

}  // namespace ofn::vehicle
