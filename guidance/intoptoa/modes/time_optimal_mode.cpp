#include "guidance/intoptoa/modes/time_optimal_mode.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/atomic_file.h"
#include "guidance/intoptoa/output_claim.h"
#include "guidance/intoptoa/perception/perception.h"

namespace ofn::intoptoa::modes {
namespace {

const char* state_name(ToState s) {
  switch (s) {
    case ToState::kBase:
      return "base";
    case ToState::kCruise:
      return "cruise";
    case ToState::kManeuver:
      return "maneuver";
    case ToState::kPass:
      return "pass";
  }
  return "?";
}

}  // namespace

TimeOptimalMode::TimeOptimalMode(const TimeOptimalParams& p, const Mission& m,
                                 const ofn_guidance_host* host)
    : p_(p),
      m_(m),
      host_(host),
      base_(p.base, m),
      handled_(p.obstacles.size(), false),
      climb_(p.climb),
      climb_min_(p.climb.nominal_limit) {
  columns_ = {"mode_state",      "mode_t_f_s",           "mode_solves",
              "mode_avoidances", "mode_climb_limit_mps", "mode_climb_error_mps2",
              "mode_w_max_mps"};
}

void TimeOptimalMode::update_climb_limit(double t, const core::NavState& nav) {
  const core::CommandSample cmd = sample(t);
  const double dt = t - t_prev_;
  if (!climb_started_ || !(dt > 0.0)) {
    climb_.reset(nav.p_W.z(), nav.v_W.z());
    climb_started_ = true;
    t_prev_ = t;
    return;
  }
  // The controller's vertical reference model at its period over the guidance period (the
  // command is known at every sub-step), the error at the navigation sample (Fig. 44).
  const double h = p_.climb.step > 0.0 ? p_.climb.step : m_.control_period;
  const int n = h > 0.0 && h < dt ? std::max(1, static_cast<int>(std::lround(dt / h))) : 1;
  for (int k = n - 1; k >= 0; --k) {
    const core::CommandSample c = k == 0 ? cmd : sample(t - k * dt / n);
    climb_.propagate(dt / n, c.p_W.z(), c.v_W.z(), c.a_W.z());
  }
  const double before = climb_.limit();
  climb_.evaluate(dt, cmd.v_W.z(), nav.p_W.z(), nav.v_W.z());
  climb_min_ = std::min(climb_min_, climb_.limit());
  if (climb_.limit() < before && climb_.triggered() && before >= p_.climb.nominal_limit - 1e-9)
    event({{"type", "climb_limit"}, {"t_s", t}, {"detail", "lowering from nominal"}});
  t_prev_ = t;
}

void TimeOptimalMode::event(const nlohmann::json& j) const {
  if (host_ && host_->event) host_->event(host_->ctx, j.dump().c_str());
}

void TimeOptimalMode::set_state(ToState s, double t) {
  if (s == state_) return;
  const nlohmann::json j = {{"type", "mode_switch"},
                            {"mode", "time_optimal"},
                            {"from", state_name(state_)},
                            {"to", state_name(s)}};
  event(j);
  nlohmann::json r = j;
  r["t_s"] = t;
  switches_.push_back(r);
  state_ = s;
}

std::optional<TimeOptimalMode::BoxG> TimeOptimalMode::detect(const core::NavState& nav,
                                                             const perception::Perception& per) {
  const GuidanceFrame f = base_.frame();
  const double xv = f.to_guidance(nav.p_W).x();
  const double zc = base_.sample(nav.t_s).p_W.z();
  std::optional<BoxG> best;
  auto consider = [&](const Eigen::Vector2d* corners, double top, int index, double range) {
    BoxG b;
    b.x0 = b.y0 = 1e300;
    b.x1 = b.y1 = -1e300;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d g = f.to_guidance({corners[i].x(), corners[i].y(), 0.0});
      b.x0 = std::min(b.x0, g.x());
      b.x1 = std::max(b.x1, g.x());
      b.y0 = std::min(b.y0, g.y());
      b.y1 = std::max(b.y1, g.y());
    }
    b.top = top;
    b.index = index;
    const bool ahead = b.x1 > xv && b.x0 - xv <= range;
    const bool on_leg = b.y0 <= p_.corridor_half_width && b.y1 >= -p_.corridor_half_width;
    const bool in_the_way = top + p_.clearance > zc;
    if (ahead && on_leg && in_the_way && (!best || b.x0 < best->x0)) best = b;
  };
  if (p_.source == "virtual") {
    for (std::size_t i = 0; i < p_.obstacles.size(); ++i) {
      if (handled_[i]) continue;
      const VirtualObstacle& o = p_.obstacles[i];
      const double hx = 0.5 * o.size.x(), hy = 0.5 * o.size.y();
      const Eigen::Vector2d c(o.base_W.x(), o.base_W.y());
      const Eigen::Vector2d corners[4] = {c + Eigen::Vector2d(-hx, -hy),
                                          c + Eigen::Vector2d(hx, -hy), c + Eigen::Vector2d(hx, hy),
                                          c + Eigen::Vector2d(-hx, hy)};
      consider(corners, o.base_W.z() + o.size.z(), static_cast<int>(i), o.detect_range);
    }
  } else {
    for (const perception::Cuboid& cu : per.cuboids().cuboids()) {
      if (std::find(handled_cuboids_.begin(), handled_cuboids_.end(), cu.id) !=
          handled_cuboids_.end())
        continue;
      Eigen::Vector2d corners[4];
      perception::footprint_corners(cu, corners);
      consider(corners, cu.z_max, cu.id, p_.detection_range);
    }
  }
  return best;
}

bool TimeOptimalMode::plan(const BoxG& b, double t, const core::CommandSample& cmd, double w_max,
                           bool replan) {
  Avoidance av;
  av.w_max = w_max;
  av.replan = replan;
  av.frame = base_.frame();
  av.box = b;
  av.t_detect = t;
  const Eigen::Vector3d pg = av.frame.to_guidance(cmd.p_W);
  const Eigen::Vector3d vg = av.frame.vec_to_guidance(cmd.v_W);
  const Eigen::Vector3d ag = av.frame.vec_to_guidance(cmd.a_W);
  av.x_cmd = pg.x();
  const double x_safe = b.x0 - p_.x_back;
  nlohmann::json fail = {{"type", "time_optimal_failed"}, {"t_s", t}, {"obstacle", b.index}};
  if (x_safe <= pg.x() + 0.5) {
    fail["detail"] = "the safe waypoint is behind the command (detected too late)";
    failures_.push_back(fail);
    event(fail);
    return false;
  }
  // Eq. 72: a level, non-accelerating command at cruise speed lets the start x be free in front.
  av.free_start = !replan && std::abs(vg.y()) < 0.1 && std::abs(vg.z()) < 0.1 && ag.norm() < 0.1 &&
                  std::abs(vg.x() - p_.lim.u_max) < 0.1;
  studies::FreeStart fs;
  fs.x_min = pg.x();
  fs.x_max = x_safe;
  fs.x_free = true;
  fs.y = pg.y();
  fs.z = pg.z();
  fs.speed = std::clamp(vg.x(), 0.0, p_.lim.u_max);
  const std::array<double, 9> st{pg.x(), pg.y(), pg.z(), std::clamp(vg.x(), 0.0, p_.lim.u_max),
                                 vg.y(), vg.z(), ag.x(), ag.y(),
                                 ag.z()};
  av.u0 = fs.speed;
  struct Try {
    std::string dir;
    studies::TimeOptimalNlp nlp;
    studies::Solution sol;
    std::array<double, 3> safe;
  };
  std::vector<Try> tries;
  for (const std::string d : {"vertical", "horizontal"}) {
    if (p_.directions != "auto" && p_.directions != d) continue;
    studies::Limits l = p_.lim;
    l.w_max = w_max;
    studies::EndCondition e;
    e.x = x_safe;
    if (d == "vertical") {
      l.v_min = l.v_max = 0.0;
      e.y = pg.y();
      e.z = b.top + p_.clearance;
    } else {
      l.w_min = l.w_max = 0.0;
      e.y = std::abs(b.y0 - pg.y()) <= std::abs(b.y1 - pg.y()) ? b.y0 - p_.lateral_clearance
                                                               : b.y1 + p_.lateral_clearance;
      e.z = pg.z();
    }
    Try tr;
    tr.dir = d;
    tr.safe = {e.x, e.y, e.z};
    // A re-plan starts from the measured state: a vertical avoidance has no lateral rates, a
    // horizontal one no vertical rates (Eq. 76 with v or w fixed at 0).
    std::array<double, 9> st_d = st;
    if (replan) {
      const int a = d == "vertical" ? 1 : 2;  // y or z
      st_d[3 + a] = 0.0;
      st_d[6 + a] = 0.0;
    }
    tr.nlp = studies::build_time_optimal(fs, {e}, {}, l, p_.disc, 8.0, 0.0,
                                         av.free_start ? nullptr : &st_d);
    tr.sol = studies::solve_with_retry(tr.nlp, p_.solver);
    ++solves_;
    event({{"type", "time_optimal_solve"},
           {"t_s", t},
           {"replan", replan},
           {"w_max_mps", w_max},
           {"direction", d},
           {"status", tr.sol.status},
           {"t_f_s", tr.sol.t_f},
           {"iterations", tr.sol.iterations}});
    tries.push_back(std::move(tr));
  }
  int best = -1;
  for (std::size_t i = 0; i < tries.size(); ++i) {
    if (tries[i].sol.ok && (best < 0 || tries[i].sol.t_f < tries[best].sol.t_f))
      best = static_cast<int>(i);
  }
  if (best < 0) {
    fail["detail"] = "no direction solved";
    for (const Try& tr : tries) fail[tr.dir] = tr.sol.status;
    failures_.push_back(fail);
    event(fail);
    return false;
  }
  Try& w = tries[best];
  av.direction = w.dir;
  av.safe_G = w.safe;
  av.nlp = std::move(w.nlp);
  av.sol = std::move(w.sol);
  for (std::size_t i = 0; i < tries.size(); ++i) {
    if (static_cast<int>(i) != best) av.other = tries[i].sol;
  }
  const double x_start = studies::trajectory_at(av.nlp, av.sol.x, 0.0)[studies::kX];
  av.t_start = av.free_start && av.u0 > 1e-3 ? t + std::max(0.0, x_start - av.x_cmd) / av.u0 : t;
  av.x_pass = b.x1 + p_.pass_margin;
  avoidances_.push_back(std::move(av));
  return true;
}

std::array<double, 9> TimeOptimalMode::avoid_G(double t) const {
  const Avoidance& a = avoidances_.back();
  std::array<double, 9> s{};
  if (t < a.t_start) {
    const auto q0 = studies::trajectory_at(a.nlp, a.sol.x, 0.0);
    s = {a.x_cmd + a.u0 * (t - a.t_detect), q0[studies::kY], q0[studies::kZ], a.u0, 0, 0, 0, 0, 0};
    return s;
  }
  const double tf = a.sol.t_f;
  if (t <= a.t_start + tf) {
    const auto q = studies::trajectory_at(a.nlp, a.sol.x, t - a.t_start);
    for (int i = 0; i < 9; ++i) s[i] = q[i];
    return s;
  }
  // Pass: level at the safe waypoint, speeding up from u_f to the cruise speed.
  const auto qf = studies::trajectory_at(a.nlp, a.sol.x, tf);
  const double u_f = std::max(qf[studies::kU], 0.0), dt = t - a.t_start - tf;
  const double A = p_.base.max_accel, uc = std::max(p_.base.cruise_speed, u_f);
  const double t_acc = (uc - u_f) / A;
  double x, u, ax;
  if (dt < t_acc) {
    x = qf[studies::kX] + u_f * dt + 0.5 * A * dt * dt;
    u = u_f + A * dt;
    ax = A;
  } else {
    x = qf[studies::kX] + u_f * t_acc + 0.5 * A * t_acc * t_acc + uc * (dt - t_acc);
    u = uc;
    ax = 0.0;
  }
  s = {x, qf[studies::kY], qf[studies::kZ], u, 0, 0, ax, 0, 0};
  return s;
}

int TimeOptimalMode::step(const ofn_guidance_inputs& in, const core::NavState& nav,
                          const perception::Perception& perception) {
  const double t = in.t_s;
  if (!nav.p_W.allFinite() || !nav.v_W.allFinite()) {
    error_ = "time_optimal: non-finite navigation state";
    return OFN_GUIDANCE_ERROR;
  }
  if (arrived_) return OFN_GUIDANCE_ARRIVED;
  update_climb_limit(t, nav);
  const double w_limit = p_.climb.enabled ? std::min(p_.lim.w_max, climb_.limit()) : p_.lim.w_max;
  if (state_ == ToState::kBase) {
    bool switched = false;
    if (base_.step(t, nav, switched)) {
      arrived_ = true;
      return OFN_GUIDANCE_ARRIVED;
    }
    if (t - last_attempt_t_ >= 1.0) {
      if (const auto b = detect(nav, perception)) {
        last_attempt_t_ = t;
        const core::CommandSample cmd = base_.sample(t);
        const bool ok = plan(*b, t, cmd, w_limit);
        if (p_.source == "virtual") {
          handled_[b->index] = ok || handled_[b->index];
        } else if (ok) {
          handled_cuboids_.push_back(b->index);
        }
        if (ok)
          set_state(t < avoidances_.back().t_start ? ToState::kCruise : ToState::kManeuver, t);
      }
    }
    return OFN_GUIDANCE_OK;
  }
  // Detector (thesis §4.3.3): the limit fell below the flown plan's w_U during a vertical
  // avoidance: solve again from the command's state with the lowered limit (Fig. 47). If that
  // fails the flown plan is kept (event time_optimal_failed).
  if (p_.climb.enabled && (state_ == ToState::kCruise || state_ == ToState::kManeuver) &&
      avoidances_.back().direction == "vertical" &&
      w_limit < avoidances_.back().w_max - p_.climb_replan_drop &&
      t - last_replan_t_ >= p_.climb_replan_period) {
    last_replan_t_ = t;
    const BoxG box = avoidances_.back().box;
    const double x_pass = avoidances_.back().x_pass;
    // From the vehicle's measured state (the command has run ahead of a vehicle that cannot
    // climb as planned, and its climb rate is above the lowered limit): in the leg's frame,
    // forward speed and climb rate within the limits, acceleration inside the Eq. 75
    // ellipsoid (plan() zeroes the lateral or vertical rates of the direction it solves).
    const GuidanceFrame& fr = avoidances_.back().frame;
    Eigen::Vector3d pg = fr.to_guidance(nav.p_W), vg = fr.vec_to_guidance(nav.v_W),
                    ag = fr.vec_to_guidance(nav.a_W);
    vg.x() = std::clamp(vg.x(), 0.0, p_.lim.u_max);
    vg.z() = std::clamp(vg.z(), p_.lim.w_min, w_limit);
    const double e = std::sqrt(std::pow(ag.x() / p_.lim.accel_max[0], 2) +
                               std::pow(ag.y() / p_.lim.accel_max[1], 2) +
                               std::pow(ag.z() / p_.lim.accel_max[2], 2));
    if (e > 0.9) ag *= 0.9 / e;
    core::CommandSample from;
    from.p_W = fr.to_world(pg);
    from.v_W = fr.vec_to_world(vg);
    from.a_W = fr.vec_to_world(ag);
    from.valid = true;
    if (plan(box, t, from, w_limit, true)) {
      ++replans_;
      avoidances_.back().x_pass = x_pass;
      set_state(t < avoidances_.back().t_start ? ToState::kCruise : ToState::kManeuver, t);
    }
  }
  const Avoidance& a = avoidances_.back();
  if (state_ == ToState::kCruise && t >= a.t_start) set_state(ToState::kManeuver, t);
  if (state_ == ToState::kManeuver && t > a.t_start + a.sol.t_f) set_state(ToState::kPass, t);
  if (state_ == ToState::kPass && avoid_G(t)[studies::kX] >= a.x_pass) {
    // Hand back (§3.1): the base planner flies on from the command's position and speed.
    const core::CommandSample c = sample(t);
    set_state(ToState::kBase, t);
    base_.start(c.p_W, t, c.v_W.norm());
  }
  return OFN_GUIDANCE_OK;
}

core::CommandSample TimeOptimalMode::sample(double t) const {
  if (state_ == ToState::kBase) return base_.sample(t);
  const Avoidance& a = avoidances_.back();
  const auto s = avoid_G(t);
  core::CommandSample c;
  c.p_W = a.frame.to_world({s[0], s[1], s[2]});
  c.v_W = a.frame.vec_to_world({s[3], s[4], s[5]});
  c.a_W = a.frame.vec_to_world({s[6], s[7], s[8]});
  c.yaw = a.frame.heading;
  c.yaw_rate = 0.0;
  c.valid = true;
  return c;
}

void TimeOptimalMode::values(double* out) const {
  out[0] = static_cast<double>(static_cast<int>(state_));
  out[1] = avoidances_.empty() ? 0.0 : avoidances_.back().sol.t_f;
  out[2] = solves_;
  out[3] = static_cast<double>(avoidances_.size());
  out[4] = p_.climb.enabled ? std::min(p_.lim.w_max, climb_.limit()) : p_.lim.w_max;
  out[5] = climb_.filtered_error();
  out[6] = avoidances_.empty() ? 0.0 : avoidances_.back().w_max;
}

nlohmann::json TimeOptimalMode::summary() {
  auto ms = [&](double s) { return m_.record_timing ? nlohmann::json(1e3 * s) : nlohmann::json(); };
  nlohmann::json av = nlohmann::json::array();
  for (const Avoidance& a : avoidances_) {
    const auto q0 = studies::trajectory_at(a.nlp, a.sol.x, 0.0);
    const Eigen::Vector3d sw = a.frame.to_world({a.safe_G[0], a.safe_G[1], a.safe_G[2]});
    const Eigen::Vector3d st = a.frame.to_world({q0[0], q0[1], q0[2]});
    nlohmann::json j = {{"t_detect_s", a.t_detect},
                        {"t_start_s", a.t_start},
                        {"obstacle", a.box.index},
                        {"obstacle_face_distance_m", a.box.x0 - a.x_cmd},
                        {"direction", a.direction},
                        {"transcription", studies::to_string(p_.disc.transcription)},
                        {"free_start", a.free_start},
                        {"t_f_s", a.sol.t_f},
                        {"status", a.sol.status},
                        {"iterations", a.sol.iterations},
                        {"attempts", a.sol.attempts},
                        {"solve_ms", ms(a.sol.cpu_s)},
                        {"nodes", a.sol.nodes},
                        {"hull_points", a.sol.hull_points},
                        {"maneuver_start_W_m", {st.x(), st.y(), st.z()}},
                        {"safe_waypoint_W_m", {sw.x(), sw.y(), sw.z()}},
                        {"pass_end_x_G_m", a.x_pass},
                        {"w_max_mps", a.w_max},
                        {"replan", a.replan}};
    if (!a.other.status.empty()) {
      j["other_direction"] = {{"t_f_s", a.other.t_f}, {"status", a.other.status}};
    }
    av.push_back(j);
  }
  nlohmann::json out = {{"kind", "time_optimal"},    {"avoidances", av},
                        {"failures", failures_},     {"switches", switches_},
                        {"solves", solves_},         {"final_state", state_name(state_)},
                        {"climb_replans", replans_}, {"climb_limit_min_mps", climb_min_},
                        {"arrived", arrived_}};
  // The planned avoidance commands, world frame (guidance/mode_plan.csv).
  if (host_ && host_->output_dir && *host_->output_dir && !avoidances_.empty()) {
    std::ostringstream o;
    o.precision(9);
    o << "avoidance,t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2\n";
    for (std::size_t k = 0; k < avoidances_.size(); ++k) {
      const Avoidance& a = avoidances_[k];
      const int n = static_cast<int>(std::ceil((a.t_start + a.sol.t_f - a.t_detect) / 0.05));
      for (int i = 0; i <= n; ++i) {
        const double tt = a.t_detect + 0.05 * i;
        std::array<double, 9> s{};
        if (tt < a.t_start) {
          const auto q0s = studies::trajectory_at(a.nlp, a.sol.x, 0.0);
          s = {a.x_cmd + a.u0 * (tt - a.t_detect), q0s[1], q0s[2], a.u0, 0, 0, 0, 0, 0};
        } else {
          const auto q = studies::trajectory_at(a.nlp, a.sol.x, tt - a.t_start);
          for (int m = 0; m < 9; ++m) s[m] = q[m];
        }
        const Eigen::Vector3d p = a.frame.to_world({s[0], s[1], s[2]});
        const Eigen::Vector3d v = a.frame.vec_to_world({s[3], s[4], s[5]});
        const Eigen::Vector3d acc = a.frame.vec_to_world({s[6], s[7], s[8]});
        o << k << ',' << tt << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << v.x() << ','
          << v.y() << ',' << v.z() << ',' << acc.x() << ',' << acc.y() << ',' << acc.z() << '\n';
      }
    }
    try {
      claim_output(host_, "mode_plan.csv");
      core::write_file_atomic(std::filesystem::path(host_->output_dir) / "mode_plan.csv", o.str());
      out["plan_file"] = "guidance/mode_plan.csv";
    } catch (const std::exception& e) {
      out["plan_file_error"] = e.what();
    }
  }
  return out;
}

}  // namespace ofn::intoptoa::modes
