#include "sim/simulation.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <thread>

#include "core/atomic_file.h"
#include "core/output_dir.h"
#include "core/sha256.h"
#include "core/version.h"
#include "sensors/lidar.h"
#include "sensors/nav_sensor.h"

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

// A temporary file of core::AtomicFile (".NAME.XXXXXXXX.tmp"), not an output.
bool is_temporary(const std::filesystem::path& p) {
  const std::string n = p.filename().string();
  return n.size() > 5 && n.front() == '.' && n.ends_with(".tmp");
}

// Regular files under `dir` (recursively, symlinks not followed), sorted; none if it is missing.
std::vector<std::filesystem::path> regular_files_under(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file(ec) && !it->is_symlink(ec) && !is_temporary(it->path()))
      files.push_back(it->path());
  std::sort(files.begin(), files.end());
  return files;
}

// Lists in the manifest the files a plug-in wrote under `sub` during the run: those there now
// that were not there before it.
void record_new_files(core::OutputDir& out, const std::string& sub, bool existed,
                      const std::vector<std::filesystem::path>& before) {
  std::error_code ec;
  if (!std::filesystem::is_directory(out.path() / sub, ec)) return;
  if (!existed) out.record_dir(sub);
  for (const auto& f : regular_files_under(out.path() / sub))
    if (!std::binary_search(before.begin(), before.end(), f))
      out.record(std::filesystem::relative(f, out.path()).generic_string(), false);
  out.flush();
}

// Shortest round-trip text of a double: deterministic and exact.
void append_number(std::string& out, double v) {
  char buf[32];
  if (!std::isfinite(v)) {
    out += std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    return;
  }
  if (v == 0.0) v = 0.0;  // no "-0"
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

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
  std::filesystem::path guidance_dir;
  std::string guidance_dir_str;

  void add_event(nlohmann::json e, const char* source) {
    nlohmann::json line = {{"t_s", now_s}, {"tick", now_tick}, {"source", source}};
    line.update(e);
    event_lines.push_back(line.dump());
  }
  static void host_event(void* ctx, const char* json_object) {
    auto* self = static_cast<Impl*>(ctx);
    auto j = nlohmann::json::parse(json_object ? json_object : "", nullptr, false);
    if (j.is_discarded() || !j.is_object())
      j = nlohmann::json{{"type", "invalid_event"}, {"text", json_object ? json_object : ""}};
    self->add_event(std::move(j), "guidance");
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
  ofn_guidance_host scratch_host{nullptr, [](void*, const char*) {}, ""};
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
      if (const std::string want = impl_->vehicle->check_runtime(ev.key, ev.value); !want.empty())
        throw ConfigError(ev.loc, "events.set." + ev.target,
                          "value " + num(ev.value) + " refused; expected " + want);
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

Simulation::~Simulation() = default;

RunResult Simulation::run(const std::filesystem::path& out_dir, const std::atomic<int>* interrupt,
                          bool force_out) {
  Impl& m = *impl_;
  const RunParams& rp = sc_.run;
  const double h = rp.h;
  core::OutputDir out = core::OutputDir::open(
      out_dir, "run",
      force_out ? core::OutputDir::Foreign::kAllow : core::OutputDir::Foreign::kRefuse);
  // Outputs of an earlier run in this folder (as its manifest lists them, the plug-in's files
  // under guidance/ included) must not outlive a failed or killed new run, nor be drawn by
  // `ofnsim render` for a run with another plug-in.
  out.remove_previous();
  std::error_code ec;
  const bool guidance_existed = std::filesystem::exists(out_dir / "guidance", ec);
  const std::vector<std::filesystem::path> guidance_before =
      regular_files_under(out_dir / "guidance");
  out.write("scenario.resolved.yaml", resolved_yaml_);
  m.guidance_dir = out_dir / "guidance";
  m.guidance_dir_str = m.guidance_dir.string();
  m.host.output_dir = m.guidance_dir_str.c_str();

  core::OutputFile ts = out.create("timeseries.csv");
  const std::vector<std::string> base_cols = {"t_s",
                                              "x_m",
                                              "y_m",
                                              "z_m",
                                              "vx_mps",
                                              "vy_mps",
                                              "vz_mps",
                                              "ax_mps2",
                                              "ay_mps2",
                                              "az_mps2",
                                              "qw",
                                              "qx",
                                              "qy",
                                              "qz",
                                              "roll_rad",
                                              "pitch_rad",
                                              "yaw_rad",
                                              "speed_mps",
                                              "hspeed_mps",
                                              "climb_rate_mps",
                                              "accel_mps2",
                                              "cmd_valid",
                                              "cmd_x_m",
                                              "cmd_y_m",
                                              "cmd_z_m",
                                              "cmd_vx_mps",
                                              "cmd_vy_mps",
                                              "cmd_vz_mps",
                                              "cmd_yaw_rad",
                                              "clearance_m",
                                              "clearance_h_m",
                                              "clearance_v_m",
                                              "in_clearance_box",
                                              "ground_height_m"};
  const auto vcols = m.vehicle->log_columns();
  const auto gcols = m.guidance->log_columns();
  {
    std::string header;
    auto add = [&](const std::string& c) { header += (header.empty() ? "" : ",") + c; };
    for (const auto& c : base_cols) add(c);
    for (const auto& c : vcols) add(c);
    for (const auto& c : gcols) add("guidance_" + c);
    header += "\n";
    ts.write(header);
  }

  vehicle::InitialCondition ic;
  ic.p_W = mission_.start;
  ic.yaw = mission_.start_yaw;
  ic.on_ground = mission_.start_on_ground;
  if (ic.on_ground) ic.p_W.z() = m.world->ground_height(ic.p_W.x(), ic.p_W.y());

  RunStatus status = RunStatus::kTimeout;
  nlohmann::json error_info;
  auto fail = [&](const char* module, const std::string& what) {
    status = RunStatus::kError;
    error_info = {{"module", module}, {"tick", m.now_tick}, {"t_s", m.now_s}, {"message", what}};
    m.add_event({{"type", "error"}, {"module", module}, {"message", what}}, "kernel");
  };

  m.now_s = 0.0;
  m.now_tick = 0;
  m.add_event({{"type", "run_start"},
               {"seed", rp.seed},
               {"vehicle", m.vehicle->model()},
               {"guidance", m.guidance->name()},
               {"mission_source", mission_.source}},
              "kernel");
  if (auto st = m.vehicle->reset(ic); !st.ok) fail("vehicle", st.what);

  Bus bus;
  sensors::Pose prev_pose{m.vehicle->state().p_W, m.vehicle->state().q_WB};
  core::LidarScan scan;
  std::string lidar_row;
  std::optional<core::OutputFile> lidar_log;
  if (m.lidar && rp.log_lidar) {
    lidar_log.emplace(out.create("lidar_hits.csv"));
    lidar_log->write("scan,t_s,angle_rad,layer,range_m,x_m,y_m,z_m,class_index\n");
  }
  double min_clearance = std::numeric_limits<double>::infinity();
  core::Tick box_ticks = 0;
  int collisions = 0;
  bool in_collision = false;
  double max_speed = 0.0, max_climb = 0.0, max_accel = 0.0;
  std::optional<double> time_to_goal;
  std::size_t next_event = 0;
  std::string row;
  std::vector<double> extra;
  const auto wall_start = std::chrono::steady_clock::now();
  core::Tick k = 0;

  for (; status != RunStatus::kError; ++k) {
    const double t = static_cast<double>(k) * h;
    m.now_s = t;
    m.now_tick = k;
    const core::VehicleState& x = m.vehicle->state();

    // The tick at t = duration only monitors and logs the final state: in n ticks a module
    // with divisor d runs ceil(n / d) times.
    const bool final_tick = k >= rp.n_ticks;
    if (!final_tick) {
      // 0. events
      while (next_event < sc_.events.size() && sc_.events[next_event].tick == k) {
        const TimedEvent& ev = sc_.events[next_event++];
        bool ok = false;
        if (ev.module == "vehicle") ok = m.vehicle->set_runtime(ev.key, ev.value);
        if (ev.module == "guidance") ok = m.guidance->set_runtime(ev.key, ev.value);
        if (ev.module == "sensors.lidar" && m.lidar) ok = m.lidar->set_runtime(ev.key, ev.value).ok;
        if (ev.module == "sensors.nav") ok = m.nav->set_runtime(ev.key, ev.value).ok;
        m.add_event(
            {{"type", "timed_event"}, {"key", ev.target}, {"value", ev.value}, {"applied", ok}},
            "kernel");
        if (!ok) fail("events", "run-time key '" + ev.target + "' was not accepted");
      }
      if (status == RunStatus::kError) break;

      // 1. sense
      if (k % rp.rates.nav == 0) {
        bus.nav = m.nav->measure(t, x);
        if (!bus.nav.p_W.allFinite() || !bus.nav.v_W.allFinite() || !bus.nav.a_W.allFinite() ||
            !bus.nav.q_WB.coeffs().allFinite() || !bus.nav.w_B.allFinite()) {
          fail("nav", "non-finite navigation solution");
          break;
        }
      }
      if (m.lidar) {
        const sensors::Pose pose{x.p_W, x.q_WB};
        if (k > 0) {
          if (auto st = m.lidar->advance(t - h, prev_pose, t, pose, *m.world); !st.ok) {
            fail("lidar", st.what);
            break;
          }
        }
        prev_pose = pose;
        while (m.lidar->poll(t, scan)) {
          ++bus.scans_delivered;
          for (const auto& r : scan.returns) {
            ofn_lidar_point pt{};
            pt.t_s = r.t_s;
            for (int i = 0; i < 3; ++i) {
              pt.origin_W[i] = r.origin_W[i];
              pt.point_W[i] = r.point_W[i];
            }
            pt.range = r.range;
            pt.hit = r.hit ? 1 : 0;
            pt.object_class = r.object_class;
            bus.pending_points.push_back(pt);
            if (r.hit && lidar_log) {
              lidar_row.clear();
              append_number(lidar_row, static_cast<double>(scan.sequence));
              for (double v : {r.t_s, r.angle, static_cast<double>(r.layer), r.range, r.point_W.x(),
                               r.point_W.y(), r.point_W.z(), static_cast<double>(r.object_class)}) {
                lidar_row += ',';
                append_number(lidar_row, v);
              }
              lidar_row += '\n';
              lidar_log->write(lidar_row);
            }
          }
        }
      }

      // 2. plan
      if (k % rp.rates.guidance == 0) {
        ofn_guidance_inputs in{};
        in.t_s = t;
        in.nav = guidance::to_c(bus.nav);
        in.points = bus.pending_points.empty() ? nullptr : bus.pending_points.data();
        in.n_points = bus.pending_points.size();
        in.climb_limit_hint_mps = 0.0;
        const int gs = m.guidance->step(in);
        bus.pending_points.clear();
        if (gs == OFN_GUIDANCE_ERROR) {
          const std::string e = m.guidance->last_error();
          fail("guidance", e.empty() ? "guidance step failed" : e);
          break;
        }
        if (gs == OFN_GUIDANCE_ARRIVED && !time_to_goal) {
          time_to_goal = t;
          m.add_event({{"type", "arrived"}, {"position_m", vec_json(x.p_W)}}, "kernel");
        }
      }

      // 3. control
      if (k % rp.rates.control == 0) {
        bus.command = m.guidance->sample(t);
        const core::CommandSample& c = bus.command;
        if (c.valid && !(c.p_W.allFinite() && c.v_W.allFinite() && c.a_W.allFinite() &&
                         std::isfinite(c.yaw) && std::isfinite(c.yaw_rate))) {
          fail("guidance", "non-finite command from guidance '" + m.guidance->name() + "'");
          break;
        }
        if (auto st = m.vehicle->control(t, bus.command, bus.nav); !st.ok) {
          fail("controller", st.what);
          break;
        }
      }
    }

    // 4. monitor
    const scenes::Clearance clr = m.world->clearance(x.p_W, rp.clearance_query_range);
    const double ground = m.world->ground_height(x.p_W.x(), x.p_W.y());
    const double clr_d = clr.found ? clr.distance : rp.clearance_query_range;
    min_clearance = std::min(min_clearance, clr_d);
    const bool in_box =
        m.world->inside_clearance_box(x.p_W, rp.clearance_horizontal, rp.clearance_vertical);
    if (in_box) ++box_ticks;
    const bool hit =
        (clr.found && clr.distance < m.vehicle->collision_radius()) || x.p_W.z() < ground - 1e-9;
    if (hit && !in_collision) {
      ++collisions;
      m.add_event({{"type", "collision"},
                   {"position_m", vec_json(x.p_W)},
                   {"object", clr.found && clr.object >= 0 ? m.world->body_name(clr.object)
                                                           : std::string("ground")}},
                  "kernel");
    }
    in_collision = hit;
    max_speed = std::max(max_speed, x.v_W.norm());
    max_climb = std::max(max_climb, x.v_W.z());
    max_accel = std::max(max_accel, x.a_W.norm());

    // 5. log
    if (k % rp.rates.log == 0) {
      row.clear();
      const Eigen::Matrix3d R = x.q_WB.toRotationMatrix();
      const double pitch = -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
      const double roll = std::atan2(R(2, 1), R(2, 2));
      const double yaw = std::atan2(R(1, 0), R(0, 0));
      const core::CommandSample& c = bus.command;
      const double vals[] = {t,
                             x.p_W.x(),
                             x.p_W.y(),
                             x.p_W.z(),
                             x.v_W.x(),
                             x.v_W.y(),
                             x.v_W.z(),
                             x.a_W.x(),
                             x.a_W.y(),
                             x.a_W.z(),
                             x.q_WB.w(),
                             x.q_WB.x(),
                             x.q_WB.y(),
                             x.q_WB.z(),
                             roll,
                             pitch,
                             yaw,
                             x.v_W.norm(),
                             x.v_W.head<2>().norm(),
                             x.v_W.z(),
                             x.a_W.norm(),
                             c.valid ? 1.0 : 0.0,
                             c.p_W.x(),
                             c.p_W.y(),
                             c.p_W.z(),
                             c.v_W.x(),
                             c.v_W.y(),
                             c.v_W.z(),
                             c.yaw,
                             clr_d,
                             clr.found ? clr.horizontal : clr_d,
                             clr.found ? clr.vertical : clr_d,
                             in_box ? 1.0 : 0.0,
                             ground};
      bool first = true;
      for (double v : vals) {
        if (!first) row += ',';
        first = false;
        append_number(row, v);
      }
      extra.clear();
      m.vehicle->log_values(extra);
      m.guidance->log_values(extra);
      for (double v : extra) {
        row += ',';
        append_number(row, v);
      }
      row += '\n';
      ts.write(row);
    }

    // 6. stop
    if (time_to_goal && rp.stop_on_arrival) {
      status = RunStatus::kArrived;
      break;
    }
    if (hit && rp.stop_on_collision) {
      status = RunStatus::kCollision;
      break;
    }
    if (interrupt && interrupt->load() != 0) {
      status = RunStatus::kInterrupted;
      m.add_event({{"type", "interrupted"}}, "kernel");
      break;
    }
    if (k >= rp.n_ticks) {
      status = time_to_goal ? RunStatus::kArrived : RunStatus::kTimeout;
      break;
    }

    // 7. integrate
    if (auto st = m.vehicle->integrate(h); !st.ok) {
      m.now_s = t + h;
      m.now_tick = k + 1;
      fail("dynamics", st.what);
      break;
    }
    if (rp.realtime)
      std::this_thread::sleep_until(wall_start + std::chrono::duration<double>(t + h));
  }
  if (status != RunStatus::kError && collisions > 0 && status != RunStatus::kInterrupted &&
      !rp.stop_on_collision && !time_to_goal)
    status = RunStatus::kCollision;

  const double sim_time = static_cast<double>(std::min(k, rp.n_ticks)) * h;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  m.add_event({{"type", "run_end"}, {"status", to_string(status)}}, "kernel");

  nlohmann::json s;
  s["status"] = to_string(status);
  s["time_to_goal_s"] = time_to_goal ? nlohmann::json(*time_to_goal) : nlohmann::json(nullptr);
  s["sim_time_s"] = sim_time;
  s["wall_time_s"] = rp.record_wall_time ? nlohmann::json(wall) : nlohmann::json(nullptr);
  s["realtime_factor"] =
      rp.record_wall_time && wall > 0 ? nlohmann::json(sim_time / wall) : nlohmann::json(nullptr);
  s["min_clearance_m"] = std::isfinite(min_clearance) ? min_clearance : rp.clearance_query_range;
  s["clearance_violation_s"] = static_cast<double>(box_ticks) * h;
  s["collisions"] = collisions;
  s["max_speed_mps"] = max_speed;
  s["max_climb_rate_mps"] = max_climb;
  s["max_accel_mps2"] = max_accel;
  s["seed"] = rp.seed;
  s["version"] = core::kVersion;
  s["scenario_sha256"] = core::sha256_hex(resolved_yaml_);
  s["vehicle"] = m.vehicle->model();
  s["base_step_s"] = h;
  s["ticks"] = std::min(k, rp.n_ticks);
  s["clearance_box_m"] = {{"horizontal", rp.clearance_horizontal},
                          {"vertical", rp.clearance_vertical}};
  if (!error_info.is_null()) s["error"] = error_info;
  s.update(m.guidance->summary());

  ts.commit();
  if (lidar_log) lidar_log->commit();
  if (m.lidar) s["lidar"] = {{"scans", bus.scans_delivered}};
  std::string events;
  for (const auto& l : m.event_lines) events += l + "\n";
  out.write("events.jsonl", events);
  record_new_files(out, "guidance", guidance_existed, guidance_before);
  out.write("summary.json", s.dump(2) + "\n");
  return {status, s};
}

}  // namespace ofn::sim
