#include "guidance/studies/reference.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "guidance/intoptoa/hyperdual.h"
#include "guidance/intoptoa/nlp.h"
#include "guidance/studies/studies.h"

namespace ofn::studies {

using intoptoa::HD;

namespace {

// State (z, w, a) after s seconds at constant command c from (z0, w0, a0), Eq. 69-71 in 1-D.
struct Za {
  double z = 0.0, w = 0.0, a = 0.0;
};
Za arc(const Za& x, double c, double s, double tau) {
  const double e = std::exp(-s / tau), d = x.a - c;
  return {x.z + x.w * s + 0.5 * c * s * s + d * tau * (s - tau * (1.0 - e)),
          x.w + c * s + d * tau * (1.0 - e), c + d * e};
}

}  // namespace

ShootingResult lag_climb_shooting(const ClimbProblem& c) {
  ShootingResult r;
  const double A = c.accel, tau = c.tau;
  if (!(tau > 0.0 && A > 0.0 && c.w_max > 0.0 && c.dz > 0.0)) {
    r.detail = "needs tau > 0, accel > 0, w_max > 0, dz > 0";
    return r;
  }
  // +A for t1, then -A until a = 0 (t2 = tau ln(2 - e^(-t1/tau))): w at that instant rises
  // monotonically with t1; bisect for w = w_max.
  auto t2_of = [&](double t1) { return tau * std::log(2.0 - std::exp(-t1 / tau)); };
  auto w_end = [&](double t1) {
    const Za x1 = arc({}, A, t1, tau);
    return arc(x1, -A, t2_of(t1), tau).w;
  };
  double lo = 0.0, hi = c.w_max / A + tau;
  while (w_end(hi) < c.w_max) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (w_end(mid) < c.w_max ? lo : hi) = mid;
  }
  const double t1 = 0.5 * (lo + hi), t2 = t2_of(t1);
  // Down from (w_max, a = 0): -A for t1, +A for t2 ends at w = 0, a = 0 (the mirror image).
  Za x = arc(arc({}, A, t1, tau), -A, t2, tau);
  const double z_up = x.z;
  Za y = arc(arc({0.0, c.w_max, 0.0}, -A, t1, tau), A, t2, tau);
  const double coast = (c.dz - z_up - y.z) / c.w_max;
  if (coast < 0.0) {
    r.detail = "the climb is too short to reach w_max (no coast arc): not covered";
    return r;
  }
  r.arcs = {t1, t2, coast, t1, t2};
  // Propagate all five arcs from rest and measure the end conditions.
  Za e{};
  const double cmd[5] = {A, -A, 0.0, -A, A};
  for (int k = 0; k < 5; ++k) {
    if (k == 2) {
      e = {e.z + e.w * coast, e.w, e.a};  // coast at w_max with a = 0 (and a_c = 0)
    } else {
      e = arc(e, cmd[k], r.arcs[k], tau);
    }
  }
  r.end_residual =
      std::max({std::abs(e.w) / c.w_max, std::abs(e.a) / A, std::abs(e.z - c.dz) / c.dz,
                std::abs(x.w - c.w_max) / c.w_max, std::abs(x.a) / A});
  r.t_f = t1 + t2 + coast + t1 + t2;
  r.ok = r.end_residual < 1e-9;
  if (!r.ok) r.detail = "end conditions not met";
  return r;
}

namespace {

// Trapezoidal collocation of the climb (reference.h). Variables: node-major (z, w, a[, c], h)
// for nodes 0..N, where h_i is the step of interval i (the last one unused), joined by
// h_{i+1} = h_i: a free common step without a dense column, so the KKT matrix stays banded.
// Rows per interval i: the defects of z' = w, w' = a (and a' = (c - a) / tau), then the step
// link. Every defect is bilinear in h_i and the node values: the Hessian holds only
// (h_i, node value) entries.
class ClimbNlp final : public intoptoa::SparseNlp {
 public:
  ClimbNlp(const ClimbProblem& c, int N) : c_(c), N_(N), lag_(c.tau > 0.0), nv_(lag_ ? 5 : 4) {}
  int h_of(int i) const { return nv_ * i + nv_ - 1; }
  int defects() const { return lag_ ? 3 : 2; }
  int num_variables() const override { return nv_ * (N_ + 1); }
  int num_constraints() const override { return (defects() + 1) * N_; }
  int jacobian_nnz() const override { return (5 * defects() + 2) * N_; }
  int hessian_nnz() const override { return 2 * (nv_ - 2) * N_; }
  void variable_bounds(double* lo, double* hi) const override {
    for (int i = 0; i <= N_; ++i) {
      double* l = lo + nv_ * i;
      double* u = hi + nv_ * i;
      l[0] = -1e20;
      u[0] = 1e20;
      l[1] = -c_.w_max;
      u[1] = c_.w_max;
      l[2] = -c_.accel;
      u[2] = c_.accel;
      if (lag_) {
        l[3] = -c_.accel;
        u[3] = c_.accel;
      }
      if (i == 0 || i == N_) {
        l[0] = u[0] = i == 0 ? 0.0 : c_.dz;
        l[1] = u[1] = 0.0;
        l[2] = u[2] = 0.0;
      }
      l[nv_ - 1] = 1e-7;
      u[nv_ - 1] = 10.0;
    }
  }
  void constraint_bounds(double* lo, double* hi) const override {
    for (int i = 0; i < num_constraints(); ++i) lo[i] = hi[i] = 0.0;
  }
  void jacobian_structure(int* rows, int* cols) const override {
    int e = 0;
    for (int i = 0; i < N_; ++i) {
      const int a = nv_ * i, b = nv_ * (i + 1), H = h_of(i);
      const int r0 = (defects() + 1) * i;
      // z defect: z_b, z_a, w_a, w_b, h; w defect: w_b, w_a, a_a, a_b, h
      for (int d = 0; d < 2; ++d) {
        const int c5[5] = {b + d, a + d, a + d + 1, b + d + 1, H};
        for (int k = 0; k < 5; ++k, ++e) {
          rows[e] = r0 + d;
          cols[e] = c5[k];
        }
      }
      if (lag_) {
        const int c5[5] = {b + 2, a + 2, a + 3, b + 3, H};
        for (int k = 0; k < 5; ++k, ++e) {
          rows[e] = r0 + 2;
          cols[e] = c5[k];
        }
      }
      rows[e] = r0 + defects();
      cols[e++] = h_of(i + 1);
      rows[e] = r0 + defects();
      cols[e++] = H;
    }
  }
  // Per interval: (h_i, v_i) and (h_i, v_{i+1}) for v = w, a[, c], lower triangle.
  void hessian_structure(int* rows, int* cols) const override {
    int e = 0;
    for (int i = 0; i < N_; ++i) {
      for (int v = 1; v < nv_ - 1; ++v) {
        for (int side = 0; side < 2; ++side, ++e) {
          const int var = nv_ * (i + side) + v, H = h_of(i);
          rows[e] = std::max(var, H);
          cols[e] = std::min(var, H);
        }
      }
    }
  }
  bool eval_f(const double* x, double* f) const override {
    *f = N_ * x[h_of(0)];
    return true;
  }
  bool eval_grad_f(const double*, double* g) const override {
    std::fill(g, g + num_variables(), 0.0);
    g[h_of(0)] = N_;
    return true;
  }
  bool eval_g(const double* x, double* g) const override {
    for (int i = 0; i < N_; ++i) {
      double* r = g + (defects() + 1) * i;
      for (int d = 0; d < defects(); ++d) {
        const std::array<int, 5> c = defect_vars(i, d);
        double v[5];
        for (int k = 0; k < 5; ++k) v[k] = x[c[k]];
        r[d] = defect(d, v);
      }
      r[defects()] = x[h_of(i + 1)] - x[h_of(i)];
    }
    return true;
  }
  bool eval_jac_g(const double* x, double* v) const override {
    int e = 0;
    for (int i = 0; i < N_; ++i) {
      for (int d = 0; d < defects(); ++d) {
        const HD<5, 1> r = defect_hd<1>(x, i, d);
        for (int k = 0; k < 5; ++k) v[e++] = r.g[k];
      }
      v[e++] = 1.0;
      v[e++] = -1.0;
    }
    return true;
  }
  bool eval_h(const double* x, double, const double* lambda, double* v) const override {
    std::fill(v, v + hessian_nnz(), 0.0);
    for (int i = 0; i < N_; ++i) {
      const double* l = lambda + (defects() + 1) * i;
      for (int d = 0; d < defects(); ++d) {
        const HD<5> r = defect_hd<2>(x, i, d);
        const std::array<int, 5> c = defect_vars(i, d);
        // The only second derivatives are (h_i, node value): row 4 of the local Hessian.
        for (int k = 0; k < 4; ++k) {
          if (r.h[4 * 5 + k] == 0.0) continue;
          const int side = c[k] / nv_ - i, var = c[k] % nv_;
          v[i * 2 * (nv_ - 2) + (var - 1) * 2 + side] += l[d] * r.h[4 * 5 + k];
        }
      }
    }
    return true;
  }

 private:
  // The local variables of defect d of interval i (the Jacobian's column order): with
  // a = node i, b = node i + 1: (z_b, z_a, w_a, w_b, h), (w_b, w_a, a_a, a_b, h) and
  // (a_b, a_a, c_a, c_b, h).
  std::array<int, 5> defect_vars(int i, int d) const {
    const int a = nv_ * i, b = nv_ * (i + 1);
    return {b + d, a + d, a + d + 1, b + d + 1, h_of(i)};
  }
  // Defect d as a function of its local variables (double or hyper-dual): trapezoidal
  // x_b - x_a - h (x'_a + x'_b) / 2 with z' = w, w' = a and a' = (c - a) / tau.
  template <class S>
  S defect(int d, const S* v) const {
    if (d < 2) return v[0] - v[1] - 0.5 * v[4] * (v[2] + v[3]);
    return v[0] - v[1] - 0.5 * v[4] / c_.tau * (v[2] + v[3] - v[1] - v[0]);
  }
  template <int O>
  HD<5, O> defect_hd(const double* x, int i, int d) const {
    const std::array<int, 5> c = defect_vars(i, d);
    std::array<HD<5, O>, 5> v;
    for (int k = 0; k < 5; ++k) v[k] = HD<5, O>::variable(x[c[k]], k);
    return defect(d, v.data());
  }

 private:
  ClimbProblem c_;
  int N_;
  bool lag_;
  int nv_;
};

}  // namespace

std::unique_ptr<intoptoa::SparseNlp> climb_collocation_nlp(const ClimbProblem& c, int intervals) {
  return std::make_unique<ClimbNlp>(c, intervals);
}

std::vector<double> climb_collocation_start(const ClimbProblem& c, int intervals) {
  // Start: the zero-lag bang-coast-bang profile, slowed by 10 % (the acceleration by 1.21).
  const double tc = 1.1 * bang_coast_bang_time(c.dz, c.accel, c.accel, c.w_max);
  const double A = c.accel / 1.21, wm = c.w_max / 1.1;
  const double ta = std::min(wm / A, 0.5 * tc);
  const double wp = A * ta;
  const int nv = c.tau > 0.0 ? 5 : 4;
  std::vector<double> x0(static_cast<std::size_t>(nv) * (intervals + 1), 0.0);
  for (int i = 0; i <= intervals; ++i) {
    const double t = tc * i / intervals;
    double z, w, a;
    if (t < ta) {
      z = 0.5 * A * t * t;
      w = A * t;
      a = A;
    } else if (t < tc - ta) {
      z = 0.5 * A * ta * ta + wp * (t - ta);
      w = wp;
      a = 0.0;
    } else {
      const double r = tc - t;
      z = c.dz - 0.5 * A * r * r;
      w = A * r;
      a = -A;
    }
    double* p = x0.data() + nv * i;
    p[0] = z;
    p[1] = w;
    p[2] = (i == 0 || i == intervals) ? 0.0 : a;
    if (nv == 5) p[3] = p[2];
    p[nv - 1] = tc / intervals;
  }
  return x0;
}

CollocationResult climb_collocation(const ClimbProblem& c, int intervals,
                                    const intoptoa::SolverOptions& opt) {
  CollocationResult out;
  out.intervals = intervals;
  if (intervals < 2 || !(c.dz > 0.0 && c.accel > 0.0 && c.w_max > 0.0 && c.tau >= 0.0)) {
    out.status = "bad problem";
    return out;
  }
  ClimbNlp nlp(c, intervals);
  const std::vector<double> x0 = climb_collocation_start(c, intervals);
  intoptoa::IpoptSolver solver(opt);
  const intoptoa::SolveResult r = solver.solve(nlp, x0);
  out.ok = r.usable();
  out.status = intoptoa::to_string(r.status);
  out.iterations = r.iterations;
  out.cpu_s = r.cpu_time_s;
  if (!r.x.empty()) out.t_f = intervals * r.x[nlp.h_of(0)];
  return out;
}

}  // namespace ofn::studies
