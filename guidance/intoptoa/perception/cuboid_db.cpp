// Cuboid database: blob detection, blob-to-cuboid, insert or merge (thesis §5.4.2, Table 2).
#include "guidance/intoptoa/perception/cuboid_db.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "guidance/intoptoa/perception/obstacle_grid.h"

namespace ofn::perception {

namespace {

using Poly = std::array<Eigen::Vector2d, 16>;

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Clips polygon (in, n) by the half-plane left of the directed edge p -> q.
int clip(const Poly& in, int n, const Eigen::Vector2d& p, const Eigen::Vector2d& q, Poly& out) {
  int m = 0;
  const Eigen::Vector2d e = q - p;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d& a = in[static_cast<std::size_t>(k)];
    const Eigen::Vector2d& b = in[static_cast<std::size_t>((k + 1) % n)];
    const double da = cross(e, a - p), db = cross(e, b - p);
    if (da >= 0.0) out[static_cast<std::size_t>(m++)] = a;
    if ((da >= 0.0) != (db >= 0.0)) {
      const double t = da / (da - db);
      out[static_cast<std::size_t>(m++)] = a + t * (b - a);
    }
  }
  return m;
}

// Merges cuboid `b` into `a`: bounding rectangle of both footprints in a's frame, union of the
// vertical extents, flags by the rule in the header of insert_or_merge.
void merge_into(Cuboid& a, const Cuboid& b) {
  Eigen::Vector2d ca[4], cb[4];
  footprint_corners(a, ca);
  footprint_corners(b, cb);
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector2d w = (k < 4 ? ca[k] : cb[k - 4]) - a.center_W;
    const Eigen::Vector2d l(c * w.x() + s * w.y(), -s * w.x() + c * w.y());
    lo = lo.cwiseMin(l);
    hi = hi.cwiseMax(l);
  }
  const Eigen::Vector2d mid_l = 0.5 * (lo + hi);
  a.center_W += Eigen::Vector2d(c * mid_l.x() - s * mid_l.y(), s * mid_l.x() + c * mid_l.y());
  a.half_size = 0.5 * (hi - lo);
  // The newer observation decides "top unseen" if it is at least as tall; otherwise keep both.
  if (b.z_max >= a.z_max) {
    a.extends_up = b.extends_up;
  } else {
    a.extends_up = a.extends_up || b.extends_up;
  }
  a.extends_lateral = a.extends_lateral || b.extends_lateral;
  a.z_min = std::min(a.z_min, b.z_min);
  a.z_max = std::max(a.z_max, b.z_max);
  a.observations += b.observations;
}

}  // namespace

double footprint_area(const Cuboid& c) {
  return 4.0 * c.half_size.x() * c.half_size.y();
}

void footprint_corners(const Cuboid& c, Eigen::Vector2d out[4]) {
  const double co = std::cos(c.yaw), si = std::sin(c.yaw);
  const Eigen::Vector2d ex(co, si), ey(-si, co);
  const double hx = c.half_size.x(), hy = c.half_size.y();
  out[0] = c.center_W - hx * ex - hy * ey;
  out[1] = c.center_W + hx * ex - hy * ey;
  out[2] = c.center_W + hx * ex + hy * ey;
  out[3] = c.center_W - hx * ex + hy * ey;
}

double footprint_overlap(const Cuboid& a, const Cuboid& b) {
  Eigen::Vector2d ca[4], cb[4];
  footprint_corners(a, ca);
  footprint_corners(b, cb);
  // Quick reject by bounding circles.
  if ((a.center_W - b.center_W).norm() > a.half_size.norm() + b.half_size.norm()) return 0.0;
  Poly p, q;
  int n = 4;
  for (int k = 0; k < 4; ++k) p[static_cast<std::size_t>(k)] = ca[k];
  for (int e = 0; e < 4 && n > 0; ++e) {
    n = clip(p, n, cb[e], cb[(e + 1) % 4], q);
    p = q;
  }
  double area2 = 0.0;
  for (int k = 0; k < n; ++k) {
    area2 += cross(p[static_cast<std::size_t>(k)], p[static_cast<std::size_t>((k + 1) % n)]);
  }
  return std::max(0.0, 0.5 * area2);
}

std::vector<Blob> detect_blobs(const ObstacleGrid& grid, const CuboidParams& params,
                               BlobScratch& scratch) {
  const int n = grid.cells();
  const double thr = grid.params().ground_height + params.blob_threshold;
  const std::size_t nn = static_cast<std::size_t>(n) * n;
  scratch.label.assign(nn, -1);
  scratch.stack.clear();
  scratch.stack.reserve(nn);
  const std::vector<double>& f = grid.filtered_data();
  std::vector<Blob> blobs;
  static constexpr int kDi[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const int nbr = params.eight_connected ? 8 : 4;
  int next = 0;
  for (std::size_t start = 0; start < nn; ++start) {
    if (scratch.label[start] >= 0 || !(f[start] > thr)) continue;
    Blob b;
    b.i0 = b.i1 = static_cast<int>(start) / n;
    b.j0 = b.j1 = static_cast<int>(start) % n;
    b.max_height = -1e300;
    scratch.label[start] = next;
    scratch.stack.push_back(static_cast<int>(start));
    // Flood fill from this cell.
    while (!scratch.stack.empty()) {
      const int k = scratch.stack.back();
      scratch.stack.pop_back();
      const int i = k / n, j = k % n;
      ++b.cells;
      b.i0 = std::min(b.i0, i);
      b.i1 = std::max(b.i1, i);
      b.j0 = std::min(b.j0, j);
      b.j1 = std::max(b.j1, j);
      b.max_height = std::max(b.max_height, grid.raw(i, j));
      b.flags |= grid.flags(i, j);
      for (int d = 0; d < nbr; ++d) {
        const int ii = i + kDi[d], jj = j + kDj[d];
        if (ii < 0 || ii >= n || jj < 0 || jj >= n) continue;
        const std::size_t kk = static_cast<std::size_t>(ii) * n + jj;
        if (scratch.label[kk] >= 0 || !(f[kk] > thr)) continue;
        scratch.label[kk] = next;
        scratch.stack.push_back(static_cast<int>(kk));
      }
    }
    ++next;
    if (b.cells >= params.min_blob_cells) blobs.push_back(b);
  }
  return blobs;
}

Cuboid blob_to_cuboid(const ObstacleGrid& grid, const Blob& blob) {
  const double d = grid.cell_size();
  const Eigen::Vector2d lo_G((grid.origin_i() + blob.i0) * d, (grid.origin_j() + blob.j0) * d);
  const Eigen::Vector2d hi_G((grid.origin_i() + blob.i1 + 1) * d,
                             (grid.origin_j() + blob.j1 + 1) * d);
  Cuboid c;
  c.center_W = grid.to_world(0.5 * (lo_G + hi_G));
  c.half_size = 0.5 * (hi_G - lo_G);
  c.yaw = grid.leg_angle();
  c.z_min = grid.params().ground_height;
  c.z_max = std::max(blob.max_height, c.z_min);
  c.extends_up = (blob.flags & kCellTopUnseen) != 0;
  c.extends_lateral = (blob.flags & kCellLateralEdge) != 0;
  c.source = "grid";
  return c;
}

MergeAction CuboidDatabase::insert_or_merge(const Cuboid& c) {
  const double area_c = footprint_area(c);
  // (a) inside an existing cuboid: merge into the first such cuboid.
  for (Cuboid& e : cuboids_) {
    const double ov = footprint_overlap(c, e);
    if (area_c > 0.0 && ov >= area_c * (1.0 - 1e-9)) {
      merge_into(e, c);
      return MergeAction::kMergedInside;
    }
  }
  // (c) overlap ratio above the threshold with one of them: merge with the largest ratio.
  int best = -1;
  double best_ratio = params_.merge_overlap_ratio;
  for (std::size_t k = 0; k < cuboids_.size(); ++k) {
    const double amin = std::min(area_c, footprint_area(cuboids_[k]));
    if (amin <= 0.0) continue;
    const double ratio = footprint_overlap(c, cuboids_[k]) / amin;
    if (ratio > best_ratio) {
      best_ratio = ratio;
      best = static_cast<int>(k);
    }
  }
  if (best >= 0) {
    merge_into(cuboids_[static_cast<std::size_t>(best)], c);
    return MergeAction::kMerged;
  }
  // (b) insert as a new cuboid.
  Cuboid n = c;
  n.id = next_id_++;
  cuboids_.push_back(std::move(n));
  return MergeAction::kInserted;
}

int CuboidDatabase::consolidate() {
  int merges = 0;
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t a = 0; a < cuboids_.size() && !changed; ++a) {
      for (std::size_t b = a + 1; b < cuboids_.size(); ++b) {
        const double amin = std::min(footprint_area(cuboids_[a]), footprint_area(cuboids_[b]));
        if (amin <= 0.0) continue;
        if (footprint_overlap(cuboids_[a], cuboids_[b]) / amin > params_.merge_overlap_ratio) {
          merge_into(cuboids_[a], cuboids_[b]);
          cuboids_.erase(cuboids_.begin() + static_cast<std::ptrdiff_t>(b));
          ++merges;
          changed = true;
          break;
        }
      }
    }
  }
  return merges;
}

namespace {
void count(CuboidUpdateStats& s, MergeAction a) {
  switch (a) {
    case MergeAction::kInserted:
      ++s.inserted;
      break;
    case MergeAction::kMergedInside:
      ++s.merged_inside;
      break;
    case MergeAction::kMerged:
      ++s.merged;
      break;
  }
}
}  // namespace

CuboidUpdateStats CuboidDatabase::update_from_grid(const ObstacleGrid& grid) {
  CuboidUpdateStats s;
  const std::vector<Blob> blobs = detect_blobs(grid, params_, scratch_);
  s.blobs = static_cast<int>(blobs.size());
  for (const Blob& b : blobs) count(s, insert_or_merge(blob_to_cuboid(grid, b)));
  s.consolidated = consolidate();
  return s;
}

CuboidUpdateStats CuboidDatabase::merge_external(const std::vector<Cuboid>& cuboids) {
  CuboidUpdateStats s;
  s.blobs = static_cast<int>(cuboids.size());
  for (const Cuboid& c : cuboids) count(s, insert_or_merge(c));
  s.consolidated = consolidate();
  return s;
}

void CuboidDatabase::set(std::vector<Cuboid> cuboids) {
  cuboids_ = std::move(cuboids);
  std::vector<int> ids;
  for (const Cuboid& c : cuboids_) ids.push_back(c.id);
  std::sort(ids.begin(), ids.end());
  const bool unique =
      std::adjacent_find(ids.begin(), ids.end()) == ids.end() && (ids.empty() || ids.front() >= 0);
  next_id_ = 0;
  for (std::size_t k = 0; k < cuboids_.size(); ++k) {
    if (!unique) cuboids_[k].id = static_cast<int>(k);
    next_id_ = std::max(next_id_, cuboids_[k].id + 1);
  }
}

}  // namespace ofn::perception
