// Readers of the intoptoa parameter structs from the scenario (core::Section). Keys and units are
// documented in docs/intoptoa.md; the schema mode of Section documents them too.
#include <string>

#include "core/config.h"
#include "guidance/intoptoa/climb_limit.h"
#include "guidance/intoptoa/horizon_problem.h"
#include "guidance/intoptoa/planner.h"
#include "guidance/intoptoa/waypoints.h"

namespace ofn::intoptoa {
namespace {

using core::Dim;
using core::Range;

Eigen::Vector3d positive_vec3(core::Section& s, std::string_view key, const Eigen::Vector3d& def,
                              Dim dim, std::string_view doc, bool allow_zero = false) {
  const Eigen::Vector3d v = s.vec3(key, def, dim, doc);
  if (!s.schema_mode() && (allow_zero ? v.minCoeff() < 0.0 : v.minCoeff() <= 0.0)) {
    s.fail(key, allow_zero ? "three values >= 0" : "three values > 0");
  }
  return v;
}

}  // namespace

HorizonParams parse_horizon_params(core::Section& s) {
  HorizonParams p;
  p.spline.order = static_cast<int>(
      s.integer("spline_order", p.spline.order, 4, 12, "B-spline order k (degree + 1)"));
  p.spline.smoothness = static_cast<int>(s.integer("spline_smoothness", p.spline.smoothness, 0, 11,
                                                   "smoothness s: C^(s-1) at breakpoints"));
  p.spline.intervals = static_cast<int>(
      s.integer("spline_intervals", p.spline.intervals, 1, 100, "number of intervals l"));
  p.spline.grading =
      s.number("grading", p.spline.grading, Dim::kNone, Range::closed(1.0, 4.0),
               "breakpoints and collocation nodes at (i / n)^grading over the horizon: 1 uniform "
               "(the thesis), above 1 denser at the start, where the plan is flown");
  if (!s.schema_mode() && p.spline.smoothness >= p.spline.order) {
    s.fail("spline_smoothness", "a value below spline_order");
  }
  p.collocation_points = static_cast<int>(
      s.integer("collocation_points", p.collocation_points, 3, 1000, "collocation nodes N"));
  p.clearance_subdivisions = static_cast<int>(
      s.integer("clearance_subdivisions", p.clearance_subdivisions, 0, 20,
                "clearance rows between the nodes: points per node interval (0: nodes only)"));
  p.clearance_recovery_rate = s.number(
      "clearance_recovery_rate", p.clearance_recovery_rate, Dim::kSpeed, Range::non_negative(),
      "climb-out from a start below the clearance: the rows' bound rises at this rate (0: off)");
  p.clearance_recovery_level = s.boolean(
      "clearance_recovery_level", p.clearance_recovery_level,
      "the climb-out's allowance only over the start's surface, withdrawn where it rises");
  p.clearance_recovery_onset = s.boolean(
      "clearance_recovery_onset", p.clearance_recovery_onset,
      "the climb-out starts from the start's climb rate (stop a descent, speed up) at half a_z");
  const std::string cost =
      s.choice("cost", "tracking", {"tracking", "time"}, "Eq. 84 tracking cost or Eq. 68 time");
  p.cost = cost == "time" ? CostKind::kTime : CostKind::kTracking;
  p.cost_scale =
      positive_vec3(s, "cost_scale", p.cost_scale, Dim::kLength, "R_x, R_y, R_z of Eq. 84");
  p.clearance = s.number("clearance", p.clearance, Dim::kLength, Range::non_negative(),
                         "safety clearance above the height surface (Eq. 85)");
  p.u_min = s.number("u_min", p.u_min, Dim::kSpeed, Range::any(), "longitudinal speed lower bound");
  p.u_max = s.number("u_max", p.u_max, Dim::kSpeed, Range::any(), "longitudinal speed upper bound");
  p.v_min = s.number("v_min", p.v_min, Dim::kSpeed, Range::any(), "lateral speed lower bound");
  p.v_max = s.number("v_max", p.v_max, Dim::kSpeed, Range::any(), "lateral speed upper bound");
  p.w_min =
      s.number("w_min", p.w_min, Dim::kSpeed, Range::any(), "vertical speed lower bound (up +)");
  p.w_max = s.number("w_max", p.w_max, Dim::kSpeed, Range::any(),
                     "nominal climb-rate limit (the detector may lower it)");
  p.speed_min = s.number("speed_min", p.speed_min, Dim::kSpeed, Range::non_negative(),
                         "total speed lower bound");
  p.speed_max =
      s.number("speed_max", p.speed_max, Dim::kSpeed, Range::positive(), "total speed upper bound");
  p.speed_max_horizontal =
      s.number("speed_max_horizontal", p.speed_max_horizontal, Dim::kSpeed, Range::non_negative(),
               "horizontal speed upper bound sqrt(u^2 + v^2) (0: none)");
  if (!s.schema_mode()) {
    if (p.u_min > p.u_max) s.fail("u_min", "u_min <= u_max");
    if (p.v_min > p.v_max) s.fail("v_min", "v_min <= v_max");
    if (p.w_min > p.w_max) s.fail("w_min", "w_min <= w_max");
    if (p.speed_min > p.speed_max) s.fail("speed_min", "speed_min <= speed_max");
  }
  p.accel_max = positive_vec3(s, "accel_max", p.accel_max, Dim::kAccel,
                              "semi-axes of the acceleration ellipsoid (Eq. 75)");
  p.lag_tau = positive_vec3(s, "lag_tau", p.lag_tau, Dim::kTime,
                            "first-order lag time constants of Eq. 71", true);
  p.limit_command_accel = s.boolean("limit_command_accel", p.limit_command_accel,
                                    "also bound a_c = a + tau da/dt by the ellipsoid");
  p.terminal_accel_zero = s.choice("terminal_accel", "free", {"free", "zero"},
                                   "terminal acceleration (Eq. 87)") == "zero";
  p.terminal_z_fixed =
      s.boolean("terminal_z_fixed", p.terminal_z_fixed, "fix z(t_f) (chapter-3 studies, Eq. 73)");
  p.terminal_z_at_goal = s.boolean("terminal_z_at_goal", p.terminal_z_at_goal,
                                   "a horizon ending at rest at the goal also ends at the goal's "
                                   "height (else z(t_f) is tracked)");
  p.t_f_min =
      s.number("t_f_min", p.t_f_min, Dim::kTime, Range::positive(), "final time lower bound");
  p.t_f_max =
      s.number("t_f_max", p.t_f_max, Dim::kTime, Range::positive(), "final time upper bound");
  if (!s.schema_mode() && p.t_f_min >= p.t_f_max) s.fail("t_f_min", "t_f_min < t_f_max");
  p.height_hessian_step =
      s.number("height_hessian_step", p.height_hessian_step, Dim::kLength, Range::positive(),
               "step of the height map's second differences (exact Hessian)");
  return p;
}

SolverOptions parse_solver_options(core::Section& s) {
  SolverOptions o;
  o.tol = s.number("tol", o.tol, Dim::kNone, Range::positive(), "Ipopt tol");
  o.acceptable_tol = s.number("acceptable_tol", o.acceptable_tol, Dim::kNone, Range::positive(),
                              "Ipopt acceptable_tol");
  o.acceptable_iter = static_cast<int>(
      s.integer("acceptable_iter", o.acceptable_iter, 0, 1000, "Ipopt acceptable_iter"));
  o.constr_viol_tol = s.number("constr_viol_tol", o.constr_viol_tol, Dim::kNone, Range::positive(),
                               "Ipopt constr_viol_tol");
  o.max_iter = static_cast<int>(s.integer("max_iter", o.max_iter, 0, 100000, "Ipopt max_iter"));
  o.max_cpu_time = s.number("max_cpu_time", o.max_cpu_time, Dim::kTime, Range::positive(),
                            "Ipopt max_cpu_time (reads the CPU clock: not deterministic)");
  o.exact_hessian = s.choice("hessian", "exact", {"exact", "limited-memory"},
                             "exact Hessian or Ipopt's L-BFGS") == "exact";
  o.mu_strategy =
      s.choice("mu_strategy", o.mu_strategy, {"monotone", "adaptive"}, "Ipopt mu_strategy");
  o.mu_init = s.number("mu_init", o.mu_init, Dim::kNone, Range::positive(), "Ipopt mu_init");
  o.bound_push =
      s.number("bound_push", o.bound_push, Dim::kNone, Range::positive(), "Ipopt bound_push/frac");
  o.mumps_pivot_order = static_cast<int>(
      s.integer("mumps_pivot_order", o.mumps_pivot_order, 0, 7, "MUMPS ordering (0 = AMD)"));
  if (const core::ConfigNode* extra = s.raw("ipopt", "further Ipopt options, name: value")) {
    if (!extra->is_map()) s.fail("ipopt", "a map of Ipopt option names to values");
    for (const auto& [key, value] : extra->entries()) {
      if (!value.is_scalar()) s.fail("ipopt", "scalar values (option '" + key + "')");
      o.extra.emplace_back(key, value.text());
    }
  }
  return o;
}

sqp::SqpOptions parse_sqp_options(core::Section& s) {
  sqp::SqpOptions o;
  o.tol = s.number("tol", o.tol, Dim::kNone, Range::positive(),
                   "stationarity and complementarity tolerance (relative to max(1, |grad f|))");
  o.feasibility_tol = s.number("feasibility_tol", o.feasibility_tol, Dim::kNone, Range::positive(),
                               "largest row violation at a solution (row units)");
  o.max_iterations = static_cast<int>(
      s.integer("max_iterations", o.max_iterations, 1, 100000, "safety bound on SQP iterations"));
  o.second_order_correction = s.boolean("second_order_correction", o.second_order_correction,
                                        "second-order correction of a rejected full step");
  o.elastic_weight = s.number("elastic_weight", o.elastic_weight, Dim::kNone, Range::positive(),
                              "weight of the elastic variable of an inconsistent QP");
  return o;
}

WaypointParams parse_waypoint_params(core::Section& s) {
  WaypointParams p;
  p.arrival_radius = s.number("arrival_radius", p.arrival_radius, Dim::kLength, Range::positive(),
                              "switch to the next leg within this distance");
  p.sensor_range = s.number("sensor_range", p.sensor_range, Dim::kLength, Range::positive(),
                            "R_sensor of Eq. 87");
  p.obstacle_margin = s.number("obstacle_margin", p.obstacle_margin, Dim::kLength,
                               Range::non_negative(), "margin beyond the farthest obstacle");
  p.min_horizon =
      s.number("min_horizon", p.min_horizon, Dim::kLength, Range::positive(), "shortest horizon");
  p.stop_at_goal = s.boolean("stop_at_goal", p.stop_at_goal,
                             "end the final horizon at rest on the last waypoint");
  p.stop_turn_angle =
      s.number("stop_turn_angle", p.stop_turn_angle, Dim::kAngle, Range::closed(0.0, 3.2),
               "stop (rest) at a waypoint where the course turns by more than this");
  p.stop_speed = s.number("stop_speed", p.stop_speed, Dim::kSpeed, Range::positive(),
                          "leave a stop once slower than this");
  return p;
}

ClimbLimitParams parse_climb_limit_params(core::Section& s, const ClimbLimitParams& defaults) {
  ClimbLimitParams p = defaults;
  p.enabled = s.boolean("enabled", p.enabled, "lower the climb-rate limit on detection");
  p.nominal_limit = s.number("nominal_limit", p.nominal_limit, Dim::kSpeed, Range::positive(),
                             "climb-rate limit when nothing is detected");
  p.min_limit = s.number("min_limit", p.min_limit, Dim::kSpeed, Range::non_negative(),
                         "lowest climb-rate limit");
  p.omega = s.number("omega", p.omega, Dim::kAngRate, Range::non_negative(),
                     "reference model natural frequency (the controller's rm_wn_outer z)");
  p.zeta = s.number("zeta", p.zeta, Dim::kNone, Range::non_negative(),
                    "reference model damping (the controller's rm_zeta_outer)");
  p.kp = s.number("kp", p.kp, Dim::kNone, Range::non_negative(),
                  "height error gain [1/s^2] (the controller's vertical PD: pd_wn_outer z ^ 2)");
  p.kd = s.number("kd", p.kd, Dim::kNone, Range::non_negative(),
                  "climb-rate error gain [1/s] (2 pd_zeta_outer pd_wn_outer z)");
  p.max_accel = s.number("max_accel", p.max_accel, Dim::kAccel, Range::positive(),
                         "reference model acceleration limit (the controller's "
                         "max_accel_vertical)");
  p.max_climb_rate = s.number("max_climb_rate", p.max_climb_rate, Dim::kSpeed, Range::positive(),
                              "reference model climb-rate limit (the controller's)");
  p.max_descent_rate =
      s.number("max_descent_rate", p.max_descent_rate, Dim::kSpeed, Range::positive(),
               "reference model descent-rate limit, positive (the controller's)");
  p.step = s.number("step", p.step, Dim::kTime, Range::closed(0.0, 1.0),
                    "reference model step; 0: the run's control period (the controller's)");
  p.filter_tau = s.number("filter_tau", p.filter_tau, Dim::kTime, Range::non_negative(),
                          "composite error filter time constant");
  p.threshold = s.number("threshold", p.threshold, Dim::kAccel, Range::positive(),
                         "trigger level of the filtered composite error (15 ft/s^2)");
  p.lower_rate = s.number("lower_rate", p.lower_rate, Dim::kAccel, Range::non_negative(),
                          "rate of lowering the limit [m/s per s]");
  p.raise_rate = s.number("raise_rate", p.raise_rate, Dim::kAccel, Range::non_negative(),
                          "rate of recovering the limit [m/s per s]");
  p.climb_rate_min =
      s.number("climb_rate_min", p.climb_rate_min, Dim::kSpeed, Range::non_negative(),
               "commanded climb rate that counts as climbing");
  p.recover_only_when_climbing =
      s.boolean("recover_only_when_climbing", p.recover_only_when_climbing,
                "recover the limit only during un-triggered climbs");
  if (!s.schema_mode() && p.min_limit > p.nominal_limit) s.fail("min_limit", "<= nominal_limit");
  return p;
}

PlannerParams parse_planner_params(core::Section& s) {
  PlannerParams p;
  {
    core::Section h = s.section("horizon", "horizon problem");
    p.horizon = parse_horizon_params(h);
    h.finish();
  }
  {
    core::Section o = s.section("solver", "horizon solver: backend, Ipopt options, SQP options");
    p.backend = o.choice("backend", "ipopt", {"ipopt", "sqp"},
                         "ipopt: Ipopt 3.11 + MUMPS (process-wide lock); sqp: the dense SQP "
                         "(guidance/sqp, no lock)") == "sqp"
                    ? SolverBackend::kSqp
                    : SolverBackend::kIpopt;
    p.solver = parse_solver_options(o);
    {
      core::Section q = o.section("sqp", "dense SQP options (backend sqp)");
      p.sqp = parse_sqp_options(q);
      q.finish();
    }
    p.sqp_warm_start = o.boolean("sqp_warm_start", p.sqp_warm_start,
                                 "SQP: start from the last converged solve's multipliers and "
                                 "active set");
    o.finish();
  }
  {
    core::Section w = s.section("waypoints", "waypoint manager");
    p.waypoints = parse_waypoint_params(w);
    w.finish();
  }
  {
    core::Section c = s.section("climb_limit", "climb-rate limit detector");
    p.climb = parse_climb_limit_params(c);
    c.finish();
  }
  p.latency_steps = static_cast<int>(s.integer("latency_steps", p.latency_steps, 0, 1000,
                                               "guidance steps from a solve's start to its use"));
  p.latency_per_iteration = s.number(
      "latency_per_iteration", p.latency_per_iteration, Dim::kTime, Range::closed(0.0, 10.0),
      "modelled solve time per iteration: a solve is active after max(latency_steps, "
      "ceil(iterations x this / guidance period)) steps (0: latency_steps only)");
  p.travel_speed_min =
      s.number("travel_speed_min", p.travel_speed_min, Dim::kSpeed, Range::closed(0.0, 100.0),
               "V_tL of Eq. 86: total speed lower bound once reachable, released when the "
               "horizon ends at rest and on a retry (0: off)");
  p.start_from_command =
      s.choice("initial_state", "nav", {"nav", "command"},
               "state each solve starts from: nav (the navigation state) or command (the active "
               "trajectory's state at the solve's time while within command_reset_distance of "
               "the vehicle)") == "command";
  p.command_reset_distance =
      s.number("command_reset_distance", p.command_reset_distance, Dim::kLength, Range::positive(),
               "initial_state command: use the nav state beyond this error");
  p.blocking = s.choice("execution", "async", {"async", "blocking"},
                        "async: the previous trajectory is flown while a solve is pending; "
                        "blocking: the command is frozen until the solve's result is active "
                        "(the single-threaded case, thesis Fig. 63)") == "blocking";
  const std::string g =
      s.choice("initial_guess", "path", {"path", "shifted", "lifted", "straight"},
               "initial guess of each solve: path (the global path, else the shifted previous "
               "solution, else the line lifted over the map), shifted (shifted, path, lifted), "
               "lifted (lifted, path), straight (a level line only)");
  p.guess = g == "shifted"  ? GuessKind::kShifted
            : g == "lifted" ? GuessKind::kLifted
            : g == "path"   ? GuessKind::kPath
                            : GuessKind::kStraight;
  p.retry_cold =
      s.boolean("retry_cold", p.retry_cold, "retry a failed solve once from the next guess source");
  p.screen_guesses = s.boolean(
      "screen_guesses", p.screen_guesses,
      "start a solve from a guess that stays above the obstacle surface on the current map when "
      "the selection's first one goes under it");
  p.accept_feasible_violation =
      s.number("accept_feasible_violation", p.accept_feasible_violation, Dim::kNone, Range::any(),
               "use an unconverged (max_iter) iterate violating bounds by at most this; < 0 never");
  p.record_problems = s.string("record_problems", "",
                               "write each solve's problem (input, map, guess) as JSON into this "
                               "folder (empty: none; existing files are never overwritten)");
  p.path_speed = s.number("path_speed", p.path_speed, Dim::kSpeed, Range::closed(0.0, 100.0),
                          "speed along the global path guess (0: the horizon's cruise speed)");
  p.fallback_decel = s.number("fallback_decel", p.fallback_decel, Dim::kAccel, Range::positive(),
                              "fallback horizontal deceleration");
  p.fallback_climb_rate = s.number("fallback_climb_rate", p.fallback_climb_rate, Dim::kSpeed,
                                   Range::positive(), "fallback climb rate");
  p.min_remaining = s.number("min_remaining", p.min_remaining, Dim::kTime, Range::non_negative(),
                             "fallback this long before the trajectory's end");
  p.max_plan_age =
      s.number("max_plan_age", p.max_plan_age, Dim::kTime, Range::non_negative(),
               "fallback when every solve has failed for this long since the active trajectory "
               "was planned and the current map puts an obstacle on it (0: never)");
  p.final_approach = s.boolean(
      "final_approach", p.final_approach,
      "when the held last trajectory ends off the goal by more than the mission's arrival "
      "tolerance, fly a straight rest-to-rest move to the goal if the map is clear");
  return p;
}

}  // namespace ofn::intoptoa
