#include "sim/render/run_replay.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <future>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

#include "core/config.h"
#include "core/output_dir.h"
#include "core/process.h"
#include "sim/render/csv_table.h"
#include "sim/render/renderer.h"

#include "scenes/scene.h"

namespace fs = std::filesystem;

namespace ofn::render {
namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

// Reads an optional CSV; absent gives false without a note, malformed adds a note.
bool read_optional(const fs::path& path, CsvTable* t, std::vector<std::string>* notes) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return false;
  if (const core::Status st = t->load(path); !st) {
    notes->push_back("skipped " + path.filename().string() + ": " + st.what);
    return false;
  }
  return true;
}

// Columns that must all be present and numeric; on failure a note names the first problem.
bool columns(const CsvTable& t, const std::vector<const char*>& names,
             std::vector<std::vector<double>>* out, const std::string& what,
             std::vector<std::string>* notes) {
  out->clear();
  for (const char* n : names) {
    core::Result<std::vector<double>> c = t.numbers(n);
    if (!c) {
      notes->push_back("skipped " + what + ": " + c.error());
      return false;
    }
    out->push_back(std::move(*c));
  }
  return true;
}

// An optional numeric column: its values, or nullopt if it is absent or malformed (a value that
// is not a finite number): an optional column that cannot be read is not used.
std::optional<std::vector<double>> optional_column(const CsvTable& t, std::string_view name) {
  core::Result<std::optional<std::vector<double>>> c = t.numbers_opt(name);
  if (!c) return std::nullopt;
  return std::move(*c);
}

// Groups rows into polylines by an id column, each with the time of its first row.
std::vector<TimedPolyline> read_polylines(const CsvTable& t, const char* id_col,
                                          const char* time_col, const std::string& what,
                                          std::vector<std::string>* notes) {
  std::vector<std::vector<double>> c;
  if (!columns(t, {id_col, time_col, "x_m", "y_m", "z_m"}, &c, what, notes)) return {};
  std::vector<TimedPolyline> out;
  std::map<long long, std::size_t> index;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const auto id = static_cast<long long>(std::llround(c[0][r]));
    auto it = index.find(id);
    if (it == index.end()) {
      it = index.emplace(id, out.size()).first;
      out.push_back(TimedPolyline{c[1][r], id, {}});
    }
    out[it->second].points.emplace_back(static_cast<float>(c[2][r]), static_cast<float>(c[3][r]),
                                        static_cast<float>(c[4][r]));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const TimedPolyline& a, const TimedPolyline& b) { return a.t_s < b.t_s; });
  return out;
}

// Index of the last snapshot with time <= t, or -1.
template <typename T>
int latest_at(const std::vector<T>& v, double t) {
  int k = -1;
  for (std::size_t i = 0; i < v.size() && v[i].t_s <= t + 1e-9; ++i) k = static_cast<int>(i);
  return k;
}

double yaw_from(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

// Loads the scene named by a scenario's `scene:` value (a path or an inline map).
core::Result<scenes::SceneDesc> load_scene_node(const core::ConfigNode& node,
                                                const fs::path& run_dir) {
  try {
    if (node.is_scalar()) {
      fs::path p = node.text();
      if (p.is_relative()) {
        std::error_code ec;
        if (fs::exists(run_dir / p, ec)) {
          p = run_dir / p;
        } else if (!node.loc().file.empty() &&
                   fs::exists(fs::path(node.loc().file).parent_path() / p, ec)) {
          p = fs::path(node.loc().file).parent_path() / p;
        }
      }
      return scenes::load_scene_file(p);
    }
    if (node.is_map()) {
      core::Section s(&node, "scene");
      return scenes::parse_scene(s);
    }
    return core::failure(node.loc().str() +
                         ": key 'scene': expected a scene file path or a scene map");
  } catch (const core::ConfigError& e) {
    return core::failure(std::string("scene: ") + e.what());
  }
}

// Reads `mission: waypoints:` ([[x, y, z], ...], lengths with optional units) if present.
std::vector<Eigen::Vector3d> read_waypoints(const core::ConfigNode& root) {
  std::vector<Eigen::Vector3d> out;
  const core::ConfigNode* m = root.find("mission");
  const core::ConfigNode* w = m && m->is_map() ? m->find("waypoints") : nullptr;
  if (!w || !w->is_sequence()) return out;
  for (const auto& item : w->items()) {
    if (!item.is_sequence() || item.items().size() != 3) return {};
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i) {
      const auto& s = item.items()[static_cast<std::size_t>(i)];
      const auto v =
          s.is_scalar() ? core::parse_quantity(s.text(), core::Dim::kLength) : std::nullopt;
      if (!v) return {};
      p[i] = *v;
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace

double nice_grid_spacing(double size_m) {
  const double raw = std::max(size_m, 1.0) / 20.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * p) return m * p;
  return 10.0 * p;
}

fs::path find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path p = fs::path(dir) / name;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return {};
}

namespace {

// Velocities from vx/vy/vz_mps, else finite differences of the positions.
void read_velocities(const CsvTable& ts, RunTrack* tr) {
  const std::size_t n = tr->t.size();
  const auto vx = optional_column(ts, "vx_mps");
  const auto vy = optional_column(ts, "vy_mps");
  const auto vz = optional_column(ts, "vz_mps");
  tr->v.assign(n, Eigen::Vector3d::Zero());
  if (vx && vy && vz) {
    for (std::size_t i = 0; i < n; ++i) tr->v[i] = Eigen::Vector3d((*vx)[i], (*vy)[i], (*vz)[i]);
  } else {
    const std::vector<double>& t = tr->t;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t a = i > 0 ? i - 1 : 0, b = std::min(i + 1, n - 1);
      if (t[b] > t[a]) tr->v[i] = (tr->p[b] - tr->p[a]) / (t[b] - t[a]);
    }
  }
}

// Attitude from qw/qx/qy/qz, else a heading along the horizontal velocity.
void read_attitude(const CsvTable& ts, RunTrack* tr) {
  const std::size_t n = tr->t.size();
  const auto qw = optional_column(ts, "qw");
  const auto qx = optional_column(ts, "qx");
  const auto qy = optional_column(ts, "qy");
  const auto qz = optional_column(ts, "qz");
  tr->q.assign(n, Eigen::Quaterniond::Identity());
  if (qw && qx && qy && qz) {
    tr->has_attitude = true;
    for (std::size_t i = 0; i < n; ++i) {
      Eigen::Quaterniond q((*qw)[i], (*qx)[i], (*qy)[i], (*qz)[i]);
      tr->q[i] = q.norm() > 1e-9 ? q.normalized() : Eigen::Quaterniond::Identity();
    }
  } else {
    // Heading along the horizontal velocity; held while hovering.
    double yaw = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (tr->v[i].head<2>().norm() > 0.3) yaw = std::atan2(tr->v[i].y(), tr->v[i].x());
      tr->q[i] = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    }
  }
}

// Speed (|v| if no speed_mps column), per-row status, clearance-box flags.
void read_speed_and_status(const CsvTable& ts, RunTrack* tr) {
  const std::size_t n = tr->t.size();
  auto sp = optional_column(ts, "speed_mps");
  if (sp) {
    tr->speed = std::move(*sp);
  } else {
    tr->speed.resize(n);
    for (std::size_t i = 0; i < n; ++i) tr->speed[i] = tr->v[i].norm();
  }
  if (auto st = ts.strings("status")) tr->status = std::move(*st);
  if (const auto box = optional_column(ts, "in_clearance_box")) {
    tr->in_clearance_box.resize(n);
    for (std::size_t i = 0; i < n; ++i) tr->in_clearance_box[i] = (*box)[i] != 0.0;
  }
}

// The run's final status from summary.json (the kernel writes it there, not per row).
std::string read_final_status(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (in) {
    const auto j = nlohmann::json::parse(in, nullptr, false);
    if (!j.is_discarded() && j.is_object() && j.contains("status") && j["status"].is_string())
      return j["status"].get<std::string>();
  }
  return {};
}

// The track from timeseries.csv (times and positions required) and summary.json.
core::Result<RunTrack> read_track(const fs::path& dir) {
  CsvTable ts;
  if (core::Status st = ts.load(dir / "timeseries.csv"); !st) return core::failure(st.what);
  std::vector<double> t, x, y, z;
  for (auto [name, dst] : {std::pair{"t_s", &t}, {"x_m", &x}, {"y_m", &y}, {"z_m", &z}}) {
    core::Result<std::vector<double>> c = ts.numbers(name);
    if (!c) return core::failure(c.error());
    *dst = std::move(*c);
  }
  if (t.empty()) return core::failure((dir / "timeseries.csv").string() + ": no rows");
  for (std::size_t i = 1; i < t.size(); ++i)
    if (t[i] < t[i - 1])
      return core::failure((dir / "timeseries.csv").string() + ": t_s decreases at row " +
                           std::to_string(i + 1));
  const std::size_t n = t.size();
  RunTrack track;
  track.t = t;
  track.p.resize(n);
  for (std::size_t i = 0; i < n; ++i) track.p[i] = Eigen::Vector3d(x[i], y[i], z[i]);
  read_velocities(ts, &track);
  read_attitude(ts, &track);
  read_speed_and_status(ts, &track);
  if (std::string s = read_final_status(dir); !s.empty()) track.final_status = std::move(s);
  return track;
}

// Scenario: scene and waypoints (both optional, with a note when there is no scene).
core::Status read_scenario(const fs::path& dir, RunData* run) {
  const fs::path scen = dir / "scenario.resolved.yaml";
  std::error_code ec;
  if (!fs::exists(scen, ec)) {
    run->notes.push_back("no scenario.resolved.yaml: no scene drawn");
    return {};
  }
  core::ConfigNode root;
  try {
    root = core::load_yaml_file(scen);
  } catch (const core::ConfigError& e) {
    return core::failure(e.what());
  }
  run->waypoints = read_waypoints(root);
  if (const core::ConfigNode* sn = root.is_map() ? root.find("scene") : nullptr) {
    core::Result<scenes::SceneDesc> loaded = load_scene_node(*sn, dir);
    if (!loaded) return loaded.status();
    const scenes::SceneDesc& scene = *loaded;
    run->scene = scene_geometry(scene);
    run->scene_name = scene.name;
    run->scene_outline = scene_outline_json(scene);
    if (run->waypoints.empty() && scene.benchmark) run->waypoints = scene.benchmark->waypoints();
  } else {
    run->notes.push_back("scenario.resolved.yaml has no 'scene' key: no scene drawn");
  }
  return {};
}

// LIDAR hits, sorted by time so that windows are contiguous.
void read_lidar(const fs::path& dir, RunData* run) {
  CsvTable t_hits;
  if (!read_optional(dir / "lidar_hits.csv", &t_hits, &run->notes)) return;
  std::vector<std::vector<double>> c;
  if (!columns(t_hits, {"t_s", "x_m", "y_m", "z_m"}, &c, "lidar_hits.csv", &run->notes)) return;
  run->lidar_t = c[0];
  run->lidar_p.resize(t_hits.rows());
  for (std::size_t r = 0; r < t_hits.rows(); ++r)
    run->lidar_p[r] = Eigen::Vector3d(c[1][r], c[2][r], c[3][r]).cast<float>();
  std::vector<std::size_t> order(t_hits.rows());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return c[0][a] < c[0][b]; });
  std::vector<double> ts2(order.size());
  std::vector<Eigen::Vector3f> ps2(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    ts2[i] = run->lidar_t[order[i]];
    ps2[i] = run->lidar_p[order[i]];
  }
  run->lidar_t = std::move(ts2);
  run->lidar_p = std::move(ps2);
}

// guidance/cuboids.csv: one snapshot per distinct time.
void read_cuboids(const CsvTable& tab, RunData* run) {
  std::vector<std::vector<double>> c;
  if (!columns(tab, {"t_s", "cx_m", "cy_m", "hx_m", "hy_m", "yaw_rad", "z_min_m", "z_max_m"}, &c,
               "guidance/cuboids.csv", &run->notes))
    return;
  for (std::size_t r = 0; r < tab.rows(); ++r) {
    if (run->cuboids.empty() || run->cuboids.back().t_s != c[0][r])
      run->cuboids.push_back(CuboidSnapshot{c[0][r], {}});
    run->cuboids.back().boxes.push_back(
        CuboidBox{{c[1][r], c[2][r]}, {c[3][r], c[4][r]}, c[5][r], c[6][r], c[7][r]});
  }
}

// guidance/grid.csv: one snapshot per distinct time.
void read_grids(const CsvTable& tab, RunData* run) {
  std::vector<std::vector<double>> c;
  if (!columns(tab, {"t_s", "x_m", "y_m", "h_m"}, &c, "guidance/grid.csv", &run->notes)) return;
  const auto cell = optional_column(tab, "cell_m");
  const auto yaw = optional_column(tab, "yaw_rad");
  for (std::size_t r = 0; r < tab.rows(); ++r) {
    if (run->grids.empty() || run->grids.back().t_s != c[0][r])
      run->grids.push_back(
          GridSnapshot{c[0][r], cell ? (*cell)[r] : 0.0, yaw ? (*yaw)[r] : 0.0, {}});
    run->grids.back().cells.emplace_back(static_cast<float>(c[1][r]), static_cast<float>(c[2][r]),
                                         static_cast<float>(c[3][r]));
  }
  // Cell size from the smallest spacing of x values when not given.
  for (auto& s : run->grids) {
    if (s.cell_m > 0.0) continue;
    std::vector<float> xs;
    for (const auto& p : s.cells) xs.push_back(p.x());
    std::sort(xs.begin(), xs.end());
    double best = 1e30;
    for (std::size_t i = 1; i < xs.size(); ++i)
      if (xs[i] - xs[i - 1] > 1e-4f) best = std::min(best, double(xs[i] - xs[i - 1]));
    s.cell_m = best < 1e29 ? best : 1.0;
  }
}

// Guidance outputs: command trajectories, global paths, cuboids, grid.
void read_guidance(const fs::path& dir, RunData* run) {
  const fs::path g = dir / "guidance";
  CsvTable tab;
  if (read_optional(g / "solves.csv", &tab, &run->notes))
    run->solves = read_polylines(tab, "solve", "t_solve_s", "guidance/solves.csv", &run->notes);
  if (read_optional(g / "global_path.csv", &tab, &run->notes))
    run->global_paths = read_polylines(tab, "plan", "t_s", "guidance/global_path.csv", &run->notes);
  if (read_optional(g / "cuboids.csv", &tab, &run->notes)) read_cuboids(tab, run);
  if (read_optional(g / "grid.csv", &tab, &run->notes)) read_grids(tab, run);
}

}  // namespace

core::Result<RunData> load_run(const fs::path& dir) {
  RunData run;
  run.dir = dir;
  core::Result<RunTrack> track = read_track(dir);
  if (!track) return core::failure(track.error());
  run.track = std::move(*track);
  if (const core::Status st = read_scenario(dir, &run); !st) return core::failure(st.what);
  read_lidar(dir, &run);
  read_guidance(dir, &run);
  return run;
}

VehicleView vehicle_at(const RunTrack& tr, double t) {
  VehicleView v;
  if (tr.t.empty()) return v;
  if (t <= tr.t.front()) return {tr.p.front(), tr.v.front(), tr.q.front()};
  if (t >= tr.t.back()) return {tr.p.back(), tr.v.back(), tr.q.back()};
  const auto it = std::upper_bound(tr.t.begin(), tr.t.end(), t);
  const std::size_t b = static_cast<std::size_t>(it - tr.t.begin()), a = b - 1;
  const double span = tr.t[b] - tr.t[a];
  const double u = span > 0.0 ? (t - tr.t[a]) / span : 0.0;
  v.p_W = tr.p[a] + u * (tr.p[b] - tr.p[a]);
  v.v_W = tr.v[a] + u * (tr.v[b] - tr.v[a]);
  v.q_WB = tr.q[a].slerp(u, tr.q[b]);
  return v;
}

Bounds run_bounds(const RunData& run) {
  Bounds b;
  if (run.scene) b.extend(run.scene->bounds);
  for (const auto& p : run.track.p) b.extend(p);
  for (const auto& w : run.waypoints) b.extend(w);
  return b;
}

Frame build_frame(const RunData& run, const std::vector<MeshDraw>& scene_draws, double t,
                  const FrameStyle& style) {
  Frame f;
  f.layers = style.layers;
  const Bounds b = run_bounds(run);
  const RunTrack& tr = run.track;
  const VehicleView veh = vehicle_at(tr, t);

  // Ground plane unless the scene has terrain.
  if (!(run.scene && run.scene->has_terrain) && b.valid()) {
    GroundPlane gp;
    const Eigen::Vector3d c = b.center(), s = b.size();
    const double extent = std::max({s.x(), s.y(), 20.0});
    gp.center = c.head<2>().cast<float>();
    gp.half_size = static_cast<float>(0.5 * extent * 3.0 + 50.0);
    gp.z = run.scene && run.scene->ground_z ? *run.scene->ground_z : 0.0f;
    gp.grid_m = static_cast<float>(nice_grid_spacing(extent));
    f.ground = gp;
  }
  f.meshes = scene_draws;

  // Trajectory: the whole track faint, the flown part solid.
  if (tr.p.size() >= 2) {
    LineStrip all;
    all.color = {40, 60, 120, 70};
    all.width_px = 1.5f;
    LineStrip flown;
    flown.color = {20, 50, 160, 255};
    flown.width_px = 2.5f;
    for (std::size_t i = 0; i < tr.p.size(); ++i) {
      all.points.push_back(tr.p[i].cast<float>());
      if (tr.t[i] <= t) flown.points.push_back(tr.p[i].cast<float>());
    }
    flown.points.push_back(veh.p_W.cast<float>());
    f.lines.push_back(std::move(all));
    if (flown.points.size() >= 2) f.lines.push_back(std::move(flown));
  }
  // Intermediate command trajectories (dotted black, thesis Fig. 65).
  for (const auto& s : run.solves) {
    if (s.t_s > t) break;
    LineStrip l;
    l.points = s.points;
    l.color = {0, 0, 0, 200};
    l.width_px = 1.2f;
    l.dash_m = 1.5f;
    l.layer = kLayerCommands;
    f.lines.push_back(std::move(l));
  }
  if (const int k = latest_at(run.global_paths, t); k >= 0) {
    LineStrip l;
    l.points = run.global_paths[static_cast<std::size_t>(k)].points;
    l.color = {190, 30, 170, 255};
    l.width_px = 2.0f;
    l.layer = kLayerGlobalPath;
    f.lines.push_back(std::move(l));
  }
  if (const int k = latest_at(run.cuboids, t); k >= 0) {
    LineStrip l;
    l.segments = true;
    l.color = {235, 120, 20, 255};
    l.width_px = 1.5f;
    l.layer = kLayerCuboids;
    for (const auto& c : run.cuboids[static_cast<std::size_t>(k)].boxes) {
      const Eigen::Rotation2Dd R(c.yaw);
      Eigen::Vector3f corner[8];
      for (int i = 0; i < 8; ++i) {
        const Eigen::Vector2d local((i & 1 ? 1 : -1) * c.half.x(), (i & 2 ? 1 : -1) * c.half.y());
        const Eigen::Vector2d xy = c.center + R * local;
        corner[i] = Eigen::Vector3f(static_cast<float>(xy.x()), static_cast<float>(xy.y()),
                                    static_cast<float>(i & 4 ? c.z_max : c.z_min));
      }
      for (int i = 0; i < 8; ++i)
        for (int bit : {1, 2, 4})
          if (!(i & bit)) {
            l.points.push_back(corner[i]);
            l.points.push_back(corner[i | bit]);
          }
    }
    f.lines.push_back(std::move(l));
  }
  if (const int k = latest_at(run.grids, t); k >= 0) {
    const GridSnapshot& g = run.grids[static_cast<std::size_t>(k)];
    Surface s;
    s.layer = kLayerGrid;
    s.color = {40, 110, 230, 100};
    const float h = static_cast<float>(0.5 * g.cell_m);
    // Half-cell edge vectors along the grid's axes (rotated by its yaw).
    const Eigen::Vector3f ex(h * static_cast<float>(std::cos(g.yaw)),
                             h * static_cast<float>(std::sin(g.yaw)), 0.0f);
    const Eigen::Vector3f ey(-ex.y(), ex.x(), 0.0f);
    for (const auto& c : g.cells) {
      const auto i = static_cast<std::uint32_t>(s.mesh.positions.size());
      s.mesh.positions.insert(s.mesh.positions.end(),
                              {c - ex - ey, c + ex - ey, c + ex + ey, c - ex + ey});
      s.mesh.normals.insert(s.mesh.normals.end(), 4, Eigen::Vector3f::UnitZ());
      s.mesh.indices.insert(s.mesh.indices.end(), {i, i + 1, i + 2, i, i + 2, i + 3});
    }
    if (!s.mesh.indices.empty()) f.surfaces.push_back(std::move(s));
  }
  if (!run.lidar_t.empty()) {
    PointCloud pc;
    pc.layer = kLayerLidar;
    pc.color = {225, 35, 35, 255};
    pc.size_px = 3.0f;
    const double t0 = style.lidar_window_s > 0.0 ? t - style.lidar_window_s : -1e300;
    const auto lo = std::lower_bound(run.lidar_t.begin(), run.lidar_t.end(), t0);
    const auto hi = std::upper_bound(run.lidar_t.begin(), run.lidar_t.end(), t);
    pc.points.assign(run.lidar_p.begin() + (lo - run.lidar_t.begin()),
                     run.lidar_p.begin() + (hi - run.lidar_t.begin()));
    if (!pc.points.empty()) f.points.push_back(std::move(pc));
  }
  if (!run.waypoints.empty()) {
    PointCloud pc;
    pc.layer = kLayerWaypoints;
    pc.color = {200, 0, 200, 255};
    pc.size_px = 9.0f;
    for (const auto& w : run.waypoints) pc.points.push_back(w.cast<float>());
    f.points.push_back(std::move(pc));
  }
  if (!tr.t.empty()) {
    VehicleDraw v;
    v.p_W = veh.p_W;
    v.q_WB = veh.q_WB;
    double scale = style.vehicle_scale;
    if (scale <= 0.0) {
      const bool close = style.view == View::kChase || style.view == View::kFollow;
      scale = close ? 1.0 : std::max(1.0, b.size().norm() / 40.0);
    }
    v.scale = scale;
    f.vehicle = v;
    // Overlay: time, speed, altitude, status (the status of the last sample at or before t).
    const auto it = std::upper_bound(tr.t.begin(), tr.t.end(), t);
    const std::size_t k = it == tr.t.begin() ? 0 : static_cast<std::size_t>(it - tr.t.begin()) - 1;
    const double speed = vehicle_at(tr, t).v_W.norm();
    f.text.push_back("t      " + fmt("%8.2f s", t));
    f.text.push_back("speed  " +
                     fmt("%8.2f m/s", tr.speed.size() == tr.t.size() && k < tr.speed.size()
                                          ? tr.speed[k]
                                          : speed));
    f.text.push_back("alt    " + fmt("%8.2f m", veh.p_W.z()));
    f.text.push_back("climb  " + fmt("%8.2f m/s", veh.v_W.z()));
    f.text.push_back("hdg    " + fmt("%8.1f deg", yaw_from(veh.q_WB) * 180.0 / 3.14159265358979));
    std::string status;
    if (!tr.status.empty())
      status = tr.status[k];
    else if (!tr.final_status.empty())
      status = t >= tr.t.back() ? tr.final_status : "flying";
    if (!tr.in_clearance_box.empty() && tr.in_clearance_box[k])
      status += status.empty() ? "IN CLEARANCE BOX" : ", IN CLEARANCE BOX";
    if (!status.empty()) f.text.push_back("status " + status);
  }
  return f;
}

namespace {

void note(const RenderOptions& opt, const std::string& m) {
  if (opt.log) *opt.log << "ofnsim render: " << m << "\n";
}

std::string time_tag(double t) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", t);
  return buf;
}

// Checks the options: fails with the first problem.
core::Status check_options(const RenderOptions& opt) {
  if (opt.width < 1 || opt.height < 1 || opt.width > kMaxImageSide || opt.height > kMaxImageSide)
    return core::failure("--size " + std::to_string(opt.width) + "x" + std::to_string(opt.height) +
                         ": each side must be 1.." + std::to_string(kMaxImageSide));
  if (opt.frames && !(opt.fps > 0.0 && opt.fps <= 1000.0))
    return core::failure("--fps " + std::to_string(opt.fps) + ": expected 0 < fps <= 1000");
  if (opt.run_dir.empty() == opt.scene_file.empty())
    return core::failure("give either a run folder or --scene SCENE");
  if (opt.frames && opt.time_s) return core::failure("--time and --frames exclude each other");
  return {};
}

// The run of `--scene SCENE`: the scene alone, with its waypoints (no track).
core::Result<RunData> load_scene_run(const fs::path& scene_file) {
  scenes::SceneDesc scene;
  try {
    scene = scenes::load_scene_file(scene_file);
  } catch (const core::ConfigError& e) {
    return core::failure(std::string("scene: ") + e.what());
  }
  RunData run;
  run.scene = scene_geometry(scene);
  run.scene_name = scene.name;
  run.scene_outline = scene_outline_json(scene);
  if (scene.benchmark) run.waypoints = scene.benchmark->waypoints();
  if (scene.benchmark) run.waypoints.insert(run.waypoints.begin(), scene.benchmark->start_W);
  if (scene.course) run.waypoints = scene.course->waypoints_W;
  return run;
}

// The name of frame i inside the frames folder `frames_rel`.
std::string frame_rel(const std::string& frames_rel, long long i) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%05lld.png", i);
  return frames_rel + "/" + name;
}

// Encodes the numbered frames of `frames_dir` into `tmp` with ffmpeg.
core::Status run_ffmpeg(const fs::path& ffmpeg, const fs::path& frames_dir, double fps,
                        const fs::path& tmp, const fs::path& mp4) {
  std::string pattern;
  for (const char c : (fs::absolute(frames_dir) / "frame_").string())
    pattern += c == '%' ? std::string("%%") : std::string(1, c);
  pattern += "%05d.png";
  int rc = -1;
  std::string spawn_error;
  try {
    rc = core::run_process({ffmpeg.string(), "-nostdin", "-loglevel", "error", "-framerate",
                            fmt("%g", fps), "-i", pattern, "-c:v", "libx264", "-preset",
                            "ultrafast", "-crf", "20", "-pix_fmt", "yuv420p", "-vf",
                            "pad=ceil(iw/2)*2:ceil(ih/2)*2", tmp.string()});
  } catch (const core::SpawnError& e) {
    spawn_error = e.what();
  }
  if (rc == 0) return {};
  return core::failure(spawn_error.empty() ? "ffmpeg failed (exit code " + std::to_string(rc) +
                                                 ") making " + mp4.string()
                                           : spawn_error);
}

// One render after its options are checked and its run is read: the output folder, the
// renderer, and the encoding of a frame on a second thread while the next one renders. Its
// steps return what failed; `failure` says of which kind.
struct RenderJob {
  RenderJob(const RenderOptions& o, const RunData& r, bool scene, RenderSummary& s)
      : opt(o), run(r), scene_only(scene), sum(s) {}

  const RenderOptions& opt;
  const RunData& run;
  const bool scene_only;
  RenderSummary& sum;
  RenderFailure failure = RenderFailure::kFailed;  // of a failed step: kBadInput if bad() said so
  fs::path out_dir;
  std::optional<core::OutputDir> out;
  std::unique_ptr<Renderer> renderer;
  std::vector<MeshDraw> draws;
  FrameStyle style;
  double aspect = 1.0;
  Bounds bounds;
  Image img;
  // Frames are encoded on a second thread while the next one renders (at 1280x720, PNG
  // encoding takes about as long as rendering). The bytes written are the same either way.
  Image encoding;
  std::future<core::Status> pending;

  core::Status bad(const std::string& m) {
    failure = RenderFailure::kBadInput;
    return core::failure(m);
  }
  core::Replace replace_for(const std::string& rel) const {
    return out->listed(rel) ? core::Replace::kAllowed : core::Replace::kNever;
  }

  core::Status open();
  core::Status finish_pending();
  core::Status claim(const std::vector<std::string>& rels);
  core::Status render_at(double t, const std::string& rel, core::Replace replace);
  core::Status render_still();
  core::Status render_frames();
  core::Status make_video(const fs::path& frames_dir);
};

// Opens the output folder, creates the renderer, uploads the scene and writes its outline.
core::Status RenderJob::open() {
  out_dir =
      !opt.out_dir.empty() ? opt.out_dir : (scene_only ? fs::path(".") : opt.run_dir / "render");
  // Render adds images to a folder (which may be the current one): it never removes or replaces
  // what it did not write there (core::OutputDir).
  try {
    out.emplace(core::OutputDir::open(out_dir, "render", core::OutputDir::Foreign::kAllow));
  } catch (const core::ConfigError& e) {
    return bad(e.what());
  } catch (const core::OutputError& e) {
    return core::failure(e.what());
  }
  const int msaa = opt.msaa_samples >= 0 ? opt.msaa_samples : (opt.frames ? 0 : 4);
  core::Result<std::unique_ptr<Renderer>> created = Renderer::create(opt.width, opt.height, msaa);
  if (!created) return created.status();
  renderer = std::move(*created);
  if (run.scene) draws = upload_scene(*renderer, *run.scene);
  if (!run.scene_outline.empty()) {
    sum.outline_json = out_dir / "scene_outline.json";
    try {
      out->write("scene_outline.json", run.scene_outline);
    } catch (const core::OutputError& e) {
      return core::failure(e.what());
    }
  }
  style.layers = opt.layers;
  style.view = opt.view;
  style.vehicle_scale = opt.vehicle_scale;
  style.lidar_window_s = opt.lidar_window_s;
  aspect = double(opt.width) / double(opt.height);
  bounds = run_bounds(run);
  return {};
}

core::Status RenderJob::finish_pending() {
  if (!pending.valid()) return {};
  return pending.get();
}

// `rel` is the image's name relative to the output folder.
// A name is claimed (listed in the manifest) before its file is placed, so a render killed
// mid-way leaves no unlisted image that the next render could not replace. `replace` is
// whether the name was listed before its claim: only then may an existing file be replaced.
core::Status RenderJob::claim(const std::vector<std::string>& rels) {
  try {
    std::string taken;
    if (out->claim_all(rels, &taken)) return {};
    return core::failure("refusing to replace " + (out_dir / taken).string() +
                         ": it exists and ofnsim did not write it there (it is not in the "
                         "folder's .ofnsim-manifest.json); move it away or choose another "
                         "output folder");
  } catch (const core::OutputError& e) {
    return core::failure(e.what());
  }
}

core::Status RenderJob::render_at(double t, const std::string& rel, core::Replace replace) {
  const fs::path path = out_dir / rel;
  Frame f = build_frame(run, draws, t, style);
  if (scene_only) {
    f.vehicle.reset();
    f.text = {"scene " + run.scene_name, "view  " + std::string(view_name(opt.view))};
  }
  const VehicleView veh =
      run.track.t.empty() ? VehicleView{bounds.center(), {}, {}} : vehicle_at(run.track, t);
  const Camera cam = fit_camera(opt.view, bounds, aspect, veh);
  if (core::Status st = renderer->render(f, cam, &img); !st) return st;
  if (!opt.frames) {
    if (core::Status st = claim({rel}); !st) return st;
    if (core::Status st = write_png(path, img, PngSpeed::kSmall, replace); !st) {
      if (replace == core::Replace::kNever) out->unclaim(rel);
      return st;
    }
    out->record(rel);
  } else {
    if (core::Status st = finish_pending(); !st) return st;
    std::swap(img, encoding);
    pending = std::async(std::launch::async, [&encoding = encoding, path, replace] {
      return write_png(path, encoding, PngSpeed::kFast, replace);
    });
  }
  sum.images.push_back(path);
  return {};
}

core::Status RenderJob::render_still() {
  const double t = opt.time_s ? *opt.time_s : (run.track.t.empty() ? 0.0 : run.track.t.back());
  std::string name = scene_only ? opt.scene_file.stem().string() + "_" + view_name(opt.view)
                                : std::string("still_") + view_name(opt.view);
  if (opt.time_s) name += "_t" + time_tag(t);
  return render_at(t, name + ".png", replace_for(name + ".png"));
}

core::Status RenderJob::render_frames() {
  if (run.track.t.empty()) return bad("--frames needs a run with a time series");
  const std::string frames_rel = std::string("frames_") + view_name(opt.view);
  const fs::path frames_dir = out_dir / frames_rel;
  // Old frames would be picked up by the video encoder: remove those an earlier render wrote
  // (and only those; a frame name taken by another file is an error when it is written).
  try {
    out->remove_previous(frames_rel + "/");
    out->make_subdir(frames_rel);
  } catch (const core::OutputError& e) {
    return core::failure(e.what());
  }
  const double t0 = run.track.t.front(), t1 = run.track.t.back();
  const auto n = static_cast<long long>(std::floor((t1 - t0) * opt.fps + 1e-9)) + 1;
  constexpr long long kClaimBatch = 100;  // frames claimed per manifest write
  std::set<std::string> listed_before;    // frame names listed before their claim
  std::string written;                    // the frame whose encoding is pending
  // Waits for the pending frame's encoding. A frame is recorded in the manifest once its
  // encoding has succeeded; when it failed, its claim is taken back as a still's is (the name
  // may be a file ofnsim did not write) and the failure returned.
  auto settle = [&](bool flush) {
    core::Status st = finish_pending();
    if (!written.empty()) {
      if (st.ok)
        out->record(written, flush);
      else if (!listed_before.count(written))
        out->unclaim(written);
      written.clear();
    }
    return st;
  };
  // A failure elsewhere: the pending frame is settled first.
  auto failed_after = [&](core::Status first) {
    (void)settle(true);
    return first;
  };
  for (long long i = 0; i < n; ++i) {
    const double t = t0 + static_cast<double>(i) / opt.fps;
    const std::string rel = frame_rel(frames_rel, i);
    if (i % kClaimBatch == 0) {
      std::vector<std::string> batch;
      for (long long k = i; k < std::min(n, i + kClaimBatch); ++k) {
        batch.push_back(frame_rel(frames_rel, k));
        if (out->listed(batch.back())) listed_before.insert(batch.back());
      }
      if (core::Status st = claim(batch); !st) return failed_after(std::move(st));
    }
    const core::Replace replace =
        listed_before.count(rel) ? core::Replace::kAllowed : core::Replace::kNever;
    if (core::Status st = settle((i % 100) == 0); !st) return st;
    if (core::Status st = render_at(t, rel, replace); !st) return failed_after(std::move(st));
    written = rel;
    if (opt.log && (i + 1) % 100 == 0)
      note(opt, std::to_string(i + 1) + "/" + std::to_string(n) + " frames");
  }
  if (core::Status st = settle(true); !st) return st;
  out->flush();
  return opt.video ? make_video(frames_dir) : core::Status{};
}

// Encodes the frames into replay_VIEW.mp4 (a note instead when ffmpeg is not on PATH).
core::Status RenderJob::make_video(const fs::path& frames_dir) {
  const fs::path ffmpeg = find_on_path("ffmpeg");
  if (ffmpeg.empty()) {
    sum.notes.push_back("ffmpeg not on PATH: no MP4 made (frames are in " + frames_dir.string() +
                        ")");
    note(opt, sum.notes.back());
    return {};
  }
  const std::string mp4_rel = std::string("replay_") + view_name(opt.view) + ".mp4";
  const fs::path mp4 = out_dir / mp4_rel;
  // ffmpeg writes into a private folder of ours (mkdtemp: new, mode 0700), so it cannot be
  // led to a planted file; the video is then renamed into place. Paths are absolute (a name
  // starting with '-' or holding ':' is not an option or a protocol), and '%' in the
  // folder's name is escaped for the image-sequence pattern.
  std::string tmpl = (fs::absolute(out_dir) / ".replay.XXXXXX").string();
  if (!::mkdtemp(tmpl.data()))
    return core::failure("cannot create a temporary folder in " + out_dir.string() + ": " +
                         std::strerror(errno));
  const fs::path tmp_dir = tmpl;
  const fs::path tmp = tmp_dir / "replay.mp4";
  auto cleanup = [&] {
    ::unlink(tmp.c_str());
    ::rmdir(tmp_dir.c_str());
  };
  if (core::Status st = run_ffmpeg(ffmpeg, frames_dir, opt.fps, tmp, mp4); !st) {
    cleanup();
    return st;
  }
  const bool mp4_listed = out->listed(mp4_rel);
  if (core::Status st = claim({mp4_rel}); !st) {
    cleanup();
    return st;
  }
  try {
    if (mp4_listed) {
      if (::rename(tmp.c_str(), mp4.c_str()) != 0)
        throw core::OutputError("cannot rename " + tmp.string() + " to " + mp4.string() + ": " +
                                std::strerror(errno));
    } else {
      core::rename_no_replace(tmp, mp4);
    }
    out->record(mp4_rel);
  } catch (const core::OutputError& e) {
    cleanup();
    if (!mp4_listed) out->unclaim(mp4_rel);
    return core::failure(e.what());
  }
  cleanup();
  sum.video = mp4;
  return {};
}

}  // namespace

core::Result<RenderSummary> render_run(const RenderOptions& opt, RenderFailure* failure) {
  auto fail = [&](RenderFailure kind, const std::string& m) {
    if (failure) *failure = kind;
    return core::failure(m);
  };
  if (const core::Status st = check_options(opt); !st)
    return fail(RenderFailure::kBadInput, st.what);

  const bool scene_only = !opt.scene_file.empty();
  core::Result<RunData> loaded =
      scene_only ? load_scene_run(opt.scene_file) : load_run(opt.run_dir);
  if (!loaded) return fail(RenderFailure::kBadInput, loaded.error());
  const RunData& run = *loaded;
  RenderSummary sum;
  sum.notes = run.notes;
  for (const auto& n : run.notes) note(opt, n);

  RenderJob job(opt, run, scene_only, sum);
  if (const core::Status st = job.open(); !st) return fail(job.failure, st.what);
  const auto t_start = std::chrono::steady_clock::now();
  if (const core::Status st = opt.frames ? job.render_frames() : job.render_still(); !st)
    return fail(job.failure, st.what);
  sum.render_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  note(opt, "wrote " + std::to_string(sum.images.size()) + " image(s) to " + job.out_dir.string() +
                (sum.video.empty() ? "" : " and " + sum.video.string()));
  return sum;
}

}  // namespace ofn::render
