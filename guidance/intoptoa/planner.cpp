#include "guidance/intoptoa/planner.h"

#include <chrono>

#include "core/config.h"
#include "guidance/intoptoa/problem_record.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace ofn::intoptoa {
namespace {

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace

const char* to_string(GuessSource g) {
  switch (g) {
    case GuessSource::kPath:
      return "path";
    case GuessSource::kShifted:
      return "shifted";
    case GuessSource::kLifted:
      return "lifted";
    default:
      return "straight";
  }
}

const char* to_string(SolverBackend b) {
  return b == SolverBackend::kSqp ? "sqp" : "ipopt";
}

core::CommandSample FallbackPlan::sample(double t_s) const {
  core::CommandSample c;
  const double t = std::max(0.0, t_s - t0);
  Eigen::Vector3d vh(v0_W.x(), v0_W.y(), 0.0);
  const double speed = vh.norm();
  Eigen::Vector3d p = p0_W;
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
  if (speed > 1e-9 && decel > 0.0) {
    const Eigen::Vector3d dir = vh / speed;
    const double t_stop = speed / decel;
    const double ts = std::min(t, t_stop);
    p += dir * (speed * ts - 0.5 * decel * ts * ts);
    if (t < t_stop) {
      v = dir * (speed - decel * t);
      a = -decel * dir;
    }
  }
  // Vertical: move towards z_target at climb_rate (ramp, then hold).
  const double dz = z_target - p0_W.z();
  const double t_climb = climb_rate > 0.0 ? std::abs(dz) / climb_rate : 0.0;
  if (t < t_climb) {
    const double w = std::copysign(climb_rate, dz);
    p.z() = p0_W.z() + w * t;
    v.z() = w;
  } else {
    p.z() = z_target;
  }
  c.p_W = p;
  c.v_W = v;
  c.a_W = a;
  c.yaw = yaw;
  c.yaw_rate = 0.0;
  c.valid = true;
  return c;
}

Planner::Planner(const PlannerParams& params, std::vector<Eigen::Vector3d> waypoints_W)
    : params_(params),
      problem_(params.horizon),
      waypoints_(std::move(waypoints_W), params.waypoints),
      climb_(params.climb) {
  if (params.latency_steps < 0)
    throw core::ConfigError(core::in_code("PlannerParams"), "latency_steps",
                            "expected a count >= 0");
  if (params.backend == SolverBackend::kSqp) {
    sqp_ = std::make_unique<sqp::SqpSolver>(params.sqp);
  } else {
    ipopt_ = std::make_unique<IpoptSolver>(params.solver);
  }
}

void Planner::record_problems_to(const std::string& dir, const std::string& tag) {
  recorder_ = std::make_unique<ProblemRecorder>(dir, tag);
}

int Planner::problems_recorded() const {
  return recorder_ ? recorder_->written() : 0;
}

int Planner::problems_skipped() const {
  return recorder_ ? recorder_->skipped() : 0;
}

SolveResult Planner::solve_once(const std::vector<double>& x0, bool warm_duals) {
  if (!sqp_) return ipopt_->solve(problem_, x0);
  const bool use = warm_duals && params_.sqp_warm_start && has_sqp_warm_;
  sqp::SqpResult r = sqp_->solve(problem_, x0, use ? &sqp_warm_ : nullptr);
  if (r.solved()) {
    sqp_warm_.lambda = r.lambda;
    sqp_warm_.active = r.active;
    has_sqp_warm_ = true;
  }
  return to_solve_result(std::move(r));
}

SolveResult to_solve_result(sqp::SqpResult r) {
  SolveResult out;
  switch (r.status) {
    case sqp::SqpStatus::kSolved:
      out.status = SolveStatus::kSolved;
      break;
    case sqp::SqpStatus::kMaxIterations:
      out.status = SolveStatus::kMaxIterations;
      break;
    case sqp::SqpStatus::kInfeasible:
      out.status = SolveStatus::kInfeasible;
      break;
    case sqp::SqpStatus::kInvalidNumber:
      out.status = SolveStatus::kInvalidNumber;
      break;
    default:
      out.status = SolveStatus::kFailed;
      break;
  }
  out.iterations = r.iterations;
  out.cost = r.objective;
  out.constraint_violation = r.violation;
  out.cpu_time_s = r.cpu_time_s;
  out.kkt_residual = r.kkt_residual;
  out.x = std::move(r.x);
  return out;
}

void Planner::start_fallback(core::Tick tick, double t_s, const core::NavState& nav,
                             const HeightMap* map, const std::string& why) {
  FallbackPlan f;
  f.t0 = t_s;
  f.p0_W = nav.p_W;
  f.v0_W = nav.v_W;
  f.decel = params_.fallback_decel;
  f.climb_rate = params_.fallback_climb_rate;
  f.yaw = core::yaw_of(nav.q_WB);
  // Climb if the map says the clearance is violated here or where the vehicle stops.
  const double speed = nav.v_W.head<2>().norm();
  Eigen::Vector3d dir = Eigen::Vector3d::Zero();
  if (speed > 1e-9) dir = Eigen::Vector3d(nav.v_W.x(), nav.v_W.y(), 0.0) / speed;
  const Eigen::Vector3d stop = nav.p_W + dir * (speed * speed / (2.0 * std::max(f.decel, 1e-6)));
  double z_needed = nav.p_W.z();
  if (map) {
    for (int i = 0; i <= 10; ++i) {
      const Eigen::Vector3d q = nav.p_W + (stop - nav.p_W) * (i / 10.0);
      z_needed = std::max(z_needed, map->sample(q.x(), q.y()).h + params_.horizon.clearance);
    }
  }
  f.z_target = z_needed;
  fallback_ = f;
  events_.push_back({tick, "fallback", why});
}

bool Planner::runs_into_map(double t_s, const HeightMap* map) const {
  return runs_into_map(active_, t_s, map);
}

bool Planner::runs_into_map(const Trajectory& traj, double t_s, const HeightMap* map) {
  if (!map || !traj.valid()) return false;
  // The rest of the trajectory, every 0.1 s, against the map's height (the obstacle grid with
  // its safety margin), without the clearance: a dip into the clearance is not an obstacle.
  for (double t = t_s; t <= traj.t_end() + 1e-9; t += 0.1) {
    const TrajectorySample c = traj.sample(t);
    if (c.p_W.z() < map->sample(c.p_W.x(), c.p_W.y()).h) return true;
  }
  return false;
}

void Planner::maybe_final_approach(core::Tick tick, double t_s, const HeightMap* map) {
  if (!params_.final_approach || approach_tried_ || !waypoints_.finished() || !active_.valid() ||
      has_pending_ || in_flight_ || fallback_ || t_s < active_.t_end())
    return;
  const TrajectorySample end = active_.sample(active_.t_end());
  const Eigen::Vector3d goal = waypoints_.waypoints().back();
  const double off = (end.p_W - goal).norm();
  if (!(off > params_.goal_tolerance)) return;
  approach_tried_ = true;
  char what[96];
  std::snprintf(what, sizeof what, "%.2f m off the goal", off);
  YawPolicy yaw;
  yaw.along_velocity = false;
  yaw.hold_yaw = end.yaw;
  Trajectory line = rest_to_rest_line(params_.horizon, waypoints_.frame(), end.p_W, goal, t_s,
                                      params_.horizon.t_f_min, yaw);
  if (!line.valid()) {
    events_.push_back({tick, "final_approach_failed", std::string(what) + ": no trajectory"});
  } else if (runs_into_map(line, t_s, map)) {
    events_.push_back({tick, "final_approach_failed", std::string(what) + ": the map blocks it"});
  } else {
    active_ = std::move(line);
    active_rest_ = true;
    events_.push_back({tick, "final_approach", what});
  }
}

bool Planner::holding_at_rest(const Eigen::Vector3d& p_W) const {
  return (waypoints_.finished() || waypoints_.holding(p_W)) && active_.valid() && active_rest_;
}

double Planner::clearance_deficit(const std::vector<double>& x) const {
  double worst = -std::numeric_limits<double>::infinity();
  const int m = problem_.num_constraints();
  if (static_cast<int>(x.size()) != problem_.num_variables() || m == 0) return worst;
  std::vector<double> g(static_cast<std::size_t>(m)), lo(g.size()), hi(g.size());
  if (!problem_.eval_g(x.data(), g.data())) return std::numeric_limits<double>::infinity();
  problem_.constraint_bounds(lo.data(), hi.data());
  const std::vector<RowInfo>& rows = problem_.rows();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].kind != RowKind::kClearance || !std::isfinite(lo[r])) continue;
    // A non-finite row (the map's surface at a NaN) counts as the deepest.
    const double d = std::isfinite(g[r]) ? lo[r] - g[r] : std::numeric_limits<double>::infinity();
    worst = std::max(worst, d);
  }
  return worst;
}

std::vector<double> Planner::make_guess(GuessSource src, double t_s,
                                        const std::vector<Eigen::Vector3d>& path) const {
  switch (src) {
    case GuessSource::kPath:
      return timed_path_guess(problem_, path, params_.path_speed);
    case GuessSource::kShifted:
      return active_.valid() ? shifted_guess(problem_, active_, t_s) : std::vector<double>{};
    case GuessSource::kLifted:
      return lifted_guess(problem_);
    default:
      return problem_.straight_guess();
  }
}

Planner::SolveOutcome Planner::run_solve(std::vector<double> x0, GuessSource first,
                                         std::vector<double> retry, GuessSource second) {
  SolveOutcome o;
  o.res = solve_once(x0, true);
  o.cpu_s = o.res.cpu_time_s;
  o.iterations = o.res.iterations;
  o.source = first;
  if (!o.res.usable() && !retry.empty()) {
    if (problem_.input().speed_min > 0.0) {  // the retry without V_tL
      HorizonInput in = problem_.input();
      in.speed_min = -1.0;
      problem_.set_input(in);
    }
    if (recorder_) {
      recorder_->record(static_cast<int>(solve_ms_.size()), true, to_string(second),
                        params_.horizon, problem_.input(), retry, nullptr);
    }
    SolveResult again = solve_once(retry, false);
    o.cpu_s += again.cpu_time_s;
    o.iterations += again.iterations;
    o.res = std::move(again);
    o.source = second;
    o.retried = true;
  }
  return o;
}

void Planner::finish_solve(const SolveJob& job, SolveOutcome o, core::Tick now) {
  SolveResult& res = o.res;
  solve_ms_.push_back(1e3 * o.cpu_s);
  solve_iterations_.push_back(o.iterations);
  const bool stopped_early =
      res.status == SolveStatus::kMaxIterations || res.status == SolveStatus::kMaxCpuTime;
  const bool feasible_iterate =
      stopped_early && params_.accept_feasible_violation >= 0.0 &&
      res.x.size() == static_cast<std::size_t>(problem_.num_variables()) &&
      res.constraint_violation <= params_.accept_feasible_violation;
  if (feasible_iterate) ++accepted_unconverged_;
  if (o.retried) ++retries_;
  if (res.usable() || feasible_iterate) {
    ++accepted_by_guess_[static_cast<int>(o.source)];
    pending_ = make_trajectory(problem_, res.x, job.t_s, YawPolicy{});
    pending_rest_ = job.rest;
    pending_tick_ = job.tick;
    pending_planned_t_ = job.t_s;
    pending_index_ = static_cast<int>(solve_ms_.size()) - 1;
    pending_status_ = res.status;
    pending_latency_ = params_.latency_steps;
    if (params_.latency_per_iteration > 0.0 && params_.period_s > 0.0) {
      const double steps = o.iterations * params_.latency_per_iteration / params_.period_s;
      pending_latency_ = std::max(pending_latency_, static_cast<int>(std::ceil(steps - 1e-9)));
    }
    has_pending_ = true;
    frozen_ = job.at_start;
    if (pending_latency_ == 0 || params_.threaded) promote(now);
  } else {
    ++failures_;
    events_.push_back({now, "solve_failed", to_string(res.status)});
  }
  last_ = std::move(res);
}

void Planner::promote(core::Tick now) {
  active_ = pending_;
  active_rest_ = pending_rest_;
  active_index_ = pending_index_;
  active_status_ = pending_status_;
  active_planned_t_ = pending_planned_t_;
  ++activations_;
  has_pending_ = false;
  if (fallback_) {
    fallback_.reset();
    events_.push_back({now, "fallback_end", "new trajectory"});
  }
}

Planner::~Planner() {
  if (in_flight_) future_.wait();
}

void Planner::step(core::Tick tick, double t_s, const core::NavState& nav, const HeightMap* map,
                   const std::vector<Eigen::Vector3d>& global_path_W,
                   double detected_obstacle_range) {
  // 1. A pending solution whose latency has elapsed becomes active.
  if (has_pending_ && tick >= pending_tick_ + pending_latency_) promote(tick);
  // 2. Leg switching.
  if (waypoints_.update(nav.p_W, nav.v_W)) {
    events_.push_back({tick, "leg_switch", "leg " + std::to_string(waypoints_.leg())});
  }
  // 3. Threaded: collect a finished solve (it becomes active at once).
  if (in_flight_ && future_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    in_flight_ = false;
    finish_solve(job_, future_.get(), tick);
  }
  maybe_final_approach(tick, t_s, map);
  // Start a solve unless one is pending or running, the mission is finished, or the vehicle is
  // near a stop whose trajectory (ending at rest there) is active.
  if (!has_pending_ && !in_flight_ && !waypoints_.finished() && !holding_at_rest(nav.p_W)) {
    const GuidanceFrame& F = waypoints_.frame();
    HorizonInput in;
    in.frame = F;
    Eigen::Vector3d p0 = nav.p_W, v0 = nav.v_W, a0 = nav.a_W;
    if (params_.start_from_command && active_.valid() && !fallback_ && !params_.blocking) {
      const TrajectorySample c = active_.sample(t_s);
      if (c.in_horizon && (c.p_W - nav.p_W).norm() <= params_.command_reset_distance) {
        p0 = c.p_W;
        v0 = c.v_W;
        a0 = c.a_W;
      }
    }
    in.p0_G = F.to_guidance(p0);
    in.v0_G = F.vec_to_guidance(v0);
    in.a0_G = F.vec_to_guidance(a0);
    in.target_G = F.to_guidance(waypoints_.target_W());
    in.target_velocity_G = F.vec_to_guidance(waypoints_.target_velocity_W());
    in.x_final_G = waypoints_.terminal_x(nav.p_W, detected_obstacle_range);
    in.terminal_rest = waypoints_.terminal_at_goal(in.x_final_G);
    in.y_final_G = F.to_guidance(waypoints_.waypoints().back()).y();
    if (params_.horizon.terminal_z_at_goal && in.terminal_rest)
      in.z_final_G = F.to_guidance(waypoints_.waypoints().back()).z();
    in.w_max = climb_cap_ > 0.0 ? std::min(climb_.limit(), climb_cap_) : climb_.limit();
    in.map = map;
    // V_tL (Eq. 86): from the first node the vehicle can reach it at, estimated on the straight
    // horizon at the cruise speed; released when the horizon ends at rest.
    if (params_.travel_speed_min > 0.0 && !in.terminal_rest) {
      const HorizonParams& H = params_.horizon;
      double cruise = std::min(H.u_max, H.speed_max);
      if (H.speed_max_horizontal > 0.0) cruise = std::min(cruise, H.speed_max_horizontal);
      const double vtl = std::min(params_.travel_speed_min, 0.95 * cruise);
      const double acc = 0.5 * std::min(H.accel_max.x(), H.accel_max.y());
      const double t_reach = std::max(0.0, vtl - in.v0_G.norm()) / std::max(acc, 1e-3);
      const double t_est = std::max(in.x_final_G - in.p0_G.x(), 0.0) / std::max(cruise, 0.1);
      const int last = params_.horizon.collocation_points - 1;
      const int node =
          t_est > 0.0 ? static_cast<int>(std::ceil(last * (t_reach + 1.0) / t_est)) : last + 1;
      if (vtl > 0.0 && node <= last) {
        in.speed_min = vtl;
        in.speed_min_node = std::max(1, node);
      }
    }
    problem_.set_input(in);
    // The guess sources in the order of the selection; the first that makes a guess starts the
    // solve, the next one (if any, and retry_cold) is the retry after a failure.
    std::vector<GuessSource> order;
    switch (params_.guess) {
      case GuessKind::kPath:
        order = {GuessSource::kPath, GuessSource::kShifted, GuessSource::kLifted};
        break;
      case GuessKind::kShifted:
        order = {GuessSource::kShifted, GuessSource::kPath, GuessSource::kLifted};
        break;
      case GuessKind::kLifted:
        order = {GuessSource::kLifted, GuessSource::kPath};
        break;
      default:
        order = {GuessSource::kStraight};
        break;
    }
    std::vector<double> x0, retry;
    GuessSource first = GuessSource::kStraight, second = GuessSource::kStraight;
    // The sources' guesses in the selection's order; with screen_guesses those that go under
    // the obstacle surface on the current map after the others (a stable sort: the selection's
    // order among the clear ones, the shallowest first among the others). The first starts the
    // solve, the second (with retry_cold) is the retry. Without screening (or without a map)
    // only the guesses that are used are made.
    struct Candidate {
      GuessSource src;
      std::vector<double> x;
      double under;  // > 0: this deep under the surface [m]
    };
    std::vector<Candidate> cands;
    const bool screen = params_.screen_guesses && map != nullptr;
    const std::size_t needed = screen ? order.size() : params_.retry_cold ? 2 : 1;
    for (std::size_t k = 0; k < order.size() && cands.size() < needed; ++k) {
      std::vector<double> x = make_guess(order[k], t_s, global_path_W);
      if (x.empty()) continue;
      const double under = screen ? clearance_deficit(x) - params_.horizon.clearance : 0.0;
      cands.push_back({order[k], std::move(x), under > 0.0 ? under : 0.0});
    }
    if (!cands.empty()) {
      const GuessSource preferred = cands.front().src;
      std::stable_sort(cands.begin(), cands.end(),
                       [](const Candidate& a, const Candidate& b) { return a.under < b.under; });
      if (cands.front().src != preferred) ++guesses_screened_;
      x0 = std::move(cands.front().x);
      first = cands.front().src;
      if (params_.retry_cold && cands.size() > 1) {
        retry = std::move(cands[1].x);
        second = cands[1].src;
      }
    }
    if (x0.empty()) {  // cannot happen with a lifted or straight source; kept safe
      x0 = problem_.straight_guess();
      first = GuessSource::kStraight;
    }
    if (recorder_) {
      const bool duals = params_.sqp_warm_start && has_sqp_warm_ && sqp_;
      recorder_->record(static_cast<int>(solve_ms_.size()), false, to_string(first),
                        params_.horizon, problem_.input(), x0, duals ? &sqp_warm_ : nullptr);
    }
    // Blocking: what the vehicle is commanded until this solve's result is active.
    SolveJob job{tick, t_s, in.terminal_rest, command(t_s)};
    if (params_.threaded) {
      // The solve runs in its own thread on problem_ and solver_, which nothing else touches
      // until it is collected (no new solve starts meanwhile); `map` must stay unchanged too.
      job_ = job;
      in_flight_ = true;
      future_ = std::async(std::launch::async, [this, x0 = std::move(x0), first,
                                                retry = std::move(retry), second]() mutable {
        return run_solve(std::move(x0), first, std::move(retry), second);
      });
    } else {
      finish_solve(job, run_solve(std::move(x0), first, std::move(retry), second), tick);
    }
  }
  // 4. Out of a valid trajectory: fallback. Not when the mission is finished and the active
  // trajectory ends at rest on the last waypoint: it is held there (hover at the goal).
  // So is a trajectory planned too long ago (every solve since has failed) that the current map
  // puts into an obstacle: it was planned on an older map.
  const bool stale = params_.max_plan_age > 0.0 && active_.valid() &&
                     t_s - active_planned_t_ > params_.max_plan_age + 1e-9 &&
                     runs_into_map(t_s, map);
  if (!fallback_ && !holding_at_rest(nav.p_W) &&
      (!active_.valid() || t_s > active_.t_end() - params_.min_remaining || stale)) {
    if (!has_pending_ && !in_flight_) {
      start_fallback(tick, t_s, nav, map,
                     !active_.valid() ? "no trajectory yet"
                     : stale          ? "every solve failed since the active trajectory was planned"
                                      : "trajectory ran out");
    }
  }
}

void Planner::update_climb_limit(double dt, const core::CommandSample& cmd,
                                 const core::NavState& nav) {
  const double before = climb_.limit();
  // The reference model at the controller's period over the guidance period (the command is
  // the active trajectory's at each sub-step), the error at the navigation sample.
  const double h = params_.climb.step > 0.0 ? params_.climb.step : control_period_;
  if (!climb_started_ || !cmd.valid) {
    // No command yet: the reference model waits at the vehicle.
    climb_.reset(nav.p_W.z(), nav.v_W.z());
    climb_started_ = true;
  } else if (h > 0.0 && h < dt) {
    const int n = std::max(1, static_cast<int>(std::lround(dt / h)));
    for (int k = n - 1; k >= 0; --k) {
      core::CommandSample c = k == 0 ? cmd : command(nav.t_s - k * dt / n);
      if (!c.valid) c = cmd;
      climb_.propagate(dt / n, c.p_W.z(), c.v_W.z(), c.a_W.z());
    }
  } else {
    climb_.propagate(dt, cmd.p_W.z(), cmd.v_W.z(), cmd.a_W.z());
  }
  climb_.evaluate(dt, cmd.v_W.z(), nav.p_W.z(), nav.v_W.z());
  if (climb_.limit() < before && !climb_lowered_logged_) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "lowering from %.2f m/s", before);
    events_.push_back(
        {static_cast<core::Tick>(std::llround(nav.t_s / std::max(dt, 1e-9))), "climb_limit", buf});
    climb_lowered_logged_ = true;
  } else if (climb_.limit() >= before) {
    climb_lowered_logged_ = false;
  }
}

core::CommandSample Planner::command(double t_s) const {
  if (params_.blocking && has_pending_ && frozen_.valid) return frozen_;
  if (fallback_) return fallback_->sample(t_s);
  if (active_.valid()) return active_.sample(t_s).to_command();
  return {};
}

SolverStats Planner::stats() const {
  SolverStats s;
  s.solves = static_cast<int>(solve_ms_.size());
  s.failures = failures_;
  s.accepted_unconverged = accepted_unconverged_;
  s.median_ms = percentile(solve_ms_, 0.5);
  s.p95_ms = percentile(solve_ms_, 0.95);
  s.max_ms = solve_ms_.empty() ? 0.0 : *std::max_element(solve_ms_.begin(), solve_ms_.end());
  double total_ms = 0.0;
  long total_it = 0;
  for (double m : solve_ms_) total_ms += m;
  for (int i : solve_iterations_) total_it += i;
  s.mean_iterations = s.solves ? static_cast<double>(total_it) / s.solves : 0.0;
  s.ms_per_iteration = total_it ? total_ms / total_it : 0.0;
  for (int g = 0; g < kGuessSources; ++g) s.accepted_by_guess[g] = accepted_by_guess_[g];
  s.retries = retries_;
  s.guesses_screened = guesses_screened_;
  return s;
}

}  // namespace ofn::intoptoa
