// parse_mode_config: the keys of the chapter-3 flight modes (docs/intoptoa.md).
#include <algorithm>
#include <string>

#include "guidance/intoptoa/modes/flight_mode.h"

namespace ofn::intoptoa::modes {
namespace {

using core::Dim;
using core::Range;

guidance::WaypointParams parse_base(core::Section& parent, const guidance::WaypointParams& def) {
  core::Section s = parent.section("base", "the base waypoint planner (§3.1)");
  guidance::WaypointParams p = def;
  p.cruise_speed = s.number("cruise_speed", def.cruise_speed, Dim::kSpeed, Range::positive(),
                            "horizontal speed along the legs: u_cmd and u_U of Eq. 76");
  p.max_climb_rate =
      s.number("max_climb_rate", def.max_climb_rate, Dim::kSpeed, Range::positive(), "climb rate");
  p.max_descent_rate = s.number("max_descent_rate", def.max_descent_rate, Dim::kSpeed,
                                Range::positive(), "descent rate (positive)");
  p.max_accel = s.number("max_accel", def.max_accel, Dim::kAccel, Range::positive(),
                         "acceleration along the legs");
  p.stop_at_waypoints = s.boolean("stop_at_waypoints", def.stop_at_waypoints,
                                  "rest-to-rest legs (true) or fly through (false)");
  s.finish();
  return p;
}

void parse_limits(core::Section& parent, studies::Limits& l, bool lateral) {
  core::Section s = parent.section("limits", "path limits (Eq. 75-76)");
  const auto am = s.numbers("accel_max", {l.accel_max[0], l.accel_max[1], l.accel_max[2]},
                            Dim::kAccel, Range::positive(), 3, 3,
                            "Eq. 75 semi-axes of the acceleration ellipsoid (a_x, a_y, a_z)");
  l.accel_max = {am[0], am[1], am[2]};
  if (lateral) {
    l.v_max = s.number("v_max", l.v_max, Dim::kSpeed, Range::positive(),
                       "lateral speed bound |v| <= v_max (horizontal avoidance)");
    l.speed_max = s.number("speed_max", l.speed_max, Dim::kSpeed, Range::non_negative(),
                           "total speed bound V_tU (0: none)");
    l.lag_tau = s.number("lag_tau", l.lag_tau, Dim::kTime, Range::non_negative(),
                         "Eq. 71 acceleration time constant");
    l.limit_command_accel = s.boolean("limit_command_accel", l.limit_command_accel,
                                      "also bound a_c = a + tau da/dt by Eq. 75");
  }
  l.w_min = s.number("w_min", l.w_min, Dim::kSpeed, Range::any(), "descent bound (w < 0 down)");
  l.w_max = s.number("w_max", l.w_max, Dim::kSpeed, Range::positive(), "climb-rate limit w_U");
  if (!s.schema_mode() && l.w_min >= l.w_max) s.fail("w_min", "w_min < w_max");
  s.finish();
}

// The terrain-following horizons keep Ipopt's strict stop (acceptable_tol 1e-6 for 5 iterations,
// Ipopt's own acceptable violation): with the time-optimal problems' acceptable termination
// (studies::chapter3_solver_options) tf_fig31_10ftps accepted a looser horizon at the 100 ft
// building and collided with it at 62.9 s, where it arrives otherwise (measured 2026-12-24).
intoptoa::SolverOptions terrain_solver_options() {
  intoptoa::SolverOptions o;
  o.tol = 1e-8;
  o.acceptable_tol = 1e-6;
  o.constr_viol_tol = 1e-6;
  o.max_iter = 3000;
  o.mu_strategy = "adaptive";
  return o;
}

intoptoa::SolverOptions parse_solver(core::Section& parent, intoptoa::SolverOptions o) {
  core::Section s = parent.section("solver", "Ipopt options of the mode's solves");
  o.tol = s.number("tol", o.tol, Dim::kNone, Range::positive(), "Ipopt tol");
  o.acceptable_tol = s.number("acceptable_tol", o.acceptable_tol, Dim::kNone, Range::positive(),
                              "Ipopt acceptable_tol (with acceptable_iter)");
  o.acceptable_iter = static_cast<int>(
      s.integer("acceptable_iter", o.acceptable_iter, 0, 1000, "Ipopt acceptable_iter"));
  o.max_iter = static_cast<int>(s.integer("max_iter", o.max_iter, 1, 100000, "Ipopt max_iter"));
  o.mu_strategy = s.choice("mu_strategy", o.mu_strategy, {"monotone", "adaptive"}, "Ipopt");
  s.finish();
  return o;
}

TimeOptimalParams parse_time_optimal(core::Section& a) {
  core::Section s = a.section("time_optimal", "mode time_optimal (thesis §3.2, Eq. 68-76)");
  TimeOptimalParams p;
  guidance::WaypointParams bd;
  bd.cruise_speed = 9.144;  // 30 ft/s
  bd.max_climb_rate = 3.048;
  bd.max_descent_rate = 3.048;
  bd.max_accel = 1.0;
  bd.stop_at_waypoints = false;
  p.base = parse_base(s, bd);
  p.lim.v_max = 9.144;
  p.lim.w_min = -9.144;
  parse_limits(s, p.lim, true);
  p.lim.u_max = p.base.cruise_speed;
  p.lim.v_min = -p.lim.v_max;
  const std::string tr = s.choice("transcription", "phases", {"phases", "thesis_basis"},
                                  "docs/studies.md: free-duration phases or the thesis's basis");
  p.disc.transcription =
      tr == "phases" ? studies::Transcription::kPhases : studies::Transcription::kThesisBasis;
  p.solver = parse_solver(s, studies::chapter3_solver_options());
  p.clearance = s.number("clearance", p.clearance, Dim::kLength, Range::non_negative(),
                         "Delta r_s of Eq. 74 above the top / beside the sides");
  p.lateral_clearance = s.number("lateral_clearance", p.clearance, Dim::kLength,
                                 Range::non_negative(), "Delta r_s beside the side faces");
  p.x_back = s.number("x_back", p.x_back, Dim::kLength, Range::non_negative(),
                      "x_safe = nearest face - x_back (the flight test's ~100 ft)");
  p.directions = s.choice("directions", p.directions, {"auto", "vertical", "horizontal"},
                          "Fig. 11: the shorter of both, or one");
  p.source = s.choice("source", p.source, {"virtual", "perception"},
                      "obstacles from `obstacles` or from the LIDAR cuboid database");
  for (core::Section& o : s.sections("obstacles", "virtual obstacles (Fig. 20)")) {
    VirtualObstacle v;
    v.base_W = o.vec3_req("base", Dim::kLength, "centre of the bottom face (world)");
    v.size = o.vec3_req("size", Dim::kLength, "length x, width y, height z");
    v.detect_range = o.number("detect_range", v.detect_range, Dim::kLength, Range::positive(),
                              "known when the face is this far ahead along the leg");
    if (!o.schema_mode() && v.size.minCoeff() <= 0.0) o.fail("size", "three values > 0");
    o.finish();
    p.obstacles.push_back(v);
  }
  p.detection_range = s.number("detection_range", p.detection_range, Dim::kLength,
                               Range::positive(), "perception: a cuboid face within this");
  p.corridor_half_width =
      s.number("corridor_half_width", p.corridor_half_width, Dim::kLength, Range::positive(),
               "perception: cuboids reaching this close to the leg line");
  p.pass_margin = s.number("pass_margin", p.clearance, Dim::kLength, Range::non_negative(),
                           "hold the avoidance this far past the far face");
  {
    core::Section c =
        s.section("climb_limit", "climb-rate limit detector (thesis §4.3; off by default here)");
    ClimbLimitParams d;
    d.enabled = false;
    d.nominal_limit = p.lim.w_max;
    p.climb = parse_climb_limit_params(c, d);
    c.finish();
  }
  p.climb_replan_drop =
      s.number("climb_replan_drop", p.climb_replan_drop, Dim::kSpeed, Range::non_negative(),
               "solve a vertical avoidance again when the detector's limit is this far below "
               "the flown plan's w_U");
  p.climb_replan_period = s.number("climb_replan_period", p.climb_replan_period, Dim::kTime,
                                   Range::non_negative(), "at most one such solve per this period");
  s.finish();
  return p;
}

TerrainParams parse_terrain(core::Section& a) {
  core::Section s =
      a.section("terrain_following", "mode terrain_following (thesis §3.3, Eq. 79-82)");
  TerrainParams p;
  guidance::WaypointParams bd;
  bd.cruise_speed = 3.048;  // 10 ft/s
  bd.max_climb_rate = 3.048;
  bd.max_descent_rate = 3.048;
  bd.max_accel = 1.0;
  bd.stop_at_waypoints = false;
  p.base = parse_base(s, bd);
  p.lim.w_min = -4.572;  // 15 ft/s (Fig. 31-33)
  p.lim.w_max = 6.096;   // 20 ft/s
  parse_limits(s, p.lim, false);
  p.lim.u_max = p.base.cruise_speed;
  p.disc.transcription = studies::Transcription::kThesisBasis;
  p.disc.spline.order =
      static_cast<int>(s.integer("spline_order", p.disc.spline.order, 5, 12, "k"));
  p.disc.spline.smoothness =
      static_cast<int>(s.integer("spline_smoothness", p.disc.spline.smoothness, 0, 11, "s"));
  p.disc.spline.intervals =
      static_cast<int>(s.integer("spline_intervals", p.disc.spline.intervals, 1, 100, "l"));
  p.disc.nodes = static_cast<int>(s.integer("nodes", p.disc.nodes, 3, 1000, "collocation nodes"));
  if (!s.schema_mode() && p.disc.spline.smoothness >= p.disc.spline.order)
    s.fail("spline_smoothness", "a value below spline_order");
  p.solver = parse_solver(s, terrain_solver_options());
  p.solver.tol = std::max(p.solver.tol, 1e-9);
  p.clearance =
      s.number("clearance", p.clearance, Dim::kLength, Range::non_negative(), "r_s of Eq. 81-82");
  p.z_min = s.number("z_min", p.z_min, Dim::kLength, Range::any(), "z_min of Eq. 82");
  p.range = s.number("range", p.range, Dim::kLength, Range::positive(), "R_sensor of Eq. 81");
  p.x_f_free = s.choice("terminal_x", "free", {"free", "range"},
                        "Eq. 81: x_f free in [x + horizon_min, x + R], or x_f = x + R") == "free";
  if (auto h = s.number_opt("horizon_min", Dim::kLength, Range::non_negative(),
                            "lower bound of x_f - x when free (default R / 2)")) {
    p.horizon_min = *h;
  }
  p.replan_period = s.number("replan_period", p.replan_period, Dim::kTime, Range::positive(),
                             "receding-horizon period");
  p.bin = s.number("bin", p.bin, Dim::kLength, Range::positive(), "contour bin along the leg");
  p.corridor_half_width =
      s.number("corridor_half_width", p.corridor_half_width, Dim::kLength, Range::positive(),
               "LIDAR hits this close to the leg's vertical plane build the contour");
  p.corridor_angle =
      s.number("corridor_angle", p.corridor_angle, Dim::kAngle, Range::closed(0.0, 0.5),
               "the corridor widens by tan(this) per metre ahead (the scan plane yaws)");
  p.ground = s.number("ground", p.ground, Dim::kLength, Range::any(),
                      "contour height where nothing has been seen");
  p.saturation_elevation =
      s.number("saturation_elevation", p.saturation_elevation, Dim::kAngle,
               Range::closed(-1.5, 1.5), "returns of beams this high (world) may be saturated");
  p.saturation_margin = s.number("saturation_margin", p.saturation_margin, Dim::kLength,
                                 Range::non_negative(), "added to a saturated return (0: off)");
  s.finish();
  return p;
}

}  // namespace

ModeConfig parse_mode_config(core::Section& a) {
  ModeConfig c;
  const std::string m = a.choice(
      "mode", "receding_horizon", {"receding_horizon", "time_optimal", "terrain_following"},
      "planner: the chapter-5 receding horizon, or a chapter-3 flight mode");
  c.kind = m == "time_optimal"        ? ModeKind::kTimeOptimal
           : m == "terrain_following" ? ModeKind::kTerrainFollowing
                                      : ModeKind::kRecedingHorizon;
  c.time_optimal = parse_time_optimal(a);
  c.terrain = parse_terrain(a);
  if (!a.schema_mode() && c.kind == ModeKind::kTimeOptimal && c.time_optimal.source == "virtual" &&
      c.time_optimal.obstacles.empty()) {
    a.fail("time_optimal.obstacles", "at least one obstacle with source virtual");
  }
  return c;
}

}  // namespace ofn::intoptoa::modes
