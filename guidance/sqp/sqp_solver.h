// A dense SQP method for any SparseNlp (guidance/intoptoa/nlp.h), written for the receding-horizon
// problem of INTOPTOA (43 variables, ~190 rows; thesis §2.2 used NPSOL, a dense SQP, the same way).
//
// Per iteration at x with multipliers lambda:
//   - the exact Hessian H of the Lagrangian (nlp.eval_h) in a dense matrix; if it is not positive
//     definite, B = H + rho sum a_i a_i^T over the rows expected active (equalities and the last
//     QP's active set, normalised gradients a_i), which leaves the QP step unchanged while the
//     active set is right (the reduced Hessian is what matters), with the smallest rho of a
//     geometric sequence for which the Cholesky factorisation succeeds; only if the reduced
//     Hessian itself is indefinite is tau I added as well;
//   - the QP  min 1/2 d^T B d + grad f^T d  s.t.  g_lo - g <= J d <= g_hi - g,
//     x_lo - x <= d <= x_hi - x,  solved by the Goldfarb–Idnani QpSolver (qp_solver.h),
//     warm-started from the previous QP's active set;
//   - elastic mode when that QP is infeasible (inconsistent linearisation): one extra variable
//     s >= 0 relaxes every row side by s (an l_inf elastic QP, as in SLSQP's inconsistency
//     handling), weighted in the objective so the step first reduces the infeasibility;
//   - a backtracking (Armijo) line search on the l1 merit  f + nu sum_i viol_i(x), nu raised when
//     needed so the step is a descent direction (Nocedal & Wright, Eq. 18.36), and a
//     second-order correction when the full step is rejected (the Maratos effect): a second QP
//     with the same Hessian and the rows shifted by g(x + d) - g(x) - J d.
// It stops only at a point that satisfies the bounds of x exactly, the rows within
// `feasibility_tol`, and stationarity and complementarity within `tol` (the KKT residual is in
// the result), or reports why it stopped. Variable bounds hold at every iterate.
//
// Deterministic: no clocks or threads affect the iterates (cpu_time_s is a statistic only).
// Storage is sized at the first solve of a problem size; later solves of the same size do not
// allocate in the iteration. No global state: any number of SqpSolver objects may solve at once in
// different threads (each object one solve at a time).
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>
#include <vector>

#include "guidance/intoptoa/nlp.h"
#include "guidance/sqp/qp_solver.h"

namespace ofn::sqp {

/// Options of the SQP method.
struct SqpOptions {
  /// Stationarity and complementarity tolerance, relative to max(1, |grad f|_inf).
  double tol = 1e-6;
  /// Largest row violation accepted at a solution (absolute, units of the rows).
  double feasibility_tol = 1e-6;
  /// Safety bound on SQP iterations; reaching it is reported (kMaxIterations).
  int max_iterations = 200;
  double armijo = 1e-4;                 ///< sufficient decrease fraction of the line search
  double min_step = 1e-8;               ///< smallest step length before the line search fails
  bool second_order_correction = true;  ///< try a second-order correction on a rejected step
  /// Smallest Hessian shift tried, relative to max(1, max |H_ii|).
  double hessian_shift_min = 1e-10;
  /// Weight of the elastic variable, times max(1, nu, |grad f|) (that factor capped at 1e9).
  double elastic_weight = 1e3;
  /// Step bound after a cut step: |d|_inf <= alpha |d|_inf of the last cut step, at least
  /// min_step_bound; quadrupled after each full step that used half of it, removed above
  /// max_step_bound (units of the variables: m and s here).
  bool step_bound = false;
  double min_step_bound = 1e-3;
  double max_step_bound = 1e3;
  /// Globalisation: true the line-search filter (Waechter & Biegler 2006), false the l1 merit.
  bool filter = true;
  /// Convexify along the last QP's active rows too (not only the equalities).
  bool convexify_active = true;
  /// Debugging only: 1 prints one line per iteration to stderr.
  int print_level = 0;
};

/// Outcome of an SQP solve.
enum class SqpStatus {
  kSolved,            ///< KKT point to the tolerances
  kMaxIterations,     ///< stopped at max_iterations
  kInfeasible,        ///< stationary point of the infeasibility with violation > feasibility_tol
  kLineSearchFailed,  ///< no acceptable step (possibly at a point that is almost optimal)
  kInvalidNumber,     ///< the problem returned a non-finite value at the start point or Hessian
  kQpFailed,          ///< the QP could not be solved (Hessian not made positive definite, ...)
};

/// Name of a status ("solved", "max_iterations", ...).
const char* to_string(SqpStatus s);

/// A warm start from an earlier solve of a problem with the same structure.
struct SqpWarmStart {
  std::vector<double> lambda;            ///< row multipliers (size m) for the first Hessian
  std::vector<ActiveConstraint> active;  ///< first QP's working set
};

/// Result of an SQP solve. Multipliers use the convention of nlp.h (Lagrangian f + lambda^T g
/// + z^T x; > 0 at an upper bound).
struct SqpResult {
  SqpStatus status = SqpStatus::kQpFailed;
  std::vector<double> x;       ///< final iterate (the start point if the first evaluation failed)
  std::vector<double> lambda;  ///< row multipliers (size m)
  std::vector<double> z;       ///< bound multipliers (size n)
  std::vector<ActiveConstraint> active;  ///< the last QP's active set (for a warm start)
  int iterations = 0;                    ///< SQP iterations (QPs solved, corrections excluded)
  int qp_changes = 0;                    ///< active-set changes over all QPs
  int elastic_iterations = 0;            ///< iterations whose QP was the elastic one
  int second_order_corrections = 0;      ///< accepted second-order corrections
  int hessian_shifts = 0;                ///< iterations whose Hessian had to be convexified
  int restoration_steps = 0;             ///< filter: steps that only reduced the violation
  double objective = 0.0;                ///< f(x)
  double violation = 0.0;                ///< max row violation at x (bounds of x hold exactly)
  double stationarity = 0.0;             ///< |grad f + J^T lambda + z|_inf at x
  double complementarity = 0.0;          ///< max |multiplier| x distance to its bound
  /// KKT residual: max(violation, stationarity, complementarity) with the scaling of the test.
  double kkt_residual = 0.0;
  double cpu_time_s = 0.0;  ///< thread CPU time of the solve (statistics only) [s]
  bool solved() const { return status == SqpStatus::kSolved; }
};

/// Dense SQP solver; see the file comment.
class SqpSolver {
 public:
  explicit SqpSolver(const SqpOptions& options = {}) : options_(options) {}
  const SqpOptions& options() const { return options_; }
  /// Solves `nlp` from `x0` (size nlp.num_variables(); projected into the variable bounds).
  /// `warm` (may be null) gives starting multipliers and the first QP's working set.
  SqpResult solve(const intoptoa::SparseNlp& nlp, const std::vector<double>& x0,
                  const SqpWarmStart* warm = nullptr);

 private:
  void allocate(const intoptoa::SparseNlp& nlp);
  bool eval_point(const intoptoa::SparseNlp& nlp, const Eigen::VectorXd& x, double* f,
                  Eigen::VectorXd* g) const;
  bool eval_derivatives(const intoptoa::SparseNlp& nlp, const Eigen::VectorXd& x);
  double row_violation_l1(const Eigen::VectorXd& g) const;
  double row_violation_max(const Eigen::VectorXd& g) const;
  /// Solves the elastic QP at the current point; d_ and the multipliers come out as for the
  /// normal QP, plus the linearised l1 violation of the step.
  bool solve_elastic(double nu, double* lin_viol);
  /// Replaces the QP's multipliers by least-squares estimates at the current point over the
  /// same active set (signs kept: a wrong-signed estimate becomes 0).
  void least_squares_multipliers(Eigen::VectorXd* lam, Eigen::VectorXd* z);
  /// Restoration step from x_ (largest row violation theta_inf), accepted when it reduces that
  /// largest violation: on success xt_, gt_ hold the new point and f_restored_ its objective.
  bool restore(const intoptoa::SparseNlp& nlp, double theta_inf);
  /// Makes B_ = H_ + rho A^T A (+ tau I) positive definite and factorises it; false if impossible.
  bool convexify(SqpResult* res);

  SqpOptions options_;
  int n_ = -1, m_ = -1;
  std::vector<int> jac_rows_, jac_cols_, hess_rows_, hess_cols_;
  std::vector<double> jac_vals_, hess_vals_;
  Eigen::VectorXd xl_, xu_, gl_, gu_;
  Eigen::VectorXd x_, g_, grad_, lambda_, d_, xt_, gt_, dsoc_;
  Eigen::VectorXd qlo_, qhi_, qlb_, qub_;
  Eigen::MatrixXd C_;  // n x m: column i = gradient of row i
  Eigen::MatrixXd H_, B_;
  double tau_last_ = 0.0, rho_last_ = 0.0, rho_used_ = 0.0;
  std::vector<char> conv_;
  std::vector<int> ls_cols_;
  QpResult qrest_;
  Eigen::VectorXd zero_;
  double f_restored_ = 0.0;
  std::vector<std::pair<double, double>> filter_;  // (theta, f) pairs
  Eigen::MatrixXd ls_M_;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd>
      ls_qr_;          // per row (m) and bound (n): in the rho term of this iteration
  Eigen::MatrixXd A_;  // sum of a a^T over the rows expected active
  QpSolver qp_, qp_elastic_;
  QpResult qres_, qsoc_, qel_;
  // Elastic QP data: n + 1 variables, up to 2 m rows.
  Eigen::MatrixXd Ce_, Be_;
  Eigen::VectorXd ae_, elo_, ehi_, elb_, eub_;
  std::vector<int> erow_;  // elastic row -> original row (sign in esign_)
  std::vector<char> eupper_;
  std::vector<ActiveConstraint> warm_active_;
  Eigen::VectorXd lam_qp_, z_qp_, bd_;
};

}  // namespace ofn::sqp
