#include "guidance/sqp/qp_solver.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

namespace ofn::sqp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A new constraint whose normal's component outside the active span is below this (relative)
// is linearly dependent on the active ones.
constexpr double kDependent = 1e-12;

bool finite_bound(double v) {
  return std::abs(v) < kInfinity;
}

// Rotation (c, s) with c a + s b = h >= 0... applied to a pair of columns of J.
void rotate_columns(Eigen::MatrixXd& J, int i, int j, double c, double s) {
  const int n = static_cast<int>(J.rows());
  double* a = J.col(i).data();
  double* b = J.col(j).data();
  for (int k = 0; k < n; ++k) {
    const double t1 = a[k], t2 = b[k];
    a[k] = c * t1 + s * t2;
    b[k] = -s * t1 + c * t2;
  }
}

}  // namespace

const char* to_string(QpStatus s) {
  switch (s) {
    case QpStatus::kOptimal:
      return "optimal";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kNotConvex:
      return "not_convex";
    case QpStatus::kIterationLimit:
      return "iteration_limit";
    case QpStatus::kNumericalError:
      return "numerical_error";
  }
  return "infeasible";
}

void QpSolver::resize(int n, int m) {
  n_ = n;
  m_ = m;
  q_ = 0;
  factored_ = false;
  L_.setZero(n, n);
  Jinit_.setZero(n, n);
  J_.setZero(n, n);
  R_.setZero(n, n);
  act_.reserve(n);
  is_eq_.reserve(n);
  u_.setZero(n + 1);
  uplus_.setZero(n + 1);
  bact_.setZero(n + 1);
  x_.setZero(n);
  d_.setZero(n);
  z_.setZero(n);
  r_.setZero(n + 1);
  np_.setZero(n);
  s_lo_.setZero(m);
  cnorm_.setZero(m);
  s_hi_.setZero(m);
  tmp_.setZero(std::max(n, m));
  in_active_lo_.assign(static_cast<std::size_t>(m + n), 0);
  in_active_hi_.assign(static_cast<std::size_t>(m + n), 0);
}

bool QpSolver::is_positive_definite(const Eigen::MatrixXd& G) {
  factored_ = false;
  if (G.rows() != n_ || G.cols() != n_) return false;
  L_ = G.triangularView<Eigen::Lower>();
  Eigen::Ref<Eigen::MatrixXd> ref(L_);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(ref);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::VectorXd diag = L_.diagonal();
  const double dmax = diag.maxCoeff(), dmin = diag.minCoeff();
  return dmin > 0.0 && std::isfinite(dmax) && dmin >= 1e-10 * dmax;
}

bool QpSolver::factorize(const Eigen::MatrixXd& G) {
  factored_ = false;
  if (G.rows() != n_ || G.cols() != n_) return false;
  L_ = G.triangularView<Eigen::Lower>();
  Eigen::Ref<Eigen::MatrixXd> ref(L_);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(ref);  // in place, no allocation
  if (llt.info() != Eigen::Success) return false;
  // Reject a numerically singular factor: the smallest pivot relative to the largest.
  const Eigen::VectorXd diag = L_.diagonal();
  const double dmax = diag.maxCoeff(), dmin = diag.minCoeff();
  if (!(dmin > 0.0) || !std::isfinite(dmax) || dmin < 1e-10 * dmax) return false;
  L_.triangularView<Eigen::StrictlyUpper>().setZero();
  // J0 = L^-T: solve L^T J0 = I.
  Jinit_.setIdentity();
  L_.transpose().triangularView<Eigen::Upper>().solveInPlace(Jinit_);
  factored_ = true;
  return true;
}

void QpSolver::normal(const Eigen::MatrixXd& C, const ActiveConstraint& k,
                      Eigen::VectorXd* np) const {
  if (k.index < m_) {
    if (k.upper) {
      *np = -C.col(k.index);
    } else {
      *np = C.col(k.index);
    }
  } else {
    np->setZero();
    (*np)[k.index - m_] = k.upper ? -1.0 : 1.0;
  }
}

double QpSolver::rhs(const ActiveConstraint& k, const Eigen::VectorXd& lo,
                     const Eigen::VectorXd& hi, const Eigen::VectorXd& lb,
                     const Eigen::VectorXd& ub) const {
  if (k.index < m_) return k.upper ? -hi[k.index] : lo[k.index];
  const int j = k.index - m_;
  return k.upper ? -ub[j] : lb[j];
}

bool QpSolver::add_to_factorization() {
  // Zero d[q+1..n-1] by rotations from the bottom, applied to J's columns as well.
  for (int j = n_ - 1; j > q_; --j) {
    const double a = d_[j - 1], b = d_[j];
    if (b == 0.0) continue;
    const double h = std::hypot(a, b);
    const double c = a / h, s = b / h;
    d_[j - 1] = h;
    d_[j] = 0.0;
    rotate_columns(J_, j - 1, j, c, s);
  }
  if (std::abs(d_[q_]) <= std::numeric_limits<double>::epsilon() * r_norm_) return false;
  R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
  r_norm_ = std::max(r_norm_, std::abs(d_[q_]));
  ++q_;
  return true;
}

void QpSolver::drop(int pos) {
  const ActiveConstraint k = act_[pos];
  (k.upper ? in_active_hi_ : in_active_lo_)[k.index] = 0;
  // Remove the column of R and the entries of the lists; uplus_ holds q_ + 1 entries (the
  // last one belongs to a constraint being added, if any) and keeps its tail.
  for (int c = pos; c + 1 < q_; ++c) R_.col(c).head(q_) = R_.col(c + 1).head(q_);
  for (int c = pos; c < q_; ++c) {
    uplus_[c] = uplus_[c + 1];
    u_[c] = u_[c + 1];
    bact_[c] = bact_[c + 1];
  }
  act_.erase(act_.begin() + pos);
  is_eq_.erase(is_eq_.begin() + pos);
  --q_;
  // R is upper Hessenberg from column pos on: restore the triangle with rotations of rows
  // (j, j+1), applied to J's columns (j, j+1).
  for (int j = pos; j < q_; ++j) {
    const double a = R_(j, j), b = R_(j + 1, j);
    if (b == 0.0) continue;
    const double h = std::hypot(a, b);
    const double c = a / h, s = b / h;
    R_(j, j) = h;
    R_(j + 1, j) = 0.0;
    for (int col = j + 1; col < q_; ++col) {
      const double t1 = R_(j, col), t2 = R_(j + 1, col);
      R_(j, col) = c * t1 + s * t2;
      R_(j + 1, col) = -s * t1 + c * t2;
    }
    rotate_columns(J_, j, j + 1, c, s);
  }
  for (int c = 0; c < q_; ++c) R_(q_, c) = 0.0;
}

void QpSolver::solve_on_face(const Eigen::VectorXd& a) {
  // y = R^-T b_A; x = J1 y - J2 J2^T a; u = R^-1 (y + J1^T a).
  auto y = r_.head(q_);
  y = bact_.head(q_);
  R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().transpose().solveInPlace(y);
  tmp_.head(n_).noalias() = J_.transpose() * a;
  x_.noalias() = J_.leftCols(q_) * y;
  x_.noalias() -= J_.rightCols(n_ - q_) * tmp_.segment(q_, n_ - q_);
  auto u = u_.head(q_);
  u = y + tmp_.head(q_);
  R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(u);
}

QpStatus QpSolver::solve(const Eigen::VectorXd& a, const Eigen::MatrixXd& C,
                         const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                         const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
                         const std::vector<ActiveConstraint>* warm, QpResult* out,
                         const QpOptions& opt) {
  QpResult& res = *out;
  res.x.resize(n_);
  res.lambda.setZero(m_);
  res.z.setZero(n_);
  res.active.clear();
  res.changes = 0;
  res.objective = 0.0;
  if (!factored_) {
    res.x.setZero();
    return res.status = QpStatus::kNotConvex;
  }
  const int max_changes = opt.max_changes > 0 ? opt.max_changes : 10 * (n_ + m_) + 100;
  if (!a.allFinite() || C.hasNaN() || lo.hasNaN() || hi.hasNaN() || lb.hasNaN() || ub.hasNaN()) {
    res.x.setZero();
    return res.status = QpStatus::kNumericalError;
  }
  int changes = 0;
  J_ = Jinit_;
  q_ = 0;
  r_norm_ = 1.0;
  act_.clear();
  is_eq_.clear();
  std::fill(in_active_lo_.begin(), in_active_lo_.end(), 0);
  std::fill(in_active_hi_.begin(), in_active_hi_.end(), 0);
  // Unconstrained minimum: x = -G^-1 a = -J0 J0^T a.
  tmp_.head(n_).noalias() = J_.transpose() * a;
  x_.noalias() = -J_ * tmp_.head(n_);

  auto tol_of = [&](double b) { return opt.feasibility_tol * std::max(1.0, std::abs(b)); };
  auto finish = [&](QpStatus st) {
    res.status = st;
    res.x = x_;
    res.changes = changes;
    for (int j = 0; j < q_; ++j) {
      const ActiveConstraint& k = act_[j];
      res.active.push_back(k);
      const double lam = k.upper ? u_[j] : -u_[j];
      if (k.index < m_) {
        res.lambda[k.index] = lam;
      } else {
        res.z[k.index - m_] = lam;
      }
    }
    // Objective from the factor: 1/2 |L^T x|^2 + a^T x.
    tmp_.head(n_).noalias() = L_.transpose() * x_;
    res.objective = 0.5 * tmp_.head(n_).squaredNorm() + a.dot(x_);
    return st;
  };

  // Imposes constraint k with a full step whatever its multiplier's sign (equalities and the
  // warm start). Returns 1 if added, 0 if linearly dependent on the active set, -1 if dependent
  // and violated (for an equality: infeasible).
  auto impose = [&](const ActiveConstraint& k, bool equality) -> int {
    normal(C, k, &np_);
    const double b = rhs(k, lo, hi, lb, ub);
    d_.noalias() = J_.transpose() * np_;
    const double zn = d_.tail(n_ - q_).squaredNorm();
    const double s = np_.dot(x_) - b;
    if (q_ == n_ || zn <= kDependent * kDependent * d_.squaredNorm()) {
      return std::abs(s) <= tol_of(b) ? 0 : -1;
    }
    z_.noalias() = J_.rightCols(n_ - q_) * d_.tail(n_ - q_);
    auto r = r_.head(q_);
    r = d_.head(q_);
    R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r);
    const double t = -s / zn;
    x_ += t * z_;
    u_.head(q_) -= t * r;
    u_[q_] = t;
    bact_[q_] = b;
    if (!add_to_factorization()) return 0;
    act_.push_back(k);
    is_eq_.push_back(equality ? 1 : 0);
    (k.upper ? in_active_hi_ : in_active_lo_)[k.index] = 1;
    ++changes;
    return 1;
  };

  // 1. Equalities, and rows that cannot hold at all.
  for (int i = 0; i < m_; ++i) {
    if (finite_bound(lo[i]) && finite_bound(hi[i]) && lo[i] > hi[i] + tol_of(hi[i])) {
      return finish(QpStatus::kInfeasible);
    }
    if (finite_bound(lo[i]) && lo[i] == hi[i] && impose({i, false}, true) < 0) {
      return finish(QpStatus::kInfeasible);
    }
  }
  for (int j = 0; j < n_; ++j) {
    if (finite_bound(lb[j]) && finite_bound(ub[j]) && lb[j] > ub[j] + tol_of(ub[j])) {
      return finish(QpStatus::kInfeasible);
    }
    if (finite_bound(lb[j]) && lb[j] == ub[j] && impose({m_ + j, false}, true) < 0) {
      return finish(QpStatus::kInfeasible);
    }
  }
  // 2. Warm start: impose the working set, then drop what has a negative multiplier.
  if (warm && !warm->empty()) {
    bool any = false;
    for (const ActiveConstraint& k : *warm) {
      if (q_ == n_) break;
      if (k.index < 0 || k.index >= m_ + n_) continue;
      const bool row = k.index < m_;
      const double l = row ? lo[k.index] : lb[k.index - m_];
      const double h = row ? hi[k.index] : ub[k.index - m_];
      if (finite_bound(l) && l == h) continue;  // an equality, already in
      if (!finite_bound(k.upper ? h : l)) continue;
      if (in_active_lo_[k.index] || in_active_hi_[k.index]) continue;
      any |= impose(k, false) == 1;
    }
    while (any) {
      int worst = -1;
      double most = 0.0;
      for (int j = 0; j < q_; ++j) {
        if (!is_eq_[j] && u_[j] < most) {
          most = u_[j];
          worst = j;
        }
      }
      if (worst < 0) break;
      uplus_.head(q_ + 1) = u_.head(q_ + 1);
      drop(worst);
      ++changes;
      solve_on_face(a);
      if (changes > max_changes) return finish(QpStatus::kIterationLimit);
    }
  }

  // 3. The dual active-set iteration.
  for (int i = 0; i < m_; ++i) cnorm_[i] = std::max(C.col(i).norm(), 1e-300);
  for (;;) {
    // Most violated constraint, by violation over the normal's length.
    tmp_.head(m_).noalias() = C.transpose() * x_;
    ActiveConstraint p{-1, false};
    double worst = 0.0, s_p = 0.0;
    for (int i = 0; i < m_; ++i) {
      if (in_active_lo_[i] || in_active_hi_[i]) continue;
      const double v = tmp_[i];
      double s = 0.0;
      bool up = false;
      if (finite_bound(lo[i]) && v - lo[i] < -tol_of(lo[i])) {
        s = v - lo[i];
      } else if (finite_bound(hi[i]) && hi[i] - v < -tol_of(hi[i])) {
        s = hi[i] - v;
        up = true;
      } else {
        continue;
      }
      const double score = s / cnorm_[i];
      if (score < worst) {
        worst = score;
        p = {i, up};
        s_p = s;
      }
    }
    for (int j = 0; j < n_; ++j) {
      const int k = m_ + j;
      if (in_active_lo_[k] || in_active_hi_[k]) continue;
      double s = 0.0;
      bool up = false;
      if (finite_bound(lb[j]) && x_[j] - lb[j] < -tol_of(lb[j])) {
        s = x_[j] - lb[j];
      } else if (finite_bound(ub[j]) && ub[j] - x_[j] < -tol_of(ub[j])) {
        s = ub[j] - x_[j];
        up = true;
      } else {
        continue;
      }
      if (s < worst) {
        worst = s;
        p = {k, up};
        s_p = s;
      }
    }
    (void)s_p;
    if (p.index < 0) return finish(QpStatus::kOptimal);

    normal(C, p, &np_);
    const double b_p = rhs(p, lo, hi, lb, ub);
    uplus_.head(q_) = u_.head(q_);
    uplus_[q_] = 0.0;
    for (;;) {
      if (++changes > max_changes) return finish(QpStatus::kIterationLimit);
      d_.noalias() = J_.transpose() * np_;
      const double zn = q_ < n_ ? d_.tail(n_ - q_).squaredNorm() : 0.0;
      const bool primal = q_ < n_ && zn > kDependent * kDependent * d_.squaredNorm();
      if (primal) z_.noalias() = J_.rightCols(n_ - q_) * d_.tail(n_ - q_);
      auto r = r_.head(q_);
      r = d_.head(q_);
      R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r);
      // Partial step: the first inequality multiplier to reach zero.
      double t1 = kInf;
      int k_drop = -1;
      const double rmax = q_ > 0 ? r.cwiseAbs().maxCoeff() : 0.0;
      for (int j = 0; j < q_; ++j) {
        if (is_eq_[j] || !(r[j] > 1e-12 * rmax)) continue;
        const double ratio = uplus_[j] / r[j];
        if (ratio < t1) {
          t1 = ratio;
          k_drop = j;
        }
      }
      const double s = np_.dot(x_) - b_p;
      const double t2 = primal ? -s / zn : kInf;
      if (!primal && k_drop < 0) return finish(QpStatus::kInfeasible);
      if (!primal) {
        // Dual step only, then drop.
        uplus_.head(q_) -= t1 * r;
        uplus_[q_] += t1;
        drop(k_drop);
        continue;
      }
      if (!(t2 <= t1) && k_drop < 0) return finish(QpStatus::kNumericalError);
      const double t = std::min(t1, t2);
      x_ += t * z_;
      uplus_.head(q_) -= t * r;
      uplus_[q_] += t;
      if (t2 <= t1) {
        u_.head(q_ + 1) = uplus_.head(q_ + 1);
        bact_[q_] = b_p;
        if (!add_to_factorization()) return finish(QpStatus::kInfeasible);
        act_.push_back(p);
        is_eq_.push_back(0);
        (p.upper ? in_active_hi_ : in_active_lo_)[p.index] = 1;
        break;
      }
      drop(k_drop);
    }
  }
}

}  // namespace ofn::sqp
