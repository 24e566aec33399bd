// Solving recorded horizon problems (guidance/intoptoa/problem_record.h) with each backend: shared
// by bench_solvers and the corpus test. Timing is the solver's thread CPU time.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "guidance/intoptoa/horizon_problem.h"
#include "guidance/intoptoa/ipopt/ipopt_solver.h"
#include "guidance/intoptoa/planner.h"
#include "guidance/intoptoa/problem_record.h"
#include "guidance/sqp/sqp_solver.h"

namespace ofn::intoptoa::testing {

/// How a corpus problem is solved.
enum class CorpusSolver {
  kIpopt,       ///< Ipopt with the planner's defaults (max_iter 100, tol 1e-6)
  kIpoptTight,  ///< reference: Ipopt tol 1e-10, constr_viol_tol 1e-9, max_iter 3000, no relaxation
  kSqp,         ///< the SQP with the planner's defaults, warm multipliers when recorded
  kSqpCold,     ///< the SQP without the recorded warm start
};

inline const char* to_string(CorpusSolver s) {
  switch (s) {
    case CorpusSolver::kIpopt:
      return "ipopt";
    case CorpusSolver::kIpoptTight:
      return "ipopt_tight";
    case CorpusSolver::kSqp:
      return "sqp";
    case CorpusSolver::kSqpCold:
      return "sqp_cold";
  }
  return "?";
}

/// One solve of one problem.
struct CorpusOutcome {
  bool converged = false;  ///< solved (Ipopt: solved or acceptable)
  bool capped = false;     ///< stopped by the iteration bound
  std::string status;
  int iterations = 0;
  double cpu_ms = 0.0;
  double objective = 0.0;
  double violation = 0.0;
};

/// Solves problems with one backend; reuses its solver objects.
class CorpusRunner {
 public:
  explicit CorpusRunner(CorpusSolver s) : kind_(s) {
    if (s == CorpusSolver::kIpopt) ipopt_ = std::make_unique<IpoptSolver>(SolverOptions{});
    if (s == CorpusSolver::kIpoptTight) {
      SolverOptions o;
      o.tol = 1e-10;
      o.acceptable_tol = 1e-10;
      o.constr_viol_tol = 1e-9;
      o.max_iter = 3000;
      o.extra = {{"bound_relax_factor", "0.0"}};  // Ipopt relaxes bounds by 1e-8 by default
      ipopt_ = std::make_unique<IpoptSolver>(o);
    }
    if (s == CorpusSolver::kSqp || s == CorpusSolver::kSqpCold) {
      sqp_ = std::make_unique<sqp::SqpSolver>(sqp::SqpOptions{});
    }
  }
  CorpusOutcome solve(const RecordedProblem& p) {
    HorizonProblem prob(p.params);
    prob.set_input(p.input);
    CorpusOutcome o;
    if (ipopt_) {
      const SolveResult r = ipopt_->solve(prob, p.x0);
      o.converged = r.usable();
      o.capped = r.status == SolveStatus::kMaxIterations;
      o.status = intoptoa::to_string(r.status);
      o.iterations = r.iterations;
      o.cpu_ms = 1e3 * r.cpu_time_s;
      o.objective = r.cost;
      o.violation = r.constraint_violation;
      return o;
    }
    const bool warm = kind_ == CorpusSolver::kSqp && p.has_warm;
    const sqp::SqpResult r = sqp_->solve(prob, p.x0, warm ? &p.warm : nullptr);
    o.converged = r.solved();
    o.capped = r.status == sqp::SqpStatus::kMaxIterations;
    o.status = sqp::to_string(r.status);
    o.iterations = r.iterations;
    o.cpu_ms = 1e3 * r.cpu_time_s;
    o.objective = r.objective;
    o.violation = r.violation;
    return o;
  }

 private:
  CorpusSolver kind_;
  std::unique_ptr<IpoptSolver> ipopt_;
  std::unique_ptr<sqp::SqpSolver> sqp_;
};

/// Linear-interpolated quantile q in [0, 1] (0 for an empty list).
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

/// Relative objective gap |a - b| / max(1, |b|).
inline double relative_gap(double a, double b) {
  return std::abs(a - b) / std::max(1.0, std::abs(b));
}

}  // namespace ofn::intoptoa::testing
