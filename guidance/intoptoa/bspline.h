// B-spline basis on the normalised interval [0, 1] (thesis §2.1.7, Eq. 52–57): order k (degree
// k - 1), smoothness s at the interior breakpoints (the curve is C^(s-1) there, knot multiplicity
// m = k - s), l intervals (uniform, or graded towards t = 0). The end knots are clamped
// (multiplicity k), so the curve starts at the first coefficient and ends at the last. Number of
// coefficients p = l (k - s) + s (Eq. 53): k = 6, s = 4, l = 5 gives the thesis's 14 coefficients
// per flat output.
#pragma once

#include <cmath>
#include <vector>

namespace ofn::intoptoa {

/// Parameters of a B-spline basis. Valid when order >= 1, 0 <= smoothness < order, intervals >= 1.
struct BSplineSpec {
  int order = 6;       ///< k: polynomial degree + 1
  int smoothness = 4;  ///< s: the curve is C^(s-1) at interior breakpoints
  int intervals = 5;   ///< l: number of polynomial pieces over [0, 1]
  /// Interior breakpoints at (b / l)^grading, b = 1..l-1: 1 is the uniform basis; above 1 the
  /// pieces are shorter near t = 0 and longer near t = 1.
  double grading = 1.0;
};

/// u in [0, 1] graded towards 0: u^grading (u itself, bit for bit, at grading 1). The interior
/// breakpoints are graded_point(b / l, grading); HorizonProblem grades its nodes the same way.
inline double graded_point(double u, double grading) {
  return grading == 1.0 ? u : std::pow(u, grading);
}

/// An immutable B-spline basis over [0, 1]. Evaluation does not allocate.
class BSpline {
 public:
  /// Throws core::ConfigError if `spec` is not valid (load-time only).
  explicit BSpline(const BSplineSpec& spec = {});

  const BSplineSpec& spec() const { return spec_; }
  int order() const { return spec_.order; }
  /// p = l (k - s) + s.
  int num_coefficients() const { return n_coeff_; }
  /// Full knot vector (size p + k), non-decreasing, from 0 to 1.
  const std::vector<double>& knots() const { return knots_; }

  /// Index of the first of the `order()` basis functions that can be non-zero at `t` (t is
  /// clamped into [0, 1]); those are first .. first + order() - 1.
  int first_active(double t) const;

  /// Values of the `order()` active basis functions and their derivatives with respect to t up
  /// to `n_deriv` (0 <= n_deriv < order()) at `t`: out[r * order() + i] = d^r B_{first+i}/dt^r.
  /// `out` must hold (n_deriv + 1) * order() doubles. Returns `first`. Derivatives above the
  /// degree are zero; at a breakpoint the right-hand piece is used (left at t = 1).
  int eval_basis(double t, int n_deriv, double* out) const;

  /// d^deriv/dt^deriv of sum_i B_i(t) coeffs[i]; `coeffs` holds num_coefficients() values.
  double eval(const double* coeffs, double t, int deriv) const;

  /// d^deriv B_i / dt^deriv at t for one basis function (slow; for tests and fitting).
  double basis(int i, double t, int deriv) const;

 private:
  BSplineSpec spec_;
  int n_coeff_ = 0;
  std::vector<double> knots_;
};

/// Least-squares B-spline coefficients for samples (t_j, y_j), t_j in [0, 1]:
/// argmin_c sum_j (sum_i B_i(t_j) c_i - y_j)^2 + reg * ||D2 c||^2, where reg >= 0 is a small
/// second-difference regulariser that keeps the fit defined when samples are sparse.
/// Returns num_coefficients() values. Precondition: t.size() == y.size() >= 1.
std::vector<double> fit_bspline(const BSpline& basis, const std::vector<double>& t,
                                const std::vector<double>& y, double reg = 1e-9);

}  // namespace ofn::intoptoa
