#include "sim/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <thread>

#include "core/atomic_file.h"
#include "core/output_dir.h"
#include "core/sha256.h"
#include "core/version.h"
#include "sensors/lidar.h"
#include "sensors/nav_sensor.h"
#include "sim/run_recorder.h"

namespace ofn::sim {

using core::ConfigError;
using core::Dim;
using core::Range;

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::kArrived:
      return "arrived";
    case RunStatus::kCollision:
      return "collision";
    case RunStatus::kTimeout:
      return "timeout";
    case RunStatus::kError:
      return "error";
    case RunStatus::kInterrupted:
      return "interrupted";
  }
  return "error";
}

MissionParams parse_mission(core::Section& s, const scenes::SceneDesc& scene) {
  MissionParams m;
  std::optional<Eigen::Vector3d> start;
  std::vector<Eigen::Vector3d> wps;
  if (s.has("start"))
    start = s.vec3("start", Eigen::Vector3d::Zero(), Dim::kLength,
                   "start position (default: the scene's benchmark start or "
                   "the course's first waypoint)");
  else
    s.known("start");
  wps =
      s.vec3_list("waypoints", Dim::kLength, 0,
                  "waypoints flown in order (default: the scene's benchmark goal, or its course)");
  m.source = "mission";
  if (wps.empty() && !s.schema_mode()) {
    if (scene.benchmark) {
      wps = scene.benchmark->waypoints();
      if (!start) start = scene.benchmark->start_W;
      m.source = "scene.benchmark";
    } else if (scene.course && !scene.course->waypoints_W.empty()) {
      const auto& c = scene.course->waypoints_W;
      if (!start) start = c.front();
      wps.assign(c.begin() + 1, c.end());
      if (scene.course->closed) wps.push_back(c.front());
      m.source = "scene.course";
    } else {
      s.fail("waypoints",
             "expected a list of waypoints [[x, y, z], ...] (the scene has no "
             "benchmark mission or course to fly)");
    }
  }
  if (wps.empty() && !s.schema_mode()) s.fail("waypoints", "expected at least one waypoint");
  // Waypoints given without a start: the scene's start, as the schema says (issue 16 defect 18:
  // this was the origin, inside the ground of a benchmark scene).
  if (!start && scene.benchmark) start = scene.benchmark->start_W;
  if (!start && scene.course && !scene.course->waypoints_W.empty())
    start = scene.course->waypoints_W.front();
  m.start = start.value_or(Eigen::Vector3d::Zero());
  m.waypoints = wps;
  const double default_yaw =
      wps.empty() ? 0.0 : std::atan2(wps[0].y() - m.start.y(), wps[0].x() - m.start.x());
  m.start_yaw = s.number("start_yaw", default_yaw, Dim::kAngle, Range::any(),
                         "initial heading (default: towards the first waypoint)");
  m.start_on_ground = s.boolean("start_on_ground", false, "start resting on the ground");
  m.arrival_tolerance = s.number("arrival_tolerance", m.arrival_tolerance, Dim::kLength,
                                 Range::positive(), "distance to the final waypoint at arrival");
  m.arrival_speed = s.number("arrival_speed", m.arrival_speed, Dim::kSpeed, Range::positive(),
                             "speed below which the vehicle has arrived");
  s.finish();
  return m;
}

namespace {

nlohmann::json vec_json(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

}  // namespace

struct Simulation::Impl {
  std::unique_ptr<scenes::SceneWorld> world;
  std::unique_ptr<vehicle::Vehicle> vehicle;
  std::unique_ptr<guidance::GuidanceInstance> guidance;
  std::vector<std::string> vehicle_runtime_keys;
  sensors::LidarParams lidar_params;
  std::unique_ptr<sensors::Lidar> lidar;  ///< null when no LIDAR is fitted
  std::unique_ptr<sensors::NavSensor> nav;
  // Events collected during the run (guidance events arrive through the host callback).
  std::vector<std::string> event_lines;
  double now_s = 0.0;
  core::Tick now_tick = 0;
  ofn_guidance_host host{};
  std::string guidance_dir_str;  ///< the plug-in's output folder, as the host gives it

  // The host's keys win over the event's own (a plug-in's event cannot set its time or pose as
  // the kernel), and text that is not UTF-8 (a plug-in's invalid event or error message) is
  // written with U+FFFD in place of the bad bytes instead of throwing (found by
  // fuzz_plugin_json).
  void add_event(nlohmann::json e, const char* source) {
    e["t_s"] = now_s;
    e["tick"] = now_tick;
    e["source"] = source;
    event_lines.push_back(e.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }
  static void host_event(void* ctx, const char* json_object) {
    auto* self = static_cast<Impl*>(ctx);
    auto j = nlohmann::json::parse(json_object ? json_object : "", nullptr, false);
    if (j.is_discarded() || !j.is_object())
      j = nlohmann::json{{"type", "invalid_event"}, {"text", json_object ? json_object : ""}};
    self->add_event(std::move(j), "guidance");
  }
  RunRecorder* recorder = nullptr;  ///< the running run's, while one runs with a folder
  static int host_claim_output(void* ctx, const char* rel) {
    auto* self = static_cast<Impl*>(ctx);
    if (!self->recorder || !rel) return 1;
    try {
      return self->recorder->claim_guidance_file(rel) ? 0 : 1;
    } catch (const std::exception&) {
      return 1;  // the manifest could not be written: the file must not be placed either
    }
  }
};

Simulation::Simulation(Scenario sc, const std::vector<guidance::BuiltinGuidance>& builtins)
    : sc_(std::move(sc)), impl_(std::make_unique<Impl>()) {
  // Every default a module takes is recorded for the resolved scenario.
  const core::DefaultsScope defaults(sc_.defaults.get());
  core::Section root(&sc_.root, "");
  for (const auto& k : scenario_keys()) root.known(k);

  // Scene.
  if (!root.has("scene"))
    root.fail("scene", "required key is missing: expected a scene file path or a scene map");
  core::Section scene_sec = root.section("scene", "the scene: a scene file path or an inline map");
  scene_ = scenes::parse_scene(scene_sec);
  impl_->world = std::make_unique<scenes::SceneWorld>(scene_);

  // Mission.
  core::Section mission_sec = root.section("mission", "start, waypoints, arrival");
  mission_ = parse_mission(mission_sec, scene_);
  if (scene_.benchmark && !root.section("run", "").section("clearance", "").has("horizontal")) {
    sc_.run.clearance_horizontal = scene_.benchmark->clearance_horizontal;
    sc_.run.clearance_vertical = scene_.benchmark->clearance_vertical;
  }

  // Vehicle.
  core::Section veh_sec = root.section("vehicle", "the vehicle model and its parameters");
  // The vehicle file may give the LIDAR mount; read here (the vehicle model does not use it),
  // overridden key by key by sensors.lidar.mount (docs/sensors.md).
  core::Section mount_sec = veh_sec.section("lidar_mount", "LIDAR mount pose on the body");
  const sensors::LidarMount mount = sensors::parse_lidar_mount(mount_sec);
  impl_->vehicle = vehicle::make_vehicle(veh_sec, sc_.run.seed);
  impl_->vehicle_runtime_keys = impl_->vehicle->runtime_keys();

  // Sensors: the navigation sensor always (perfect by default), the LIDAR when configured.
  core::Section sens_sec = root.section("sensors", "LIDAR and navigation sensor");
  {
    core::Section nav_sec = sens_sec.section("nav", "navigation sensor (perfect by default)");
    impl_->nav = std::make_unique<sensors::NavSensor>(sensors::parse_nav(nav_sec), sc_.run.seed);
    if (sens_sec.has("lidar")) {
      core::Section l_sec = sens_sec.section("lidar", "2D scanning LIDAR (docs/sensors.md)");
      impl_->lidar_params = sensors::parse_lidar(l_sec, mount);
      impl_->lidar = std::make_unique<sensors::Lidar>(impl_->lidar_params, impl_->world->classes(),
                                                      sc_.run.seed);
    }
  }
  sens_sec.finish();

  // Guidance plug-in.
  core::Section g_sec = root.section("guidance", "the guidance plug-in and its parameters");
  const std::string spec = g_sec.string(
      "plugin", "builtin:waypoints",
      "builtin:NAME (waypoints, intoptoa, ...) or the path of a shared-library plug-in");
  nlohmann::json ctx;
  nlohmann::json wps = nlohmann::json::array();
  for (const auto& w : mission_.waypoints) wps.push_back(vec_json(w));
  ctx["mission"] = {{"start", vec_json(mission_.start)},
                    {"start_yaw", mission_.start_yaw},
                    {"waypoints", wps},
                    {"arrival_tolerance", mission_.arrival_tolerance},
                    {"arrival_speed", mission_.arrival_speed}};
  ctx["run"] = {{"base_step_s", sc_.run.h},
                {"guidance_period_s", sc_.run.h * static_cast<double>(sc_.run.rates.guidance)},
                {"control_period_s", sc_.run.h * static_cast<double>(sc_.run.rates.control)},
                {"duration_s", sc_.run.duration},
                {"seed", sc_.run.seed},
                {"realtime", sc_.run.realtime},
                {"record_wall_time", sc_.run.record_wall_time}};
  ctx["scene"] = {{"classes", scene_.classes}};
  impl_->host.ctx = impl_.get();
  impl_->host.event = &Impl::host_event;
  impl_->host.output_dir = "";
  impl_->guidance = guidance::GuidanceInstance::open(spec, g_sec, builtins, ctx, &impl_->host);
  g_sec.finish();

  // Events must name run-time keys of the modules present, with values they accept: checked
  // here, so that a bad event is bad input (exit 2, nothing written), not a failed run.
  std::unique_ptr<guidance::GuidanceInstance> scratch_guidance;
  ofn_guidance_host scratch_host{nullptr, [](void*, const char*) {}, "", nullptr};
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  for (const auto& ev : sc_.events) {
    if (ev.module == "vehicle" &&
        std::find(impl_->vehicle_runtime_keys.begin(), impl_->vehicle_runtime_keys.end(), ev.key) ==
            impl_->vehicle_runtime_keys.end()) {
      std::string keys;
      for (const auto& k : impl_->vehicle_runtime_keys) keys += (keys.empty() ? "" : ", ") + k;
      throw ConfigError(ev.loc, "events.set." + ev.target,
                        "vehicle model '" + impl_->vehicle->model() + "' has no run-time key '" +
                            ev.key + "'; run-time keys: " + keys);
    }
    if (ev.module == "vehicle")
      if (const core::Status st = impl_->vehicle->check_runtime(ev.key, ev.value); !st.ok)
        throw ConfigError(ev.loc, "events.set." + ev.target,
                          "value " + num(ev.value) + " refused; " + st.what);
    if (ev.module == "guidance") {
      // Try the key on a scratch instance of the plug-in with the same parameters (the plug-in
      // ABI has no separate check), so the flown instance is untouched.
      if (!scratch_guidance) {
        core::Section g2(sc_.root.find("guidance"), "guidance");
        scratch_guidance = guidance::GuidanceInstance::open(spec, g2, builtins, ctx, &scratch_host);
      }
      if (!scratch_guidance->set_runtime(ev.key, ev.value))
        throw ConfigError(ev.loc, "events.set." + ev.target,
                          "guidance '" + spec + "' refused run-time key '" + ev.key +
                              "' with value " + num(ev.value) +
                              " (not one of its run-time keys, or a value out of its range)");
    }
    if (ev.module == "sensors.lidar") {
      if (!impl_->lidar)
        throw ConfigError(ev.loc, "events.set." + ev.target,
                          "no LIDAR is fitted in this scenario (sensors.lidar is absent)");
      // Try the key on a scratch LIDAR with the same parameters.
      sensors::Lidar scratch(impl_->lidar_params, impl_->world->classes(), 0);
      if (auto st = scratch.set_runtime(ev.key, ev.value); !st.ok)
        throw ConfigError(ev.loc, "events.set." + ev.target, st.what);
    }
    if (ev.module == "sensors.nav") {
      sensors::NavSensor scratch(impl_->nav->params(), 0);
      if (auto st = scratch.set_runtime(ev.key, ev.value); !st.ok)
        throw ConfigError(ev.loc, "events.set." + ev.target, st.what);
    }
  }
  root.finish();
  // The whole configuration: the files' keys, then every default a module took (in SI, with
  // units), so that the file alone repeats the run with this version.
  core::ConfigNode resolved = sc_.root;
  sc_.defaults->apply_to(resolved);
  resolved_yaml_ = resolved.to_yaml();
}

namespace {

/// One run: the kernel's step, phase by phase, over the modules of a built Simulation. Each
/// phase is one function; step() calls them in the order sim/simulation.h documents. A phase
/// returns false when the run must end at this tick (an error, or a stop condition).
class RunLoop {
 public:
  RunLoop(Simulation::Impl& m, const Scenario& sc, const MissionParams& mission, RunRecorder& rec,
          const std::atomic<int>* interrupt)
      : m_(m), sc_(sc), rp_(sc.run), mission_(mission), rec_(rec), interrupt_(interrupt) {}

  /// Resets the vehicle to the mission's start and opens the logs.
  void start();
  /// Runs up to `n` ticks, until a phase ends the run; returns false once it has ended.
  bool advance(core::Tick n);
  /// Ends a run that has not ended (status interrupted, as a poll of the interrupt would).
  void stop_now();
  bool done() const { return done_; }
  core::Tick tick() const { return k_; }
  /// The summary of the finished run (the plug-in's summary nested under "guidance").
  nlohmann::json summary(const std::string& resolved_yaml);
  RunStatus status() const { return status_; }
  const Bus& bus() const { return bus_; }
  const std::vector<ofn_lidar_point>& recent_points() const { return recent_points_; }
  void keep_points(bool keep) { keep_points_ = keep; }

 private:
  bool step(core::Tick k);
  void end(core::Tick k);
  bool apply_events(core::Tick k);
  bool sense(core::Tick k, double t);
  bool plan(core::Tick k, double t);
  bool control(core::Tick k, double t);
  bool monitor(double t);
  void log(core::Tick k, double t);
  bool stop(core::Tick k);
  bool integrate(core::Tick k, double t);
  void fail(const char* module, const std::string& what);

  Simulation::Impl& m_;
  const Scenario& sc_;
  const RunParams& rp_;
  const MissionParams& mission_;
  RunRecorder& rec_;
  const std::atomic<int>* interrupt_;

  Bus bus_;
  RunStatus status_ = RunStatus::kTimeout;
  nlohmann::json error_info_;
  sensors::Pose prev_pose_;
  core::LidarScan scan_;
  // The vehicle's state at the start of the current tick (a copy: the vehicle's own cache is
  // recomputed lazily after control() changes its inputs), read by every phase of the tick.
  core::VehicleState x_;
  // The monitor's readings at the current tick, read by the log phase.
  Sample sample_;
  bool hit_ = false;
  // Statistics.
  double min_clearance_ = std::numeric_limits<double>::infinity();
  core::Tick box_ticks_ = 0;
  int collisions_ = 0;
  bool in_collision_ = false;
  double max_speed_ = 0.0, max_climb_ = 0.0, max_accel_ = 0.0;
  std::optional<double> time_to_goal_;
  std::size_t next_event_ = 0;
  std::vector<double> extra_;
  core::Tick k_end_ = 0;
  core::Tick k_ = 0;  ///< the tick the next advance() runs
  bool done_ = false;
  bool keep_points_ = false;
  std::vector<ofn_lidar_point> recent_points_;  ///< the last advance()'s points (keep_points_)
  std::chrono::steady_clock::time_point wall_start_;
};

void RunLoop::fail(const char* module, const std::string& what) {
  status_ = RunStatus::kError;
  error_info_ = {{"module", module}, {"tick", m_.now_tick}, {"t_s", m_.now_s}, {"message", what}};
  m_.add_event({{"type", "error"}, {"module", module}, {"message", what}}, "kernel");
}

void RunLoop::start() {
  rec_.begin_timeseries(m_.vehicle->log_columns(), m_.guidance->log_columns());
  vehicle::InitialCondition ic;
  ic.p_W = mission_.start;
  ic.yaw = mission_.start_yaw;
  ic.on_ground = mission_.start_on_ground;
  if (ic.on_ground) ic.p_W.z() = m_.world->ground_height(ic.p_W.x(), ic.p_W.y());
  m_.now_s = 0.0;
  m_.now_tick = 0;
  m_.add_event({{"type", "run_start"},
                {"seed", rp_.seed},
                {"vehicle", m_.vehicle->model()},
                {"guidance", m_.guidance->name()},
                {"mission_source", mission_.source}},
               "kernel");
  if (auto st = m_.vehicle->reset(ic); !st.ok) fail("vehicle", st.what);
  prev_pose_ = {m_.vehicle->state().p_W, m_.vehicle->state().q_WB};
  if (m_.lidar && rp_.log_lidar) rec_.begin_lidar_log();
  wall_start_ = std::chrono::steady_clock::now();
}

bool RunLoop::advance(core::Tick n) {
  if (keep_points_) recent_points_.clear();
  for (core::Tick i = 0; i < n && !done_; ++i) {
    if (status_ == RunStatus::kError || !step(k_))
      end(k_);
    else
      ++k_;
  }
  return !done_;
}

// The run ended at tick k (the last tick that ran, or the tick an error came before).
void RunLoop::end(core::Tick k) {
  done_ = true;
  k_end_ = k;
  if (status_ != RunStatus::kError && collisions_ > 0 && status_ != RunStatus::kInterrupted &&
      !rp_.stop_on_collision && !time_to_goal_)
    status_ = RunStatus::kCollision;
}

void RunLoop::stop_now() {
  if (done_) return;
  status_ = RunStatus::kInterrupted;
  m_.add_event({{"type", "interrupted"}}, "kernel");
  end(k_);
}

// Tick k. The tick at t = duration only monitors and logs the final state: in n ticks a module
// with divisor d runs ceil(n / d) times.
bool RunLoop::step(core::Tick k) {
  const double t = static_cast<double>(k) * rp_.h;
  m_.now_s = t;
  m_.now_tick = k;
  x_ = m_.vehicle->state();
  if (k < rp_.n_ticks) {
    if (!apply_events(k) || !sense(k, t) || !plan(k, t) || !control(k, t)) return false;
  }
  const bool go_on = monitor(t);
  log(k, t);
  return go_on && stop(k) && integrate(k, t);
}

// 0. events: timed events of tick k, applied and logged.
bool RunLoop::apply_events(core::Tick k) {
  while (next_event_ < sc_.events.size() && sc_.events[next_event_].tick == k) {
    const TimedEvent& ev = sc_.events[next_event_++];
    bool ok = false;
    if (ev.module == "vehicle") ok = m_.vehicle->set_runtime(ev.key, ev.value).ok;
    if (ev.module == "guidance") ok = m_.guidance->set_runtime(ev.key, ev.value);
    if (ev.module == "sensors.lidar" && m_.lidar) ok = m_.lidar->set_runtime(ev.key, ev.value).ok;
    if (ev.module == "sensors.nav") ok = m_.nav->set_runtime(ev.key, ev.value).ok;
    m_.add_event(
        {{"type", "timed_event"}, {"key", ev.target}, {"value", ev.value}, {"applied", ok}},
        "kernel");
    if (!ok) fail("events", "run-time key '" + ev.target + "' was not accepted");
  }
  return status_ != RunStatus::kError;
}

// 1. sense: the navigation sensor, then the LIDAR beams of [t - h, t) and its delivered scans.
bool RunLoop::sense(core::Tick k, double t) {
  const core::VehicleState& x = x_;
  if (k % rp_.rates.nav == 0) {
    bus_.nav = m_.nav->measure(t, x);
    if (!bus_.nav.p_W.allFinite() || !bus_.nav.v_W.allFinite() || !bus_.nav.a_W.allFinite() ||
        !bus_.nav.q_WB.coeffs().allFinite() || !bus_.nav.w_B.allFinite()) {
      fail("nav", "non-finite navigation solution");
      return false;
    }
  }
  if (!m_.lidar) return true;
  const sensors::Pose pose{x.p_W, x.q_WB};
  if (k > 0) {
    if (auto st = m_.lidar->advance(t - rp_.h, prev_pose_, t, pose, *m_.world); !st.ok) {
      fail("lidar", st.what);
      return false;
    }
  }
  prev_pose_ = pose;
  while (m_.lidar->poll(t, scan_)) {
    ++bus_.scans_delivered;
    for (const auto& r : scan_.returns) {
      ofn_lidar_point pt{};
      pt.t_s = r.t_s;
      for (int i = 0; i < 3; ++i) {
        pt.origin_W[i] = r.origin_W[i];
        pt.point_W[i] = r.point_W[i];
      }
      pt.range = r.range;
      pt.hit = r.hit ? 1 : 0;
      pt.object_class = r.object_class;
      bus_.pending_points.push_back(pt);
      if (keep_points_) recent_points_.push_back(pt);
    }
    rec_.log_scan(scan_);
  }
  return true;
}

// 2. plan: the guidance plug-in's step, with the returns delivered since its last step.
bool RunLoop::plan(core::Tick k, double t) {
  if (k % rp_.rates.guidance != 0) return true;
  ofn_guidance_inputs in{};
  in.t_s = t;
  in.nav = guidance::to_c(bus_.nav);
  in.points = bus_.pending_points.empty() ? nullptr : bus_.pending_points.data();
  in.n_points = bus_.pending_points.size();
  in.climb_limit_hint_mps = 0.0;
  const int gs = m_.guidance->step(in);
  bus_.pending_points.clear();
  if (gs == OFN_GUIDANCE_ERROR) {
    const std::string e = m_.guidance->last_error();
    fail("guidance", e.empty() ? "guidance step failed" : e);
    return false;
  }
  if (gs == OFN_GUIDANCE_ARRIVED && !time_to_goal_) {
    time_to_goal_ = t;
    m_.add_event({{"type", "arrived"}, {"position_m", vec_json(x_.p_W)}}, "kernel");
  }
  return true;
}

// 3. control: the command sampled from the guidance, checked, and the controller updated.
bool RunLoop::control(core::Tick k, double t) {
  if (k % rp_.rates.control != 0) return true;
  bus_.command = m_.guidance->sample(t);
  const core::CommandSample& c = bus_.command;
  if (c.valid && !(c.p_W.allFinite() && c.v_W.allFinite() && c.a_W.allFinite() &&
                   std::isfinite(c.yaw) && std::isfinite(c.yaw_rate))) {
    fail("guidance", "non-finite command from guidance '" + m_.guidance->name() + "'");
    return false;
  }
  if (auto st = m_.vehicle->control(t, bus_.command, bus_.nav); !st.ok) {
    fail("controller", st.what);
    return false;
  }
  return true;
}

// 4. monitor: collision, clearance and envelope statistics on the state at t.
bool RunLoop::monitor(double t) {
  const core::VehicleState& x = x_;
  Sample& s = sample_;
  s.t_s = t;
  s.x = &x;
  s.command = &bus_.command;
  s.clearance = m_.world->clearance(x.p_W, rp_.clearance_query_range);
  s.ground_height_m = m_.world->ground_height(x.p_W.x(), x.p_W.y());
  s.clearance_m = s.clearance.found ? s.clearance.distance : rp_.clearance_query_range;
  min_clearance_ = std::min(min_clearance_, s.clearance_m);
  s.in_clearance_box =
      m_.world->inside_clearance_box(x.p_W, rp_.clearance_horizontal, rp_.clearance_vertical);
  if (s.in_clearance_box) ++box_ticks_;
  hit_ = (s.clearance.found && s.clearance.distance < m_.vehicle->collision_radius()) ||
         x.p_W.z() < s.ground_height_m - 1e-9;
  if (hit_ && !in_collision_) {
    ++collisions_;
    const scenes::Clearance& clr = s.clearance;
    m_.add_event({{"type", "collision"},
                  {"position_m", vec_json(x.p_W)},
                  {"object", clr.found && clr.object >= 0 ? m_.world->body_name(clr.object)
                                                          : std::string("ground")}},
                 "kernel");
  }
  in_collision_ = hit_;
  max_speed_ = std::max(max_speed_, x.v_W.norm());
  max_climb_ = std::max(max_climb_, x.v_W.z());
  max_accel_ = std::max(max_accel_, x.a_W.norm());
  return true;
}

// 5. log: one timeseries row every rates.log ticks.
void RunLoop::log(core::Tick k, double) {
  if (k % rp_.rates.log != 0) return;
  extra_.clear();
  m_.vehicle->log_values(extra_);
  m_.guidance->log_values(extra_);
  sample_.set_attitude();
  rec_.log_row(sample_, extra_);
}

// 6. stop: arrival, collision, interruption, or the end of the run.
bool RunLoop::stop(core::Tick k) {
  if (time_to_goal_ && rp_.stop_on_arrival) {
    status_ = RunStatus::kArrived;
    return false;
  }
  if (hit_ && rp_.stop_on_collision) {
    status_ = RunStatus::kCollision;
    return false;
  }
  if (interrupt_ && interrupt_->load() != 0) {
    status_ = RunStatus::kInterrupted;
    m_.add_event({{"type", "interrupted"}}, "kernel");
    return false;
  }
  if (k >= rp_.n_ticks) {
    status_ = time_to_goal_ ? RunStatus::kArrived : RunStatus::kTimeout;
    return false;
  }
  return true;
}

// 7. integrate: the vehicle dynamics from t to t + h (and --realtime pacing).
bool RunLoop::integrate(core::Tick k, double t) {
  if (auto st = m_.vehicle->integrate(rp_.h); !st.ok) {
    m_.now_s = t + rp_.h;
    m_.now_tick = k + 1;
    fail("dynamics", st.what);
    return false;
  }
  if (rp_.realtime)
    std::this_thread::sleep_until(wall_start_ + std::chrono::duration<double>(t + rp_.h));
  return true;
}

nlohmann::json RunLoop::summary(const std::string& resolved_yaml) {
  const double h = rp_.h;
  const core::Tick ticks = std::min(k_end_, rp_.n_ticks);
  const double sim_time = static_cast<double>(ticks) * h;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  m_.add_event({{"type", "run_end"}, {"status", to_string(status_)}}, "kernel");

  nlohmann::json s;
  s["status"] = to_string(status_);
  s["time_to_goal_s"] = time_to_goal_ ? nlohmann::json(*time_to_goal_) : nlohmann::json(nullptr);
  s["sim_time_s"] = sim_time;
  s["wall_time_s"] = rp_.record_wall_time ? nlohmann::json(wall) : nlohmann::json(nullptr);
  s["realtime_factor"] =
      rp_.record_wall_time && wall > 0 ? nlohmann::json(sim_time / wall) : nlohmann::json(nullptr);
  s["min_clearance_m"] = std::isfinite(min_clearance_) ? min_clearance_ : rp_.clearance_query_range;
  s["clearance_violation_s"] = static_cast<double>(box_ticks_) * h;
  s["collisions"] = collisions_;
  s["max_speed_mps"] = max_speed_;
  s["max_climb_rate_mps"] = max_climb_;
  s["max_accel_mps2"] = max_accel_;
  s["seed"] = rp_.seed;
  s["version"] = core::kVersion;
  s["scenario_sha256"] = core::sha256_hex(resolved_yaml);
  s["vehicle"] = m_.vehicle->model();
  s["base_step_s"] = h;
  s["ticks"] = ticks;
  s["clearance_box_m"] = {{"horizontal", rp_.clearance_horizontal},
                          {"vertical", rp_.clearance_vertical}};
  if (!error_info_.is_null()) s["error"] = error_info_;
  // The plug-in's own summary, under its own key: it cannot overwrite the kernel's.
  s["guidance"] = m_.guidance->summary();
  if (m_.lidar) s["lidar"] = {{"scans", bus_.scans_delivered}};
  return s;
}

}  // namespace

struct Simulation::Running {
  RunRecorder rec;
  RunLoop loop;
  bool finished = false;
  Running(Simulation::Impl& m, const Scenario& sc, const MissionParams& mission,
          const std::filesystem::path& out_dir, bool force_out, const std::string& resolved_yaml,
          const std::atomic<int>* interrupt)
      : rec(out_dir, force_out, resolved_yaml), loop(m, sc, mission, rec, interrupt) {}
};

Simulation::~Simulation() {
  // The run (and its recorder) goes before the plug-in: a plug-in's last claim finds none.
  if (impl_) impl_->recorder = nullptr;
}

RunResult Simulation::run(const std::filesystem::path& out_dir, const std::atomic<int>* interrupt,
                          bool force_out) {
  begin(out_dir, interrupt, force_out);
  while (step(std::numeric_limits<core::Tick>::max())) {
  }
  return finish();
}

void Simulation::begin(const std::filesystem::path& out_dir, const std::atomic<int>* interrupt,
                       bool force_out) {
  if (running_) throw std::logic_error("Simulation::begin: a run was begun before");
  Impl& m = *impl_;
  running_ =
      std::make_unique<Running>(m, sc_, mission_, out_dir, force_out, resolved_yaml_, interrupt);
  m.guidance_dir_str = running_->rec.guidance_dir().string();
  m.host.output_dir = m.guidance_dir_str.c_str();
  m.recorder = &running_->rec;
  m.host.claim_output = &Impl::host_claim_output;
  running_->loop.start();
}

bool Simulation::step(core::Tick n_ticks) {
  if (!running_ || running_->finished)
    throw std::logic_error("Simulation::step: no run begun, or it was finished");
  return running_->loop.advance(n_ticks);
}

bool Simulation::done() const {
  return !running_ || running_->loop.done();
}

RunResult Simulation::finish() {
  if (!running_ || running_->finished)
    throw std::logic_error("Simulation::finish: no run begun, or it was finished");
  RunLoop& loop = running_->loop;
  loop.stop_now();
  running_->finished = true;
  nlohmann::json s = loop.summary(resolved_yaml_);
  running_->rec.finish(impl_->event_lines, s);
  return {loop.status(), s};
}

core::Tick Simulation::tick() const {
  return running_ ? running_->loop.tick() : 0;
}

double Simulation::time_s() const {
  return static_cast<double>(tick()) * sc_.run.h;
}

core::VehicleState Simulation::state() const {
  return impl_->vehicle->state();
}

const Bus& Simulation::bus() const {
  static const Bus empty;
  return running_ ? running_->loop.bus() : empty;
}

const std::vector<ofn_lidar_point>& Simulation::recent_lidar() const {
  static const std::vector<ofn_lidar_point> none;
  return running_ ? running_->loop.recent_points() : none;
}

void Simulation::keep_lidar(bool keep) {
  if (!running_) throw std::logic_error("Simulation::keep_lidar: no run begun");
  running_->loop.keep_points(keep);
}

}  // namespace ofn::sim
