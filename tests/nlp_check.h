// The one finite-difference harness of ofnsim's NLPs (intoptoa::SparseNlp): the horizon problem,
// the baseline's leg problem and the chapter-3 multi-phase problems are all checked by it.
//
// At a point x, with multipliers lambda and objective factor sigma:
//   - the cost gradient against central differences of eval_f;
//   - the Jacobian against central differences of eval_g, and every non-zero of the difference
//     inside the declared structure, which has no duplicate entry;
//   - the Hessian of the Lagrangian sigma f + lambda^T g against central differences of its
//     gradient (eval_grad_f and eval_jac_g), entries in the lower triangle, no duplicates, and
//     every non-zero of the difference inside the declared structure.
// Steps are relative to max(1, |x_i|); an error is compared with tol * (1 + |difference|).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "guidance/intoptoa/nlp.h"

namespace ofn::test {

struct NlpCheckOptions {
  double grad_tol = 1e-6;     ///< cost gradient
  double jac_tol = 1e-5;      ///< Jacobian
  double hess_tol = 2e-4;     ///< Hessian of the Lagrangian
  double first_step = 1e-6;   ///< relative step of the first differences
  double second_step = 1e-5;  ///< relative step of the differences of the gradient
  /// A difference larger than this must lie inside the declared structure.
  double structure_eps = 1e-6;
  bool check_grad = true;
};

namespace detail {

inline std::vector<double> dense_jacobian(const intoptoa::SparseNlp& nlp, const double* x) {
  const int n = nlp.num_variables(), m = nlp.num_constraints(), nnz = nlp.jacobian_nnz();
  std::vector<int> r(nnz), c(nnz);
  std::vector<double> v(nnz);
  nlp.jacobian_structure(r.data(), c.data());
  EXPECT_TRUE(nlp.eval_jac_g(x, v.data())) << "eval_jac_g failed";
  std::vector<double> J(static_cast<std::size_t>(m) * n, 0.0);
  for (int e = 0; e < nnz; ++e) J[static_cast<std::size_t>(r[e]) * n + c[e]] += v[e];
  return J;
}

/// sigma grad f + J^T lambda.
inline std::vector<double> lagrangian_gradient(const intoptoa::SparseNlp& nlp, const double* x,
                                               double sigma, const std::vector<double>& lambda) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  std::vector<double> g(n);
  EXPECT_TRUE(nlp.eval_grad_f(x, g.data())) << "eval_grad_f failed";
  for (double& v : g) v *= sigma;
  const std::vector<double> J = dense_jacobian(nlp, x);
  for (int r = 0; r < m; ++r)
    for (int i = 0; i < n; ++i) g[i] += J[static_cast<std::size_t>(r) * n + i] * lambda[r];
  return g;
}

inline double step_of(double xi, double rel) {
  return rel * std::max(1.0, std::abs(xi));
}

}  // namespace detail

/// Checks the NLP's derivatives at x (see the file comment); `what` names the case in messages.
inline void expect_nlp_derivatives(const intoptoa::SparseNlp& nlp, const std::vector<double>& x,
                                   const std::vector<double>& lambda, double sigma,
                                   const std::string& what, const NlpCheckOptions& o = {}) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  ASSERT_EQ(static_cast<int>(x.size()), n) << what;
  ASSERT_EQ(static_cast<int>(lambda.size()), m) << what;

  if (o.check_grad) {
    std::vector<double> grad(n);
    ASSERT_TRUE(nlp.eval_grad_f(x.data(), grad.data())) << what;
    for (int i = 0; i < n; ++i) {
      const double h = detail::step_of(x[i], o.first_step);
      std::vector<double> xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      double fp = 0.0, fm = 0.0;
      ASSERT_TRUE(nlp.eval_f(xp.data(), &fp)) << what;
      ASSERT_TRUE(nlp.eval_f(xm.data(), &fm)) << what;
      const double fd = (fp - fm) / (2 * h);
      EXPECT_NEAR(grad[i], fd, o.grad_tol * (1.0 + std::abs(fd))) << what << ": grad " << i;
    }
  }

  // Jacobian.
  std::set<std::pair<int, int>> jstruct;
  {
    std::vector<int> r(nlp.jacobian_nnz()), c(nlp.jacobian_nnz());
    nlp.jacobian_structure(r.data(), c.data());
    for (std::size_t e = 0; e < r.size(); ++e) jstruct.insert({r[e], c[e]});
    EXPECT_EQ(jstruct.size(), r.size()) << what << ": duplicate Jacobian entries";
  }
  const std::vector<double> J = detail::dense_jacobian(nlp, x.data());
  std::vector<double> gp(m), gm(m);
  for (int i = 0; i < n; ++i) {
    const double h = detail::step_of(x[i], o.first_step);
    std::vector<double> xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    ASSERT_TRUE(nlp.eval_g(xp.data(), gp.data())) << what;
    ASSERT_TRUE(nlp.eval_g(xm.data(), gm.data())) << what;
    for (int r = 0; r < m; ++r) {
      const double fd = (gp[r] - gm[r]) / (2 * h);
      EXPECT_NEAR(J[static_cast<std::size_t>(r) * n + i], fd, o.jac_tol * (1.0 + std::abs(fd)))
          << what << ": jac " << r << "," << i;
      if (std::abs(fd) > o.structure_eps) {
        EXPECT_TRUE(jstruct.count({r, i}))
            << what << ": non-zero outside the structure " << r << "," << i;
      }
    }
  }

  // Hessian of the Lagrangian (lower triangle) against differences of its gradient.
  const int hnz = nlp.hessian_nnz();
  std::vector<int> hr(hnz), hc(hnz);
  std::vector<double> hv(hnz);
  nlp.hessian_structure(hr.data(), hc.data());
  ASSERT_TRUE(nlp.eval_h(x.data(), sigma, lambda.data(), hv.data())) << what;
  std::vector<double> H(static_cast<std::size_t>(n) * n, 0.0);
  std::set<std::pair<int, int>> hstruct;
  for (int e = 0; e < hnz; ++e) {
    ASSERT_GE(hr[e], hc[e]) << what << ": Hessian entries must be in the lower triangle";
    H[static_cast<std::size_t>(hr[e]) * n + hc[e]] += hv[e];
    hstruct.insert({hr[e], hc[e]});
  }
  EXPECT_EQ(hstruct.size(), static_cast<std::size_t>(hnz)) << what << ": duplicate Hessian entries";
  for (int i = 0; i < n; ++i) {
    const double h = detail::step_of(x[i], o.second_step);
    std::vector<double> xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    const std::vector<double> lp = detail::lagrangian_gradient(nlp, xp.data(), sigma, lambda);
    const std::vector<double> lm = detail::lagrangian_gradient(nlp, xm.data(), sigma, lambda);
    for (int r = i; r < n; ++r) {
      const double fd = (lp[r] - lm[r]) / (2 * h);
      EXPECT_NEAR(H[static_cast<std::size_t>(r) * n + i], fd, o.hess_tol * (1.0 + std::abs(fd)))
          << what << ": hess " << r << "," << i;
      if (std::abs(fd) > o.structure_eps) {
        EXPECT_TRUE(hstruct.count({r, i}))
            << what << ": Hessian non-zero outside the structure " << r << "," << i;
      }
    }
  }
}

}  // namespace ofn::test
