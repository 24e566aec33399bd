// The Ipopt adapter: solves any SparseNlp (guidance/intoptoa/nlp.h) with Ipopt 3.11 + MUMPS.
// This file and ipopt_solver.cpp are the only code that sees Ipopt; its headers stay in the .cpp.
//
// Ipopt prints nothing (no console journal, `sb yes`, print_level 0) and reads no ipopt.opt file,
// so a solve depends only on the problem, the start point and these options. `max_cpu_time`
// reads the CPU clock: leave it at its (disabled) default in deterministic runs and bound solves
// with `max_iter`.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "guidance/intoptoa/nlp.h"

namespace ofn::intoptoa {

/// Ipopt options used by the horizon solves.
struct SolverOptions {
  double tol = 1e-6;              ///< Ipopt `tol` (scaled NLP error)
  double acceptable_tol = 1e-4;   ///< Ipopt `acceptable_tol`
  int acceptable_iter = 5;        ///< Ipopt `acceptable_iter`
  double constr_viol_tol = 1e-4;  ///< Ipopt `constr_viol_tol` (absolute, units of the rows)
  int max_iter = 100;             ///< Ipopt `max_iter`
  double max_cpu_time = 1e6;      ///< Ipopt `max_cpu_time` [s]; default effectively disabled
  bool exact_hessian = true;      ///< false: Ipopt's limited-memory (L-BFGS) approximation
  double mu_init = 0.1;           ///< Ipopt `mu_init` (initial barrier parameter)
  double bound_push = 0.01;       ///< Ipopt `bound_push` and `bound_frac` (start pushed inside)
  std::string mu_strategy = "monotone";  ///< "monotone" or "adaptive"
  int mumps_pivot_order = 0;             ///< 0 = AMD (measured faster here), 7 = automatic
  int print_level = 0;                   ///< Ipopt print level
  /// Any further Ipopt options as text (integer, number or string, detected from the text).
  std::vector<std::pair<std::string, std::string>> extra;
  std::string derivative_test = "none";  ///< debugging: "first-order" / "second-order" check
  bool console = false;  ///< debugging only: let Ipopt print to stdout (banner, iterations)
};

/// Outcome of a solve.
enum class SolveStatus {
  kSolved,         ///< converged to `tol`
  kAcceptable,     ///< converged to `acceptable_tol`
  kMaxIterations,  ///< hit `max_iter`
  kMaxCpuTime,     ///< hit `max_cpu_time`
  kInfeasible,     ///< Ipopt detected local infeasibility
  kInvalidNumber,  ///< the problem returned a non-finite value Ipopt could not recover from
  kFailed,         ///< any other failure (restoration failed, step too small, bad setup, ...)
};

/// Name of a status for logs ("solved", "max_iterations", ...).
const char* to_string(SolveStatus s);

/// Result of one solve. `x` is the final iterate (also on failure, if one exists). The planner
/// maps the SQP backend's result into this too (ipopt_status 0 then).
struct SolveResult {
  SolveStatus status = SolveStatus::kFailed;
  int ipopt_status = 0;             ///< Ipopt's ApplicationReturnStatus value
  int iterations = 0;               ///< Ipopt iterations (from the iteration callback)
  double cost = 0.0;                ///< final objective
  double constraint_violation = 0;  ///< max bound violation of g(x) and x at the end
  double cpu_time_s = 0.0;          ///< thread CPU time of the solve (statistics only) [s]
  /// Scaled KKT residual at x (SQP backend; -1 when the backend does not report one).
  double kkt_residual = -1.0;
  std::vector<double> x;
  /// True if the solution may be used (solved or acceptable).
  bool usable() const {
    return status == SolveStatus::kSolved || status == SolveStatus::kAcceptable;
  }
};

/// A reusable Ipopt instance with fixed options. Not thread-safe: one solve at a time per object.
class IpoptSolver {
 public:
  /// Throws core::ConfigError if Ipopt rejects the options (load time).
  explicit IpoptSolver(const SolverOptions& options = {});
  ~IpoptSolver();
  IpoptSolver(const IpoptSolver&) = delete;
  IpoptSolver& operator=(const IpoptSolver&) = delete;

  const SolverOptions& options() const { return options_; }
  /// Solves `nlp` from the start point `x0` (size nlp.num_variables()).
  SolveResult solve(const SparseNlp& nlp, const std::vector<double>& x0);

 private:
  struct Impl;
  SolverOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ofn::intoptoa
