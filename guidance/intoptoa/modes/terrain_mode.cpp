#include "guidance/intoptoa/modes/terrain_mode.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "core/atomic_file.h"
#include "guidance/intoptoa/output_claim.h"

namespace ofn::intoptoa::modes {
namespace {

const char* state_name(TfState s) {
  switch (s) {
    case TfState::kBase:
      return "base";
    case TfState::kFollow:
      return "follow";
    case TfState::kApproach:
      return "approach";
  }
  return "?";
}

}  // namespace

TerrainMode::TerrainMode(const TerrainParams& p, const Mission& m, const ofn_guidance_host* host)
    : p_(p), m_(m), host_(host), base_(p.base, m) {
  if (p_.horizon_min < 0.0) p_.horizon_min = 0.5 * p_.range;
  solver_ = std::make_unique<intoptoa::IpoptSolver>(p_.solver);
  columns_ = {"mode_state", "mode_t_f_s", "mode_solves", "mode_x_f_rel_m"};
}

void TerrainMode::event(const nlohmann::json& j) const {
  if (host_ && host_->event) host_->event(host_->ctx, j.dump().c_str());
}

void TerrainMode::set_state(TfState s, double t) {
  if (s == state_) return;
  const nlohmann::json j = {{"type", "mode_switch"},
                            {"mode", "terrain_following"},
                            {"from", state_name(state_)},
                            {"to", state_name(s)}};
  event(j);
  nlohmann::json r = j;
  r["t_s"] = t;
  switches_.push_back(r);
  state_ = s;
}

void TerrainMode::reset_map() {
  frame_ = base_.frame();
  map_x0_ = -p_.range - 10.0 * p_.bin;
  const double span = base_.leg_length() + 2.0 * p_.range + 20.0 * p_.bin;
  map_.assign(static_cast<std::size_t>(span / p_.bin) + 1,
              std::numeric_limits<double>::quiet_NaN());
  seen_ = false;
  plans_.clear();
}

void TerrainMode::add_points(const ofn_guidance_inputs& in, const core::NavState& nav) {
  const Eigen::Vector3d v = frame_.to_guidance(nav.p_W);
  const double slope = std::tan(p_.corridor_angle);
  for (std::size_t i = 0; i < in.n_points; ++i) {
    const ofn_lidar_point& pt = in.points[i];
    if (!pt.hit) continue;
    const Eigen::Vector3d w(pt.point_W[0], pt.point_W[1], pt.point_W[2]);
    if (!w.allFinite()) continue;
    const Eigen::Vector3d g = frame_.to_guidance(w);
    // The scan plane turns with the vehicle's yaw: the corridor widens with the distance.
    if (std::abs(g.y()) > p_.corridor_half_width + slope * std::abs(g.x() - v.x())) continue;
    const long k = static_cast<long>(std::floor((g.x() - map_x0_) / p_.bin));
    if (k < 0 || k >= static_cast<long>(map_.size())) continue;
    // Saturation (Fig. 34): a return of a beam at or above saturation_elevation (world frame)
    // may hide a higher top; it is raised by saturation_margin.
    double z = g.z();
    if (p_.saturation_margin > 0.0) {
      const Eigen::Vector3d o(pt.origin_W[0], pt.origin_W[1], pt.origin_W[2]);
      const Eigen::Vector3d d = w - o;
      if (std::atan2(d.z(), d.head<2>().norm()) >= p_.saturation_elevation)
        z += p_.saturation_margin;
    }
    double& h = map_[static_cast<std::size_t>(k)];
    if (std::isnan(h) || z > h) h = z;
    seen_ = true;
  }
}

// The contour over [x - 3 bins, x + R + 3 bins]: seen bins; unseen ones hold the last seen value
// (the ground before the first), each bin raised to its neighbours' (a wall is not moved half a
// bin into the interpolation ramp), monotone-cubic interpolated (as run_terrain_following).
std::shared_ptr<studies::MonotoneCubic> TerrainMode::contour(double x) const {
  const long i0 = static_cast<long>(std::floor((x - map_x0_) / p_.bin)) - 3;
  const long i1 = static_cast<long>(std::floor((x + p_.range - map_x0_) / p_.bin)) + 3;
  std::vector<double> cx, cz;
  double last = p_.ground;
  for (long i = i0; i <= i1; ++i) {
    const double v = (i >= 0 && i < static_cast<long>(map_.size()))
                         ? map_[static_cast<std::size_t>(i)]
                         : std::numeric_limits<double>::quiet_NaN();
    if (!std::isnan(v)) last = v;
    cx.push_back(map_x0_ + (static_cast<double>(i) + 0.5) * p_.bin);
    cz.push_back(last);
  }
  std::vector<double> dil(cz.size());
  for (std::size_t i = 0; i < cz.size(); ++i) {
    dil[i] = std::max({cz[i], cz[i > 0 ? i - 1 : i], cz[i + 1 < cz.size() ? i + 1 : i]});
  }
  return std::make_shared<studies::MonotoneCubic>(cx, dil);
}

bool TerrainMode::covered(double t) const {
  if (plans_.empty()) return false;
  const Plan& pl = plans_.back();
  return t <= pl.t0 + pl.h.t_f;
}

void TerrainMode::replan(double t) {
  next_replan_ = t + p_.replan_period;
  const core::CommandSample cmd = sample(t);
  const Eigen::Vector3d pg = frame_.to_guidance(cmd.p_W);
  const Eigen::Vector3d vg = frame_.vec_to_guidance(cmd.v_W);
  const Eigen::Vector3d ag = frame_.vec_to_guidance(cmd.a_W);
  const double remaining = base_.leg_length() - pg.x();
  if (remaining < p_.horizon_min) {
    // §3.1: the base planner flies the final approach to the waypoint.
    set_state(TfState::kApproach, t);
    base_.start(cmd.p_W, t, std::max(0.0, vg.x()));
    plans_.clear();
    return;
  }
  const std::array<double, 9> st{
      pg.x(), 0.0, pg.z(), std::clamp(vg.x(), 0.0, p_.lim.u_max), 0.0, vg.z(), ag.x(), 0.0, ag.z()};
  studies::TfHorizonParams hp;
  hp.clearance = p_.clearance;
  hp.z_min = p_.z_min;
  hp.range = std::min(p_.range, remaining);
  hp.x_f_free = p_.x_f_free;
  hp.horizon_min = std::min(p_.horizon_min, hp.range);
  hp.speed_guess = p_.base.cruise_speed;
  hp.lim = p_.lim;
  hp.disc = p_.disc;
  Plan pl;
  pl.t0 = t;
  pl.contour = contour(pg.x());
  pl.frame = frame_;
  pl.h = studies::solve_terrain_horizon(st, *pl.contour, hp, *solver_);
  ++solves_;
  solve_s_.push_back(pl.h.result.cpu_time_s);
  if (!pl.h.result.usable()) {
    ++failures_;
    event({{"type", "terrain_solve_failed"}, {"detail", to_string(pl.h.result.status)}});
    return;
  }
  last_x_f_rel_ = pl.h.x_f - pg.x();
  x_f_rel_.push_back(last_x_f_rel_);
  if (solves_ % 5 == 1) {
    for (int j = 0; j <= 30; ++j) {
      const double tt = pl.h.t_f * j / 30.0;
      const auto q = pl.h.at(tt);
      const Eigen::Vector3d w = frame_.to_world({q[0], q[1], q[2]});
      plan_log_.push_back({static_cast<double>(solves_), t + tt, w.x(), w.y(), w.z()});
    }
  }
  plans_.push_back(std::move(pl));
  if (plans_.size() > 2) plans_.erase(plans_.begin());
  set_state(TfState::kFollow, t);
}

int TerrainMode::step(const ofn_guidance_inputs& in, const core::NavState& nav,
                      const perception::Perception&) {
  const double t = in.t_s;
  if (!nav.p_W.allFinite() || !nav.v_W.allFinite()) {
    error_ = "terrain_following: non-finite navigation state";
    return OFN_GUIDANCE_ERROR;
  }
  if (arrived_) return OFN_GUIDANCE_ARRIVED;
  if (state_ != TfState::kFollow) {
    bool switched = false;
    if (base_.step(t, nav, switched)) {
      arrived_ = true;
      return OFN_GUIDANCE_ARRIVED;
    }
    if (switched && state_ == TfState::kApproach) set_state(TfState::kBase, t);
  }
  if (base_.target() != map_leg_) {
    map_leg_ = base_.target();
    reset_map();
  }
  if (in.points && in.n_points) add_points(in, nav);
  // Engage on the first contour seen on this leg; replan every period while following.
  if (state_ == TfState::kBase && seen_ && t >= next_replan_) replan(t);
  if (state_ == TfState::kFollow && t >= next_replan_) replan(t);
  if (state_ == TfState::kFollow && !covered(t + 1e-9)) {
    // No plan covers the time (failed solves): the base planner takes over from the command.
    const core::CommandSample c = sample(t);
    ++fallbacks_;
    event({{"type", "fallback"}, {"detail", "terrain_following: no plan covers the time"}});
    set_state(TfState::kBase, t);
    base_.start(c.p_W, t, c.v_W.norm());
    plans_.clear();
  }
  return OFN_GUIDANCE_OK;
}

core::CommandSample TerrainMode::sample(double t) const {
  if (state_ != TfState::kFollow || plans_.empty()) return base_.sample(t);
  const Plan& pl = plans_.back();
  const double dt = t - pl.t0;
  auto q = pl.h.at(std::min(dt, pl.h.t_f));
  if (dt > pl.h.t_f) {
    // Past the end (a_f = 0): straight on at the final velocity.
    q[0] += q[3] * (dt - pl.h.t_f);
    q[2] += q[5] * (dt - pl.h.t_f);
  }
  core::CommandSample c;
  c.p_W = pl.frame.to_world({q[0], 0.0, q[2]});
  c.v_W = pl.frame.vec_to_world({q[3], 0.0, q[5]});
  c.a_W = pl.frame.vec_to_world({q[6], 0.0, q[8]});
  c.yaw = pl.frame.heading;
  c.yaw_rate = 0.0;
  c.valid = true;
  return c;
}

void TerrainMode::values(double* out) const {
  out[0] = static_cast<double>(static_cast<int>(state_));
  out[1] = plans_.empty() ? 0.0 : plans_.back().h.t_f;
  out[2] = solves_;
  out[3] = last_x_f_rel_;
}

nlohmann::json TerrainMode::summary() {
  std::vector<double> s = solve_s_, x = x_f_rel_;
  std::sort(s.begin(), s.end());
  std::sort(x.begin(), x.end());
  auto ms = [&](double v) { return m_.record_timing ? nlohmann::json(1e3 * v) : nlohmann::json(); };
  nlohmann::json out = {{"kind", "terrain_following"},
                        {"solves", solves_},
                        {"failures", failures_},
                        {"fallbacks", fallbacks_},
                        {"x_f_free", p_.x_f_free},
                        {"horizon_min_m", p_.horizon_min},
                        {"range_m", p_.range},
                        {"x_f_rel_min_m", x.empty() ? 0.0 : x.front()},
                        {"x_f_rel_median_m", x.empty() ? 0.0 : x[x.size() / 2]},
                        {"x_f_rel_max_m", x.empty() ? 0.0 : x.back()},
                        {"median_solve_ms", s.empty() ? nlohmann::json() : ms(s[s.size() / 2])},
                        {"max_solve_ms", s.empty() ? nlohmann::json() : ms(s.back())},
                        {"switches", switches_},
                        {"final_state", state_name(state_)},
                        {"arrived", arrived_}};
  if (host_ && host_->output_dir && *host_->output_dir && !plan_log_.empty()) {
    std::ostringstream o;
    o.precision(9);
    o << "plan,t_s,x_m,y_m,z_m\n";
    for (const auto& r : plan_log_)
      o << r[0] << ',' << r[1] << ',' << r[2] << ',' << r[3] << ',' << r[4] << '\n';
    try {
      claim_output(host_, "mode_plans.csv");
      core::write_file_atomic(std::filesystem::path(host_->output_dir) / "mode_plans.csv", o.str());
      out["plan_file"] = "guidance/mode_plans.csv";
    } catch (const std::exception& e) {
      out["plan_file_error"] = e.what();
    }
  }
  return out;
}

}  // namespace ofn::intoptoa::modes
