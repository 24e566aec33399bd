// Replays of a run folder: reads the run's outputs, builds one Frame per instant and renders a
// still, numbered frames, and an MP4 (when ffmpeg is on PATH). Entry point of `ofnsim render`.
//
// Inputs in RUN_DIR (file formats in docs/rendering.md; every file but timeseries.csv optional):
//   timeseries.csv          t_s, x_m, y_m, z_m [, vx_mps, vy_mps, vz_mps, qw, qx, qy, qz,
//                           speed_mps, status, ...]; columns read by name, others ignored
//   scenario.resolved.yaml  `scene:` a scene file path or an inline scene map;
//                           `mission: waypoints:` (optional)
//   summary.json            "status": the run's final status (shown at the last sample)
//   lidar_hits.csv          t_s, x_m, y_m, z_m read by name (the kernel also writes scan,
//                           angle_rad, layer, range_m, class_index: docs/sensors.md)
//   guidance/solves.csv     solve, t_solve_s, x_m, y_m, z_m      (command trajectory samples)
//   guidance/global_path.csv plan, t_s, x_m, y_m, z_m
//   guidance/cuboids.csv    t_s, id, cx_m, cy_m, hx_m, hy_m, yaw_rad, z_min_m, z_max_m
//   guidance/grid.csv       t_s, x_m, y_m, h_m [, cell_m, yaw_rad] (obstacle grid snapshots)
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "core/error.h"
#include "sim/render/camera.h"
#include "sim/render/frame.h"
#include "sim/render/scene_drawables.h"

namespace ofn::render {

/// What `ofnsim render` was asked for.
struct RenderOptions {
  std::filesystem::path run_dir;     ///< a run folder, or empty with scene_file
  std::filesystem::path scene_file;  ///< `--scene`: render this scene file alone
  View view = View::kIso;
  std::optional<double> time_s;  ///< `--time T`: still at run time T [s] (default: last sample)
  bool frames = false;           ///< `--frames`: numbered frames over the whole run (+ MP4)
  double fps = 10.0;             ///< frame rate of `--frames` [1/s]
  int width = 1280;
  int height = 720;
  std::filesystem::path out_dir;  ///< default RUN_DIR/render (run) or "." (scene)
  std::uint32_t layers = kLayerAll;
  int msaa_samples = -1;        ///< -1: 4x for stills, none for frames (llvmpipe MSAA costs ~2x)
  double vehicle_scale = 0.0;   ///< 0: 1 in chase/follow, enlarged to stay visible otherwise
  double lidar_window_s = 5.0;  ///< LIDAR hits shown: those of the last W seconds; 0: all so far
  bool video = true;            ///< with `frames`, encode MP4 when ffmpeg is on PATH
  std::ostream* log = nullptr;  ///< progress and notes ("ffmpeg not found ..."); may be null
};

/// What render_run wrote.
struct RenderSummary {
  std::vector<std::filesystem::path> images;  ///< stills or frames, in order
  std::filesystem::path video;                ///< empty if none was made
  std::filesystem::path outline_json;         ///< scene outline for plot_run.py (if a scene)
  double render_seconds = 0.0;     ///< wall time spent rendering and writing images (report only)
  std::vector<std::string> notes;  ///< optional inputs that were absent or skipped
};

/// Which kind of failure render_run had (`ofnsim render` exits with 2 on bad input, 1 otherwise).
enum class RenderFailure {
  kBadInput,  ///< missing or malformed run files, bad options, scene errors
  kFailed,    ///< a rendering or output failure
};

/// Runs `ofnsim render`: what it wrote, or what failed. On failure, `*failure` (if given) says
/// which kind of failure it was.
core::Result<RenderSummary> render_run(const RenderOptions& opt, RenderFailure* failure = nullptr);

// ---- The pieces, for tests, benchmarks and other callers. ----

/// The vehicle's track from timeseries.csv.
struct RunTrack {
  std::vector<double> t;               ///< [s], non-decreasing
  std::vector<Eigen::Vector3d> p;      ///< [m]
  std::vector<Eigen::Vector3d> v;      ///< [m/s] (finite differences if no velocity columns)
  std::vector<Eigen::Quaterniond> q;   ///< identity-based yaw from velocity if no quaternion
  std::vector<double> speed;           ///< [m/s] (|v| if no speed_mps column)
  std::vector<std::string> status;     ///< empty if no status column
  std::vector<bool> in_clearance_box;  ///< from `in_clearance_box` (empty if absent)
  std::string final_status;  ///< summary.json "status" (empty if absent), shown at the end
  bool has_attitude = false;
};

/// A polyline that became known at time t_s (a solve's command trajectory, a global path).
struct TimedPolyline {
  double t_s = 0.0;
  long long id = 0;
  std::vector<Eigen::Vector3f> points;
};

/// One cuboid of the obstacle approximation (footprint rectangle with yaw, height range).
struct CuboidBox {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d half = Eigen::Vector2d::Zero();
  double yaw = 0.0;
  double z_min = 0.0, z_max = 0.0;
};

struct CuboidSnapshot {
  double t_s = 0.0;
  std::vector<CuboidBox> boxes;
};

/// Obstacle grid cells at one time: (x, y, height) of each cell centre, the cell size and the
/// grid's rotation (cell edges along the leg, yaw_rad from world x).
struct GridSnapshot {
  double t_s = 0.0;
  double cell_m = 1.0;
  double yaw = 0.0;
  std::vector<Eigen::Vector3f> cells;
};

/// Everything read from a run folder.
struct RunData {
  std::filesystem::path dir;
  RunTrack track;
  std::optional<SceneGeometry> scene;
  std::string scene_name;
  std::string scene_outline;  ///< outline JSON (empty without a scene)
  std::vector<Eigen::Vector3d> waypoints;
  std::vector<double> lidar_t;
  std::vector<Eigen::Vector3f> lidar_p;
  std::vector<TimedPolyline> solves;
  std::vector<TimedPolyline> global_paths;
  std::vector<CuboidSnapshot> cuboids;
  std::vector<GridSnapshot> grids;
  std::vector<std::string> notes;
};

/// Reads a run folder. Fails if timeseries.csv is missing or lacks a required column (t_s, x_m,
/// y_m, z_m), if times decrease, or if the scene cannot be loaded. Optional files that are absent
/// or malformed are skipped with a note (RunData::notes).
core::Result<RunData> load_run(const std::filesystem::path& dir);

/// Interpolated vehicle state at time t (clamped to the track's span).
VehicleView vehicle_at(const RunTrack& track, double t);

/// Bounds of the scene and the whole track.
Bounds run_bounds(const RunData& run);

/// How frames are drawn.
struct FrameStyle {
  std::uint32_t layers = kLayerAll;
  View view = View::kIso;
  double vehicle_scale = 0.0;  ///< as RenderOptions::vehicle_scale
  double lidar_window_s = 5.0;
};

/// The frame at time t: scene draws (from upload_scene), ground, flown and whole trajectory,
/// commands, global path, cuboids, grid, LIDAR hits, waypoints, vehicle and overlay text.
Frame build_frame(const RunData& run, const std::vector<MeshDraw>& scene_draws, double t,
                  const FrameStyle& style);

/// A "nice" grid spacing (1, 2 or 5 times a power of ten) for a ground of extent `size_m`.
double nice_grid_spacing(double size_m);

/// Full path of an executable found on PATH, or empty.
std::filesystem::path find_on_path(const std::string& name);

}  // namespace ofn::render
