// The perception layer as the INTOPTOA plug-in runs it (thesis §5.6, Fig. 62): LIDAR points are
// buffered as they arrive; at the grid period (0.1 s) the grid follows the vehicle, the
// saturation detector takes the new beams, and the points are mapped and filtered; at the
// cuboid period (1 s) blobs are merged into the cuboid database; at the global-path period
// (1 s) the path from the vehicle to the leg's goal is searched. Periods are met on a fixed
// time lattice (k * period), so results depend only on the inputs. PerceptionLog writes the
// grid snapshots, the global paths and the cuboid database into a run folder.
#pragma once

#include "core/atomic_file.h"

#include <Eigen/Core>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/numeric.h"
#include "core/types.h"
#include "guidance/intoptoa/perception/cuboid_db.h"
#include "guidance/intoptoa/perception/global_path.h"
#include "guidance/intoptoa/perception/obstacle_grid.h"
#include "guidance/intoptoa/perception/perception_params.h"
#include "guidance/intoptoa/perception/saturation.h"

struct ofn_lidar_point;

namespace ofn::perception {

/// What one step did.
struct PerceptionStepInfo {
  bool grid_updated = false;
  bool cuboids_updated = false;
  bool path_updated = false;
  bool snapshot_due = false;  ///< a grid snapshot is due (snapshot_period)
  int points_mapped = 0;
  CuboidUpdateStats cuboid_stats;
};

/// Grid, saturation detector, cuboid database and global path with their update schedule.
class Perception {
 public:
  /// Loads `params.cuboid_file` into the database if set (throws core::ConfigError, at load).
  explicit Perception(const PerceptionParams& params);
  const PerceptionParams& params() const { return params_; }

  /// Merges cuboids known before flight (file, ground station) into the database.
  void preload_cuboids(const std::vector<Cuboid>& cuboids);
  /// Buffers LIDAR beams (hits and misses; misses feed the saturation detector's view).
  /// ofn_lidar_point: the vertical angle is the beam's elevation (point_W is the beam end for
  /// misses). core::LidarReturn: the vertical angle is its scan angle `angle` (a vertically
  /// mounted scanner, positive up); misses carry no end point, so only hits give azimuths.
  void add_points(std::span<const ofn_lidar_point> points);
  void add_points(std::span<const core::LidarReturn> returns);

  /// One guidance tick at t_s [s] with the vehicle position p_W, the leg direction leg_angle
  /// [rad, from world x] and the goal of the leg goal_W. Runs the updates that are due. Fails
  /// (and changes nothing further) on non-finite input or grid values.
  core::Status step(double t_s, const Eigen::Vector3d& p_W, double leg_angle,
                    const Eigen::Vector3d& goal_W, PerceptionStepInfo* info = nullptr);

  const ObstacleGrid& grid() const { return grid_; }
  /// The height surface for the optimiser (the filtered grid).
  const intoptoa::HeightMap& height_map() const { return grid_; }
  const SaturationReport& saturation() const { return saturation_.report(); }
  const CuboidDatabase& cuboids() const { return db_; }
  CuboidDatabase& cuboids() { return db_; }
  /// The latest global path search (status kNoPath until the first search).
  const GlobalPath& global_path() const { return path_; }
  /// Beams dropped because more than kMaxPendingBeams waited for one grid update.
  std::size_t dropped_beams() const { return dropped_beams_; }
  /// The false-return filter (`returns` section) and its counts.
  const ReturnFilter& return_filter() const { return filter_; }
  static constexpr std::size_t kMaxPendingBeams = 1u << 20;

 private:
  // A buffered beam; `scan_angle` is NaN unless the source reports one (core::LidarReturn).
  struct Beam {
    double t_s;
    Eigen::Vector3d origin_W, end_W;
    bool hit;
    double scan_angle;
    int object_class;
  };
  static bool due(double t, double& next, double period);
  PerceptionParams params_;
  ObstacleGrid grid_;
  SaturationDetector saturation_;
  CuboidDatabase db_;
  GlobalPath path_;
  std::vector<Beam> pending_;
  std::size_t dropped_beams_ = 0;
  ReturnFilter filter_;
  std::vector<FilterBeam> filter_beams_;
  std::vector<std::uint8_t> keep_;
  bool have_leg_ = false;
  double last_leg_ = 0.0;
  double next_grid_ = 0.0, next_cuboids_ = 0.0, next_path_ = 0.0, next_snapshot_ = 0.0;
};

/// Extra log columns of the perception layer (names carry units) and their current values.
const std::vector<std::string>& perception_log_columns();
void perception_log_values(const Perception& p, std::vector<double>& out);

/// Run-folder outputs (formats in docs/perception.md, "Outputs"; the names and columns
/// `ofnsim render` reads, docs/rendering.md):
/// - `grid.csv`: t_s,x_m,y_m,h_m,raw_m,flags,cell_m,yaw_rad; at each due snapshot, one row per
///   cell whose raw or filtered height is above ground + grid.snapshot_min_height (h_m filtered);
/// - `grid_snapshots.bin`: every cell of each snapshot (OFNGRID1 records), only if
///   grid.snapshot_binary;
/// - `cuboids.csv`: t_s,id,cx_m,cy_m,hx_m,hy_m,yaw_rad,z_min_m,z_max_m,extends_up,
///   extends_lateral,observations; the database after each cuboid update that changed it;
/// - `global_path.csv`: plan,t_s,status,index,t_path_s,x_m,y_m,z_m; each search that gave a path
///   (plan = search number, t_s = search time, t_path_s = time along the path);
/// - `cuboids.json`: the database (cuboid_json.h), rewritten atomically when it changed and by
///   finish().
/// Numbers are printed with fixed precision, so the same inputs give byte-identical files.
/// Throws core::OutputError if the folder is unwritable. `claim`, if given, is called with each
/// file's name before anything is written (the host lists it in the run folder's manifest;
/// ofn_guidance_host::claim_output) and throws if the name may not be used.
class PerceptionLog {
 public:
  explicit PerceptionLog(const std::filesystem::path& dir, const GridParams& grid = GridParams{},
                         const std::function<void(const std::string&)>& claim = {});
  /// Writes what `info` says was updated at t_s.
  void record(const Perception& p, const PerceptionStepInfo& info, double t_s);
  /// Writes the final database (cuboids.json) and puts the files in place. Until then they are
  /// temporary files (core::AtomicFile): a run killed before it leaves none of them.
  void finish(const Perception& p);
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  GridParams grid_params_;
  std::optional<core::AtomicFile> grid_csv_, grid_bin_, cuboids_csv_, paths_;
  bool cuboids_json_written_ = false;  // cuboids.json is rewritten as the database changes
  std::string last_cuboids_;           // rows of the last cuboid snapshot, without their time
  long long searches_ = 0;
};

}  // namespace ofn::perception
