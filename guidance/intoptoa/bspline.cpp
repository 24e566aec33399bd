#include "guidance/intoptoa/bspline.h"
#include "core/config.h"

#include <Eigen/Dense>
#include <algorithm>
#include <string>

namespace ofn::intoptoa {
namespace {
constexpr int kMaxOrder = 12;  // bounds the stack arrays of eval_basis
}

BSpline::BSpline(const BSplineSpec& spec) : spec_(spec) {
  const int k = spec.order, s = spec.smoothness, l = spec.intervals;
  if (k < 1 || k > kMaxOrder) {
    throw core::ConfigError(
        core::in_code("BSplineSpec"), "order",
        "expected an order in [1, " + std::to_string(kMaxOrder) + "], got " + std::to_string(k));
  }
  if (s < 0 || s >= k) {
    throw core::ConfigError(core::in_code("BSplineSpec"), "smoothness",
                            "expected a smoothness in [0, order - 1], got " + std::to_string(s));
  }
  if (l < 1)
    throw core::ConfigError(core::in_code("BSplineSpec"), "intervals",
                            "expected at least 1 interval, got " + std::to_string(l));
  if (!(spec.grading >= 1.0 && spec.grading <= 4.0))
    throw core::ConfigError(core::in_code("BSplineSpec"), "grading",
                            "expected a grading in [1, 4], got " + std::to_string(spec.grading));
  n_coeff_ = l * (k - s) + s;
  // Clamped ends (multiplicity k), interior breakpoints with multiplicity k - s.
  knots_.assign(k, 0.0);
  for (int b = 1; b < l; ++b) {
    const double knot = graded_point(static_cast<double>(b) / l, spec.grading);
    for (int m = 0; m < k - s; ++m) knots_.push_back(knot);
  }
  for (int m = 0; m < k; ++m) knots_.push_back(1.0);
}

int BSpline::first_active(double t) const {
  const int k = spec_.order;
  t = std::clamp(t, 0.0, 1.0);
  // Span mu with knots[mu] <= t < knots[mu + 1], mu in [k - 1, p - 1].
  if (t >= 1.0) return n_coeff_ - k;
  const auto it = std::upper_bound(knots_.begin() + k, knots_.begin() + n_coeff_, t);
  const int mu = static_cast<int>(it - knots_.begin()) - 1;
  return mu - (k - 1);
}

int BSpline::eval_basis(double t, int n_deriv, double* out) const {
  // Piegl & Tiller, The NURBS Book, algorithm A2.3 (basis functions and derivatives).
  const int k = spec_.order;
  const int p = k - 1;
  t = std::clamp(t, 0.0, 1.0);
  const int first = first_active(t);
  const int i = first + p;
  const int n = std::min(n_deriv, p);
  const std::vector<double>& U = knots_;
  double ndu[kMaxOrder][kMaxOrder];
  double left[kMaxOrder], right[kMaxOrder];
  double a[2][kMaxOrder];
  ndu[0][0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = t - U[i + 1 - j];
    right[j] = U[i + j] - t;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      ndu[j][r] = right[r + 1] + left[j - r];
      const double temp = ndu[r][j - 1] / ndu[j][r];
      ndu[r][j] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    ndu[j][j] = saved;
  }
  for (int j = 0; j <= p; ++j) out[j] = ndu[j][p];
  for (int r = 0; r <= p; ++r) {
    int s1 = 0, s2 = 1;
    a[0][0] = 1.0;
    for (int kk = 1; kk <= n; ++kk) {
      double d = 0.0;
      const int rk = r - kk, pk = p - kk;
      if (r >= kk) {
        a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
        d = a[s2][0] * ndu[rk][pk];
      }
      const int j1 = (rk >= -1) ? 1 : -rk;
      const int j2 = (r - 1 <= pk) ? kk - 1 : p - r;
      for (int j = j1; j <= j2; ++j) {
        a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
        d += a[s2][j] * ndu[rk + j][pk];
      }
      if (r <= pk) {
        a[s2][kk] = -a[s1][kk - 1] / ndu[pk + 1][r];
        d += a[s2][kk] * ndu[r][pk];
      }
      out[kk * k + r] = d;
      std::swap(s1, s2);
    }
  }
  double fac = p;
  for (int kk = 1; kk <= n; ++kk) {
    for (int j = 0; j <= p; ++j) out[kk * k + j] *= fac;
    fac *= (p - kk);
  }
  for (int kk = n + 1; kk <= n_deriv; ++kk) {
    for (int j = 0; j <= p; ++j) out[kk * k + j] = 0.0;
  }
  return first;
}

double BSpline::eval(const double* coeffs, double t, int deriv) const {
  double buf[kMaxOrder * kMaxOrder];
  const int k = spec_.order;
  if (deriv >= k) return 0.0;
  const int first = eval_basis(t, deriv, buf);
  double sum = 0.0;
  for (int i = 0; i < k; ++i) sum += buf[deriv * k + i] * coeffs[first + i];
  return sum;
}

double BSpline::basis(int i, double t, int deriv) const {
  double buf[kMaxOrder * kMaxOrder];
  const int k = spec_.order;
  if (deriv >= k) return 0.0;
  const int first = eval_basis(t, deriv, buf);
  if (i < first || i >= first + k) return 0.0;
  return buf[deriv * k + (i - first)];
}

std::vector<double> fit_bspline(const BSpline& basis, const std::vector<double>& t,
                                const std::vector<double>& y, double reg) {
  const int n = basis.num_coefficients();
  const int k = basis.order();
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  double buf[kMaxOrder * kMaxOrder];
  for (std::size_t j = 0; j < t.size() && j < y.size(); ++j) {
    const int first = basis.eval_basis(t[j], 0, buf);
    for (int a = 0; a < k; ++a) {
      b(first + a) += buf[a] * y[j];
      for (int c = 0; c < k; ++c) N(first + a, first + c) += buf[a] * buf[c];
    }
  }
  // Second-difference regulariser (and a tiny ridge) so the system is always positive definite.
  for (int i = 0; i + 2 < n; ++i) {
    const int idx[3] = {i, i + 1, i + 2};
    const double w[3] = {1.0, -2.0, 1.0};
    for (int a = 0; a < 3; ++a) {
      for (int c = 0; c < 3; ++c) N(idx[a], idx[c]) += reg * w[a] * w[c];
    }
  }
  N.diagonal().array() += 1e-12 * (1.0 + N.diagonal().maxCoeff());
  const Eigen::VectorXd c = N.ldlt().solve(b);
  return std::vector<double>(c.data(), c.data() + n);
}

}  // namespace ofn::intoptoa
