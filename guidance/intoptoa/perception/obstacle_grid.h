// INTOPTOA obstacle grid (thesis §5.4.1, Fig. 51-54, Eq. 88-89): a square grid of N x N cells that
// moves with the vehicle, its x axis along the guidance frame (the current leg direction). LIDAR
// hits are mapped with a safety boundary (every cell whose centre lies within the margin of a
// hit is filled) keeping the highest point per cell; the raw grid is smoothed by the averaging
// window (Eq. 88) or the first-order spatial filter (Eq. 89); the smoothed grid is offered to
// the trajectory optimiser as a C1 height surface (bicubic Catmull-Rom over the cell centres).
//
// Frames: W world (z up). G grid frame: origin at the world origin, x_G along the leg direction
// (angle `leg_angle` from world x, counter-clockwise), y_G to its left, z up. Cell (i, j) covers
// x_G in [(ox + i) d, (ox + i + 1) d), y_G in [(oy + j) d, (oy + j + 1) d) where (ox, oy) is the
// integer cell origin, d the cell size; i runs along x_G, j along y_G.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "core/numeric.h"
#include "core/types.h"
#include "guidance/intoptoa/height_map.h"

struct ofn_lidar_point;

namespace ofn::perception {

/// Smoothing applied to the raw grid before it is offered to the optimiser.
enum class GridFilter {
  kNone,        ///< filtered = raw
  kAverage,     ///< Eq. 88: mean over a (2a+1) x (2b+1) window (cells outside the grid excluded)
  kFirstOrder,  ///< Eq. 89: first-order recursive filter along +x_G, then along +y_G
};

/// Constant parameters of the obstacle grid.
struct GridParams {
  int cells = 100;               ///< N: cells per side (thesis: 100)
  double cell_size = 0.762;      ///< d: cell edge [m] (thesis: 2.5 ft)
  double behind_fraction = 0.2;  ///< part of the grid behind the vehicle along x_G [0, 1)
  double safety_margin = 1.5;    ///< horizontal safety boundary around each hit [m]
  double height_margin = 0.0;    ///< added to every hit height [m]
  double ground_height = 0.0;    ///< height of an empty cell [m], world z
  GridFilter filter = GridFilter::kAverage;
  int average_half_x = 3;                  ///< a of Eq. 88: window half-size along x_G [cells]
  int average_half_y = 3;                  ///< b of Eq. 88: window half-size along y_G [cells]
  double first_order_tau = 4.572;          ///< tau_r of Eq. 89 [m] (thesis: alpha 0.143 at 2.5 ft)
  bool first_order_bidirectional = false;  ///< also run Eq. 89 backwards (zero phase lag)
  double unseen_top_extra = 10.0;          ///< height added to cells flagged top-unseen [m] (§6.3)
  /// Lateral continuation of an obstacle into cells no beam has looked at [m]: along y_G, an
  /// obstacle cell's height is carried into up to this distance of consecutive never-seen cells
  /// beside it (the part of a face the sweep has not reached yet, or beyond the edge of the
  /// view, is assumed to continue; §6.3's "assume a bigger obstacle"). 0: off.
  double unseen_lateral_extent = 0.0;
  /// A cell is an obstacle above ground + this [m]; parse_perception_params sets it to
  /// saturation.min_obstacle_height (one threshold for both).
  double unseen_obstacle_height = 1.0;
  double update_period = 0.1;        ///< grid update period for the caller [s] (thesis: 0.1 s)
  double snapshot_period = 1.0;      ///< snapshot logging period for the caller [s]; 0 = never
  bool snapshot_binary = false;      ///< also log whole-grid binary snapshots (grid_snapshots.bin)
  double snapshot_min_height = 2.0;  ///< grid.csv keeps cells above ground + this [m]
};

/// Per-cell flags (bit set).
enum CellFlag : std::uint8_t {
  kCellTopUnseen = 1,    ///< highest hit came from a beam at the top of the vertical view
  kCellLateralEdge = 2,  ///< highest hit came while returns covered the whole lateral view
};

/// Moving obstacle grid. Invariant: raw_, flags_ and filtered_ are N*N arrays in row-major order
/// index i * N + j; filtered_ is the filter of the current raw_ after `filter()`.
/// Not thread-safe for writers; `sample()` is const and may run concurrently with other reads.
class ObstacleGrid final : public intoptoa::HeightMap {
 public:
  explicit ObstacleGrid(const GridParams& params);

  const GridParams& params() const { return params_; }
  int cells() const { return n_; }
  double cell_size() const { return params_.cell_size; }
  double leg_angle() const { return leg_angle_; }
  /// Integer cell origin (ox, oy) of cell (0, 0) in the grid frame.
  int origin_i() const { return ox_; }
  int origin_j() const { return oy_; }

  /// Empties the grid (all cells at ground height, no flags).
  void clear();

  /// Places the grid around the vehicle at horizontal position p_W with the leg direction
  /// `leg_angle` [rad]. If the origin moves by whole cells the content shifts and cells that
  /// leave are erased; if the leg angle changes the content is resampled (nearest cell) into the
  /// new frame. Returns the number of cells the origin moved (|di| + |dj|).
  int follow(const Eigen::Vector2d& p_W, double leg_angle);

  /// Maps one hit point (world frame) with the safety boundary; `flags` (CellFlag bits) are
  /// stored in cells whose height the point raises. Returns false if no cell was touched.
  bool map_point(const Eigen::Vector3d& p_W, std::uint8_t flags = 0);
  /// Marks the cells under the horizontal trace of a beam from origin_W to end_W (its hit point)
  /// as seen; seen cells are never continued into (unseen_lateral_extent). Only tracked when
  /// unseen_lateral_extent > 0. Returns the number of cells newly marked.
  int mark_seen(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& end_W);
  /// True if a beam has looked at cell (i, j) (always false while the continuation is off).
  bool seen(int i, int j) const { return seen_[idx(i, j)] != 0; }
  /// Maps every hit of a batch (misses are skipped); returns the number of points mapped.
  int map_points(std::span<const core::LidarReturn> returns);
  int map_points(std::span<const ofn_lidar_point> points);

  /// Restores a recorded surface (recorded horizon problems, guidance/intoptoa/problem_record.h):
  /// the placement (leg angle [rad], integer cell origin) and the N*N filtered heights [m]
  /// (row-major i * N + j); raw heights become ground and flags 0. Throws core::ConfigError
  /// if `filtered` does not hold N*N finite values.
  void restore_filtered(double leg_angle, int origin_i, int origin_j,
                        const std::vector<double>& filtered);

  /// Recomputes the filtered grid from the raw grid. Fails if a value is not finite.
  core::Status filter();

  /// Height and world gradient of the filtered surface at (x_W, y_W): bicubic Catmull-Rom over
  /// cell centres (C1 everywhere); outside the grid the edge values continue with zero normal
  /// slope (mirror ghost cells), so the surface stays C1 across the border.
  intoptoa::HeightSample sample(double x_W, double y_W) const override;

  /// Raw (highest point), flags and filtered value of cell (i, j); 0 <= i, j < N.
  double raw(int i, int j) const { return raw_[idx(i, j)]; }
  std::uint8_t flags(int i, int j) const { return flags_[idx(i, j)]; }
  double filtered(int i, int j) const { return filtered_[idx(i, j)]; }
  /// Height of a cell before the lateral continuation: raw plus unseen_top_extra where flagged
  /// top-unseen.
  double effective(int i, int j) const;
  /// Height fed to the filter by the last `filter()`: `effective`, raised in never-seen cells
  /// beside an obstacle by the lateral continuation.
  double continued(int i, int j) const { return eff_[idx(i, j)]; }
  const std::vector<double>& filtered_data() const { return filtered_; }

  /// World position of the centre of cell (i, j).
  Eigen::Vector2d cell_center_W(int i, int j) const;
  /// Continuous grid coordinates of a world point: (u, v) in cells, so that cell (i, j) spans
  /// [i, i+1) x [j, j+1).
  Eigen::Vector2d grid_coords(const Eigen::Vector2d& p_W) const;
  /// Grid-frame coordinates [m] of a world point (rotation by -leg_angle).
  Eigen::Vector2d to_grid_frame(const Eigen::Vector2d& p_W) const;
  /// World coordinates of a grid-frame point [m].
  Eigen::Vector2d to_world(const Eigen::Vector2d& p_G) const;

 private:
  std::size_t idx(int i, int j) const { return static_cast<std::size_t>(i) * n_ + j; }
  double node(int i, int j) const;  // filtered value with mirror ghost cells
  void filter_average();
  void filter_first_order();
  void continue_laterally();

  GridParams params_;
  int n_ = 0;
  double leg_angle_ = 0.0;
  double c_ = 1.0, s_ = 0.0;  // cos, sin of leg_angle_
  int ox_ = 0, oy_ = 0;
  bool placed_ = false;
  std::vector<double> raw_;
  std::vector<std::uint8_t> flags_;
  std::vector<double> filtered_;
  std::vector<double> scratch_;  // shift / filter work buffer
  std::vector<std::uint8_t> scratch_flags_;
  std::vector<std::uint8_t> seen_;          // 1: a beam's trace crossed the cell
  std::vector<std::uint8_t> scratch_seen_;  // shift buffer of seen_
  std::vector<double> eff_;                 // heights fed to the filter (effective + continuation)
  std::vector<double> sat_;                 // summed-area table, (N+1)^2
};

/// Writes a snapshot of the grid as CSV: a comment line "# t_s=..,leg_angle_rad=..,origin_i=..,
/// origin_j=..,cell_size_m=..,cells=.." then header "i,j,x_W_m,y_W_m,raw_m,filtered_m,flags" and
/// one row per cell. Values printed with 17 significant digits at most ("%.9g" for positions).
void write_grid_snapshot_csv(std::ostream& out, const ObstacleGrid& grid, double t_s);

/// Compact binary snapshot (little-endian): magic "OFNGRID1", int32 N, int32 origin_i,
/// int32 origin_j, float64 t_s, float64 cell_size_m, float64 leg_angle_rad, then N*N float32 raw
/// heights [m], N*N float32 filtered heights [m], N*N uint8 flags, all row-major i * N + j.
void write_grid_snapshot_binary(std::ostream& out, const ObstacleGrid& grid, double t_s);

}  // namespace ofn::perception
