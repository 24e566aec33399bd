#include "guidance/intoptoa/plugin.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/config.h"
#include "guidance/intoptoa/modes/flight_mode.h"
#include "guidance/intoptoa/output_claim.h"
#include "guidance/intoptoa/perception/perception.h"
#include "guidance/intoptoa/perception/perception_params.h"
#include "guidance/intoptoa/planner.h"
#include "guidance/intoptoa/solve_log.h"
#include "guidance/waypoint_follower.h"

namespace ofn::intoptoa {
namespace {

// JSON (as the host passes the validated section) back into a config tree, so the same
// Section readers parse it again (numbers are SI or keep their unit text).
core::ConfigNode to_node(const nlohmann::json& j) {
  const core::SourceLoc loc{"guidance (plug-in configuration)", 0, 0};
  if (j.is_object()) {
    core::ConfigNode n = core::ConfigNode::map(loc);
    for (auto it = j.begin(); it != j.end(); ++it) n.set(it.key(), to_node(it.value()));
    return n;
  }
  if (j.is_array()) {
    core::ConfigNode n = core::ConfigNode::sequence(loc);
    for (const auto& e : j) n.push_back(to_node(e));
    return n;
  }
  if (j.is_null()) return {};
  if (j.is_string()) return core::ConfigNode::scalar(j.get<std::string>(), loc, true);
  if (j.is_boolean()) return core::ConfigNode::scalar(j.get<bool>() ? "true" : "false", loc);
  return core::ConfigNode::scalar(j.dump(), loc);
}

struct Config {
  PlannerParams planner;
  SolveLogParams solve_log;  ///< intoptoa.log_solves: guidance/solves.csv
  perception::PerceptionParams perception;
  modes::ModeConfig mode;             ///< intoptoa.mode: a chapter-3 flight mode (modes/)
  bool perception_only = false;       ///< fly the waypoint follower; perception runs and logs
  guidance::WaypointParams follower;  ///< its limits (as builtin:waypoints)
};

Config read_config(core::Section& s) {
  Config c;
  core::Section a = s.section("intoptoa", "receding-horizon planner (docs/intoptoa.md)");
  c.planner = parse_planner_params(a);
  core::Section l =
      a.section("log_solves", "the accepted command trajectories in guidance/solves.csv");
  c.solve_log = parse_solve_log_params(l);
  l.finish();
  c.mode = modes::parse_mode_config(a);
  a.finish();
  core::Section p = s.section("perception", "obstacle grid, cuboids, global path");
  c.perception = perception::parse_perception_params(p);
  p.finish();
  core::Section w = s.section(
      "perception_only",
      "fly the plain waypoint follower while perception runs and logs (the optimiser is off)");
  c.perception_only = w.boolean("enabled", false, "perception-only mode");
  const nlohmann::json f = guidance::parse_waypoint_guidance(w);
  c.follower.cruise_speed = f.at("cruise_speed").get<double>();
  c.follower.max_climb_rate = f.at("max_climb_rate").get<double>();
  c.follower.max_descent_rate = f.at("max_descent_rate").get<double>();
  c.follower.max_accel = f.at("max_accel").get<double>();
  c.follower.stop_at_waypoints = f.at("stop_at_waypoints").get<bool>();
  w.finish();
  return c;
}

nlohmann::json parse_section(core::Section& s) {
  const Config c = read_config(s);  // validates with file and line
  nlohmann::json j = nlohmann::json::object();
  for (const char* key : {"intoptoa", "perception", "perception_only"}) {
    const core::ConfigNode* n = s.raw(key, "");
    j[key] = n ? guidance::to_json(*n) : nlohmann::json::object();
  }
  // The cuboid file as resolved against the scenario file (create() re-reads it elsewhere).
  if (!c.perception.cuboid_file.empty())
    j["perception"]["cuboid_file"] = std::filesystem::absolute(c.perception.cuboid_file).string();
  return j;
}

const std::vector<std::string>& own_columns() {
  static const std::vector<std::string> c = {"intoptoa_climb_limit_mps", "intoptoa_iterations",
                                             "intoptoa_solve_ok",        "intoptoa_fallback",
                                             "intoptoa_t_f_s",           "intoptoa_leg"};
  return c;
}

// Fault injection for the numerical-guard tests (timed events guidance.debug_nan_optimiser):
// the surface the horizon problem evaluates reads NaN heights.
struct NanHeightMap final : HeightMap {
  HeightSample sample(double, double) const override {
    return {std::nan(""), std::nan(""), std::nan("")};
  }
};

struct Instance {
  Instance(const Config& c, std::vector<Eigen::Vector3d> wps, double period,
           const ofn_guidance_host* h)
      : planner(c.planner, std::move(wps)),
        perception(c.perception),
        solve_log_params(c.solve_log),
        period_s(period),
        host(h),
        record_problems(c.planner.record_problems) {}
  // A solve still running in its thread reads grid_snapshot, which is destroyed before the
  // planner (members go in reverse order): wait for it first (found by UBSan's vptr check).
  ~Instance() { planner.wait_idle(); }
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;
  Planner planner;
  perception::Perception perception;
  SolveLogParams solve_log_params;
  double period_s;
  const ofn_guidance_host* host;
  std::string record_problems;  ///< intoptoa.record_problems (empty: none)
  bool recorder_started = false;
  // The mission's arrival criterion (ARRIVED only at the last waypoint, slow enough).
  double arrival_tolerance = 1.0;  // [m]
  double arrival_speed = 0.3;      // [m/s]
  // Perception log (run folder; opened at the first step, when the host has set output_dir)
  // and the perception-only mode (waypoint follower, legs of the mission).
  // The accepted command trajectories (guidance/solves.csv; not in perception-only mode).
  std::unique_ptr<perception::PerceptionLog> log;
  std::unique_ptr<SolveLog> solve_log;
  long long activations_seen = 0;  ///< planner.activations() at the last step
  bool log_opened = false;
  bool any_points = false;  // a LIDAR return (hit or not) has arrived
  bool warned_blind = false;
  std::optional<guidance::WaypointFollower> follower;
  Eigen::Vector3d mission_start = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> mission_wps;
  double follow_heading = 0.0;
  std::size_t events_sent = 0;
  int leg = 0;
  double obstacle_range = -1.0;  ///< Eq. 87 obstacle horizon ahead of the vehicle [m], < 0 none
  std::string summary, error;
  std::vector<std::string> columns;
  std::vector<double> perception_values;
  bool record_timing = true;    ///< false: measured solve times are null (byte-identical summary)
  bool debug_nan_grid = false;  ///< inject one absurd LIDAR return (1e308 m high) once
  bool debug_nan_optimiser = false;  ///< the horizon problem sees NaN surface heights
  NanHeightMap nan_map;
  std::optional<perception::ObstacleGrid> grid_snapshot;  ///< threaded mode: the solve's map
  std::unique_ptr<modes::FlightMode> mode;  ///< a chapter-3 flight mode flies instead (modes/)
};

void copy_err(char* err, std::size_t n, const std::string& msg) {
  if (!err || n == 0) return;
  std::strncpy(err, msg.c_str(), n - 1);
  err[n - 1] = '\0';
}

void* create(const char* config_json, const ofn_guidance_host* host, char* err, std::size_t len) {
  try {
    const auto cfg = nlohmann::json::parse(config_json);
    const core::ConfigNode g = to_node(cfg.at("guidance"));
    core::Section s(&g, "guidance");
    Config c = read_config(s);
    // A real-time run (--realtime) solves in a thread while the previous trajectory is flown
    // (thesis §5.6); the blocking mode stays synchronous (its command is frozen meanwhile).
    if (cfg.contains("run") && cfg.at("run").value("realtime", false))
      c.planner.threaded = !c.planner.blocking;
    std::vector<Eigen::Vector3d> wps;
    const auto& m = cfg.at("mission");
    for (const auto& w : m.at("waypoints")) {
      wps.emplace_back(w.at(0).get<double>(), w.at(1).get<double>(), w.at(2).get<double>());
    }
    // The first leg starts at the mission start (unless it is above the first waypoint).
    if (m.contains("start") && !wps.empty()) {
      const auto& st = m.at("start");
      const Eigen::Vector3d p0(st.at(0).get<double>(), st.at(1).get<double>(),
                               st.at(2).get<double>());
      if ((wps.front() - p0).head<2>().norm() > 1e-6) wps.insert(wps.begin(), p0);
    }
    double period = 0.1;
    if (cfg.contains("run") && cfg.at("run").contains("guidance_period_s")) {
      period = cfg.at("run").at("guidance_period_s").get<double>();
    }
    c.planner.period_s = period;
    c.planner.goal_tolerance = m.value("arrival_tolerance", c.planner.goal_tolerance);
    auto inst = std::make_unique<Instance>(c, std::move(wps), period, host);
    if (cfg.contains("run") && cfg.at("run").contains("control_period_s"))
      inst->planner.set_control_period(cfg.at("run").at("control_period_s").get<double>());
    if (cfg.contains("run") && cfg.at("run").contains("record_wall_time"))
      inst->record_timing = cfg.at("run").at("record_wall_time").get<bool>();
    inst->columns = own_columns();
    inst->arrival_tolerance = m.value("arrival_tolerance", inst->arrival_tolerance);
    inst->arrival_speed = m.value("arrival_speed", inst->arrival_speed);
    if (m.contains("start")) {
      const auto& st = m.at("start");
      inst->mission_start = {st.at(0).get<double>(), st.at(1).get<double>(),
                             st.at(2).get<double>()};
    }
    for (const auto& w : m.at("waypoints"))
      inst->mission_wps.emplace_back(w.at(0).get<double>(), w.at(1).get<double>(),
                                     w.at(2).get<double>());
    if (c.perception_only) {
      if (inst->mission_wps.empty())
        throw core::ConfigError({}, "mission.waypoints", "expected at least one waypoint");
      inst->follow_heading = m.value("start_yaw", 0.0);
      inst->follower.emplace(c.follower, inst->mission_wps, m.value("arrival_tolerance", 3.0),
                             m.value("arrival_speed", 1.0), host);
    }
    for (const auto& n : perception::perception_log_columns()) inst->columns.push_back(n);
    if (c.mode.kind != modes::ModeKind::kRecedingHorizon) {
      if (c.perception_only)
        throw core::ConfigError({}, "perception_only",
                                "expected false with a flight mode (they exclude each other)");
      modes::Mission mm{inst->mission_start, inst->mission_wps, inst->arrival_tolerance,
                        inst->arrival_speed, inst->record_timing};
      if (cfg.contains("run") && cfg.at("run").contains("control_period_s"))
        mm.control_period = cfg.at("run").at("control_period_s").get<double>();
      inst->mode = modes::make_flight_mode(c.mode, mm, host);
      for (const auto& n : inst->mode->columns()) inst->columns.push_back(n);
    }
    return inst.release();
  } catch (const std::exception& e) {
    copy_err(err, len, e.what());
    return nullptr;
  }
}

core::NavState to_nav(const ofn_nav_state& n) {
  core::NavState s;
  s.t_s = n.t_s;
  s.p_W = {n.p_W[0], n.p_W[1], n.p_W[2]};
  s.v_W = {n.v_W[0], n.v_W[1], n.v_W[2]};
  s.a_W = {n.a_W[0], n.a_W[1], n.a_W[2]};
  s.q_WB = Eigen::Quaterniond(n.q_WB[0], n.q_WB[1], n.q_WB[2], n.q_WB[3]);
  s.w_B = {n.w_B[0], n.w_B[1], n.w_B[2]};
  return s;
}

// Time without any LIDAR return after which the plug-in warns that it flies blind [s].
constexpr double kBlindWarningS = 2.0;

// Flying blind is allowed (a study may want it) but never silent: the kernel passes every
// beam, hit or not, so no return at all for kBlindWarningS means no LIDAR, a LIDAR delayed
// beyond that, or one blacked out from the start.
void warn_if_blind(Instance* I, const ofn_guidance_inputs* in) {
  if (!I->any_points && !I->warned_blind && in->t_s >= kBlindWarningS && I->host &&
      I->host->event) {
    I->warned_blind = true;
    const nlohmann::json j = {
        {"type", "warning"},
        {"detail", "intoptoa: no LIDAR return in the first " +
                       std::to_string(static_cast<int>(kBlindWarningS)) +
                       " s; the obstacle grid stays empty and obstacles are not avoided (is "
                       "sensors.lidar set?)"}};
    I->host->event(I->host->ctx, j.dump().c_str());
  }
}

// A return 1e308 m high, 5 m ahead: finite, so the grid maps it, and its filter overflows.
void inject_absurd_return(Instance* I, const ofn_guidance_inputs* in) {
  I->debug_nan_grid = false;
  ofn_lidar_point bad{};
  bad.t_s = in->t_s;
  for (int i = 0; i < 3; ++i) bad.origin_W[i] = in->nav.p_W[i];
  bad.point_W[0] = in->nav.p_W[0] + 5.0 * std::cos(I->planner.waypoints().frame().heading);
  bad.point_W[1] = in->nav.p_W[1] + 5.0 * std::sin(I->planner.waypoints().frame().heading);
  bad.point_W[2] = 1e308;
  bad.range = 1e308;
  bad.hit = 1;
  bad.object_class = -1;
  I->perception.add_points({&bad, 1});
}

// Steps perception on the leg it works in (the planner's, or in perception-only mode the
// follower's) and writes the perception log; false with I->error set on a failure.
bool perceive(Instance* I, const ofn_guidance_inputs* in, const core::NavState& nav) {
  const WaypointManager& wm = I->planner.waypoints();
  double heading = wm.frame().heading;
  Eigen::Vector3d goal = wm.target_W();
  if (I->follower) {
    const std::size_t k = std::min(I->follower->target_index(), I->mission_wps.size() - 1);
    const Eigen::Vector3d& from = k == 0 ? I->mission_start : I->mission_wps[k - 1];
    const Eigen::Vector2d d = (I->mission_wps[k] - from).head<2>();
    if (d.norm() > 1e-6) I->follow_heading = std::atan2(d.y(), d.x());
    heading = I->follow_heading;
    goal = I->mission_wps[k];
  }
  perception::PerceptionStepInfo info;
  const core::Status st = I->perception.step(in->t_s, nav.p_W, heading, goal, &info);
  if (!st.ok) {
    I->error = "perception: " + st.what;
    return false;
  }
  try {
    if (!I->log_opened && I->host && I->host->output_dir && *I->host->output_dir) {
      I->log_opened = true;
      I->log = std::make_unique<perception::PerceptionLog>(
          I->host->output_dir, I->perception.params().grid, output_claimer(I->host));
      if (!I->follower && !I->mode && I->solve_log_params.enabled)
        I->solve_log = std::make_unique<SolveLog>(I->host->output_dir, I->solve_log_params,
                                                  output_claimer(I->host));
    }
    if (I->log) I->log->record(I->perception, info, in->t_s);
  } catch (const std::exception& e) {
    I->error = std::string("perception log: ") + e.what();
    return false;
  }
  return true;
}

// At the first planning step: starts recording the horizon problems if asked; false with
// I->error set on a failure.
bool start_recorder(Instance* I) {
  if (I->recorder_started) return true;
  // Recorded problems are named after the run folder (RUN/guidance is the output folder).
  I->recorder_started = true;
  if (I->record_problems.empty()) return true;
  std::string tag = "run";
  if (I->host && I->host->output_dir && *I->host->output_dir) {
    const std::filesystem::path run = std::filesystem::path(I->host->output_dir).parent_path();
    if (!run.filename().empty()) tag = run.filename().string();
  }
  try {
    I->planner.record_problems_to(I->record_problems, tag);
  } catch (const std::exception& e) {
    I->error = std::string("record_problems: ") + e.what();
    return false;
  }
  return true;
}

// Obstacle horizon (Eq. 87): the farthest hit ahead along the leg, above the ground by more
// than 1 m, in the latest points (kept while no new points arrive; reset on a leg change).
void update_obstacle_range(Instance* I, const ofn_guidance_inputs* in, const core::NavState& nav) {
  const WaypointManager& wm = I->planner.waypoints();
  if (wm.leg() != I->leg) {
    I->leg = wm.leg();
    I->obstacle_range = -1.0;
  }
  if (!(in->points && in->n_points)) return;
  const double x0 = wm.frame().to_guidance(nav.p_W).x();
  const double ground = I->perception.params().grid.ground_height;
  double far = -1.0;
  for (std::size_t i = 0; i < in->n_points; ++i) {
    const ofn_lidar_point& pt = in->points[i];
    if (!pt.hit || pt.point_W[2] < ground + 1.0) continue;
    const double d = wm.frame().to_guidance({pt.point_W[0], pt.point_W[1], pt.point_W[2]}).x() - x0;
    if (d > 0.0) far = std::max(far, d);
  }
  I->obstacle_range = far;
}

// The surface the horizon problem evaluates.
const HeightMap* solve_map(Instance* I) {
  const HeightMap* map = &I->perception.height_map();
  if (I->planner.params_threaded()) {
    // The solve thread reads its own copy of the grid, replaced only between solves.
    if (!I->planner.solving()) I->grid_snapshot = I->perception.grid();
    map = &*I->grid_snapshot;
  }
  if (I->debug_nan_optimiser) map = &I->nan_map;
  return map;
}

// A trajectory that became the command in this step (at most one per step) is logged; false
// with I->error set on a failure.
bool log_activation(Instance* I, const ofn_guidance_inputs* in) {
  if (I->planner.activations() == I->activations_seen) return true;
  I->activations_seen = I->planner.activations();
  try {
    if (I->solve_log)
      I->solve_log->record(I->planner.active(), I->planner.active_solve_index(),
                           to_string(I->planner.active_status()), in->t_s);
  } catch (const std::exception& e) {
    I->error = std::string("solves log: ") + e.what();
    return false;
  }
  return true;
}

// Forward new planner events to the run's event log. A solve that ended on a non-finite
// value of the horizon problem (Ipopt's invalid_number: a NaN or infinity at a point it could
// not step back from) is a numerical error, not a solver failure to fly through: the run
// stops with status error (issue 12), here false with I->error set. Other failures keep the
// previous trajectory/fallback.
bool forward_events(Instance* I, const ofn_guidance_inputs* in) {
  const auto& ev = I->planner.events();
  bool invalid_number = false;
  for (; I->events_sent < ev.size(); ++I->events_sent) {
    const PlannerEvent& e = ev[I->events_sent];
    invalid_number |= e.kind == "solve_failed" && e.detail == "invalid_number";
    if (I->host && I->host->event) {
      const nlohmann::json j = {{"type", e.kind}, {"detail", e.detail}};
      I->host->event(I->host->ctx, j.dump().c_str());
    }
  }
  if (!invalid_number) return true;
  I->error =
      "optimiser: non-finite value in the horizon problem (Ipopt invalid_number) in the solve "
      "at t = " +
      std::to_string(in->t_s) + " s";
  return false;
}

// The planner's step: global path, obstacle horizon, climb limit, solve, logs and events.
int plan(Instance* I, const ofn_guidance_inputs* in, const core::NavState& nav) {
  const core::Tick tick = std::llround(in->t_s / I->period_s);
  const perception::GlobalPath& gp = I->perception.global_path();
  static const std::vector<Eigen::Vector3d> kNone;
  const std::vector<Eigen::Vector3d>& path = (gp.status == perception::PathStatus::kOk ||
                                              gp.status == perception::PathStatus::kAccelLimited)
                                                 ? gp.waypoints_W
                                                 : kNone;
  update_obstacle_range(I, in, nav);
  I->planner.set_climb_limit_cap(in->climb_limit_hint_mps);
  I->planner.update_climb_limit(I->period_s, I->planner.command(in->t_s), nav);
  const HeightMap* map = solve_map(I);
  I->planner.step(tick, in->t_s, nav, map, path, I->obstacle_range);
  if (!log_activation(I, in) || !forward_events(I, in)) return OFN_GUIDANCE_ERROR;
  // Finished means within waypoints.arrival_radius (the planner stops solving and holds the
  // last trajectory, which ends at rest with stop_at_goal, near the goal; if it ends off the
  // goal, the final approach follows); arrived is the mission's own criterion.
  if (I->planner.waypoints().finished() &&
      (nav.p_W - I->planner.waypoints().waypoints().back()).norm() <= I->arrival_tolerance &&
      nav.v_W.norm() <= I->arrival_speed)
    return OFN_GUIDANCE_ARRIVED;
  return OFN_GUIDANCE_OK;
}

int step(void* self, const ofn_guidance_inputs* in) {
  auto* I = static_cast<Instance*>(self);
  const core::NavState nav = to_nav(in->nav);
  if (in->points && in->n_points) {
    I->any_points = true;
    I->perception.add_points({in->points, in->n_points});
  }
  warn_if_blind(I, in);
  if (I->debug_nan_grid) inject_absurd_return(I, in);
  if (!perceive(I, in, nav)) return OFN_GUIDANCE_ERROR;
  if (I->follower) return I->follower->step(*in);
  if (I->mode) {
    const int r = I->mode->step(*in, nav, I->perception);
    if (r == OFN_GUIDANCE_ERROR) I->error = I->mode->error();
    return r;
  }
  if (!start_recorder(I)) return OFN_GUIDANCE_ERROR;
  return plan(I, in, nav);
}

int sample(void* self, double t_s, ofn_command_sample* out) {
  if (auto& f = static_cast<Instance*>(self)->follower) {
    *out = f->sample(t_s);
    return out->valid ? 0 : 1;
  }
  auto* I = static_cast<Instance*>(self);
  const core::CommandSample c = I->mode ? I->mode->sample(t_s) : I->planner.command(t_s);
  for (int i = 0; i < 3; ++i) {
    out->p_W[i] = c.p_W[i];
    out->v_W[i] = c.v_W[i];
    out->a_W[i] = c.a_W[i];
  }
  out->yaw = c.yaw;
  out->yaw_rate = c.yaw_rate;
  out->valid = c.valid ? 1 : 0;
  return c.valid ? 0 : 1;
}

int set_runtime(void* self, const char* key, double value) {
  auto* I = static_cast<Instance*>(self);
  const std::string k = key ? key : "";
  if (k == "debug_nan_grid") {
    I->debug_nan_grid = value != 0.0;
  } else if (k == "debug_nan_optimiser") {
    I->debug_nan_optimiser = value != 0.0;
  } else {
    return 1;
  }
  return 0;
}

std::size_t column_count(void* self) {
  return static_cast<Instance*>(self)->columns.size();
}

const char* column_name(void* self, std::size_t i) {
  return static_cast<Instance*>(self)->columns[i].c_str();
}

void values(void* self, double* out) {
  auto* I = static_cast<Instance*>(self);
  const SolveResult& r = I->planner.last_result();
  out[0] = I->planner.climb_limit();
  out[1] = r.iterations;
  out[2] = r.usable() ? 1.0 : 0.0;
  out[3] = I->planner.in_fallback() ? 1.0 : 0.0;
  out[4] = I->planner.active().duration();
  out[5] = I->planner.waypoints().leg();
  perception::perception_log_values(I->perception, I->perception_values);
  for (std::size_t i = 0; i < I->perception_values.size(); ++i)
    out[6 + i] = I->perception_values[i];
  if (I->mode) I->mode->values(out + 6 + I->perception_values.size());
}

const char* summary_json(void* self) {
  auto* I = static_cast<Instance*>(self);
  const SolverStats s = I->planner.stats();
  int fallbacks = 0;
  for (const PlannerEvent& e : I->planner.events()) fallbacks += e.kind == "fallback";
  auto timing = [&](double ms) { return I->record_timing ? nlohmann::json(ms) : nlohmann::json(); };
  const nlohmann::json j = {{"solver",
                             {{"solves", s.solves},
                              {"failures", s.failures},
                              {"accepted_unconverged", s.accepted_unconverged},
                              {"median_ms", timing(s.median_ms)},
                              {"p95_ms", timing(s.p95_ms)},
                              {"max_ms", timing(s.max_ms)},
                              {"mean_iterations", s.mean_iterations},
                              {"ms_per_iteration", timing(s.ms_per_iteration)}}},
                            {"intoptoa",
                             {{"fallbacks", fallbacks},
                              {"final_leg", I->planner.waypoints().leg()},
                              {"finished", I->planner.waypoints().finished()}}}};
  // The host asks for the summary once, at the end of the run: the perception log is
  // finished here (cuboids.json holds the final database).
  nlohmann::json out = j;
  std::string log_error;
  try {
    if (I->log) I->log->finish(I->perception);
    if (I->solve_log) I->solve_log->finish();
  } catch (const std::exception& e) {
    log_error = e.what();
  }
  out["perception"] = {
      {"cuboids", I->perception.cuboids().size()},
      {"path_status", perception::path_status_name(I->perception.global_path().status)},
      {"dropped_beams", I->perception.dropped_beams()},
      {"perception_only", I->follower.has_value()}};
  if (I->perception.return_filter().enabled()) {
    const perception::ReturnFilterStats& f = I->perception.return_filter().stats();
    // "false"/"true" by the simulator's ground truth (object class -1: a false return).
    out["perception"]["return_filter"] = {
        {"obstacle_returns", f.obstacle_returns}, {"rejected_consistency", f.rejected_consistency},
        {"rejected_sun", f.rejected_sun},         {"false_returns", f.false_returns},
        {"false_accepted", f.false_accepted},     {"true_returns", f.true_returns},
        {"true_rejected", f.true_rejected}};
  }
  if (I->solve_log) out["intoptoa"]["solves_logged"] = I->solve_log->written();
  nlohmann::json guesses = nlohmann::json::object();
  for (int g = 0; g < kGuessSources; ++g)
    guesses[to_string(static_cast<GuessSource>(g))] = s.accepted_by_guess[g];
  out["intoptoa"]["accepted_by_guess"] = guesses;
  out["intoptoa"]["retries"] = s.retries;
  out["intoptoa"]["guesses_screened"] = s.guesses_screened;
  if (I->mode) out["mode"] = I->mode->summary();
  out["solver"]["backend"] = to_string(I->planner.params_backend());
  if (!I->record_problems.empty()) {
    out["intoptoa"]["problems_recorded"] = I->planner.problems_recorded();
    out["intoptoa"]["problems_skipped"] = I->planner.problems_skipped();
  }
  if (!log_error.empty()) out["perception"]["log_error"] = log_error;
  I->summary = out.dump();
  return I->summary.c_str();
}

const char* last_error(void* self) {
  return static_cast<Instance*>(self)->error.c_str();
}

void destroy(void* self) {
  delete static_cast<Instance*>(self);
}

const ofn_guidance_api kApi = {OFN_GUIDANCE_ABI_VERSION,
                               "intoptoa",
                               create,
                               step,
                               sample,
                               set_runtime,
                               column_count,
                               column_name,
                               values,
                               summary_json,
                               last_error,
                               destroy};

}  // namespace

const ofn_guidance_api* intoptoa_guidance_api() {
  return &kApi;
}

guidance::BuiltinGuidance intoptoa_guidance_builtin() {
  return {"intoptoa", &kApi, parse_section,
          "INTOPTOA: receding-horizon trajectory optimisation over the LIDAR obstacle grid"};
}

}  // namespace ofn::intoptoa
