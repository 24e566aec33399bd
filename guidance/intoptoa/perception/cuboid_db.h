// INTOPTOA cuboid obstacle database (thesis §5.4.2, Table 2, Fig. 55): blobs are found on the
// filtered obstacle grid by thresholding (connected cells above a height), each blob becomes a
// cuboid oriented with the grid frame (its x axis along the leg direction at the time it was
// seen), and the cuboid is inserted into the database or merged with an existing cuboid by the
// overlap ratio of their footprints. The database can also be loaded before flight, written
// after, and received from another source (cuboid_json.h).
//
// Cuboid frame: centre (x, y) in W, yaw = angle of the cuboid's own x axis from world x (CCW);
// half sizes along its own x and y axes; vertical extent [z_min, z_max] in world z. Cuboids made
// from the grid include the grid's safety boundary.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace ofn::perception {

class ObstacleGrid;

/// One obstacle cuboid.
struct Cuboid {
  int id = -1;                                          ///< unique within a database
  Eigen::Vector2d center_W = Eigen::Vector2d::Zero();   ///< footprint centre [m]
  Eigen::Vector2d half_size = Eigen::Vector2d::Zero();  ///< half lengths along own x, y [m]
  double yaw = 0.0;                                     ///< own x axis from world x [rad]
  double z_min = 0.0;                                   ///< bottom [m], world z
  double z_max = 0.0;                                   ///< top [m], world z
  bool extends_up = false;       ///< top not seen (§6.3): may be taller than z_max
  bool extends_lateral = false;  ///< returns covered the lateral view: may be wider than seen
  int observations = 1;          ///< blobs merged into it
  std::string source = "grid";   ///< "grid", "file", or the name of an external source
};

/// Footprint area [m^2].
double footprint_area(const Cuboid& c);
/// The four footprint corners in W, counter-clockwise.
void footprint_corners(const Cuboid& c, Eigen::Vector2d out[4]);
/// Area of the intersection of two footprints [m^2] (convex polygon clipping, any yaws).
double footprint_overlap(const Cuboid& a, const Cuboid& b);

/// A connected region of the thresholded grid, in cell indices (inclusive bounds).
struct Blob {
  int i0 = 0, i1 = 0, j0 = 0, j1 = 0;  ///< bounding rectangle
  int cells = 0;                       ///< cells in the region
  double max_height = 0.0;             ///< highest raw cell [m]
  std::uint8_t flags = 0;              ///< OR of the CellFlag bits of its cells
};

/// Constant parameters of blob extraction and the database.
struct CuboidParams {
  double blob_threshold = 2.0;       ///< a cell is obstacle if filtered > ground + this [m]
  int min_blob_cells = 2;            ///< smaller blobs are dropped (noise)
  bool eight_connected = false;      ///< 8-connectivity instead of 4
  double merge_overlap_ratio = 0.3;  ///< merge if overlap / min(area) > this (Table 2 step 3c)
  double update_period = 1.0;        ///< database update period for the caller [s] (thesis: 1 s)
};

/// Work memory reused between extractions (no allocation once sized).
struct BlobScratch {
  std::vector<int> label;
  std::vector<int> stack;
};

/// Table 2 steps 1-2: thresholds the filtered grid and returns its connected regions, ordered by
/// their first cell in row-major order.
std::vector<Blob> detect_blobs(const ObstacleGrid& grid, const CuboidParams& params,
                               BlobScratch& scratch);

/// A blob's cuboid: the bounding rectangle in the grid frame, from ground to the highest raw
/// cell; extends_up / extends_lateral from the cells' flags.
Cuboid blob_to_cuboid(const ObstacleGrid& grid, const Blob& blob);

/// What insert_or_merge did with a cuboid.
enum class MergeAction { kInserted, kMergedInside, kMerged };

/// Counts of one database update.
struct CuboidUpdateStats {
  int blobs = 0, inserted = 0, merged_inside = 0, merged = 0, consolidated = 0;
};

/// The cuboid database. Invariant: ids are unique and increase in insertion order; after every
/// update no two cuboids overlap by more than the merge ratio.
class CuboidDatabase {
 public:
  explicit CuboidDatabase(const CuboidParams& params = {}) : params_(params) {}
  const CuboidParams& params() const { return params_; }
  const std::vector<Cuboid>& cuboids() const { return cuboids_; }
  std::size_t size() const { return cuboids_.size(); }
  void clear() { cuboids_.clear(); }

  /// Table 2 step 3 for one cuboid: (a) inside an existing cuboid -> raise that one's top;
  /// (b) overlap ratio <= threshold with all -> insert; (c) otherwise merge with the cuboid of
  /// largest ratio (bounding rectangle in that cuboid's frame, highest top).
  MergeAction insert_or_merge(const Cuboid& c);
  /// Table 2 for the current grid: blobs -> cuboids -> insert_or_merge, then merges cuboids that
  /// have grown into each other.
  CuboidUpdateStats update_from_grid(const ObstacleGrid& grid);
  /// Adds cuboids from another source (file, ground station, other vehicle), one by one.
  CuboidUpdateStats merge_external(const std::vector<Cuboid>& cuboids);
  /// Replaces the content (ids renumbered from 0 if they collide).
  void set(std::vector<Cuboid> cuboids);

 private:
  int consolidate();
  CuboidParams params_;
  std::vector<Cuboid> cuboids_;
  int next_id_ = 0;
  BlobScratch scratch_;
};

}  // namespace ofn::perception
