// Obstacle grid: mapping, shifting, filtering and C1 interpolation (thesis §5.4.1).
#include "guidance/intoptoa/perception/obstacle_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ostream>

#include "core/config.h"
#include "ofnsim/guidance_plugin.h"

namespace ofn::perception {

namespace {

// Catmull-Rom weights of the four nodes around a parameter t in [0, 1], and their derivatives.
void catmull_rom(double t, double w[4], double dw[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (-t + 2.0 * t2 - t3);
  w[1] = 0.5 * (2.0 - 5.0 * t2 + 3.0 * t3);
  w[2] = 0.5 * (t + 4.0 * t2 - 3.0 * t3);
  w[3] = 0.5 * (-t2 + t3);
  dw[0] = 0.5 * (-1.0 + 4.0 * t - 3.0 * t2);
  dw[1] = 0.5 * (-10.0 * t + 9.0 * t2);
  dw[2] = 0.5 * (1.0 + 8.0 * t - 9.0 * t2);
  dw[3] = 0.5 * (-2.0 * t + 3.0 * t2);
}

// Mirror an index into [0, n-1] (ghost cell k = -1 maps to 1, k = n maps to n-2).
int mirror(int k, int n) {
  if (n == 1) return 0;
  if (k < 0) k = -k;
  if (k > n - 1) k = 2 * (n - 1) - k;
  return std::clamp(k, 0, n - 1);
}

}  // namespace

ObstacleGrid::ObstacleGrid(const GridParams& params) : params_(params), n_(params.cells) {
  const std::size_t nn = static_cast<std::size_t>(n_) * n_;
  raw_.assign(nn, params_.ground_height);
  flags_.assign(nn, 0);
  filtered_.assign(nn, params_.ground_height);
  scratch_.assign(nn, 0.0);
  scratch_flags_.assign(nn, 0);
  seen_.assign(nn, 0);
  scratch_seen_.assign(nn, 0);
  eff_.assign(nn, params_.ground_height);
  sat_.assign(static_cast<std::size_t>(n_ + 1) * (n_ + 1), 0.0);
}

void ObstacleGrid::clear() {
  std::fill(raw_.begin(), raw_.end(), params_.ground_height);
  std::fill(flags_.begin(), flags_.end(), 0);
  std::fill(seen_.begin(), seen_.end(), 0);
  std::fill(eff_.begin(), eff_.end(), params_.ground_height);
  std::fill(filtered_.begin(), filtered_.end(), params_.ground_height);
}

Eigen::Vector2d ObstacleGrid::to_grid_frame(const Eigen::Vector2d& p_W) const {
  return {c_ * p_W.x() + s_ * p_W.y(), -s_ * p_W.x() + c_ * p_W.y()};
}

Eigen::Vector2d ObstacleGrid::to_world(const Eigen::Vector2d& p_G) const {
  return {c_ * p_G.x() - s_ * p_G.y(), s_ * p_G.x() + c_ * p_G.y()};
}

Eigen::Vector2d ObstacleGrid::grid_coords(const Eigen::Vector2d& p_W) const {
  const Eigen::Vector2d g = to_grid_frame(p_W) / params_.cell_size;
  return {g.x() - ox_, g.y() - oy_};
}

Eigen::Vector2d ObstacleGrid::cell_center_W(int i, int j) const {
  const double d = params_.cell_size;
  return to_world({(ox_ + i + 0.5) * d, (oy_ + j + 0.5) * d});
}

double ObstacleGrid::effective(int i, int j) const {
  const std::size_t k = idx(i, j);
  return (flags_[k] & kCellTopUnseen) ? raw_[k] + params_.unseen_top_extra : raw_[k];
}

int ObstacleGrid::follow(const Eigen::Vector2d& p_W, double leg_angle) {
  const double d = params_.cell_size;
  const bool rotate = placed_ && std::abs(leg_angle - leg_angle_) > 1e-12;
  const double old_c = c_, old_s = s_;
  const int old_ox = ox_, old_oy = oy_;
  leg_angle_ = leg_angle;
  c_ = std::cos(leg_angle);
  s_ = std::sin(leg_angle);
  const Eigen::Vector2d p_G = to_grid_frame(p_W);
  const int ci = static_cast<int>(std::floor(p_G.x() / d));
  const int cj = static_cast<int>(std::floor(p_G.y() / d));
  const int new_ox = ci - static_cast<int>(std::lround(params_.behind_fraction * n_));
  const int new_oy = cj - n_ / 2;
  if (!placed_) {
    ox_ = new_ox;
    oy_ = new_oy;
    placed_ = true;
    return 0;
  }
  const int di = new_ox - old_ox, dj = new_oy - old_oy;
  if (!rotate && di == 0 && dj == 0) return 0;
  ox_ = new_ox;
  oy_ = new_oy;
  // New cell (i, j) takes old cell (i + di, j + dj) (shift) or the old cell under its centre
  // (rotation); anything from outside the old grid is empty.
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      int oi = i + di, oj = j + dj;
      if (rotate) {
        const Eigen::Vector2d w = cell_center_W(i, j);
        const double gx = old_c * w.x() + old_s * w.y(), gy = -old_s * w.x() + old_c * w.y();
        oi = static_cast<int>(std::floor(gx / d)) - old_ox;
        oj = static_cast<int>(std::floor(gy / d)) - old_oy;
      }
      const std::size_t k = idx(i, j);
      if (oi >= 0 && oi < n_ && oj >= 0 && oj < n_) {
        scratch_[k] = raw_[idx(oi, oj)];
        scratch_flags_[k] = flags_[idx(oi, oj)];
        scratch_seen_[k] = seen_[idx(oi, oj)];
      } else {
        scratch_[k] = params_.ground_height;
        scratch_flags_[k] = 0;
        scratch_seen_[k] = 0;
      }
    }
  }
  raw_.swap(scratch_);
  flags_.swap(scratch_flags_);
  seen_.swap(scratch_seen_);
  return std::abs(di) + std::abs(dj);
}

bool ObstacleGrid::map_point(const Eigen::Vector3d& p_W, std::uint8_t flags) {
  if (!p_W.allFinite()) return false;
  const Eigen::Vector2d g = grid_coords(p_W.head<2>());
  const double m = params_.safety_margin / params_.cell_size;
  const double z = p_W.z() + params_.height_margin;
  const int ic = static_cast<int>(std::floor(g.x())), jc = static_cast<int>(std::floor(g.y()));
  const int i0 = std::max(0, static_cast<int>(std::floor(g.x() - m)));
  const int i1 = std::min(n_ - 1, static_cast<int>(std::floor(g.x() + m)));
  const int j0 = std::max(0, static_cast<int>(std::floor(g.y() - m)));
  const int j1 = std::min(n_ - 1, static_cast<int>(std::floor(g.y() + m)));
  bool touched = false;
  for (int i = i0; i <= i1; ++i) {
    for (int j = j0; j <= j1; ++j) {
      const double du = i + 0.5 - g.x(), dv = j + 0.5 - g.y();
      if (du * du + dv * dv > m * m && !(i == ic && j == jc)) continue;
      touched = true;
      const std::size_t k = idx(i, j);
      if (z > raw_[k]) {
        raw_[k] = z;
        flags_[k] = flags;
      }
    }
  }
  return touched;
}

int ObstacleGrid::mark_seen(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& end_W) {
  if (!(params_.unseen_lateral_extent > 0.0) || !origin_W.allFinite() || !end_W.allFinite())
    return 0;
  const Eigen::Vector2d a = grid_coords(origin_W.head<2>()), b = grid_coords(end_W.head<2>());
  // Samples at most half a cell apart along the trace, both ends included.
  const double len = (b - a).norm();
  const int steps = static_cast<int>(std::ceil(std::min(len, 4.0 * n_) * 2.0)) + 1;
  int marked = 0;
  for (int k = 0; k <= steps; ++k) {
    const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(k) / steps);
    const int i = static_cast<int>(std::floor(q.x())), j = static_cast<int>(std::floor(q.y()));
    if (i < 0 || i >= n_ || j < 0 || j >= n_) continue;
    std::uint8_t& c = seen_[idx(i, j)];
    if (!c) {
      c = 1;
      ++marked;
    }
  }
  return marked;
}

void ObstacleGrid::continue_laterally() {
  const int reach =
      static_cast<int>(std::floor(params_.unseen_lateral_extent / params_.cell_size + 1e-9));
  if (reach <= 0) return;
  const double floor_h = params_.ground_height + params_.unseen_obstacle_height;
  // scratch_ holds the effective heights; eff_ gets their continuation, row by row (along j =
  // y_G), in both directions: consecutive obstacle cells form a run, and the never-seen cells
  // after it, up to `reach` of them and until a seen cell, take the run's highest height (the
  // face is assumed to continue at its seen height, whatever the height of its last cell).
  for (int i = 0; i < n_; ++i) {
    for (int pass = 0; pass < 2; ++pass) {
      double h_run = 0.0;   // highest cell of the obstacle run last crossed
      bool in_run = false;  // the previous cell was an obstacle cell
      int left = 0;         // cells the current run may still fill
      for (int s = 0; s < n_; ++s) {
        const int j = pass == 0 ? s : n_ - 1 - s;
        const std::size_t k = idx(i, j);
        const double h = scratch_[k];
        if (h > floor_h) {
          h_run = in_run ? std::max(h_run, h) : h;
          in_run = true;
          left = reach;
        } else if (!seen_[k] && left > 0) {
          eff_[k] = std::max(eff_[k], h_run);
          in_run = false;
          --left;
        } else {
          in_run = false;
          left = 0;
        }
      }
    }
  }
}

int ObstacleGrid::map_points(std::span<const core::LidarReturn> returns) {
  int n = 0;
  for (const auto& r : returns) {
    if (r.hit && map_point(r.point_W)) ++n;
  }
  return n;
}

int ObstacleGrid::map_points(std::span<const ofn_lidar_point> points) {
  int n = 0;
  for (const auto& p : points) {
    if (p.hit && map_point({p.point_W[0], p.point_W[1], p.point_W[2]})) ++n;
  }
  return n;
}

void ObstacleGrid::filter_average() {
  const int a = params_.average_half_x, b = params_.average_half_y;
  const int m = n_ + 1;
  // Summed-area table of the effective heights: sat(i, j) = sum over cells [0, i) x [0, j).
  for (int i = 0; i <= n_; ++i) sat_[static_cast<std::size_t>(i) * m] = 0.0;
  for (int j = 0; j <= n_; ++j) sat_[j] = 0.0;
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      sat_[static_cast<std::size_t>(i + 1) * m + j + 1] =
          eff_[idx(i, j)] + sat_[static_cast<std::size_t>(i) * m + j + 1] +
          sat_[static_cast<std::size_t>(i + 1) * m + j] - sat_[static_cast<std::size_t>(i) * m + j];
    }
  }
  for (int i = 0; i < n_; ++i) {
    const int i0 = std::max(0, i - a), i1 = std::min(n_ - 1, i + a) + 1;
    for (int j = 0; j < n_; ++j) {
      const int j0 = std::max(0, j - b), j1 = std::min(n_ - 1, j + b) + 1;
      const double sum = sat_[static_cast<std::size_t>(i1) * m + j1] -
                         sat_[static_cast<std::size_t>(i0) * m + j1] -
                         sat_[static_cast<std::size_t>(i1) * m + j0] +
                         sat_[static_cast<std::size_t>(i0) * m + j0];
      filtered_[idx(i, j)] = sum / static_cast<double>((i1 - i0) * (j1 - j0));
    }
  }
}

void ObstacleGrid::filter_first_order() {
  const double d = params_.cell_size;
  const double alpha = d / (d + params_.first_order_tau);
  // Pass along +x_G (index i) into scratch_, seeded with the first cell of each line.
  for (int j = 0; j < n_; ++j) {
    double f = eff_[idx(0, j)];
    scratch_[idx(0, j)] = f;
    for (int i = 1; i < n_; ++i) {
      f = alpha * eff_[idx(i, j)] + (1.0 - alpha) * f;
      scratch_[idx(i, j)] = f;
    }
    if (params_.first_order_bidirectional) {
      for (int i = n_ - 2; i >= 0; --i) {
        f = alpha * scratch_[idx(i, j)] + (1.0 - alpha) * f;
        scratch_[idx(i, j)] = f;
      }
    }
  }
  // Pass along +y_G (index j) of the x-filtered grid.
  for (int i = 0; i < n_; ++i) {
    double f = scratch_[idx(i, 0)];
    filtered_[idx(i, 0)] = f;
    for (int j = 1; j < n_; ++j) {
      f = alpha * scratch_[idx(i, j)] + (1.0 - alpha) * f;
      filtered_[idx(i, j)] = f;
    }
    if (params_.first_order_bidirectional) {
      for (int j = n_ - 2; j >= 0; --j) {
        f = alpha * filtered_[idx(i, j)] + (1.0 - alpha) * f;
        filtered_[idx(i, j)] = f;
      }
    }
  }
}

void ObstacleGrid::restore_filtered(double leg_angle, int origin_i, int origin_j,
                                    const std::vector<double>& filtered) {
  if (filtered.size() != filtered_.size()) {
    throw core::ConfigError(core::in_code("restore_filtered"), "filtered",
                            "expected cells^2 heights");
  }
  for (double v : filtered) {
    if (!std::isfinite(v))
      throw core::ConfigError(core::in_code("restore_filtered"), "filtered",
                              "expected finite heights");
  }
  leg_angle_ = leg_angle;
  c_ = std::cos(leg_angle);
  s_ = std::sin(leg_angle);
  ox_ = origin_i;
  oy_ = origin_j;
  placed_ = true;
  filtered_ = filtered;
  std::fill(raw_.begin(), raw_.end(), params_.ground_height);
  std::fill(flags_.begin(), flags_.end(), 0);
  std::fill(seen_.begin(), seen_.end(), 0);
  eff_ = filtered;
}

core::Status ObstacleGrid::filter() {
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < n_; ++j) eff_[idx(i, j)] = effective(i, j);
  if (params_.unseen_lateral_extent > 0.0) {
    scratch_ = eff_;
    continue_laterally();
  }
  switch (params_.filter) {
    case GridFilter::kNone:
      filtered_ = eff_;
      break;
    case GridFilter::kAverage:
      filter_average();
      break;
    case GridFilter::kFirstOrder:
      filter_first_order();
      break;
  }
  for (double v : filtered_) {
    if (!std::isfinite(v)) return core::failure("non-finite obstacle grid height");
  }
  return core::Status::good();
}

double ObstacleGrid::node(int i, int j) const {
  return filtered_[idx(mirror(i, n_), mirror(j, n_))];
}

intoptoa::HeightSample ObstacleGrid::sample(double x_W, double y_W) const {
  const Eigen::Vector2d g = grid_coords({x_W, y_W});
  // Node (cell centre) coordinates; outside [0, N-1] the surface is held (zero normal slope).
  double s = g.x() - 0.5, t = g.y() - 0.5;
  const double top = static_cast<double>(n_ - 1);
  const bool hold_s = !(s > 0.0 && s < top), hold_t = !(t > 0.0 && t < top);
  s = std::clamp(s, 0.0, top);
  t = std::clamp(t, 0.0, top);
  int i0 = std::min(static_cast<int>(std::floor(s)), n_ - 2);
  int j0 = std::min(static_cast<int>(std::floor(t)), n_ - 2);
  i0 = std::max(i0, 0);
  j0 = std::max(j0, 0);
  const double fs = s - i0, ft = t - j0;
  double wi[4], dwi[4], wj[4], dwj[4];
  catmull_rom(fs, wi, dwi);
  catmull_rom(ft, wj, dwj);
  double h = 0.0, hs = 0.0, ht = 0.0;
  for (int a = 0; a < 4; ++a) {
    double row = 0.0, drow = 0.0;
    for (int b = 0; b < 4; ++b) {
      const double p = node(i0 - 1 + a, j0 - 1 + b);
      row += wj[b] * p;
      drow += dwj[b] * p;
    }
    h += wi[a] * row;
    hs += dwi[a] * row;
    ht += wi[a] * drow;
  }
  if (hold_s) hs = 0.0;
  if (hold_t) ht = 0.0;
  const double inv_d = 1.0 / params_.cell_size;
  intoptoa::HeightSample out;
  out.h = h;
  out.dh_dx = (hs * c_ - ht * s_) * inv_d;
  out.dh_dy = (hs * s_ + ht * c_) * inv_d;
  return out;
}

void write_grid_snapshot_csv(std::ostream& out, const ObstacleGrid& grid, double t_s) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "# t_s=%.6f,leg_angle_rad=%.17g,origin_i=%d,origin_j=%d,cell_size_m=%.17g,"
                "cells=%d\n",
                t_s, grid.leg_angle(), grid.origin_i(), grid.origin_j(), grid.cell_size(),
                grid.cells());
  out << buf << "i,j,x_W_m,y_W_m,raw_m,filtered_m,flags\n";
  for (int i = 0; i < grid.cells(); ++i) {
    for (int j = 0; j < grid.cells(); ++j) {
      const Eigen::Vector2d c = grid.cell_center_W(i, j);
      std::snprintf(buf, sizeof buf, "%d,%d,%.9g,%.9g,%.9g,%.9g,%u\n", i, j, c.x(), c.y(),
                    grid.raw(i, j), grid.filtered(i, j), static_cast<unsigned>(grid.flags(i, j)));
      out << buf;
    }
  }
}

namespace {
template <typename T>
void put(std::ostream& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // x86-64 / aarch64 hosts are little-endian
  out.write(b, sizeof(T));
}
}  // namespace

void write_grid_snapshot_binary(std::ostream& out, const ObstacleGrid& grid, double t_s) {
  out.write("OFNGRID1", 8);
  put<std::int32_t>(out, grid.cells());
  put<std::int32_t>(out, grid.origin_i());
  put<std::int32_t>(out, grid.origin_j());
  put<double>(out, t_s);
  put<double>(out, grid.cell_size());
  put<double>(out, grid.leg_angle());
  const int n = grid.cells();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) put<float>(out, static_cast<float>(grid.raw(i, j)));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) put<float>(out, static_cast<float>(grid.filtered(i, j)));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) put<std::uint8_t>(out, grid.flags(i, j));
}

}  // namespace ofn::perception
