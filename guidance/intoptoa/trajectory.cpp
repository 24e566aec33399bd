#include "guidance/intoptoa/trajectory.h"

#include <algorithm>
#include <cmath>

namespace ofn::intoptoa {

core::CommandSample TrajectorySample::to_command() const {
  core::CommandSample c;
  c.p_W = p_W;
  c.v_W = v_W;
  c.a_W = a_W;
  c.yaw = yaw;
  c.yaw_rate = yaw_rate;
  c.valid = in_horizon;
  return c;
}

Trajectory::Trajectory(const BSplineSpec& spline, std::vector<double> x, const GuidanceFrame& frame,
                       double t_start_s, const Eigen::Vector3d& lag_tau, const YawPolicy& yaw)
    : spline_(spline),
      x_(std::move(x)),
      frame_(frame),
      t_start_(t_start_s),
      lag_tau_(lag_tau),
      yaw_(yaw) {}

void Trajectory::sample_guidance(double t, Eigen::Vector3d* p, Eigen::Vector3d* v,
                                 Eigen::Vector3d* a, Eigen::Vector3d* j) const {
  const int n = spline_.num_coefficients();
  const double T = duration();
  const double tau = std::clamp(t / T, 0.0, 1.0);
  for (int d = 0; d < 3; ++d) {
    const double* c = x_.data() + d * n;
    if (p) (*p)[d] = spline_.eval(c, tau, 0);
    if (v) (*v)[d] = spline_.eval(c, tau, 1) / T;
    if (a) (*a)[d] = spline_.eval(c, tau, 2) / (T * T);
    if (j) (*j)[d] = spline_.eval(c, tau, 3) / (T * T * T);
  }
}

TrajectorySample Trajectory::sample(double t_s) const {
  TrajectorySample s;
  if (!valid()) return s;
  const double T = duration();
  const double t = t_s - t_start_;
  Eigen::Vector3d p, v, a, j;
  if (t > T) {
    sample_guidance(T, &p, &v, nullptr, nullptr);
    p += v * (t - T);
    a.setZero();
    j.setZero();
    s.in_horizon = false;
  } else {
    sample_guidance(std::max(t, 0.0), &p, &v, &a, &j);
    s.in_horizon = t >= -1e-9;
  }
  s.p_W = frame_.to_world(p);
  s.v_W = frame_.vec_to_world(v);
  s.a_W = frame_.vec_to_world(a);
  s.jerk_W = frame_.vec_to_world(j);
  s.a_cmd_W = frame_.vec_to_world(a + lag_tau_.cwiseProduct(j));
  const double vh2 = s.v_W.x() * s.v_W.x() + s.v_W.y() * s.v_W.y();
  if (yaw_.along_velocity && vh2 > yaw_.min_speed * yaw_.min_speed) {
    s.yaw = std::atan2(s.v_W.y(), s.v_W.x());
    s.yaw_rate = (s.v_W.x() * s.a_W.y() - s.v_W.y() * s.a_W.x()) / vh2;
  } else {
    s.yaw = yaw_.hold_yaw;
    s.yaw_rate = 0.0;
  }
  return s;
}

Trajectory make_trajectory(const HorizonProblem& prob, const std::vector<double>& x,
                           double t_start_s, const YawPolicy& yaw) {
  return Trajectory(prob.params().spline, x, prob.input().frame, t_start_s, prob.params().lag_tau,
                    yaw);
}

Trajectory rest_to_rest_line(const HorizonParams& P, const GuidanceFrame& frame,
                             const Eigen::Vector3d& p0_W, const Eigen::Vector3d& p1_W,
                             double t_start_s, double t_min, const YawPolicy& yaw) {
  const BSpline basis(P.spline);
  const int n = basis.num_coefficients();
  const Eigen::Vector3d a = frame.to_guidance(p0_W), d = frame.to_guidance(p1_W) - a;
  if (n < 6 || !(d.norm() > 0.0)) return {};
  std::vector<double> sigma(n);
  for (int i = 0; i < n; ++i) {
    sigma[i] = i < 3 ? 0.0 : i >= n - 3 ? 1.0 : static_cast<double>(i - 2) / (n - 5);
  }
  // Peak first and second derivatives of the profile in normalised time.
  double s1 = 0.0, s2 = 0.0;
  for (int k = 0; k <= 400; ++k) {
    const double t = k / 400.0;
    s1 = std::max(s1, std::abs(basis.eval(sigma.data(), t, 1)));
    s2 = std::max(s2, std::abs(basis.eval(sigma.data(), t, 2)));
  }
  // Velocity d * sigma' / T and acceleration d * sigma'' / T^2 against the bounds.
  // An axis bound that forbids the direction (u_min = 0 going back) takes the other side's
  // magnitude: the move is a correction at rest, not flight along the leg.
  auto rate = [](double dd, double lo, double hi) {
    double lim = dd >= 0.0 ? hi : -lo;
    if (!(lim > 0.0)) lim = std::max(std::abs(lo), std::abs(hi));
    return lim > 0.0 ? std::abs(dd) / lim : (dd == 0.0 ? 0.0 : 1e12);
  };
  double T = t_min;
  T = std::max(T, s1 * rate(d.x(), P.u_min, P.u_max));
  T = std::max(T, s1 * rate(d.y(), P.v_min, P.v_max));
  T = std::max(T, s1 * rate(d.z(), P.w_min, P.w_max));
  if (P.speed_max > 0.0) T = std::max(T, s1 * d.norm() / P.speed_max);
  if (P.speed_max_horizontal > 0.0)
    T = std::max(T, s1 * d.head<2>().norm() / P.speed_max_horizontal);
  const Eigen::Vector3d r = d.cwiseQuotient(P.accel_max);
  T = std::max(T, std::sqrt(s2 * r.norm()));
  if (!(T < 1e6)) return {};
  std::vector<double> x(3 * n + 1);
  for (int axis = 0; axis < 3; ++axis) {
    for (int i = 0; i < n; ++i) x[axis * n + i] = a[axis] + d[axis] * sigma[i];
  }
  x[3 * n] = T;
  return Trajectory(P.spline, std::move(x), frame, t_start_s, P.lag_tau, yaw);
}

bool FeasibilityReport::ok(double clearance_tol_m, double rate_tol, double accel_tol,
                           double bc_tol) const {
  return clearance_m <= clearance_tol_m && velocity_mps <= rate_tol && speed_mps <= rate_tol &&
         accel_ratio <= accel_tol && initial <= bc_tol && terminal <= bc_tol;
}

FeasibilityReport check_feasibility(const Trajectory& traj, const HorizonParams& P,
                                    const HorizonInput& in, int samples) {
  FeasibilityReport r;
  if (!traj.valid()) {
    r.worst = "no trajectory";
    r.clearance_m = r.velocity_mps = r.speed_mps = r.accel_ratio = 1e300;
    return r;
  }
  const double w_max = in.w_max >= 0.0 ? in.w_max : P.w_max;
  const double lo[3] = {P.u_min, P.v_min, P.w_min};
  const double hi[3] = {P.u_max, P.v_max, std::max(w_max, P.w_min)};
  double worst_norm = 0.0;
  auto note = [&](double viol, double scale, const char* what, double t) {
    if (viol / scale > worst_norm) {
      worst_norm = viol / scale;
      r.worst = what;
      r.worst_time_s = t;
    }
  };
  const double T = traj.duration();
  samples = std::max(samples, 1);
  for (int i = 0; i <= samples; ++i) {
    const double t = T * i / samples;
    const TrajectorySample s = traj.sample(traj.t_start() + t);
    // Guidance-frame velocity from the world sample (the frame of this solve's input).
    const Eigen::Vector3d v_G = in.frame.vec_to_guidance(s.v_W);
    const Eigen::Vector3d a_G = in.frame.vec_to_guidance(s.a_W);
    const Eigen::Vector3d ac_G = in.frame.vec_to_guidance(s.a_cmd_W);
    if (in.map) {
      const double h = in.map->sample(s.p_W.x(), s.p_W.y()).h;
      const double v = P.clearance - (s.p_W.z() - h);
      r.clearance_m = std::max(r.clearance_m, v);
      note(v, std::max(P.clearance, 1.0), "clearance", t);
    }
    for (int d = 0; d < 3; ++d) {
      const double v = std::max(lo[d] - v_G[d], v_G[d] - hi[d]);
      r.velocity_mps = std::max(r.velocity_mps, v);
      note(v, 1.0, d == 0 ? "velocity_u" : d == 1 ? "velocity_v" : "velocity_w", t);
    }
    const double sp = v_G.norm();
    const double vs = std::max(P.speed_min - sp, sp - P.speed_max);
    r.speed_mps = std::max(r.speed_mps, vs);
    note(vs, 1.0, "speed", t);
    const double e = std::sqrt(a_G.cwiseQuotient(P.accel_max).squaredNorm()) - 1.0;
    r.accel_ratio = std::max(r.accel_ratio, e);
    note(e, 1.0, "accel", t);
    if (P.limit_command_accel) {
      const double ec = std::sqrt(ac_G.cwiseQuotient(P.accel_max).squaredNorm()) - 1.0;
      r.accel_ratio = std::max(r.accel_ratio, ec);
      note(ec, 1.0, "command_accel", t);
    }
  }
  r.clearance_m = std::max(r.clearance_m, 0.0);
  r.velocity_mps = std::max(r.velocity_mps, 0.0);
  r.speed_mps = std::max(r.speed_mps, 0.0);
  r.accel_ratio = std::max(r.accel_ratio, 0.0);
  // Boundary conditions.
  const TrajectorySample s0 = traj.sample(traj.t_start());
  r.initial = std::max({(in.frame.to_guidance(s0.p_W) - in.p0_G).cwiseAbs().maxCoeff(),
                        (in.frame.vec_to_guidance(s0.v_W) - in.v0_G).cwiseAbs().maxCoeff(),
                        (in.frame.vec_to_guidance(s0.a_W) - in.a0_G).cwiseAbs().maxCoeff()});
  const TrajectorySample sf = traj.sample(traj.t_end());
  const Eigen::Vector3d pf = in.frame.to_guidance(sf.p_W);
  double term = std::max(std::abs(pf.x() - in.x_final_G), std::abs(sf.v_W.z()));
  if (final_z_fixed(P, in)) term = std::max(term, std::abs(pf.z() - in.z_final_G));
  if (P.terminal_accel_zero) term = std::max(term, sf.a_W.cwiseAbs().maxCoeff());
  r.terminal = term;
  r.samples = samples + 1;
  if (r.worst.empty()) r.worst = "none";
  return r;
}

std::vector<double> shifted_guess(const HorizonProblem& prob, const Trajectory& previous,
                                  double t_now_s) {
  if (!previous.valid()) return prob.straight_guess();
  const HorizonInput& in = prob.input();
  const GuidanceFrame& F = in.frame;
  // Duration of the guess: when the shifted (and past its end, extrapolated) previous trajectory
  // reaches this solve's terminal x.
  const double dt = std::max(previous.duration() / 200.0, 1e-3);
  double T = -1.0;
  for (int i = 1; i <= 1000; ++i) {
    if (F.to_guidance(previous.sample(t_now_s + i * dt).p_W).x() >= in.x_final_G) {
      T = i * dt;
      break;
    }
  }
  if (T < prob.params().t_f_min) return prob.straight_guess();
  const int n = 4 * prob.num_coefficients();
  std::vector<double> t(n + 1);
  std::vector<Eigen::Vector3d> p(n + 1);
  for (int i = 0; i <= n; ++i) {
    t[i] = T * i / n;
    p[i] = F.to_guidance(previous.sample(t_now_s + t[i]).p_W);
  }
  // Start exactly at the current position: shift the samples by the tracking error, fading out.
  const Eigen::Vector3d err = in.p0_G - p[0];
  for (int i = 0; i <= n; ++i) p[i] += err * (1.0 - static_cast<double>(i) / n);
  return prob.guess_from_samples(t, p);
}

}  // namespace ofn::intoptoa

namespace ofn::intoptoa {
namespace {

double cruise_speed(const HorizonParams& P) {
  double v = std::min(P.u_max, P.speed_max);
  if (P.speed_max_horizontal > 0.0) v = std::min(v, P.speed_max_horizontal);
  return std::max(1.0, v);
}

double climb_limit_of(const HorizonProblem& prob) {
  return std::max(0.1, prob.effective_w_max());
}

// Samples of a polyline (guidance frame, starting at the current position) timed at speed V:
// arc-length samples, a speed cap per sample (V, and the climb or descent rate on its segment),
// then forward (accelerating from the current speed) and, with terminal_rest, backward (braking
// to rest) passes at the horizontal acceleration limit. False if the polyline has no length.
bool time_polyline(const HorizonProblem& prob, const std::vector<Eigen::Vector3d>& cut, double V,
                   std::vector<double>* t_out, std::vector<Eigen::Vector3d>* p_out) {
  const HorizonInput& in = prob.input();
  const HorizonParams& P = prob.params();
  std::vector<double> s{0.0};
  for (std::size_t i = 1; i < cut.size(); ++i) s.push_back(s.back() + (cut[i] - cut[i - 1]).norm());
  const double len = s.back();
  if (!(len > 1e-6)) return false;
  const double w_up = climb_limit_of(prob), w_down = std::max(0.1, -P.w_min);
  const double acc = std::max(0.05, 0.8 * std::min(P.accel_max.x(), P.accel_max.y()));
  const int n = 8 * prob.num_coefficients();
  std::vector<Eigen::Vector3d>& p = *p_out;
  std::vector<double>& t = *t_out;
  p.assign(n + 1, Eigen::Vector3d::Zero());
  t.assign(n + 1, 0.0);
  std::vector<double> cap(n + 1), v(n + 1);
  std::size_t seg = 0;
  for (int i = 0; i <= n; ++i) {
    const double si = len * i / n;
    while (seg + 2 < cut.size() && s[seg + 1] < si) ++seg;
    const double ds = s[seg + 1] - s[seg];
    const double f = ds > 0.0 ? std::clamp((si - s[seg]) / ds, 0.0, 1.0) : 0.0;
    p[i] = cut[seg] + f * (cut[seg + 1] - cut[seg]);
    const Eigen::Vector3d d = cut[seg + 1] - cut[seg];
    double c = V;
    if (ds > 0.0) {
      const double sin_climb = d.z() / ds;
      if (sin_climb > 1e-9) c = std::min(c, w_up / sin_climb);
      if (sin_climb < -1e-9) c = std::min(c, w_down / -sin_climb);
    }
    cap[i] = c;
  }
  const double step = len / n;
  v[0] = std::min(in.v0_G.norm(), cap[0]);
  for (int i = 1; i <= n; ++i)
    v[i] = std::min(cap[i], std::sqrt(v[i - 1] * v[i - 1] + 2 * acc * step));
  if (in.terminal_rest) {
    v[n] = 0.0;
    for (int i = n - 1; i >= 1; --i)
      v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2 * acc * step));
  }
  for (int i = 1; i <= n; ++i) {
    const double vm = 0.5 * (v[i - 1] + v[i]);
    t[i] = t[i - 1] + step / std::max(vm, 0.05);
  }
  return true;
}

}  // namespace

std::vector<double> timed_path_guess(const HorizonProblem& prob,
                                     const std::vector<Eigen::Vector3d>& path_W, double speed) {
  const HorizonInput& in = prob.input();
  const HorizonParams& P = prob.params();
  if (path_W.empty()) return {};
  // Polyline in G from the current position through the path points ahead of it.
  std::vector<Eigen::Vector3d> poly{in.p0_G};
  for (const Eigen::Vector3d& q : path_W) {
    const Eigen::Vector3d g = in.frame.to_guidance(q);
    if (g.x() > poly.back().x() + 1e-6) poly.push_back(g);
  }
  if (poly.size() < 2) return {};
  std::vector<Eigen::Vector3d> cut{poly[0]};
  bool reached = false;
  for (std::size_t i = 1; i < poly.size() && !reached; ++i) {
    if (poly[i].x() >= in.x_final_G) {
      const double f = (in.x_final_G - poly[i - 1].x()) / (poly[i].x() - poly[i - 1].x());
      cut.push_back(poly[i - 1] + f * (poly[i] - poly[i - 1]));
      reached = true;
    } else {
      cut.push_back(poly[i]);
    }
  }
  if (!reached) return {};
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  if (!time_polyline(prob, cut, speed > 0.0 ? speed : cruise_speed(P), &t, &p)) return {};
  if (t.back() < P.t_f_min || t.back() > P.t_f_max) return {};
  return prob.guess_from_samples(t, p);
}

std::vector<double> lifted_guess(const HorizonProblem& prob, double margin) {
  const HorizonInput& in = prob.input();
  const HorizonParams& P = prob.params();
  if (!in.map) return prob.straight_guess();
  const double cruise = cruise_speed(P);
  const double dist = std::abs(in.x_final_G - in.p0_G.x());
  const bool rest = in.terminal_rest;
  const int n = 8 * prob.num_coefficients();
  const Eigen::Vector3d end(in.x_final_G, rest ? in.y_final_G : in.p0_G.y(), in.p0_G.z());
  std::vector<Eigen::Vector3d> p(n + 1);
  bool raised = false;
  for (int j = 0; j <= n; ++j) {
    const double s = static_cast<double>(j) / n;
    p[j] = in.p0_G + s * (end - in.p0_G);
    const double h = in.map->sample(in.frame.to_world(p[j]).x(), in.frame.to_world(p[j]).y()).h;
    if (std::isfinite(h) && j > 0 && h + P.clearance + margin > p[j].z()) {
      p[j].z() = h + P.clearance + margin;
      raised = true;
    }
  }
  if (!raised) return prob.straight_guess();
  // Climbs start early (backward sweep) and descents are gentle (forward sweep) over the nominal
  // time per sample at the cruise speed; the start stays at the current height. The raised line
  // is then timed like the global path (time_polyline): where the start is below the raised
  // height it first climbs at the rate limit with little horizontal progress, instead of
  // jumping to it between two samples.
  const double dt0 = dist / cruise / n;
  const double w_up = climb_limit_of(prob), w_down = std::max(0.1, -P.w_min);
  for (int j = n - 1; j >= 1; --j) p[j].z() = std::max(p[j].z(), p[j + 1].z() - w_up * dt0);
  for (int j = 1; j <= n; ++j) p[j].z() = std::max(p[j].z(), p[j - 1].z() - w_down * dt0);
  std::vector<double> t;
  std::vector<Eigen::Vector3d> q;
  if (!time_polyline(prob, p, cruise, &t, &q)) return prob.straight_guess();
  const double T = std::clamp(t.back(), P.t_f_min, P.t_f_max);
  const double scale = T / t.back();
  for (double& tj : t) tj *= scale;
  return prob.guess_from_samples(t, q);
}

}  // namespace ofn::intoptoa
