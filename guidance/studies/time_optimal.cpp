// solve_time_optimal: the multi-phase time-optimal problem of Eq. 68-78.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "guidance/studies/studies.h"

namespace ofn::studies {

double bang_coast_bang_time(double dz, double a_up, double a_down, double w_max) {
  dz = std::abs(dz);
  if (dz == 0.0) return 0.0;
  if (!(w_max > 0.0 && a_up > 0.0 && a_down > 0.0)) return HUGE_VAL;
  const double d_full = 0.5 * w_max * w_max * (1.0 / a_up + 1.0 / a_down);
  if (dz >= d_full) return w_max / a_up + w_max / a_down + (dz - d_full) / w_max;
  const double w_peak = std::sqrt(2.0 * dz * a_up * a_down / (a_up + a_down));
  return w_peak / a_up + w_peak / a_down;
}

double pnorm_value(const PNormObstacle& o, double p, double x, double y, double z) {
  const double s = std::pow(std::abs((x - o.x) / o.a), p) + std::pow(std::abs((y - o.y) / o.b), p) +
                   std::pow(std::abs(z / o.c), p);
  return std::pow(s, 1.0 / p) - 1.0;
}

const char* to_string(Transcription t) {
  return t == Transcription::kPhases ? "phases" : "thesis_basis";
}

namespace {

bool lagged_command(const Limits& lim) {
  return lim.limit_command_accel && lim.lag_tau > 0.0;
}

}  // namespace

int phases_per_segment(const Discretisation& d, const Limits& lim) {
  if (d.transcription == Transcription::kThesisBasis) return 1;
  if (d.phases > 0) return d.phases;
  return lagged_command(lim) ? 9 : 3;
}

int nodes_per_phase(const Discretisation& d, const Limits& lim, bool obstacles) {
  if (d.transcription == Transcription::kThesisBasis) return d.nodes;
  if (d.phase_nodes > 0) return d.phase_nodes;
  // The limits of Eq. 75-76 (and Eq. 75 on the lagged command) are on the control points; nodes
  // carry the Eq. 77 obstacle rows and the end conditions.
  if (!obstacles) return 2;
  return std::max(2, 40 / phases_per_segment(d, lim));
}

intoptoa::BSplineSpec phase_spline(const Discretisation& d, const Limits& lim) {
  intoptoa::BSplineSpec s = d.phase_spline;
  if (s.intervals <= 0) s.intervals = lagged_command(lim) ? 2 : 1;
  return s;
}

namespace {

// Where the path rows of Eq. 75-76 are imposed. At collocation nodes (the thesis basis): node 0
// of the first phase is fixed by the start, and node 0 of a later phase repeats the previous
// phase's last node in every linked quantity, so only rows on quantities that may jump there are
// repeated. On the control points (the phases): the bounds then hold along the whole curve.
struct RowPlacement {
  bool hull = false;  // velocity and acceleration rows on the control points
  int kin = 1;        // first node of the position and velocity rows
  int acc = 1;        // first node of the rows on the acceleration
  int cmd = 1;        // first node of the rows on the command a + tau da/dt (always at nodes)
};

void add_limits(MultiPhaseOcp& ocp, int ph, const Limits& lim, const RowPlacement& at) {
  auto rows = [&](const RowFn& f, double lo, double hi, int deriv, int first) {
    if (at.hull) {
      ocp.add_hull_rows(ph, f, lo, hi, deriv);
    } else {
      ocp.add_path_rows(ph, f, lo, hi, first);
    }
  };
  rows([](const Q& q) { return q[kU]; }, 0.0, lim.u_max, 1, at.kin);
  if (!(lim.v_min == 0.0 && lim.v_max == 0.0)) {
    rows([](const Q& q) { return q[kV]; }, lim.v_min, lim.v_max, 1, at.kin);
  }
  if (!(lim.w_min == 0.0 && lim.w_max == 0.0)) {
    rows([](const Q& q) { return q[kW]; }, lim.w_min, lim.w_max, 1, at.kin);
  }
  const auto am = lim.accel_max;
  rows(
      [am](const Q& q) {
        return sq(q[kAx] * Hq(1.0 / am[0])) + sq(q[kAy] * Hq(1.0 / am[1])) +
               sq(q[kAz] * Hq(1.0 / am[2]));
      },
      -1e20, 1.0, 2, at.acc);
  if (lim.limit_command_accel && lim.lag_tau > 0.0) {
    const double tau = lim.lag_tau;
    const RowFn f = [am, tau](const Q& q) {
      Hq s(0.0);
      for (int d = 0; d < 3; ++d) {
        s = s + sq((q[kAx + d] + Hq(tau) * q[kJx + d]) * Hq(1.0 / am[d]));
      }
      return s;
    };
    if (at.hull) {
      ocp.add_command_hull_rows(ph, f, -1e20, 1.0);
    } else {
      ocp.add_path_rows(ph, f, -1e20, 1.0, at.cmd);
    }
  }
  if (lim.speed_max > 0.0) {
    rows([](const Q& q) { return sq(q[kU]) + sq(q[kV]) + sq(q[kW]); }, -1e20,
         lim.speed_max * lim.speed_max, 1, at.kin);
  }
}

RowFn qrow(int i) {
  return [i](const Q& q) { return q[i]; };
}

double smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

// The start point of one axis of a segment: a rest-to-rest step flown with the command
// structure the phases are laid out for, so that its switches fall on the phase boundaries:
//   P = 3, no lag: +A, coast, -A (the closed form);
//   P = 9, lagged command: +A (three phases, 1 : 3 : 9), -A, coast, -A (three), +A, with the
//   switching times of the long-arc limit (t1 = t_a + tau ln 2, t2 = tau ln 2, coast shortened
//   by 2 tau ln 2) and the position of the lagged model under that command.
// Other layouts: equal phases and a smooth step.
class StepGuess {
 public:
  StepGuess() = default;
  StepGuess(double dz, double A, double w_max, double tau, int P) : P_(P) {
    dz = std::abs(dz);
    if (dz == 0.0 || !(A > 0.0 && w_max > 0.0)) return;
    double ta, tc;
    if (dz >= w_max * w_max / A) {
      ta = w_max / A;
      tc = (dz - w_max * w_max / A) / w_max;
    } else {
      ta = std::sqrt(dz / A);
      tc = 0.0;
    }
    if (P == 3 && tau == 0.0) {
      arcs_ = {ta, tc, ta};
      cmd_ = {1.0, 0.0, -1.0};
    } else if (P == 9 && tau > 0.0) {
      const double l2 = tau * std::log(2.0), t1 = ta + l2;
      const double coast = std::max(tc - 2.0 * l2, 0.0);
      arcs_ = {t1 / 13, 3 * t1 / 13, 9 * t1 / 13, l2, coast, t1 / 13, 3 * t1 / 13, 9 * t1 / 13, l2};
      cmd_ = {1, 1, 1, -1, 0, -1, -1, -1, 1};
    } else {
      return;
    }
    tau_ = tau;
    ok_ = true;
    double z = 0, w = 0, a = 0;
    for (int i = 0; i < P; ++i) {
      start_.push_back({z, w, a});
      step(z, w, a, cmd_[i], arcs_[i]);
    }
    end_ = z;
    if (!(end_ > 0.0)) ok_ = false;
  }
  bool ok() const { return ok_; }
  /// Natural duration (0 if not ok).
  double duration() const {
    double t = 0.0;
    for (double d : arcs_) t += d;
    return ok_ ? t : 0.0;
  }
  /// Fractions of the duration per phase.
  std::vector<double> fractions() const {
    std::vector<double> f(P_, 1.0 / P_);
    if (!ok_) return f;
    const double T = duration();
    for (int i = 0; i < P_; ++i) f[i] = arcs_[i] / T;
    return f;
  }
  /// Normalised position at the fraction s of the duration.
  double operator()(double s) const {
    s = std::clamp(s, 0.0, 1.0);
    if (!ok_) return smoothstep(s);
    double t = s * duration();
    for (int i = 0; i < P_; ++i) {
      if (t <= arcs_[i] || i == P_ - 1) {
        auto [z, w, a] = start_[i];
        step(z, w, a, cmd_[i], std::min(t, arcs_[i]));
        return z / end_;
      }
      t -= arcs_[i];
    }
    return 1.0;
  }

 private:
  // Constant command c (in units of A = 1) for d seconds: double integrator, or Eq. 71.
  void step(double& z, double& w, double& a, double c, double d) const {
    if (tau_ == 0.0) {
      z += w * d + 0.5 * c * d * d;
      w += c * d;
      a = c;
      return;
    }
    const double e = std::exp(-d / tau_), da = a - c;
    z += w * d + 0.5 * c * d * d + da * tau_ * (d - tau_ * (1.0 - e));
    w += c * d + da * tau_ * (1.0 - e);
    a = c + da * e;
  }
  int P_ = 1;
  bool ok_ = false;
  double tau_ = 0.0, end_ = 1.0;
  std::vector<double> arcs_, cmd_;
  std::vector<std::array<double, 3>> start_;
};

}  // namespace

TimeOptimalNlp build_time_optimal(const FreeStart& start, const std::vector<EndCondition>& ends,
                                  const std::vector<PNormObstacle>& obstacles, const Limits& lim,
                                  const Discretisation& disc, double p_norm, double t_guess,
                                  const std::array<double, 9>* start_state) {
  const int K = static_cast<int>(ends.size());
  const bool thesis = disc.transcription == Transcription::kThesisBasis;
  const int P = phases_per_segment(disc, lim);
  const int nodes = nodes_per_phase(disc, lim, !obstacles.empty());
  // Quantities joined between phases: all nine for the thesis basis; position and velocity
  // (and the acceleration when the lag makes it a state) for the phases.
  const bool link_acc = thesis || lagged_command(lim);
  const int n_link = link_acc ? 9 : 6;
  std::vector<PhaseSpec> specs(K * P);
  for (auto& s : specs) {
    s.spline = thesis ? disc.spline : phase_spline(disc, lim);
    s.nodes = nodes;
    if (!thesis) s.t_min = disc.phase_t_min;
  }
  TimeOptimalNlp out;
  out.ocp = std::make_unique<MultiPhaseOcp>(specs);
  out.segments = K;
  out.phases_per_segment = P;
  out.nodes_per_phase = nodes;
  out.thesis = thesis;
  MultiPhaseOcp& ocp = *out.ocp;
  auto ph = [P](int k, int j) { return k * P + j; };
  // A zero speed band makes the output constant (pure vertical or pure horizontal avoidance):
  // its coefficients are fixed and its rows left out.
  const bool fixed[3] = {false, lim.v_min == 0.0 && lim.v_max == 0.0,
                         lim.w_min == 0.0 && lim.w_max == 0.0};
  auto row = [&](int phase, int node, int i, double lo, double hi) {
    if (i < 9 && fixed[i % 3]) return;
    ocp.add_row(phase, node, qrow(i), lo, hi);
  };
  const double y_init = start_state ? (*start_state)[kY] : start.y;
  const double z_init = start_state ? (*start_state)[kZ] : start.z;
  for (int p = 0; p < K * P; ++p) {
    if (fixed[1]) ocp.fix_output(p, 1, y_init);
    if (fixed[2]) ocp.fix_output(p, 2, z_init);
  }
  // Start (Eq. 72) or a given state.
  if (start_state != nullptr) {
    for (int i = 0; i < 9; ++i) row(0, 0, i, (*start_state)[i], (*start_state)[i]);
  } else {
    row(0, 0, kX, start.x_min, start.x_free ? start.x_max : start.x_min);
    row(0, 0, kY, start.y, start.y);
    row(0, 0, kZ, start.z, start.z);
    row(0, 0, kU, start.speed, start.speed);
    row(0, 0, kV, 0.0, 0.0);
    row(0, 0, kW, 0.0, 0.0);
    // Without the lag the acceleration is the control and may jump: a(0) = 0 then holds at the
    // instant 0 and is not a row of the phases (the thesis basis, C^(s-1), keeps it).
    if (link_acc) {
      for (int d = 0; d < 3; ++d) row(0, 0, kAx + d, 0.0, 0.0);
    }
  }
  auto link = [&](int p) {
    for (int i = 0; i < n_link; ++i) {
      if (!fixed[i % 3]) ocp.add_link(p, -1, p + 1, 0, i);
    }
  };
  for (int k = 0; k < K; ++k) {
    for (int j = 0; j < P; ++j) {
      const int p = ph(k, j);
      RowPlacement at;
      if (!thesis) {
        at.hull = true;
        at.cmd = 0;  // the jerk may jump at every phase boundary (and is free at the start)
      }
      add_limits(ocp, p, lim, at);
      for (const PNormObstacle& o : obstacles) {
        ocp.add_path_rows(
            p,
            [o, p_norm](const Q& q) {
              const Hq s = pow(sq((q[kX] - Hq(o.x)) * Hq(1.0 / o.a)), 0.5 * p_norm) +
                           pow(sq((q[kY] - Hq(o.y)) * Hq(1.0 / o.b)), 0.5 * p_norm) +
                           pow(sq(q[kZ] * Hq(1.0 / o.c)), 0.5 * p_norm);
              return pow(s, 1.0 / p_norm) - Hq(1.0);
            },
            0.0, 1e20);
      }
      if (j + 1 < P) link(p);
    }
    const int last = ph(k, P - 1);
    const EndCondition& e = ends[k];
    row(last, -1, kX, e.x, e.x);
    if (e.layer != nullptr) {
      const ManifoldLayer* L = e.layer;
      ocp.add_row(
          last, -1,
          [L](const Q& q) {
            const Eval1d m = L->shape(q[kY].v);
            return q[kZ] - compose(q[kY], m.f, m.df, m.d2f);
          },
          0.0, 1e20);
    } else {
      row(last, -1, kY, e.y, e.y);
      row(last, -1, kZ, e.z, e.z);
    }
    if (e.level) {
      row(last, -1, kV, 0.0, 0.0);
      row(last, -1, kW, 0.0, 0.0);
      if (link_acc) {
        for (int d = 0; d < 3; ++d) row(last, -1, kAx + d, 0.0, 0.0);
      }
    }
    if (k + 1 < K) link(last);
  }
  // Start point: straight in x at the initial speed, steps in y and z: smooth ones for the
  // thesis basis, the phases' own command structure for the phases (StepGuess).
  const double u0 = start_state ? std::max((*start_state)[kU], 0.5) : std::max(start.speed, 0.5);
  double y0 = start_state ? (*start_state)[kY] : start.y;
  double z0 = start_state ? (*start_state)[kZ] : start.z;
  std::vector<std::array<double, 3>> from(K), to(K);
  std::vector<double> dur(K * P);
  std::vector<std::vector<double>> frac(K);
  std::vector<std::array<StepGuess, 3>> shape(K);
  const double tau_guess = lagged_command(lim) ? lim.lag_tau : 0.0;
  double x_prev = start_state ? (*start_state)[kX] : 0.0;
  for (int k = 0; k < K; ++k) {
    const EndCondition& e = ends[k];
    double ye = e.layer ? y0 : e.y;
    double ze = e.layer ? std::max(z0, e.layer->shape(y0).f + 1.0) : e.z;
    double T;
    if (thesis) {
      const double climb =
          (fixed[2]
               ? 0.0
               : bang_coast_bang_time(ze - z0, lim.accel_max[2], lim.accel_max[2], lim.w_max)) +
          (fixed[1] ? 0.0
                    : bang_coast_bang_time(ye - y0, lim.accel_max[1], lim.accel_max[1],
                                           std::max(lim.v_max, -lim.v_min)));
      T = std::max({climb * 1.3, 1.0, k == 0 ? t_guess / K : 0.0});
      frac[k] = {1.0};
    } else {
      if (!fixed[2]) shape[k][2] = StepGuess(ze - z0, lim.accel_max[2], lim.w_max, tau_guess, P);
      if (!fixed[1]) {
        shape[k][1] =
            StepGuess(ye - y0, lim.accel_max[1], std::max(lim.v_max, -lim.v_min), tau_guess, P);
      }
      const StepGuess& lead =
          shape[k][2].duration() >= shape[k][1].duration() ? shape[k][2] : shape[k][1];
      frac[k] = lead.fractions();
      T = std::max({lead.duration(), 1.0, k == 0 ? t_guess / K : 0.0});
    }
    if (k == 0 && start_state == nullptr) {
      x_prev = start.x_free ? std::clamp(e.x - u0 * T, start.x_min, start.x_max) : start.x_min;
    }
    T = std::max(T, (e.x - x_prev) / std::max(lim.u_max, u0));
    T = std::max(T, 0.5);
    from[k] = {x_prev, y0, z0};
    to[k] = {e.x, ye, ze};
    for (int j = 0; j < P; ++j) {
      dur[ph(k, j)] = std::max(T * frac[k][j], thesis ? 0.0 : 1.5 * disc.phase_t_min);
    }
    x_prev = e.x;
    y0 = ye;
    z0 = ze;
  }
  auto path = [&](int p, double tau) {
    const int k = p / P, j = p % P;
    double s = 0.0;
    for (int i = 0; i < j; ++i) s += frac[k][i];
    s += tau * frac[k][j];
    const auto& a = from[k];
    const auto& b = to[k];
    const double sy = thesis ? smoothstep(s) : shape[k][1](s);
    const double sz = thesis ? smoothstep(s) : shape[k][2](s);
    std::array<double, 3> pt{a[0] + (b[0] - a[0]) * s, a[1] + (b[1] - a[1]) * sy,
                             a[2] + (b[2] - a[2]) * sz};
    for (const PNormObstacle& o : obstacles) {
      if (std::abs(pt[0] - o.x) < 1.5 * o.a && std::abs(pt[1] - o.y) < o.b) {
        pt[2] = std::max(pt[2], 1.1 * o.c);
      }
    }
    return pt;
  };
  out.x0 = ocp.guess(path, dur);
  return out;
}

Solution solve_built(const TimeOptimalNlp& nlp, const intoptoa::SolverOptions& opt,
                     const std::vector<double>* x0) {
  const MultiPhaseOcp& ocp = *nlp.ocp;
  const int K = nlp.segments, P = nlp.phases_per_segment;
  intoptoa::IpoptSolver solver(opt);
  const intoptoa::SolveResult r = solver.solve(ocp, x0 ? *x0 : nlp.x0);
  Solution sol;
  sol.ok = r.usable();
  sol.status = intoptoa::to_string(r.status);
  sol.iterations = r.iterations;
  sol.cpu_s = r.cpu_time_s;
  sol.max_violation = r.constraint_violation;
  sol.nodes = K * P * nlp.nodes_per_phase;
  sol.variables = ocp.num_variables();
  if (!nlp.thesis) {
    for (int p = 0; p < K * P; ++p)
      sol.hull_points += ocp.hull_points(p, 1) + ocp.hull_points(p, 2);
  }
  sol.x = r.x;
  if (r.x.empty()) return sol;
  double t0 = 0.0;
  const int n = std::max(8, 200 / P);
  for (int p = 0; p < K * P; ++p) {
    const double T = r.x[ocp.t_index(p)];
    sol.phase_t.push_back(T);
    for (int j = 0; j <= n; ++j) {
      if (p > 0 && j == 0) continue;
      const double tau = static_cast<double>(j) / n;
      const auto q = ocp.quantities(r.x.data(), p, tau);
      std::array<double, 14> smp{};
      smp[0] = t0 + tau * T;
      for (int i = 0; i < kQ; ++i) smp[1 + i] = q[i];
      sol.samples.push_back(smp);
    }
    t0 += T;
  }
  sol.t_f = t0;
  return sol;
}

Solution solve_time_optimal(const FreeStart& start, const std::vector<EndCondition>& ends,
                            const std::vector<PNormObstacle>& obstacles, const Limits& lim,
                            const Discretisation& disc, const intoptoa::SolverOptions& opt,
                            double p_norm, double t_guess,
                            const std::array<double, 9>* start_state) {
  const TimeOptimalNlp nlp =
      build_time_optimal(start, ends, obstacles, lim, disc, p_norm, t_guess, start_state);
  return solve_with_retry(nlp, opt);
}

std::array<double, kQ> trajectory_at(const TimeOptimalNlp& nlp, const std::vector<double>& x,
                                     double t) {
  const int n = nlp.ocp->num_phases();
  for (int p = 0; p < n; ++p) {
    const double T = x[nlp.ocp->t_index(p)];
    if (t <= T || p == n - 1) {
      const double tau = T > 0.0 ? std::clamp(t / T, 0.0, 1.0) : 1.0;
      return nlp.ocp->quantities(x.data(), p, tau);
    }
    t -= T;
  }
  return {};
}

intoptoa::SolverOptions chapter3_solver_options() {
  intoptoa::SolverOptions o;
  o.tol = 1e-8;
  o.acceptable_tol = 1e-4;
  o.acceptable_iter = 15;
  o.constr_viol_tol = 1e-6;
  o.max_iter = 3000;
  o.mu_strategy = "adaptive";
  tie_acceptable_violation(o);
  return o;
}

void tie_acceptable_violation(intoptoa::SolverOptions& o) {
  const std::string key = "acceptable_constr_viol_tol";
  std::erase_if(o.extra, [&](const auto& kv) { return kv.first == key; });
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", o.constr_viol_tol);
  o.extra.emplace_back(key, text);
}

Solution solve_with_retry(const TimeOptimalNlp& nlp, const intoptoa::SolverOptions& opt) {
  // Retries from the same start: with the start pushed less far into the bounds (bound_push,
  // bound_frac 1e-5), then with the monotone barrier update. Measured on the lagged Fig. 12
  // climbs (docs/studies.md): each converges on some climbs where the others do not.
  Solution first = solve_built(nlp, opt);
  if (first.ok) return first;
  int iterations = first.iterations;
  double cpu = first.cpu_s;
  for (int attempt = 2; attempt <= 3; ++attempt) {
    intoptoa::SolverOptions o = opt;
    if (attempt == 2) {
      o.bound_push = 1e-5;
    } else {
      if (opt.mu_strategy == "monotone") break;
      o.mu_strategy = "monotone";
    }
    Solution s = solve_built(nlp, o);
    iterations += s.iterations;
    cpu += s.cpu_s;
    s.attempts = attempt;
    s.iterations = iterations;
    s.cpu_s = cpu;
    if (s.ok) return s;
    first.attempts = attempt;
  }
  first.iterations = iterations;
  first.cpu_s = cpu;
  return first;
}

}  // namespace ofn::studies
