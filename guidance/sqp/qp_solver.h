// A dense, strictly convex quadratic program solved by the dual active-set method of Goldfarb and
// Idnani (Math. Programming 27, 1983), on Eigen:
//
//   min  1/2 x^T G x + a^T x   subject to  lo_i <= c_i^T x <= hi_i  (i < m),  lb_j <= x_j <= ub_j
//
// G must be symmetric positive definite (factorize() checks it). c_i is column i of an n x m
// matrix C. A row with lo_i = hi_i is an equality; a side with |bound| >= kInfinity is absent.
// The method starts from the unconstrained minimum and adds violated constraints one at a time,
// keeping the iterate optimal on the current active face with non-negative multipliers (dual
// feasible), so it needs no feasible start; an infeasible QP is detected when a violated
// constraint can be reached neither by a primal step nor by dropping another one.
//
// Warm start: a working set from an earlier, similar QP (e.g. the previous SQP iteration) is
// imposed first; constraints of it whose multipliers turn out negative are dropped, and the
// usual iteration continues from there. The answer does not depend on the warm start (up to
// round-off, for a QP with a unique solution), only the work does.
//
// The factorisation of G is kept between solves with the same G (an SQP's second-order
// correction solves a second QP with the same Hessian). All storage is allocated by resize();
// solve() does not allocate. Not thread-safe: one solve at a time per object.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace ofn::sqp {

/// Bounds with |value| >= this are infinite (Ipopt's convention, nlp.h).
inline constexpr double kInfinity = 1e19;

/// Outcome of a QP solve.
enum class QpStatus {
  kOptimal,         ///< KKT point found (the unique minimiser)
  kInfeasible,      ///< the constraints have no common point
  kNotConvex,       ///< G is not (numerically) positive definite
  kIterationLimit,  ///< safety limit on active-set changes (cycling); should not happen
  kNumericalError,  ///< non-finite data, or a breakdown of the step computation
};

/// Name of a status ("optimal", "infeasible", ...).
const char* to_string(QpStatus s);

/// One active constraint: general row i (< m) or bound j (code m + j), and which side.
struct ActiveConstraint {
  int index = 0;       ///< row i in [0, m), or m + j for the bound of variable j
  bool upper = false;  ///< the upper side (hi or ub) is active; for an equality: false
  bool operator==(const ActiveConstraint&) const = default;
};

/// Options of the QP solver.
struct QpOptions {
  /// A constraint counts as satisfied when violated by at most this, relative to
  /// max(1, |bound|) (units of the row).
  double feasibility_tol = 1e-10;
  /// Safety limit on additions + drops; 0 means 10 (n + m) + 100. Reaching it is reported
  /// (kIterationLimit), it is not a tuning knob.
  int max_changes = 0;
};

/// Result of a QP solve. Multipliers use the NLP convention of nlp.h: the Lagrangian is
/// f + lambda^T (C^T x) + z^T x, lambda_i > 0 at an active upper side, < 0 at a lower side.
struct QpResult {
  QpStatus status = QpStatus::kInfeasible;
  Eigen::VectorXd x;                     ///< minimiser (size n); on failure the last iterate
  Eigen::VectorXd lambda;                ///< row multipliers (size m)
  Eigen::VectorXd z;                     ///< bound multipliers (size n)
  std::vector<ActiveConstraint> active;  ///< final active set (equalities included)
  double objective = 0.0;                ///< 1/2 x^T G x + a^T x
  int changes = 0;                       ///< constraints added + dropped
};

/// Dense Goldfarb–Idnani QP solver; see the file comment.
class QpSolver {
 public:
  QpSolver() = default;
  /// Allocates for n variables and m general rows (n >= 1, m >= 0).
  QpSolver(int n, int m) { resize(n, m); }
  /// Allocates for n variables and m general rows (n >= 1, m >= 0); forgets the factorisation.
  void resize(int n, int m);
  int num_variables() const { return n_; }
  int num_rows() const { return m_; }

  /// Cholesky-factorises G (n x n, symmetric; only its lower triangle is read). Returns false
  /// if G is not positive definite (then solve() returns kNotConvex until the next success).
  bool factorize(const Eigen::MatrixXd& G);
  /// Only tests G for positive definiteness (the Cholesky factorisation, without preparing the
  /// solve); afterwards solve() needs a successful factorize().
  bool is_positive_definite(const Eigen::MatrixXd& G);

  /// Solves the QP with the last factorised G. `C` is n x m (column i = c_i); lo, hi have size
  /// m; lb, ub size n; `warm` (may be null or empty) is a working set to start from (indices
  /// out of range, absent sides and equalities in it are ignored). `out` must not alias `warm`.
  QpStatus solve(const Eigen::VectorXd& a, const Eigen::MatrixXd& C, const Eigen::VectorXd& lo,
                 const Eigen::VectorXd& hi, const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
                 const std::vector<ActiveConstraint>* warm, QpResult* out,
                 const QpOptions& options = {});

 private:
  // The normal of constraint k (np, oriented so the constraint reads np^T x >= b) and b.
  void normal(const Eigen::MatrixXd& C, const ActiveConstraint& k, Eigen::VectorXd* np) const;
  double rhs(const ActiveConstraint& k, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
             const Eigen::VectorXd& lb, const Eigen::VectorXd& ub) const;
  // Adds the constraint whose d = J^T np is in d_ to the factorisation; false if dependent.
  bool add_to_factorization();
  // Removes active entry `pos` (0-based) from the factorisation, active list and u_.
  void drop(int pos);
  // x and u of the current active set in closed form (after warm-start drops).
  void solve_on_face(const Eigen::VectorXd& a);

  int n_ = 0, m_ = 0, q_ = 0;
  bool factored_ = false;
  Eigen::MatrixXd L_;      // Cholesky factor of G (lower)
  Eigen::MatrixXd Jinit_;  // L^-T
  Eigen::MatrixXd J_;      // L^-T Q
  Eigen::MatrixXd R_;      // upper triangular q x q block in the top-left
  double r_norm_ = 1.0;
  std::vector<ActiveConstraint> act_;  // active set, in the order of R's columns
  std::vector<char> is_eq_;            // per active entry: an equality (never dropped)
  Eigen::VectorXd u_, uplus_, bact_;   // multipliers (GI convention, >= 0 for inequalities)
  Eigen::VectorXd x_, d_, z_, r_, np_, s_lo_, s_hi_, tmp_;
  Eigen::VectorXd cnorm_;  // row normal lengths (the most violated row is chosen by distance)
  std::vector<char> in_active_lo_, in_active_hi_;  // per constraint code (m + n)
};

}  // namespace ofn::sqp
