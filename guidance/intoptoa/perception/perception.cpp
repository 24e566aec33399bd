// Perception schedule and run-folder outputs (see perception.h).
#include "guidance/intoptoa/perception/perception.h"

#include <sstream>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "core/atomic_file.h"
#include "guidance/intoptoa/perception/cuboid_json.h"
#include "ofnsim/guidance_plugin.h"

namespace ofn::perception {

Perception::Perception(const PerceptionParams& params)
    : params_(params),
      grid_(params.grid),
      saturation_(params.saturation),
      db_(params.cuboids),
      filter_(params.returns) {
  pending_.reserve(4096);
  if (!params_.cuboid_file.empty()) db_.merge_external(load_cuboids_file(params_.cuboid_file));
}

void Perception::preload_cuboids(const std::vector<Cuboid>& cuboids) {
  db_.merge_external(cuboids);
}

void Perception::add_points(std::span<const ofn_lidar_point> points) {
  for (const auto& q : points) {
    if (pending_.size() >= kMaxPendingBeams) {
      ++dropped_beams_;
      continue;
    }
    pending_.push_back({q.t_s,
                        {q.origin_W[0], q.origin_W[1], q.origin_W[2]},
                        {q.point_W[0], q.point_W[1], q.point_W[2]},
                        q.hit != 0,
                        std::nan(""),
                        q.object_class});
  }
}

void Perception::add_points(std::span<const core::LidarReturn> returns) {
  for (const auto& r : returns) {
    if (pending_.size() >= kMaxPendingBeams) {
      ++dropped_beams_;
      continue;
    }
    pending_.push_back({r.t_s, r.origin_W, r.point_W, r.hit, r.angle, r.object_class});
  }
}

bool Perception::due(double t, double& next, double period) {
  if (!(period > 0.0) || t < next - 1e-9) return false;
  // Next instant on the lattice k * period after t (no drift, no catch-up bursts).
  next = (std::floor(t / period + 1e-9) + 1.0) * period;
  return true;
}

core::Status Perception::step(double t_s, const Eigen::Vector3d& p_W, double leg_angle,
                              const Eigen::Vector3d& goal_W, PerceptionStepInfo* info) {
  PerceptionStepInfo local;
  PerceptionStepInfo& out = info ? *info : local;
  out = {};
  if (!std::isfinite(t_s) || !p_W.allFinite() || !std::isfinite(leg_angle) || !goal_W.allFinite()) {
    return core::failure("non-finite perception input");
  }
  if (due(t_s, next_grid_, params_.grid.update_period)) {
    // Beam azimuths are kept relative to the leg: a new leg starts a new saturation window.
    if (have_leg_ && leg_angle != last_leg_) saturation_.clear();
    have_leg_ = true;
    last_leg_ = leg_angle;
    grid_.follow(p_W.head<2>(), leg_angle);
    // Saturation: every beam into the window, the verdict, then each hit with its flags.
    auto vertical = [&](const Beam& b) {
      return std::isfinite(b.scan_angle) ? b.scan_angle
                                         : beam_angles(b.origin_W, b.end_W, leg_angle).y();
    };
    // False returns rejected here are beams without a return for everything after.
    if (filter_.enabled()) {
      filter_beams_.clear();
      for (const Beam& b : pending_) {
        filter_beams_.push_back({b.t_s, b.origin_W, b.end_W, b.hit,
                                 saturation_.is_obstacle(b.end_W, b.hit), b.object_class});
      }
      filter_.apply(filter_beams_, keep_);
      for (std::size_t i = 0; i < pending_.size(); ++i) {
        if (!keep_[i]) pending_[i].hit = false;
      }
    }
    for (const Beam& b : pending_) {
      const bool end_known = b.hit || !std::isfinite(b.scan_angle);
      const double az = end_known ? beam_angles(b.origin_W, b.end_W, leg_angle).x() : std::nan("");
      saturation_.add(az, vertical(b), saturation_.is_obstacle(b.end_W, b.hit), b.t_s);
    }
    saturation_.evaluate(t_s);
    for (const Beam& b : pending_) {
      if (!b.hit) continue;
      const std::uint8_t flags =
          saturation_.classify(vertical(b), saturation_.is_obstacle(b.end_W, true));
      out.points_mapped += grid_.map_point(b.end_W, flags);
      grid_.mark_seen(b.origin_W, b.end_W);
    }
    pending_.clear();
    const core::Status st = grid_.filter();
    if (!st.ok) return st;
    out.grid_updated = true;
  }
  if (due(t_s, next_snapshot_, params_.grid.snapshot_period)) out.snapshot_due = true;
  if (due(t_s, next_cuboids_, params_.cuboids.update_period)) {
    out.cuboid_stats = db_.update_from_grid(grid_);
    out.cuboids_updated = true;
  }
  if (due(t_s, next_path_, params_.global_path.update_period)) {
    path_ = plan_global_path(p_W, goal_W, leg_angle, db_.cuboids(), params_.global_path, t_s);
    out.path_updated = true;
  }
  return core::Status::good();
}

const std::vector<std::string>& perception_log_columns() {
  static const std::vector<std::string> kCols = {
      "perc_sat_lateral", "perc_sat_top_unseen", "perc_cuboids",      "perc_path_status",
      "perc_path_cost",   "perc_path_nodes",     "perc_grid_h_here_m"};
  return kCols;
}

void perception_log_values(const Perception& p, std::vector<double>& out) {
  out.resize(perception_log_columns().size());
  out[0] = p.saturation().lateral;
  out[1] = p.saturation().top_unseen;
  out[2] = static_cast<double>(p.cuboids().size());
  out[3] = static_cast<double>(static_cast<int>(p.global_path().status));
  out[4] = p.global_path().cost;
  out[5] = p.global_path().nodes;
  // Height of the filtered grid under the first path sample (the vehicle at the last search).
  const auto& s = p.global_path().samples;
  out[6] = s.empty() ? std::nan("") : p.grid().sample(s.front().p_W.x(), s.front().p_W.y()).h;
}

PerceptionLog::PerceptionLog(const std::filesystem::path& dir, const GridParams& grid,
                             const std::function<void(const std::string&)>& claim)
    : dir_(dir), grid_params_(grid) {
  core::ensure_writable_dir(dir_);
  if (claim) {
    for (const char* name : {"grid.csv", "cuboids.csv", "global_path.csv", "cuboids.json"})
      claim(name);
    if (grid_params_.snapshot_binary) claim("grid_snapshots.bin");
  }
  // The kernel has removed an earlier run's files (the run folder's manifest lists them), so an
  // existing name here is not ours: AtomicFile refuses to replace it.
  auto open = [&](std::optional<core::AtomicFile>& f, const char* name, const char* header) {
    f.emplace(dir_ / name);
    f->write(header);
  };
  open(grid_csv_, "grid.csv", "t_s,x_m,y_m,h_m,raw_m,flags,cell_m,yaw_rad\n");
  open(cuboids_csv_, "cuboids.csv",
       "t_s,id,cx_m,cy_m,hx_m,hy_m,yaw_rad,z_min_m,z_max_m,extends_up,extends_lateral,"
       "observations\n");
  open(paths_, "global_path.csv", "plan,t_s,status,index,t_path_s,x_m,y_m,z_m\n");
  if (grid_params_.snapshot_binary) open(grid_bin_, "grid_snapshots.bin", "");
}

void PerceptionLog::record(const Perception& p, const PerceptionStepInfo& info, double t_s) {
  char buf[320];
  if (info.snapshot_due) {
    const ObstacleGrid& g = p.grid();
    const double floor = grid_params_.ground_height + grid_params_.snapshot_min_height;
    for (int i = 0; i < g.cells(); ++i) {
      for (int j = 0; j < g.cells(); ++j) {
        if (std::max(g.raw(i, j), g.filtered(i, j)) <= floor) continue;
        const Eigen::Vector2d c = g.cell_center_W(i, j);
        std::snprintf(buf, sizeof buf, "%.3f,%.3f,%.3f,%.3f,%.3f,%u,%.6f,%.6f\n", t_s, c.x(), c.y(),
                      g.filtered(i, j), g.raw(i, j), static_cast<unsigned>(g.flags(i, j)),
                      g.cell_size(), g.leg_angle());
        grid_csv_->write(buf);
      }
    }
    if (grid_params_.snapshot_binary) {
      std::ostringstream bin;
      write_grid_snapshot_binary(bin, g, t_s);
      grid_bin_->write(bin.view());
    }
  }
  if (info.path_updated) {
    const GlobalPath& g = p.global_path();
    const long long plan = searches_++;
    for (std::size_t k = 0; k < g.samples.size(); ++k) {
      const auto& s = g.samples[k];
      std::snprintf(buf, sizeof buf, "%lld,%.3f,%s,%zu,%.3f,%.3f,%.3f,%.3f\n", plan, t_s,
                    path_status_name(g.status), k, s.t_s, s.p_W.x(), s.p_W.y(), s.p_W.z());
      paths_->write(buf);
    }
  }
  if (info.cuboids_updated) {
    std::string rows;
    for (const Cuboid& c : p.cuboids().cuboids()) {
      std::snprintf(buf, sizeof buf, ",%d,%.3f,%.3f,%.3f,%.3f,%.6f,%.3f,%.3f,%d,%d,%d\n", c.id,
                    c.center_W.x(), c.center_W.y(), c.half_size.x(), c.half_size.y(), c.yaw,
                    c.z_min, c.z_max, c.extends_up ? 1 : 0, c.extends_lateral ? 1 : 0,
                    c.observations);
      rows += buf;
    }
    if (rows != last_cuboids_) {
      std::snprintf(buf, sizeof buf, "%.3f", t_s);
      const std::string t = buf;
      for (std::size_t a = 0; a < rows.size();) {
        const std::size_t b = rows.find('\n', a) + 1;
        cuboids_csv_->write(t);
        cuboids_csv_->write(std::string_view(rows).substr(a, b - a));
        a = b;
      }
      last_cuboids_ = std::move(rows);
      save_cuboids_file(dir_ / "cuboids.json", p.cuboids().cuboids(), cuboids_json_written_);
      cuboids_json_written_ = true;
    }
  }
}

void PerceptionLog::finish(const Perception& p) {
  save_cuboids_file(dir_ / "cuboids.json", p.cuboids().cuboids(), cuboids_json_written_);
  cuboids_json_written_ = true;
  for (auto* f : {&grid_csv_, &grid_bin_, &cuboids_csv_, &paths_})
    if (*f) {
      (*f)->commit();
      f->reset();
    }
}

}  // namespace ofn::perception
