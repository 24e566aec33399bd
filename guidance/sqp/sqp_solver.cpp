#include "guidance/sqp/sqp_solver.h"

#include <time.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace ofn::sqp {
namespace {

constexpr double kBig = std::numeric_limits<double>::infinity();
constexpr double kGammaTheta = 1e-5;  // filter margins (Waechter & Biegler 2006)
constexpr double kGammaF = 1e-5;

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

bool finite_bound(double v) {
  return std::abs(v) < kInfinity;
}

}  // namespace

const char* to_string(SqpStatus s) {
  switch (s) {
    case SqpStatus::kSolved:
      return "solved";
    case SqpStatus::kMaxIterations:
      return "max_iterations";
    case SqpStatus::kInfeasible:
      return "infeasible";
    case SqpStatus::kLineSearchFailed:
      return "line_search_failed";
    case SqpStatus::kInvalidNumber:
      return "invalid_number";
    case SqpStatus::kQpFailed:
      return "qp_failed";
  }
  return "qp_failed";
}

void SqpSolver::allocate(const intoptoa::SparseNlp& nlp) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  const int nj = nlp.jacobian_nnz(), nh = nlp.hessian_nnz();
  // The structure may differ between problems of the same size: always re-read it (cheap).
  jac_rows_.resize(nj);
  jac_cols_.resize(nj);
  hess_rows_.resize(nh);
  hess_cols_.resize(nh);
  jac_vals_.resize(nj);
  hess_vals_.resize(nh);
  nlp.jacobian_structure(jac_rows_.data(), jac_cols_.data());
  nlp.hessian_structure(hess_rows_.data(), hess_cols_.data());
  if (n == n_ && m == m_) {
    C_.setZero();
    H_.setZero();
    return;
  }
  n_ = n;
  m_ = m;
  xl_.resize(n);
  xu_.resize(n);
  gl_.resize(m);
  gu_.resize(m);
  x_.resize(n);
  g_.resize(m);
  grad_.resize(n);
  lambda_.resize(m);
  d_.resize(n);
  xt_.resize(n);
  gt_.resize(m);
  dsoc_.resize(n);
  bd_.resize(n);
  lam_qp_.resize(m);
  z_qp_.resize(n);
  qlo_.resize(m);
  qhi_.resize(m);
  qlb_.resize(n);
  qub_.resize(n);
  C_.setZero(n, m);
  H_.setZero(n, n);
  B_.setZero(n, n);
  A_.setZero(n, n);
  conv_.assign(static_cast<std::size_t>(n + m), 0);
  qp_.resize(n, m);
  qp_elastic_.resize(n + 1, 2 * m);
  Ce_.setZero(n + 1, 2 * m);
  Be_.setZero(n + 1, n + 1);
  ae_.resize(n + 1);
  elo_.resize(2 * m);
  ehi_.resize(2 * m);
  elb_.resize(n + 1);
  eub_.resize(n + 1);
  erow_.resize(2 * m);
  eupper_.resize(2 * m);
  tau_last_ = 0.0;
}

bool SqpSolver::eval_point(const intoptoa::SparseNlp& nlp, const Eigen::VectorXd& x, double* f,
                           Eigen::VectorXd* g) const {
  if (!nlp.eval_f(x.data(), f) || !std::isfinite(*f)) return false;
  if (!nlp.eval_g(x.data(), g->data())) return false;
  return g->allFinite();
}

bool SqpSolver::eval_derivatives(const intoptoa::SparseNlp& nlp, const Eigen::VectorXd& x) {
  if (!nlp.eval_grad_f(x.data(), grad_.data()) || !grad_.allFinite()) return false;
  if (!nlp.eval_jac_g(x.data(), jac_vals_.data())) return false;
  for (std::size_t e = 0; e < jac_vals_.size(); ++e) {
    if (!std::isfinite(jac_vals_[e])) return false;
    C_(jac_cols_[e], jac_rows_[e]) = jac_vals_[e];
  }
  return true;
}

double SqpSolver::row_violation_l1(const Eigen::VectorXd& g) const {
  double v = 0.0;
  for (int i = 0; i < m_; ++i) {
    if (finite_bound(gl_[i]) && g[i] < gl_[i]) v += gl_[i] - g[i];
    if (finite_bound(gu_[i]) && g[i] > gu_[i]) v += g[i] - gu_[i];
  }
  return v;
}

double SqpSolver::row_violation_max(const Eigen::VectorXd& g) const {
  double v = 0.0;
  for (int i = 0; i < m_; ++i) {
    if (finite_bound(gl_[i])) v = std::max(v, gl_[i] - g[i]);
    if (finite_bound(gu_[i])) v = std::max(v, g[i] - gu_[i]);
  }
  return v;
}

bool SqpSolver::solve_elastic(double nu, double* lin_viol) {
  // Variables (d, s), s >= 0; every finite row side relaxed by s; objective adds rho s + 1/2 eps
  // s^2 (eps keeps the Hessian positive definite).
  const int n = n_;
  const double scale = std::min(1e9, std::max({1.0, nu, grad_.lpNorm<Eigen::Infinity>()}));
  const double rho = options_.elastic_weight * scale;
  Be_.setZero();
  Be_.topLeftCorner(n, n) = B_;
  Be_(n, n) = 1e-8 * std::max(1.0, B_.diagonal().cwiseAbs().maxCoeff());
  if (!qp_elastic_.factorize(Be_)) return false;
  ae_.head(n) = grad_;
  ae_[n] = rho;
  int r = 0;
  for (int i = 0; i < m_; ++i) {
    for (int side = 0; side < 2; ++side) {
      const double b = side == 0 ? qlo_[i] : qhi_[i];
      if (!finite_bound(b)) continue;
      Ce_.col(r).head(n) = C_.col(i);
      Ce_(n, r) = side == 0 ? 1.0 : -1.0;
      elo_[r] = side == 0 ? b : -2 * kInfinity;
      ehi_[r] = side == 0 ? 2 * kInfinity : b;
      erow_[r] = i;
      eupper_[r] = static_cast<char>(side);
      ++r;
    }
  }
  for (int k = r; k < 2 * m_; ++k) {
    Ce_.col(k).setZero();
    elo_[k] = -2 * kInfinity;
    ehi_[k] = 2 * kInfinity;
    erow_[k] = -1;
  }
  elb_.head(n) = qlb_;
  eub_.head(n) = qub_;
  elb_[n] = 0.0;
  eub_[n] = 2 * kInfinity;
  const QpStatus st = qp_elastic_.solve(ae_, Ce_, elo_, ehi_, elb_, eub_, nullptr, &qel_);
  if (st != QpStatus::kOptimal) return false;
  // Back to the normal QP's result layout.
  d_ = qel_.x.head(n);
  qres_.x = d_;
  qres_.lambda.setZero(m_);
  qres_.z = qel_.z.head(n);
  for (int k = 0; k < r; ++k) qres_.lambda[erow_[k]] += qel_.lambda[k];
  qres_.active.clear();
  double v = 0.0;
  for (int i = 0; i < m_; ++i) {
    const double jd = C_.col(i).dot(d_);
    if (finite_bound(qlo_[i])) v += std::max(0.0, qlo_[i] - jd);
    if (finite_bound(qhi_[i])) v += std::max(0.0, jd - qhi_[i]);
  }
  *lin_viol = v;
  return true;
}

void SqpSolver::least_squares_multipliers(Eigen::VectorXd* lam, Eigen::VectorXd* z) {
  // Columns: gradients of the rows (and unit vectors of the bounds) the last QP held active.
  const int n = n_;
  int q = 0;
  ls_cols_.clear();
  for (int i = 0; i < m_; ++i) {
    if ((*lam)[i] != 0.0 || (finite_bound(gl_[i]) && gl_[i] == gu_[i])) ls_cols_.push_back(i);
  }
  for (int j = 0; j < n; ++j) {
    if ((*z)[j] != 0.0) ls_cols_.push_back(m_ + j);
  }
  q = static_cast<int>(ls_cols_.size());
  if (q == 0) return;
  ls_M_.resize(n, q);
  for (int c = 0; c < q; ++c) {
    const int k = ls_cols_[c];
    if (k < m_) {
      ls_M_.col(c) = C_.col(k);
    } else {
      ls_M_.col(c).setZero();
      ls_M_(k - m_, c) = 1.0;
    }
  }
  ls_qr_.compute(ls_M_);
  const Eigen::VectorXd sol = ls_qr_.solve(-grad_);
  for (int c = 0; c < q; ++c) {
    const int k = ls_cols_[c];
    double v = std::isfinite(sol[c]) ? sol[c] : 0.0;
    if (k < m_) {
      const bool eq = finite_bound(gl_[k]) && gl_[k] == gu_[k];
      // Keep the side the QP chose; a multiplier of the wrong sign says "not optimal here".
      if (!eq && ((*lam)[k] > 0.0 ? v < 0.0 : v > 0.0)) v = 0.0;
      (*lam)[k] = v;
    } else {
      const int j = k - m_;
      if ((*z)[j] > 0.0 ? v < 0.0 : v > 0.0) v = 0.0;
      (*z)[j] = v;
    }
  }
}

bool SqpSolver::restore(const intoptoa::SparseNlp& nlp, double theta_inf) {
  // qlo_/qhi_ may hold the SOC's shifted rows: rebuild the linearisation at x.
  for (int i = 0; i < m_; ++i) {
    qlo_[i] = finite_bound(gl_[i]) ? gl_[i] - g_[i] : -2 * kInfinity;
    qhi_[i] = finite_bound(gu_[i]) ? gu_[i] - g_[i] : 2 * kInfinity;
  }
  for (int j = 0; j < n_; ++j) {
    qlb_[j] = finite_bound(xl_[j]) ? xl_[j] - x_[j] : -2 * kInfinity;
    qub_[j] = finite_bound(xu_[j]) ? xu_[j] - x_[j] : 2 * kInfinity;
  }
  zero_.setZero(n_);
  const Eigen::VectorXd grad_saved = grad_;
  QpStatus st = qp_.solve(zero_, C_, qlo_, qhi_, qlb_, qub_, &warm_active_, &qrest_);
  Eigen::VectorXd dr;
  if (st == QpStatus::kOptimal) {
    dr = qrest_.x;
  } else {
    grad_.setZero();
    double lin = 0.0;
    const bool ok = solve_elastic(1.0, &lin);
    grad_ = grad_saved;
    if (!ok) return false;
    dr = d_;
  }
  double a = 1.0;
  for (int k = 0; k < 30; ++k, a *= 0.5) {
    xt_ = x_ + a * dr;
    for (int j = 0; j < n_; ++j) {
      if (finite_bound(xl_[j])) xt_[j] = std::max(xt_[j], xl_[j]);
      if (finite_bound(xu_[j])) xt_[j] = std::min(xt_[j], xu_[j]);
    }
    double ft = 0.0;
    if (!eval_point(nlp, xt_, &ft, &gt_)) continue;
    if (row_violation_max(gt_) <= (1.0 - 1e-4 * a) * theta_inf) {
      f_restored_ = ft;
      return true;
    }
  }
  return false;
}

bool SqpSolver::convexify(SqpResult* res) {
  // 1. H + rho sum_i a_i a_i^T over the rows expected active (equalities and the last QP's
  // active set; a_i normalised). On the null space of those rows this changes nothing, so with
  // the right active set the QP step is the Newton step of the exact Hessian; it is positive
  // definite for large rho when the reduced Hessian is (Debreu's lemma).
  const double scale = std::max(1.0, H_.diagonal().cwiseAbs().maxCoeff());
  A_.setZero();
  std::fill(conv_.begin(), conv_.end(), 0);
  int rows = 0;
  auto add_row = [&](int i) {
    if (conv_[i]) return;
    conv_[i] = 1;
    const double nrm = C_.col(i).norm();
    if (nrm > 0.0) {
      bd_ = C_.col(i) / nrm;
      A_.selfadjointView<Eigen::Lower>().rankUpdate(bd_);
    }
    ++rows;
  };
  for (int i = 0; i < m_; ++i) {
    if (finite_bound(gl_[i]) && gl_[i] == gu_[i]) add_row(i);
  }
  if (options_.convexify_active) {
    for (const ActiveConstraint& k : warm_active_) {
      if (k.index < m_) {
        add_row(k.index);
      } else if (k.index < m_ + n_ && !conv_[k.index]) {
        conv_[k.index] = 1;
        A_(k.index - m_, k.index - m_) += 1.0;
        ++rows;
      }
    }
  }
  A_ = A_.selfadjointView<Eigen::Lower>();
  const double rho_max = 1e4 * scale;
  if (rows > 0) {
    double rho = rho_last_ > 0.0 ? std::max(1e-2 * scale, rho_last_ / 10.0) : 1e-2 * scale;
    for (; rho <= rho_max * 1.0001; rho *= 10.0) {
      B_ = H_ + rho * A_;
      if (qp_.factorize(B_)) {
        rho_last_ = rho_used_ = rho;
        ++res->hessian_shifts;
        return true;
      }
    }
  }
  if (options_.print_level > 1 && rows > 0) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ea(A_);
    Eigen::MatrixXd Z = ea.eigenvectors().leftCols((ea.eigenvalues().array() < 1e-9).count());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ez(Z.transpose() * H_ * Z);
    std::fprintf(stderr, "  reduced: rows %d null %d eig min %.3e max %.3e\n", rows,
                 static_cast<int>(Z.cols()), ez.eigenvalues().minCoeff(),
                 ez.eigenvalues().maxCoeff());
  }
  // 2. The reduced Hessian is not positive definite either: add the smallest tau I that makes
  // it so (the rows' part keeps the largest rho, so tau only has to cover the reduced space).
  const double rho = rows > 0 ? rho_max : 0.0;
  const double tau_min = options_.hessian_shift_min * scale;
  double tau = tau_last_ > 0.0 ? std::max(tau_min, tau_last_ / 4.0) : 1e2 * tau_min;
  auto try_tau = [&](double t) {
    B_ = H_ + rho * A_;
    B_.diagonal().array() += t;
    return qp_.is_positive_definite(B_);
  };
  double lo = 0.0;
  bool found = false;
  for (int k = 0; k < 60; ++k) {
    if (try_tau(tau)) {
      found = true;
      break;
    }
    lo = tau;
    tau *= 4.0;
  }
  if (!found) return false;
  // Refine between the last failure and the success (the smallest shift keeps the most of the
  // Hessian's curvature), then factorise the chosen one.
  for (int k = 0; k < 2 && lo > 0.0; ++k) {
    const double mid = std::sqrt(lo * tau);
    if (try_tau(mid)) {
      tau = mid;
    } else {
      lo = mid;
    }
  }
  if (!try_tau(tau) || !qp_.factorize(B_)) return false;
  tau_last_ = tau;
  rho_last_ = rho_used_ = rho;
  ++res->hessian_shifts;
  return true;
  return false;
}

SqpResult SqpSolver::solve(const intoptoa::SparseNlp& nlp, const std::vector<double>& x0,
                           const SqpWarmStart* warm) {
  const double t_start = thread_cpu_seconds();
  SqpResult res;
  allocate(nlp);
  const int n = n_, m = m_;
  res.x = x0;
  auto done = [&](SqpStatus st) {
    res.status = st;
    res.cpu_time_s = thread_cpu_seconds() - t_start;
    return res;
  };
  if (static_cast<int>(x0.size()) != n) return done(SqpStatus::kQpFailed);
  nlp.variable_bounds(xl_.data(), xu_.data());
  nlp.constraint_bounds(gl_.data(), gu_.data());
  for (int j = 0; j < n; ++j) {
    double v = x0[j];
    if (finite_bound(xl_[j])) v = std::max(v, xl_[j]);
    if (finite_bound(xu_[j])) v = std::min(v, xu_[j]);
    x_[j] = v;
  }
  lambda_.setZero();
  warm_active_.clear();
  // Every solve starts alike: results depend only on the problem and the start.
  tau_last_ = 0.0;
  rho_last_ = 0.0;
  if (warm) {
    if (static_cast<int>(warm->lambda.size()) == m) {
      lambda_ = Eigen::Map<const Eigen::VectorXd>(warm->lambda.data(), m);
    }
    warm_active_ = warm->active;
  }
  double f = 0.0;
  if (!eval_point(nlp, x_, &f, &g_) || !eval_derivatives(nlp, x_)) {
    return done(SqpStatus::kInvalidNumber);
  }
  Eigen::VectorXd& lam_qp = lam_qp_;
  Eigen::VectorXd& z_qp = z_qp_;
  lam_qp.setZero(m);
  z_qp.setZero(n);
  double nu = 0.0;
  double delta = options_.step_bound ? 2 * kInfinity : 4 * kInfinity;  // infinite until a cut
  filter_.clear();
  auto theta_of = [&](const Eigen::VectorXd& g) { return row_violation_l1(g); };
  const double theta0 = theta_of(g_);
  const double theta_max = 1e2 * std::max(1.0, theta0);
  const double theta_min = 1e-4 * std::max(1.0, theta0);

  // The KKT measures at (x_, g_, grad_, C_) with multipliers (lam, z).
  auto kkt = [&](const Eigen::VectorXd& lam, const Eigen::VectorXd& z, double* stat, double* compl_,
                 double* viol) {
    xt_.noalias() = C_ * lam;
    xt_ += grad_ + z;
    *stat = xt_.lpNorm<Eigen::Infinity>();
    double c = 0.0;
    for (int i = 0; i < m; ++i) {
      if (lam[i] > 0.0) c = std::max(c, lam[i] * std::abs(gu_[i] - g_[i]));
      if (lam[i] < 0.0) c = std::max(c, -lam[i] * std::abs(g_[i] - gl_[i]));
    }
    for (int j = 0; j < n; ++j) {
      if (z[j] > 0.0) c = std::max(c, z[j] * std::abs(xu_[j] - x_[j]));
      if (z[j] < 0.0) c = std::max(c, -z[j] * std::abs(x_[j] - xl_[j]));
    }
    *compl_ = c;
    *viol = row_violation_max(g_);
  };
  auto fill = [&](const Eigen::VectorXd& lam, const Eigen::VectorXd& z) {
    res.x.assign(x_.data(), x_.data() + n);
    res.lambda.assign(lam.data(), lam.data() + m);
    res.z.assign(z.data(), z.data() + n);
    res.active = warm_active_;
    res.objective = f;
    double stat, compl_, viol;
    kkt(lam, z, &stat, &compl_, &viol);
    res.stationarity = stat;
    res.complementarity = compl_;
    res.violation = viol;
    const double s = std::max(1.0, grad_.lpNorm<Eigen::Infinity>());
    res.kkt_residual = std::max({viol, stat / s, compl_ / s});
  };

  for (;;) {
    if (res.iterations >= options_.max_iterations) {
      fill(lam_qp, z_qp);
      return done(SqpStatus::kMaxIterations);
    }
    ++res.iterations;
    // 1. Hessian of the Lagrangian, made positive definite.
    if (!nlp.eval_h(x_.data(), 1.0, lambda_.data(), hess_vals_.data())) {
      fill(lam_qp, z_qp);
      return done(SqpStatus::kInvalidNumber);
    }
    H_.setZero();
    for (std::size_t e = 0; e < hess_vals_.size(); ++e) {
      const int r = hess_rows_[e], c = hess_cols_[e];
      H_(r, c) += hess_vals_[e];
      if (r != c) H_(c, r) += hess_vals_[e];
    }
    if (!H_.allFinite()) {
      fill(lam_qp, z_qp);
      return done(SqpStatus::kInvalidNumber);
    }
    B_ = H_;
    rho_used_ = 0.0;
    if (!qp_.factorize(B_) && !convexify(&res)) {
      fill(lam_qp, z_qp);
      return done(SqpStatus::kQpFailed);
    }
    // 2. The QP (or the elastic QP).
    for (int i = 0; i < m; ++i) {
      qlo_[i] = finite_bound(gl_[i]) ? gl_[i] - g_[i] : -2 * kInfinity;
      qhi_[i] = finite_bound(gu_[i]) ? gu_[i] - g_[i] : 2 * kInfinity;
    }
    for (int j = 0; j < n; ++j) {
      qlb_[j] = finite_bound(xl_[j]) ? xl_[j] - x_[j] : -2 * kInfinity;
      qub_[j] = finite_bound(xu_[j]) ? xu_[j] - x_[j] : 2 * kInfinity;
      // The step bound (a box trust region kept by the line search's history).
      if (delta < kInfinity) {
        qlb_[j] = std::max(qlb_[j], -delta);
        qub_[j] = std::min(qub_[j], delta);
      }
    }
    QpStatus st = qp_.solve(grad_, C_, qlo_, qhi_, qlb_, qub_, &warm_active_, &qres_);
    res.qp_changes += qres_.changes;
    if (st == QpStatus::kInfeasible && delta < kInfinity) {
      // The step bound made the linearisation inconsistent: drop it for this iteration.
      delta = 2 * kInfinity;
      for (int j = 0; j < n; ++j) {
        qlb_[j] = finite_bound(xl_[j]) ? xl_[j] - x_[j] : -2 * kInfinity;
        qub_[j] = finite_bound(xu_[j]) ? xu_[j] - x_[j] : 2 * kInfinity;
      }
      st = qp_.solve(grad_, C_, qlo_, qhi_, qlb_, qub_, &warm_active_, &qres_);
      res.qp_changes += qres_.changes;
    }
    double lin_viol = 0.0;
    bool elastic = false;
    if (st == QpStatus::kOptimal) {
      d_ = qres_.x;
      warm_active_ = qres_.active;
    } else if (st == QpStatus::kInfeasible) {
      if (!solve_elastic(nu, &lin_viol)) {
        fill(lam_qp, z_qp);
        return done(SqpStatus::kQpFailed);
      }
      res.qp_changes += qel_.changes;
      elastic = true;
      ++res.elastic_iterations;
    } else {
      fill(lam_qp, z_qp);
      return done(SqpStatus::kQpFailed);
    }
    if (!d_.allFinite()) {
      fill(lam_qp, z_qp);
      return done(SqpStatus::kInvalidNumber);
    }
    lam_qp = qres_.lambda;
    z_qp = qres_.z;
    // 3. Penalty parameter: above the multipliers, and large enough for descent.
    const double viol1 = row_violation_l1(g_);
    const double gd = grad_.dot(d_);
    bd_.noalias() = B_ * d_;
    const double dBd = d_.dot(bd_);
    // Powell's rule: above the multipliers, and allowed to come down when they do.
    const double lam_max =
        std::max(lam_qp.lpNorm<Eigen::Infinity>(), z_qp.lpNorm<Eigen::Infinity>());
    nu = std::max(1.01 * lam_max + 1e-8, 0.5 * (nu + 1.01 * lam_max + 1e-8));
    // With the QP's own step, nu > |lambda|_inf makes d a descent direction of the merit
    // (Nocedal & Wright, Thm 18.2); the elastic step also needs Eq. 18.36.
    const double decrease = viol1 - lin_viol;
    if (elastic && decrease > 0.0) {
      nu = std::max(nu, (gd + 0.5 * std::max(dBd, 0.0)) / (0.9 * decrease));
    } else if (elastic && viol1 > options_.feasibility_tol &&
               d_.lpNorm<Eigen::Infinity>() <= 1e-12 * (1.0 + x_.lpNorm<Eigen::Infinity>())) {
      // The linearised infeasibility cannot be reduced: a stationary point of the violation.
      fill(lam_qp, z_qp);
      return done(SqpStatus::kInfeasible);
    }
    const double D = gd + nu * (lin_viol - viol1);
    const double phi0 = f + nu * viol1;
    // 4. Line search on the l1 merit, with a second-order correction on a rejected full step.
    double alpha = 1.0, ft = 0.0;
    bool accepted = false, soc_tried = false;
    auto clamp_into = [&](Eigen::VectorXd& v) {
      for (int j = 0; j < n; ++j) {
        if (finite_bound(xl_[j])) v[j] = std::max(v[j], xl_[j]);
        if (finite_bound(xu_[j])) v[j] = std::min(v[j], xu_[j]);
      }
    };
    // Filter (Waechter & Biegler 2006, the line-search filter of Ipopt, on theta = the l1
    // row violation and f) or the l1 merit.
    const double theta = theta_of(g_);
    const double theta_inf = row_violation_max(g_);
    bool f_type = false;
    auto acceptable = [&](double ft_, double tht, double a) {
      if (!options_.filter) return ft_ + nu * tht <= phi0 + options_.armijo * a * D;
      if (tht > theta_max) return false;
      // An elastic step exists to reduce the violation, and the l_inf elastic QP reduces the
      // largest row violation to first order (not always the l1 sum): it must reduce that.
      if (elastic) return row_violation_max(gt_) <= (1.0 - kGammaTheta) * theta_inf;
      for (const auto& [th_j, f_j] : filter_) {
        if (tht >= (1.0 - kGammaTheta) * th_j && ft_ >= f_j - kGammaF * th_j) return false;
      }
      const bool switching = gd < 0.0 && a * std::pow(-gd, 2.3) > std::pow(theta, 1.1);
      if (theta <= theta_min && switching) {
        f_type = true;
        return ft_ <= f + options_.armijo * a * gd;
      }
      f_type = false;
      return tht <= (1.0 - kGammaTheta) * theta || ft_ <= f - kGammaF * theta;
    };
    while (!accepted) {
      xt_ = x_ + alpha * d_;
      clamp_into(xt_);
      const bool ok = eval_point(nlp, xt_, &ft, &gt_);
      const double tht = ok ? theta_of(gt_) : kBig;
      const double phit = ok ? ft + nu * tht : kBig;
      if (ok && acceptable(ft, tht, alpha)) {
        accepted = true;
        break;
      }
      if (options_.print_level > 1) {
        std::fprintf(stderr,
                     "  trial alpha %.3g ok %d f %.10g theta %.4e (theta0 %.4e f0 %.10g gd %.3e)\n",
                     alpha, ok ? 1 : 0, ft, tht, theta, f, gd);
      }
      if (alpha == 1.0 && ok && !soc_tried && options_.second_order_correction && !elastic) {
        soc_tried = true;
        // Rows shifted by the curvature seen along d: c(x + d) - c(x) - J d.
        for (int i = 0; i < m; ++i) {
          const double shift = gt_[i] - g_[i] - C_.col(i).dot(d_);
          qlo_[i] = finite_bound(gl_[i]) ? gl_[i] - g_[i] - shift : -2 * kInfinity;
          qhi_[i] = finite_bound(gu_[i]) ? gu_[i] - g_[i] - shift : 2 * kInfinity;
        }
        const QpStatus ss = qp_.solve(grad_, C_, qlo_, qhi_, qlb_, qub_, &warm_active_, &qsoc_);
        res.qp_changes += qsoc_.changes;
        if (ss == QpStatus::kOptimal && qsoc_.x.allFinite()) {
          dsoc_ = qsoc_.x;
          Eigen::VectorXd& xs = xt_;
          xs = x_ + dsoc_;
          clamp_into(xs);
          double fs = 0.0;
          if (eval_point(nlp, xs, &fs, &gt_) && acceptable(fs, theta_of(gt_), 1.0)) {
            ft = fs;
            accepted = true;
            ++res.second_order_corrections;
            break;
          }
        }
      }
      // Backtrack: quadratic interpolation of the merit, within [0.1, 0.5] of the step.
      double next = 0.5 * alpha;
      if (ok && std::isfinite(phit) && D < 0.0) {
        const double denom = 2.0 * (phit - phi0 - alpha * D);
        if (denom > 0.0) next = -D * alpha * alpha / denom;
      }
      alpha = std::clamp(next, 0.1 * alpha, 0.5 * alpha);
      if (alpha < options_.min_step) {
        // Restoration: the step of least B-norm to the linearised rows (the elastic one if
        // they are inconsistent), accepted on a decrease of the violation alone.
        if (!(options_.filter && theta_inf > options_.feasibility_tol && restore(nlp, theta_inf))) {
          fill(lam_qp, z_qp);
          return done(SqpStatus::kLineSearchFailed);
        }
        ++res.restoration_steps;
        filter_.emplace_back(theta, f);
        ft = f_restored_;
        alpha = 0.0;  // the restoration step is already in xt_, gt_
        accepted = true;
        f_type = true;  // the filter entry is added above
        break;
      }
    }
    if (options_.print_level > 0) {
      std::fprintf(
          stderr,
          "sqp %3d f %.10g viol1 %.3e |d| %.3e alpha %.3g nu %.3e D %.3e tau %.2e rho %.2e "
          "qp %s changes %d active %zu elastic %d\n",
          res.iterations, f, viol1, d_.lpNorm<Eigen::Infinity>(), alpha, nu, D, tau_last_,
          rho_last_, to_string(st), qres_.changes, qres_.active.size(), elastic ? 1 : 0);
    }
    // 5. Move; multipliers follow the step.
    if (options_.filter && !f_type) filter_.emplace_back(theta, f);
    // The step bound: shrink to a step the line search had to cut, relax after full steps.
    const double dnorm = d_.lpNorm<Eigen::Infinity>();
    if (!options_.step_bound) {
      // no step bound
    } else if (alpha < 1.0) {
      delta = std::max(options_.min_step_bound, alpha * dnorm);
    } else if (delta < kInfinity && dnorm >= 0.5 * delta) {
      delta = 4.0 * delta > options_.max_step_bound ? 2 * kInfinity : 4.0 * delta;
    }
    // Box multipliers are no NLP multipliers: keep only those of the real bounds.
    for (int j = 0; j < n; ++j) {
      if (z_qp[j] > 0.0 && !(finite_bound(xu_[j]) && qub_[j] == xu_[j] - x_[j])) z_qp[j] = 0.0;
      if (z_qp[j] < 0.0 && !(finite_bound(xl_[j]) && qlb_[j] == xl_[j] - x_[j])) z_qp[j] = 0.0;
    }
    x_ = xt_;
    g_ = gt_;
    f = ft;
    if (!eval_derivatives(nlp, x_)) {
      fill(lam_qp, z_qp);
      return done(SqpStatus::kInvalidNumber);
    }
    // 6. Multipliers at the new point: least squares on the QP's active set (the QP's own are
    // those of the convexified model and can be far off while B differs from H), then the
    // convergence test with them.
    least_squares_multipliers(&lam_qp, &z_qp);
    lambda_ = lam_qp;
    double stat, compl_, viol;
    kkt(lam_qp, z_qp, &stat, &compl_, &viol);
    const double s = std::max(1.0, grad_.lpNorm<Eigen::Infinity>());
    if (viol <= options_.feasibility_tol && stat <= options_.tol * s &&
        compl_ <= options_.tol * s) {
      fill(lam_qp, z_qp);
      return done(SqpStatus::kSolved);
    }
  }
}

}  // namespace ofn::sqp
