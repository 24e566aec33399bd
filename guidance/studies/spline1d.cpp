#include "guidance/studies/spline1d.h"
#include "core/config.h"

#include <algorithm>
#include <cmath>

namespace ofn::studies {
namespace {
void check(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 2) {
    throw core::ConfigError(core::in_code("interpolant"), "x, y",
                            "expected >= 2 samples of equal count");
  }
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (!(x[i] > x[i - 1]))
      throw core::ConfigError(core::in_code("interpolant"), "x",
                              "expected strictly increasing samples");
  }
}
std::size_t segment(const std::vector<double>& x, double t) {
  const auto it = std::upper_bound(x.begin(), x.end(), t);
  std::size_t i = static_cast<std::size_t>(it - x.begin());
  if (i == 0) return 0;
  return std::min(i - 1, x.size() - 2);
}
}  // namespace

CubicSpline::CubicSpline(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)) {
  check(x_, y_);
  const std::size_t n = x_.size();
  m_.assign(n, 0.0);
  if (n < 3) return;
  // Tridiagonal system for the second derivatives, natural ends (m_0 = m_n-1 = 0).
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 0.0), r(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = x_[i] - x_[i - 1], h1 = x_[i + 1] - x_[i];
    a[i] = h0 / 6.0;
    b[i] = (h0 + h1) / 3.0;
    c[i] = h1 / 6.0;
    r[i] = (y_[i + 1] - y_[i]) / h1 - (y_[i] - y_[i - 1]) / h0;
  }
  for (std::size_t i = 1; i < n; ++i) {
    const double w = a[i] / b[i - 1];
    b[i] -= w * c[i - 1];
    r[i] -= w * r[i - 1];
  }
  m_[n - 1] = r[n - 1] / b[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) m_[i] = (r[i] - c[i] * m_[i + 1]) / b[i];
}

Eval1d CubicSpline::operator()(double t) const {
  const std::size_t i = segment(x_, t);
  const double h = x_[i + 1] - x_[i];
  auto at = [&](double s) {
    const double A = (x_[i + 1] - s) / h, B = (s - x_[i]) / h;
    Eval1d e;
    e.f = A * y_[i] + B * y_[i + 1] +
          ((A * A * A - A) * m_[i] + (B * B * B - B) * m_[i + 1]) * h * h / 6.0;
    e.df = (y_[i + 1] - y_[i]) / h +
           (-(3 * A * A - 1) * m_[i] + (3 * B * B - 1) * m_[i + 1]) * h / 6.0;
    e.d2f = A * m_[i] + B * m_[i + 1];
    return e;
  };
  if (t < x_.front()) {
    Eval1d e = at(x_.front());
    return {e.f + e.df * (t - x_.front()), e.df, 0.0};
  }
  if (t > x_.back()) {
    Eval1d e = at(x_.back());
    return {e.f + e.df * (t - x_.back()), e.df, 0.0};
  }
  return at(t);
}

MonotoneCubic::MonotoneCubic(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)) {
  check(x_, y_);
  const std::size_t n = x_.size();
  std::vector<double> s(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) s[i] = (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
  d_.assign(n, 0.0);
  d_[0] = s[0];
  d_[n - 1] = s[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i)
    d_[i] = (s[i - 1] * s[i] <= 0.0) ? 0.0 : 0.5 * (s[i - 1] + s[i]);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (s[i] == 0.0) {
      d_[i] = d_[i + 1] = 0.0;
      continue;
    }
    const double a = d_[i] / s[i], b = d_[i + 1] / s[i];
    const double q = a * a + b * b;
    if (q > 9.0) {
      const double tau = 3.0 / std::sqrt(q);
      d_[i] = tau * a * s[i];
      d_[i + 1] = tau * b * s[i];
    }
  }
}

Eval1d MonotoneCubic::operator()(double t) const {
  if (t <= x_.front()) return {y_.front(), 0.0, 0.0};
  if (t >= x_.back()) return {y_.back(), 0.0, 0.0};
  const std::size_t i = segment(x_, t);
  const double h = x_[i + 1] - x_[i];
  const double u = (t - x_[i]) / h;
  const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
  const double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
  const double d00 = 6 * u * u - 6 * u, d10 = 3 * u * u - 4 * u + 1;
  const double d01 = -6 * u * u + 6 * u, d11 = 3 * u * u - 2 * u;
  const double s00 = 12 * u - 6, s10 = 6 * u - 4, s01 = -12 * u + 6, s11 = 6 * u - 2;
  Eval1d e;
  e.f = h00 * y_[i] + h10 * h * d_[i] + h01 * y_[i + 1] + h11 * h * d_[i + 1];
  e.df = (d00 * y_[i] + d10 * h * d_[i] + d01 * y_[i + 1] + d11 * h * d_[i + 1]) / h;
  e.d2f = (s00 * y_[i] + s10 * h * d_[i] + s01 * y_[i + 1] + s11 * h * d_[i + 1]) / (h * h);
  return e;
}

}  // namespace ofn::studies
