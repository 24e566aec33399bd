// The offline time-optimal baseline of the benchmark cases (reproduction.md §1, thesis §6.1):
// the minimum-time rest-to-rest trajectory of a point mass (double integrator) from a start to a
// goal, with full knowledge of the obstacles, under the benchmark's limits (horizontal speed,
// vertical speed, norm of the acceleration vector) and its clearance box (no obstacle point
// within `clearance_horizontal` horizontally and `clearance_vertical` vertically at once).
//
// Transcription: the flat outputs x, y, z are B-splines in normalised time tau in [0, 1]
// (guidance/intoptoa/bspline.h), t = tau T, variables [c_x(p), c_y(p), c_z(p), T], cost T. The
// default basis is order 3, smoothness 2 (C^1, piecewise-constant acceleration: the double
// integrator with l equal steps of T / l). Rest at both ends: the first two and the last two
// coefficients of every axis are fixed (p and v at the ends; the end accelerations are free).
//
// Rows (all SI):
//   - horizontal speed^2 <= v_h^2 and |w| <= v_v at the interior breakpoints (and at
//     `limit_subdivisions - 1` points inside each interval). For order 3 the velocity is
//     piecewise linear, so these convex limits hold everywhere between the points;
//   - |a|^2 <= a_max^2 at the middle of each of the `limit_subdivisions` parts of every interval
//     (for order 3 the acceleration is constant over an interval: exact);
//   - per obstacle and clearance point (`clearance_points` per interval, ends excluded):
//     smax_k(d_xy / R, d_z / V) >= 1 + ln(2) / k, where d_xy is the signed horizontal distance to
//     the obstacle's footprint, d_z the signed vertical distance to its height interval,
//     R = clearance_horizontal + margin, V = clearance_vertical + margin, and
//     smax_k(u, w) = ln(e^(k u) + e^(k w)) / k is the log-sum-exp smooth maximum. Because
//     max <= smax_k <= max + ln(2) / k, the row implies max(d_xy / R, d_z / V) >= 1, i.e. the
//     point is outside the clearance box of the obstacle (exact at a corner, conservative by at
//     most ln(2) / k of the clearance on a face).
// Derivatives: each row is written once as a function of its 2 to 4 quantities (the axis values of
// the row's derivative of the curve, and T; the clearance rows: the position) and evaluated on
// hyper-dual numbers (guidance/intoptoa/hyperdual.h), which give its exact gradient and Hessian;
// both are chained to the coefficients through the basis weights. The footprint distance is
// exact off a face (Hessian 0), off a corner (the distance to a point) and on a disc.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "guidance/intoptoa/bspline.h"
#include "guidance/intoptoa/nlp.h"

namespace ofn::baseline {

/// An obstacle as the baseline sees it: a vertical prism over a horizontal footprint (a rectangle
/// of half sizes `half_size` along its own axes, turned by `yaw` from world x, or a disc of
/// `radius`) between heights z_min and z_max.
struct Obstacle {
  enum class Footprint { kRectangle, kDisc };
  std::string name;
  Footprint footprint = Footprint::kRectangle;
  Eigen::Vector2d center_W = Eigen::Vector2d::Zero();   ///< footprint centre [m]
  Eigen::Vector2d half_size = Eigen::Vector2d::Zero();  ///< rectangle half sizes [m]
  double yaw = 0.0;                                     ///< rectangle x axis from world x [rad]
  double radius = 0.0;                                  ///< disc radius [m]
  double z_min = 0.0;                                   ///< bottom [m]
  double z_max = 0.0;                                   ///< top [m]
  /// True if nothing can pass below it (it stands on the ground): then d_z = z - z_max.
  bool grounded = true;
};

/// Limits and clearance of the benchmark (defaults: thesis §6.1 in SI).
struct Limits {
  double speed_horizontal = 3.048;      ///< [m/s] (10 ft/s)
  double speed_vertical = 1.524;        ///< [m/s] (5 ft/s)
  double accel = 0.499872;              ///< norm of the acceleration vector [m/s^2] (1.64 ft/s^2)
  double clearance_horizontal = 7.62;   ///< [m] (25 ft)
  double clearance_vertical = 6.03504;  ///< [m] (19.8 ft)
};

/// Transcription settings (the same for every scene).
struct ProblemSettings {
  intoptoa::BSplineSpec spline{3, 2, 80};  ///< order, smoothness, intervals
  int limit_subdivisions = 1;              ///< limit points per interval (see above)
  int clearance_points = 4;                ///< clearance points per interval
  double clearance_margin = 0.05;          ///< added to both clearances in the rows [m]
  double sharpness = 40.0;                 ///< k of the smooth maximum
  double min_height = 1.0;                 ///< every z coefficient >= this (convex hull) [m]
  double t_min = 1.0;                      ///< bounds of T [s]
  double t_max = 1000.0;
};

/// Signed clearance measure of a point against one obstacle: smax_k(d_xy / R, d_z / V) and its
/// gradient with respect to the point (if grad != nullptr). >= 1 + ln(2)/k means outside the box.
double clearance_measure(const Obstacle& o, const Eigen::Vector3d& p, double R, double V, double k,
                         Eigen::Vector3d* grad);

/// Signed horizontal distance from (x, y) to the footprint (negative inside) and its gradient.
double footprint_distance(const Obstacle& o, const Eigen::Vector2d& p, Eigen::Vector2d* grad);

/// One rest-to-rest leg of the baseline as a SparseNlp.
class BaselineProblem : public intoptoa::SparseNlp {
 public:
  /// Throws core::ConfigError on an invalid spline spec or settings. `clearance_active`
  /// (optional, size obstacles x num_clearance_points(), obstacle-major) selects the clearance
  /// rows that are built; null: all of them.
  BaselineProblem(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
                  std::vector<Obstacle> obstacles, const Limits& limits,
                  const ProblemSettings& settings,
                  const std::vector<std::uint8_t>* clearance_active = nullptr);

  /// Clearance points per leg (interval points, ends excluded): intervals x clearance_points - 1.
  int num_clearance_points() const;
  /// Clearance rows built (<= obstacles x num_clearance_points()).
  int num_clearance_rows() const { return clearance_rows_; }
  /// Positions [m] of the clearance points at x, in order.
  std::vector<Eigen::Vector3d> clearance_points_W(const double* x) const;
  /// The clearance measure of obstacle `o` at point p (>= clearance_threshold(): outside).
  double point_measure(int o, const Eigen::Vector3d& p) const;

  const intoptoa::BSpline& basis() const { return basis_; }
  int num_coefficients() const { return p_; }
  int t_index() const { return 3 * p_; }
  const Limits& limits() const { return limits_; }
  const Eigen::Vector3d& start() const { return start_; }
  const Eigen::Vector3d& goal() const { return goal_; }
  const ProblemSettings& settings() const { return settings_; }
  const std::vector<Obstacle>& obstacles() const { return obstacles_; }
  /// Right-hand side of the clearance rows: 1 + ln(2) / k.
  double clearance_threshold() const;

  /// Variables from per-axis coefficients and T (the end coefficients are overwritten with the
  /// rest conditions).
  std::vector<double> pack(const std::vector<double>& cx, const std::vector<double>& cy,
                           const std::vector<double>& cz, double t_f) const;

  /// Max violation of the rows and variable bounds at x (0 if feasible), and the kind of the
  /// worst row ("speed_h", "speed_v", "accel", "clearance", "bounds").
  double max_violation(const double* x, std::string* worst = nullptr) const;

  // SparseNlp
  int num_variables() const override { return 3 * p_ + 1; }
  int num_constraints() const override { return static_cast<int>(rows_.size()); }
  int jacobian_nnz() const override { return jac_nnz_; }
  int hessian_nnz() const override { return static_cast<int>(hess_rows_.size()); }
  void variable_bounds(double* lo, double* hi) const override;
  void constraint_bounds(double* lo, double* hi) const override;
  void jacobian_structure(int* rows, int* cols) const override;
  void hessian_structure(int* rows, int* cols) const override;
  bool eval_f(const double* x, double* f) const override;
  bool eval_grad_f(const double* x, double* grad) const override;
  bool eval_g(const double* x, double* g) const override;
  bool eval_jac_g(const double* x, double* values) const override;
  bool eval_h(const double* x, double obj_factor, const double* lambda,
              double* values) const override;

 private:
  enum class Kind { kSpeedH, kSpeedV, kAccel, kClearance };
  struct Row {
    Kind kind = Kind::kSpeedH;
    int obstacle = -1;
    int first = 0;              ///< first active coefficient
    std::vector<double> w;      ///< basis weights (order() values) of the row's derivative
    std::vector<int> vars;      ///< local variables (global indices), axis blocks then T
    int jac_offset = 0;         ///< first Jacobian value of the row
    std::vector<int> hess_idx;  ///< Hessian value index of local pair (a, b), a >= b, row-major
  };
  int num_axes(Kind k) const;
  bool uses_t(Kind k) const { return k != Kind::kClearance; }
  static constexpr int kMaxQ = 4;  // quantities of a row: at most 3 axes and T
  // The row's quantities q at x (axis values, then T if the row uses it); returns their number.
  int row_quantities(const Row& r, const double* x, double* q) const;
  template <class S>
  S row_phi(const Row& r, const S* q) const;
  template <int N, int O>
  void row_derivatives(const Row& r, const double* q, double* phi, double* grad,
                       double* hess) const;
  template <int O>
  void row_of_order(const Row& r, const double* q, int nq, double* phi, double* grad,
                    double* hess) const;
  // The row value, its gradient dphi/dq and (if hess) Hessian d2phi/dq2, row-major nq x nq.
  bool row_local(const Row& r, const double* x, double* phi, double* grad, double* hess) const;
  Eigen::Vector3d start_, goal_;
  std::vector<Obstacle> obstacles_;
  Limits limits_;
  ProblemSettings settings_;
  intoptoa::BSpline basis_;
  int p_ = 0;
  double R_ = 0.0, V_ = 0.0;
  std::vector<Row> rows_;
  int clearance_rows_ = 0;
  int jac_nnz_ = 0;
  std::vector<int> hess_rows_, hess_cols_;
};

}  // namespace ofn::baseline
