// solve_time_optimal: the multi-phase time-optimal problem of Eq. 68-78.
#include <algorithm>
#include <cmath>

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

namespace {

void add_limits(MultiPhaseOcp& ocp, int ph, const Limits& lim) {
  ocp.add_path_rows(
      ph, [](const Q& q) { return q[kU]; }, 0.0, lim.u_max);
  if (!(lim.v_min == 0.0 && lim.v_max == 0.0)) {
    ocp.add_path_rows(
        ph, [](const Q& q) { return q[kV]; }, lim.v_min, lim.v_max);
  }
  if (!(lim.w_min == 0.0 && lim.w_max == 0.0)) {
    ocp.add_path_rows(
        ph, [](const Q& q) { return q[kW]; }, lim.w_min, lim.w_max);
  }
  const auto am = lim.accel_max;
  ocp.add_path_rows(
      ph,
      [am](const Q& q) {
        return sq(q[kAx] * Hq(1.0 / am[0])) + sq(q[kAy] * Hq(1.0 / am[1])) +
               sq(q[kAz] * Hq(1.0 / am[2]));
      },
      -1e20, 1.0);
  if (lim.limit_command_accel && lim.lag_tau > 0.0) {
    const double tau = lim.lag_tau;
    ocp.add_path_rows(
        ph,
        [am, tau](const Q& q) {
          Hq s(0.0);
          for (int d = 0; d < 3; ++d) {
            s = s + sq((q[kAx + d] + Hq(tau) * q[kJx + d]) * Hq(1.0 / am[d]));
          }
          return s;
        },
        -1e20, 1.0);
  }
  if (lim.speed_max > 0.0) {
    ocp.add_path_rows(
        ph, [](const Q& q) { return sq(q[kU]) + sq(q[kV]) + sq(q[kW]); }, -1e20,
        lim.speed_max * lim.speed_max);
  }
}

RowFn qrow(int i) {
  return [i](const Q& q) { return q[i]; };
}

double smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3.0 - 2.0 * s);
}

}  // namespace

Solution solve_time_optimal(const FreeStart& start, const std::vector<EndCondition>& ends,
                            const std::vector<PNormObstacle>& obstacles, const Limits& lim,
                            const Discretisation& disc, const intoptoa::SolverOptions& opt,
                            double p_norm, double t_guess,
                            const std::array<double, 9>* start_state) {
  const int K = static_cast<int>(ends.size());
  std::vector<PhaseSpec> specs(K);
  for (auto& s : specs) {
    s.spline = disc.spline;
    s.nodes = disc.nodes;
  }
  MultiPhaseOcp ocp(specs);
  // A zero speed band makes the output constant (pure vertical or pure horizontal avoidance):
  // its coefficients are fixed and its rows left out.
  const bool fixed[3] = {false, lim.v_min == 0.0 && lim.v_max == 0.0,
                         lim.w_min == 0.0 && lim.w_max == 0.0};
  auto row = [&](int k, int node, int i, double lo, double hi) {
    if (i < 9 && fixed[i % 3]) return;
    ocp.add_row(k, node, qrow(i), lo, hi);
  };
  const double y_init = start_state ? (*start_state)[kY] : start.y;
  const double z_init = start_state ? (*start_state)[kZ] : start.z;
  for (int k = 0; k < K; ++k) {
    if (fixed[1]) ocp.fix_output(k, 1, y_init);
    if (fixed[2]) ocp.fix_output(k, 2, z_init);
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
    for (int d = 0; d < 3; ++d) row(0, 0, kAx + d, 0.0, 0.0);
  }
  for (int k = 0; k < K; ++k) {
    add_limits(ocp, k, lim);
    for (const PNormObstacle& o : obstacles) {
      ocp.add_path_rows(
          k,
          [o, p_norm](const Q& q) {
            const Hq s = pow(sq((q[kX] - Hq(o.x)) * Hq(1.0 / o.a)), 0.5 * p_norm) +
                         pow(sq((q[kY] - Hq(o.y)) * Hq(1.0 / o.b)), 0.5 * p_norm) +
                         pow(sq(q[kZ] * Hq(1.0 / o.c)), 0.5 * p_norm);
            return pow(s, 1.0 / p_norm) - Hq(1.0);
          },
          0.0, 1e20);
    }
    const EndCondition& e = ends[k];
    row(k, -1, kX, e.x, e.x);
    if (e.layer != nullptr) {
      const ManifoldLayer* L = e.layer;
      ocp.add_row(
          k, -1,
          [L](const Q& q) {
            const Eval1d m = L->shape(q[kY].v);
            return q[kZ] - compose(q[kY], m.f, m.df, m.d2f);
          },
          0.0, 1e20);
    } else {
      row(k, -1, kY, e.y, e.y);
      row(k, -1, kZ, e.z, e.z);
    }
    if (e.level) {
      row(k, -1, kV, 0.0, 0.0);
      row(k, -1, kW, 0.0, 0.0);
      for (int d = 0; d < 3; ++d) row(k, -1, kAx + d, 0.0, 0.0);
    }
    if (k + 1 < K) {
      for (int i = 0; i < 9; ++i) {
        if (!fixed[i % 3]) ocp.add_link(k, -1, k + 1, 0, i);
      }
    }
  }
  // Start point: straight in x at the initial speed, smooth steps in y and z.
  const double u0 = start_state ? std::max((*start_state)[kU], 0.5) : std::max(start.speed, 0.5);
  double y0 = start_state ? (*start_state)[kY] : start.y;
  double z0 = start_state ? (*start_state)[kZ] : start.z;
  std::vector<std::array<double, 3>> from(K), to(K);
  std::vector<double> dur(K);
  double total = 0.0;
  double x_prev = start_state ? (*start_state)[kX] : 0.0;
  for (int k = 0; k < K; ++k) {
    const EndCondition& e = ends[k];
    double ye = e.layer ? y0 : e.y;
    double ze = e.layer ? std::max(z0, e.layer->shape(y0).f + 1.0) : e.z;
    const double climb =
        (fixed[2] ? 0.0
                  : bang_coast_bang_time(ze - z0, lim.accel_max[2], lim.accel_max[2], lim.w_max)) +
        (fixed[1] ? 0.0
                  : bang_coast_bang_time(ye - y0, lim.accel_max[1], lim.accel_max[1],
                                         std::max(lim.v_max, -lim.v_min)));
    double T = std::max({climb * 1.3, 1.0, k == 0 ? t_guess / K : 0.0});
    if (k == 0 && start_state == nullptr) {
      x_prev = start.x_free ? std::clamp(e.x - u0 * T, start.x_min, start.x_max) : start.x_min;
    }
    T = std::max(T, (e.x - x_prev) / std::max(lim.u_max, u0));
    T = std::max(T, 0.5);
    from[k] = {x_prev, y0, z0};
    to[k] = {e.x, ye, ze};
    dur[k] = T;
    total += T;
    x_prev = e.x;
    y0 = ye;
    z0 = ze;
  }
  auto path = [&](int k, double tau) {
    const auto& a = from[k];
    const auto& b = to[k];
    std::array<double, 3> p{a[0] + (b[0] - a[0]) * tau, a[1] + (b[1] - a[1]) * smoothstep(tau),
                            a[2] + (b[2] - a[2]) * smoothstep(tau)};
    for (const PNormObstacle& o : obstacles) {
      if (std::abs(p[0] - o.x) < 1.5 * o.a && std::abs(p[1] - o.y) < o.b) {
        p[2] = std::max(p[2], 1.1 * o.c);
      }
    }
    return p;
  };
  const std::vector<double> x0 = ocp.guess(path, dur);
  intoptoa::IpoptSolver solver(opt);
  const intoptoa::SolveResult r = solver.solve(ocp, x0);
  Solution sol;
  sol.ok = r.usable();
  sol.status = intoptoa::to_string(r.status);
  sol.iterations = r.iterations;
  sol.cpu_s = r.cpu_time_s;
  sol.max_violation = r.constraint_violation;
  if (r.x.empty()) return sol;
  double t0 = 0.0;
  for (int k = 0; k < K; ++k) {
    const double T = r.x[ocp.t_index(k)];
    sol.phase_t.push_back(T);
    const int n = 200;
    for (int j = 0; j <= n; ++j) {
      if (k > 0 && j == 0) continue;
      const double tau = static_cast<double>(j) / n;
      const auto q = ocp.quantities(r.x.data(), k, tau);
      std::array<double, 14> s{};
      s[0] = t0 + tau * T;
      for (int i = 0; i < kQ; ++i) s[1 + i] = q[i];
      sol.samples.push_back(s);
    }
    t0 += T;
  }
  sol.t_f = t0;
  return sol;
}

}  // namespace ofn::studies
