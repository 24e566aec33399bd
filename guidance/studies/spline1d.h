// One-dimensional interpolants of discrete samples with first and second derivatives, for the
// terminal manifold (thesis Eq. 78: cubic-spline interpolation of discrete points) and the
// sensed terrain contour (Eq. 82).
#pragma once

#include <vector>

namespace ofn::studies {

/// f, f', f'' at a point.
struct Eval1d {
  double f = 0.0, df = 0.0, d2f = 0.0;
};

/// Natural cubic spline through (x_i, y_i), x strictly increasing, n >= 2. Outside [x_0, x_n-1]
/// it continues linearly with the end slope (so derivatives stay finite).
class CubicSpline {
 public:
  CubicSpline() = default;
  /// Throws core::ConfigError if x is not strictly increasing or sizes differ / n < 2.
  CubicSpline(std::vector<double> x, std::vector<double> y);
  Eval1d operator()(double t) const;
  bool empty() const { return x_.empty(); }
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }

 private:
  std::vector<double> x_, y_, m_;  // m_: second derivatives at the knots
};

/// Monotone piecewise-cubic Hermite interpolant (Fritsch-Carlson): no overshoot at steps such as
/// a building's wall, C1 (f'' jumps at the knots). Constant outside the samples.
class MonotoneCubic {
 public:
  MonotoneCubic() = default;
  MonotoneCubic(std::vector<double> x, std::vector<double> y);
  Eval1d operator()(double t) const;
  bool empty() const { return x_.empty(); }

 private:
  std::vector<double> x_, y_, d_;
};

}  // namespace ofn::studies
