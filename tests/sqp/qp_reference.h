// References for the QP solver's tests: random convex QPs, a brute-force active-set enumeration,
// and a QP as a SparseNlp (dense structures) so Ipopt can solve the same problem.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "guidance/intoptoa/nlp.h"
#include "guidance/sqp/qp_solver.h"

namespace ofn::sqp::testing {

constexpr double kInf = 2e19;

/// A QP in the solver's form: min 1/2 x'Gx + a'x, lo <= C'x <= hi, lb <= x <= ub.
struct Qp {
  Eigen::MatrixXd G, C;
  Eigen::VectorXd a, lo, hi, lb, ub;
  int n() const { return static_cast<int>(a.size()); }
  int m() const { return static_cast<int>(lo.size()); }
  double objective(const Eigen::VectorXd& x) const { return 0.5 * x.dot(G * x) + a.dot(x); }
  /// Largest violation of any row or bound at x.
  double violation(const Eigen::VectorXd& x) const {
    double v = 0.0;
    const Eigen::VectorXd cx = C.transpose() * x;
    for (int i = 0; i < m(); ++i) {
      if (lo[i] > -1e19) v = std::max(v, lo[i] - cx[i]);
      if (hi[i] < 1e19) v = std::max(v, cx[i] - hi[i]);
    }
    for (int j = 0; j < n(); ++j) {
      if (lb[j] > -1e19) v = std::max(v, lb[j] - x[j]);
      if (ub[j] < 1e19) v = std::max(v, x[j] - ub[j]);
    }
    return v;
  }
};

/// Outcome of the enumeration.
struct BruteForce {
  bool feasible = false;
  Eigen::VectorXd x;
  double objective = 0.0;
};

/// Enumerates every set of at most n constraint sides (rows and bounds, equalities always in),
/// solves its KKT system, and keeps the best point that is feasible with non-negative
/// inequality multipliers. For a strictly convex QP that is the minimiser; none means infeasible.
inline BruteForce brute_force(const Qp& q) {
  const int n = q.n(), m = q.m();
  struct Side {
    Eigen::VectorXd normal;
    double b;
    bool eq;
  };
  std::vector<Side> eqs, ineqs;
  for (int i = 0; i < m; ++i) {
    const Eigen::VectorXd c = q.C.col(i);
    if (q.lo[i] > -1e19 && q.lo[i] == q.hi[i]) {
      eqs.push_back({c, q.lo[i], true});
      continue;
    }
    if (q.lo[i] > -1e19) ineqs.push_back({c, q.lo[i], false});
    if (q.hi[i] < 1e19) ineqs.push_back({-c, -q.hi[i], false});
  }
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e[j] = 1.0;
    if (q.lb[j] > -1e19 && q.lb[j] == q.ub[j]) {
      eqs.push_back({e, q.lb[j], true});
      continue;
    }
    if (q.lb[j] > -1e19) ineqs.push_back({e, q.lb[j], false});
    if (q.ub[j] < 1e19) ineqs.push_back({-e, -q.ub[j], false});
  }
  BruteForce best;
  const int ni = static_cast<int>(ineqs.size());
  const long long subsets = 1LL << ni;
  for (long long mask = 0; mask < subsets; ++mask) {
    std::vector<const Side*> act;
    for (const Side& e : eqs) act.push_back(&e);
    for (int k = 0; k < ni; ++k) {
      if (mask & (1LL << k)) act.push_back(&ineqs[k]);
    }
    const int na = static_cast<int>(act.size());
    if (na > n) continue;
    // [G -N; N' 0] [x; u] = [-a; b]
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + na, n + na);
    Eigen::VectorXd rhs(n + na);
    K.topLeftCorner(n, n) = q.G;
    rhs.head(n) = -q.a;
    for (int k = 0; k < na; ++k) {
      K.block(0, n + k, n, 1) = -act[k]->normal;
      K.block(n + k, 0, 1, n) = act[k]->normal.transpose();
      rhs[n + k] = act[k]->b;
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
    if (lu.rank() < n + na) continue;
    const Eigen::VectorXd sol = lu.solve(rhs);
    const Eigen::VectorXd x = sol.head(n);
    bool ok = q.violation(x) <= 1e-9 * (1.0 + x.lpNorm<Eigen::Infinity>());
    for (int k = 0; k < na && ok; ++k) ok = act[k]->eq || sol[n + k] >= -1e-9;
    if (!ok) continue;
    const double f = q.objective(x);
    if (!best.feasible || f < best.objective) {
      best.feasible = true;
      best.x = x;
      best.objective = f;
    }
  }
  return best;
}

/// A random strictly convex QP with n variables and m rows; `kind` 0: general (mixed one-, two-
/// sided rows, some equalities, bounds), 1: degenerate (duplicated rows and several rows through
/// one point, active at the optimum), 2: infeasible (two rows that cannot both hold).
inline Qp random_qp(std::mt19937& rng, int n, int m, int kind) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Qp q;
  const Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return N(rng); });
  q.G = M.transpose() * M + 0.1 * Eigen::MatrixXd::Identity(n, n);
  q.a = Eigen::VectorXd::NullaryExpr(n, [&] { return 3.0 * N(rng); });
  q.C = Eigen::MatrixXd::NullaryExpr(n, m, [&] { return N(rng); });
  q.lo.resize(m);
  q.hi.resize(m);
  for (int i = 0; i < m; ++i) {
    const double r = U(rng), c = N(rng);
    if (r < 0.35) {
      q.lo[i] = c;
      q.hi[i] = kInf;
    } else if (r < 0.7) {
      q.lo[i] = -kInf;
      q.hi[i] = c;
    } else if (r < 0.9 || kind == 2) {
      q.lo[i] = c - 0.5 - U(rng);
      q.hi[i] = c + 0.5 + U(rng);
    } else {
      q.lo[i] = q.hi[i] = c;  // equality
    }
  }
  q.lb = Eigen::VectorXd::Constant(n, -kInf);
  q.ub = Eigen::VectorXd::Constant(n, kInf);
  for (int j = 0; j < n; ++j) {
    if (U(rng) < 0.4) q.lb[j] = -1.0 - U(rng);
    if (U(rng) < 0.4) q.ub[j] = 1.0 + U(rng);
  }
  if (kind == 1 && m >= 3) {
    // Rows 0..2 pass through a point p with the unconstrained minimum outside all of them, row 1
    // duplicated by row 2 (identical normals and bounds): a degenerate vertex.
    const Eigen::VectorXd p = Eigen::VectorXd::Constant(n, 0.2);
    const Eigen::VectorXd xu = -q.G.ldlt().solve(q.a);
    for (int i = 0; i < 3; ++i) {
      if (i == 2) {
        q.C.col(2) = q.C.col(1);
      }
      // Orient the row so that xu violates it: c'(xu - p) < 0 for a lower bound at c'p.
      if (q.C.col(i).dot(xu - p) > 0.0) q.C.col(i) = -q.C.col(i);
      q.lo[i] = q.C.col(i).dot(p);
      q.hi[i] = kInf;
    }
    q.lb.setConstant(-kInf);
    q.ub.setConstant(kInf);
  }
  if (kind == 2 && m >= 2) {
    // c'x >= 1 and c'x <= -1 with the same c.
    q.C.col(1) = q.C.col(0);
    q.lo[0] = 1.0;
    q.hi[0] = kInf;
    q.lo[1] = -kInf;
    q.hi[1] = -1.0;
  }
  return q;
}

/// A QP as a SparseNlp (dense structures), for Ipopt.
class QpAsNlp final : public intoptoa::SparseNlp {
 public:
  explicit QpAsNlp(const Qp& q) : q_(q) {}
  int num_variables() const override { return q_.n(); }
  int num_constraints() const override { return q_.m(); }
  int jacobian_nnz() const override { return q_.n() * q_.m(); }
  int hessian_nnz() const override { return q_.n() * (q_.n() + 1) / 2; }
  void variable_bounds(double* lo, double* hi) const override {
    for (int j = 0; j < q_.n(); ++j) {
      lo[j] = q_.lb[j];
      hi[j] = q_.ub[j];
    }
  }
  void constraint_bounds(double* lo, double* hi) const override {
    for (int i = 0; i < q_.m(); ++i) {
      lo[i] = q_.lo[i];
      hi[i] = q_.hi[i];
    }
  }
  void jacobian_structure(int* rows, int* cols) const override {
    int k = 0;
    for (int i = 0; i < q_.m(); ++i) {
      for (int j = 0; j < q_.n(); ++j, ++k) {
        rows[k] = i;
        cols[k] = j;
      }
    }
  }
  void hessian_structure(int* rows, int* cols) const override {
    int k = 0;
    for (int r = 0; r < q_.n(); ++r) {
      for (int c = 0; c <= r; ++c, ++k) {
        rows[k] = r;
        cols[k] = c;
      }
    }
  }
  bool eval_f(const double* x, double* f) const override {
    *f = q_.objective(Eigen::Map<const Eigen::VectorXd>(x, q_.n()));
    return true;
  }
  bool eval_grad_f(const double* x, double* g) const override {
    Eigen::Map<Eigen::VectorXd>(g, q_.n()) =
        q_.G * Eigen::Map<const Eigen::VectorXd>(x, q_.n()) + q_.a;
    return true;
  }
  bool eval_g(const double* x, double* g) const override {
    Eigen::Map<Eigen::VectorXd>(g, q_.m()) =
        q_.C.transpose() * Eigen::Map<const Eigen::VectorXd>(x, q_.n());
    return true;
  }
  bool eval_jac_g(const double*, double* v) const override {
    int k = 0;
    for (int i = 0; i < q_.m(); ++i) {
      for (int j = 0; j < q_.n(); ++j) v[k++] = q_.C(j, i);
    }
    return true;
  }
  bool eval_h(const double*, double sigma, const double*, double* v) const override {
    int k = 0;
    for (int r = 0; r < q_.n(); ++r) {
      for (int c = 0; c <= r; ++c) v[k++] = sigma * q_.G(r, c);
    }
    return true;
  }

 private:
  const Qp& q_;
};

}  // namespace ofn::sqp::testing
