#include "vehicle/rmax_params.h"

#include <numbers>

namespace ofn::vehicle {

using core::Dim;
using core::Range;

double RotorParams::solidity() const {
  return static_cast<double>(blades) * chord / (std::numbers::pi * radius);
}

double RotorParams::area() const {
  return std::numbers::pi * radius * radius;
}

double RmaxParams::initial_available_power() const {
  return available_power_W >= 0.0 ? available_power_W : available_power_fraction * rated_power_W;
}

namespace {

void parse_rotor(core::Section s, RotorParams& r) {
  r.radius = s.number("radius", r.radius, Dim::kLength, Range::positive(), "rotor radius R");
  r.chord = s.number("chord", r.chord, Dim::kLength, Range::positive(), "blade chord");
  r.blades = static_cast<int>(s.integer("blades", r.blades, 1, 8, "number of blades"));
  r.lift_slope = s.number("lift_slope", r.lift_slope, Dim::kNone, Range::closed(1.0, 7.0),
                          "blade section lift-curve slope [1/rad]");
  r.cd0 = s.number("cd0", r.cd0, Dim::kNone, Range::closed(0.0, 0.1), "blade profile drag C_d0");
  r.twist = s.number("twist", r.twist, Dim::kAngle, Range::closed(-0.5, 0.5),
                     "linear blade twist root to tip (negative = washout)");
  r.induced_power_factor =
      s.number("induced_power_factor", r.induced_power_factor, Dim::kNone, Range::closed(1.0, 2.0),
               "kappa: induced power over ideal momentum-theory induced power");
  r.profile_k = s.number("profile_k", r.profile_k, Dim::kNone, Range::closed(0.0, 10.0),
                         "K in the profile power factor (1 + K mu^2)");
  r.vortex_ring_model = s.boolean("vortex_ring_model", r.vortex_ring_model,
                                  "empirical vortex-ring induced velocity in slow descent");
  s.finish();
}

void parse_actuator(core::Section s, ActuatorParams& a) {
  a.min = s.number("min", a.min, Dim::kAngle, Range::closed(-1.0, 1.0), "lower position limit");
  a.max = s.number("max", a.max, Dim::kAngle, Range::closed(-1.0, 1.0), "upper position limit");
  if (!(a.max > a.min)) s.fail("max", "max > min");
  a.rate_max = s.number("rate_max", a.rate_max, Dim::kAngRate, Range::positive(), "rate limit");
  a.time_constant = s.number("time_constant", a.time_constant, Dim::kTime, Range::positive(),
                             "first-order servo time constant");
  s.finish();
}

}  // namespace

// The sections of the vehicle file, in the order the schema lists them.
namespace {

void parse_mass_properties(core::Section& s, RmaxParams& p) {
  auto m = s.section("mass_properties", "mass, inertia");
  p.mass = m.number("mass", p.mass, Dim::kMass, Range::positive(), "flight mass");
  p.inertia_diag = m.vec3("inertia", p.inertia_diag, Dim::kInertia, "Ixx, Iyy, Izz about the c.g.");
  if (!(p.inertia_diag.minCoeff() > 0.0)) m.fail("inertia", "positive moments of inertia");
  p.ixz = m.number("ixz", p.ixz, Dim::kInertia, Range::any(), "product of inertia Ixz");
  m.finish();
}

void parse_atmosphere(core::Section& s, RmaxParams& p) {
  auto a = s.section("atmosphere", "air and gravity");
  p.air_density =
      a.number("air_density", p.air_density, Dim::kDensity, Range::positive(), "air density");
  p.gravity = a.number("gravity", p.gravity, Dim::kAccel, Range::non_negative(), "gravity");
  a.finish();
}

void parse_main_rotor(core::Section& s, RmaxParams& p) {
  auto m = s.section("main_rotor", "main rotor, flapping");
  p.rotor_speed = m.number("rotor_speed", p.rotor_speed, Dim::kAngRate, Range::positive(),
                           "nominal governed rotor speed");
  p.r_hub_B = m.vec3("hub_position", p.r_hub_B, Dim::kLength, "hub position from the c.g., body");
  p.hub_stiffness = m.number("hub_stiffness", p.hub_stiffness, Dim::kNone, Range::non_negative(),
                             "hub moment per TPP tilt [N m/rad]");
  p.flap_time_constant = m.number("flap_time_constant", p.flap_time_constant, Dim::kTime,
                                  Range::positive(), "TPP flapping time constant");
  p.lon_cyclic_gain = m.number("lon_cyclic_gain", p.lon_cyclic_gain, Dim::kNone, Range::positive(),
                               "steady TPP tilt per lon. cyclic");
  p.lat_cyclic_gain = m.number("lat_cyclic_gain", p.lat_cyclic_gain, Dim::kNone, Range::positive(),
                               "steady TPP tilt per lat. cyclic");
  p.flapback_factor = m.number("flapback_factor", p.flapback_factor, Dim::kNone,
                               Range::closed(0.0, 2.0), "scale on blade-element flap-back");
  RotorParams r = p.main_rotor;
  parse_rotor(m.section("blades", "blade-element data"), r);
  p.main_rotor = r;
  m.finish();
}

void parse_tail_rotor(core::Section& s, RmaxParams& p) {
  auto t = s.section("tail_rotor", "tail rotor");
  p.tail_gear_ratio = t.number("gear_ratio", p.tail_gear_ratio, Dim::kNone, Range::positive(),
                               "tail rotor speed / main rotor speed");
  p.r_tail_B = t.vec3("position", p.r_tail_B, Dim::kLength, "tail rotor hub from the c.g.");
  RotorParams r = p.tail_rotor;
  parse_rotor(t.section("blades", "blade-element data"), r);
  p.tail_rotor = r;
  t.finish();
}

void parse_fuselage(core::Section& s, RmaxParams& p) {
  auto f = s.section("fuselage", "fuselage and tail surfaces");
  p.fuselage_drag_area = f.vec3("drag_area", p.fuselage_drag_area, Dim::kArea,
                                "drag areas S_x, S_y, S_z (C_D times area)");
  p.fuselage_downwash_factor =
      f.number("downwash_factor", p.fuselage_downwash_factor, Dim::kNone, Range::closed(0, 2),
               "share of rotor induced velocity seen by the fuselage");
  p.stab_area = f.number("stab_area", p.stab_area, Dim::kArea, Range::non_negative(),
                         "horizontal stabiliser area");
  p.stab_lift_slope = f.number("stab_lift_slope", p.stab_lift_slope, Dim::kNone,
                               Range::non_negative(), "stabiliser lift slope [1/rad]");
  p.r_stab_B = f.vec3("stab_position", p.r_stab_B, Dim::kLength, "stabiliser position");
  p.stab_downwash_factor =
      f.number("stab_downwash_factor", p.stab_downwash_factor, Dim::kNone, Range::closed(0, 2),
               "share of main-rotor induced velocity at the stabiliser");
  p.fin_area = f.number("fin_area", p.fin_area, Dim::kArea, Range::non_negative(), "fin area");
  p.fin_lift_slope = f.number("fin_lift_slope", p.fin_lift_slope, Dim::kNone, Range::non_negative(),
                              "fin lift slope [1/rad]");
  p.r_fin_B = f.vec3("fin_position", p.r_fin_B, Dim::kLength, "fin position");
  p.fin_wash_factor = f.number("fin_wash_factor", p.fin_wash_factor, Dim::kNone,
                               Range::closed(0, 2), "share of tail-rotor wash on the fin");
  p.surface_cd90 = f.number("surface_cd90", p.surface_cd90, Dim::kNone, Range::non_negative(),
                            "stab/fin normal-force coefficient at 90 deg");
  f.finish();
}

void parse_engine(core::Section& s, RmaxParams& p) {
  auto e = s.section("engine", "engine, governor, drive train");
  p.rated_power_W = e.number("rated_power", p.rated_power_W, Dim::kPower, Range::positive(),
                             "maximum available power at fraction 1");
  p.available_power_fraction =
      e.number("available_power_fraction", p.available_power_fraction, Dim::kFraction,
               Range::closed(0.0, 2.0), "initial fraction of rated power available");
  const auto w = e.number_opt("available_power", Dim::kPower, Range::non_negative(),
                              "absolute available power (overrides the fraction)");
  if (w) p.available_power_W = *w;
  p.rotor_inertia = e.number("rotor_inertia", p.rotor_inertia, Dim::kInertia, Range::positive(),
                             "drive train inertia referred to the main rotor shaft");
  p.governor_kp = e.number("governor_kp", p.governor_kp, Dim::kNone, Range::non_negative(),
                           "power command per relative rotor-speed error");
  p.governor_ki = e.number("governor_ki", p.governor_ki, Dim::kNone, Range::non_negative(),
                           "integral gain [1/s]");
  e.finish();
}

void parse_actuators(core::Section& s, RmaxParams& p) {
  auto a = s.section("actuators", "collective, lon_cyclic, lat_cyclic, pedal");
  const char* names[4] = {"collective", "lon_cyclic", "lat_cyclic", "pedal"};
  for (int i = 0; i < 4; ++i)
    parse_actuator(a.section(names[i], "actuator channel"), p.actuators[i]);
  a.finish();
}

void parse_ground(core::Section& s, RmaxParams& p) {
  auto g = s.section("ground", "skid contact");
  const char* names[4] = {"skid_front_left", "skid_front_right", "skid_rear_left",
                          "skid_rear_right"};
  for (int i = 0; i < 4; ++i)
    p.skid_points_B[i] = g.vec3(names[i], p.skid_points_B[i], Dim::kLength, "contact point");
  p.ground_stiffness = g.number("stiffness", p.ground_stiffness, Dim::kNone, Range::positive(),
                                "per contact point [N/m]");
  p.ground_damping = g.number("damping", p.ground_damping, Dim::kNone, Range::non_negative(),
                              "per contact point [N s/m]");
  p.ground_friction = g.number("friction", p.ground_friction, Dim::kNone, Range::closed(0.0, 2.0),
                               "Coulomb friction coefficient");
  p.friction_speed = g.number("friction_speed", p.friction_speed, Dim::kSpeed, Range::positive(),
                              "friction regularisation speed");
  g.finish();
}

void parse_wind(core::Section& s, RmaxParams& p) {
  auto w = s.section("wind", "steady wind and turbulence");
  p.wind_W = w.vec3("steady", p.wind_W, Dim::kSpeed, "steady wind (air velocity), world frame");
  auto t = w.section("turbulence", "Dryden turbulence");
  p.turbulence.enabled = t.boolean("enabled", p.turbulence.enabled, "turbulence on");
  p.turbulence.wind_speed_20ft = t.number("wind_speed_20ft", p.turbulence.wind_speed_20ft,
                                          Dim::kSpeed, Range::non_negative(), "W20");
  p.turbulence.altitude = t.number("altitude", p.turbulence.altitude, Dim::kLength,
                                   Range::closed(3.0, 300.0), "reference height");
  p.turbulence.airspeed = t.number("airspeed", p.turbulence.airspeed, Dim::kSpeed,
                                   Range::closed(0.5, 100.0), "reference airspeed");
  t.finish();
  w.finish();
}

void parse_appendix_a(core::Section& s, RmaxParams& p) {
  auto a = s.section("appendix_a", "thesis Appendix A power estimate");
  p.appendix_a_tail_fraction =
      a.number("tail_fraction", p.appendix_a_tail_fraction, Dim::kFraction, Range::closed(0.0, 0.5),
               "tail rotor power share of main rotor power");
  p.appendix_a_airplane_speed =
      a.number("airplane_speed", p.appendix_a_airplane_speed, Dim::kSpeed, Range::non_negative(),
               "speed above which climb power = W v_c");
  a.finish();
}

}  // namespace

RmaxParams parse_rmax_params(core::Section& s) {
  RmaxParams p;
  s.known("model");
  s.known("lidar_mount");  // read by the kernel for the LIDAR (docs/sensors.md "Mount pose")
  // `file` is inlined by the scenario loader (sim/scenario.cpp) before this runs; listed here so
  // the schema documents it.
  if (s.schema_mode())
    s.file_path("file", false,
                "vehicle parameter file (YAML, e.g. vehicle/data/rmax.yaml), loaded first; this "
                "section's keys override it");
  parse_mass_properties(s, p);
  parse_atmosphere(s, p);
  parse_main_rotor(s, p);
  parse_tail_rotor(s, p);
  parse_fuselage(s, p);
  parse_engine(s, p);
  parse_actuators(s, p);
  parse_ground(s, p);
  parse_wind(s, p);
  parse_appendix_a(s, p);
  p.aerodynamics = s.boolean("aerodynamics", p.aerodynamics,
                             "false: rigid body under gravity only (verification)");
  p.collision_radius = s.number("collision_radius", p.collision_radius, Dim::kLength,
                                Range::positive(), "sphere containing the vehicle");
  s.finish();
  return p;
}

RmaxParams load_rmax_params(const std::filesystem::path& file,
                            const std::vector<std::string>& overrides) {
  core::ConfigNode root = core::load_yaml_file(file);
  for (const auto& o : overrides) core::apply_override(root, o);
  core::Section s(&root, "", core::SourceLoc{file.string(), 0, 0});
  return parse_rmax_params(s);
}

std::filesystem::path default_rmax_file(const std::filesystem::path& source_root) {
  return source_root / "vehicle" / "data" / "rmax.yaml";
}

}  // namespace ofn::vehicle
