#include "guidance/intoptoa/ipopt/ipopt_solver.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "IpIpoptApplication.hpp"

#include <mutex>
#include "IpTNLP.hpp"
#include "core/config.h"

namespace ofn::intoptoa {
namespace {

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Ipopt::TNLP over a SparseNlp; collects the final iterate and the iteration count.
class TnlpAdapter final : public Ipopt::TNLP {
 public:
  TnlpAdapter(const SparseNlp& nlp, const std::vector<double>& x0) : nlp_(nlp), x0_(x0) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = nlp_.num_variables();
    m = nlp_.num_constraints();
    nnz_jac = nlp_.jacobian_nnz();
    nnz_h = nlp_.hessian_nnz();
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    nlp_.variable_bounds(xl, xu);
    nlp_.constraint_bounds(gl, gu);
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number*, Ipopt::Number*, Ipopt::Index, bool init_lambda,
                          Ipopt::Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    if (static_cast<int>(x0_.size()) != n) return false;
    std::copy(x0_.begin(), x0_.end(), x);
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    return nlp_.eval_f(x, &f);
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    return nlp_.eval_grad_f(x, g);
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    return nlp_.eval_g(x, g);
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      nlp_.jacobian_structure(rows, cols);
      return true;
    }
    return nlp_.eval_jac_g(x, values);
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows,
              Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      nlp_.hessian_structure(rows, cols);
      return true;
    }
    return nlp_.eval_h(x, obj_factor, lambda, values);
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = std::max(iterations_, static_cast<int>(iter));
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number*, Ipopt::Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n);
    cost_ = obj;
    std::vector<double> xl(n), xu(n), gl(m), gu(m);
    nlp_.variable_bounds(xl.data(), xu.data());
    nlp_.constraint_bounds(gl.data(), gu.data());
    double viol = 0.0;
    for (int i = 0; i < n; ++i) viol = std::max({viol, xl[i] - x[i], x[i] - xu[i]});
    for (int i = 0; i < m; ++i) viol = std::max({viol, gl[i] - g[i], g[i] - gu[i]});
    violation_ = std::isfinite(viol) ? viol : 1e300;
    finalized_ = true;
  }

  const SparseNlp& nlp_;
  const std::vector<double>& x0_;
  std::vector<double> x_;
  double cost_ = 0.0, violation_ = 0.0;
  int iterations_ = 0;
  bool finalized_ = false;
};

SolveStatus map_status(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return SolveStatus::kSolved;
    case Ipopt::Solved_To_Acceptable_Level:
      return SolveStatus::kAcceptable;
    case Ipopt::Maximum_Iterations_Exceeded:
      return SolveStatus::kMaxIterations;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return SolveStatus::kMaxCpuTime;
    case Ipopt::Infeasible_Problem_Detected:
      return SolveStatus::kInfeasible;
    case Ipopt::Invalid_Number_Detected:
      return SolveStatus::kInvalidNumber;
    default:
      return SolveStatus::kFailed;
  }
}

}  // namespace

const char* to_string(SolveStatus s) {
  switch (s) {
    case SolveStatus::kSolved:
      return "solved";
    case SolveStatus::kAcceptable:
      return "acceptable";
    case SolveStatus::kMaxIterations:
      return "max_iterations";
    case SolveStatus::kMaxCpuTime:
      return "max_cpu_time";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kInvalidNumber:
      return "invalid_number";
    case SolveStatus::kFailed:
      return "failed";
  }
  return "failed";
}

struct IpoptSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
};

namespace {
// Debian's Ipopt 3.11 uses the sequential MUMPS, whose fake-MPI layer keeps process-wide state:
// two solves in two threads at once abort the process ("PB allocation in DMUMPS_LOAD_INIT",
// MPI_ABORT; seen with `ofnsim bench --jobs 2`). Every call into Ipopt (creation, solve,
// destruction) holds this lock, so simulations may run in parallel threads; their solves take
// turns. Results do not depend on the order (each solver has its own state).
std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}
}  // namespace

IpoptSolver::IpoptSolver(const SolverOptions& o) : options_(o), impl_(std::make_unique<Impl>()) {
  std::lock_guard<std::mutex> lock(ipopt_mutex());
  // No console journal: Ipopt writes nothing anywhere.
  impl_->app = new Ipopt::IpoptApplication(o.console);
  Ipopt::OptionsList& opt = *impl_->app->Options();
  bool ok = true;
  ok &= opt.SetStringValue("sb", o.console ? "no" : "yes");
  ok &= opt.SetIntegerValue("print_level", o.print_level);
  ok &= opt.SetNumericValue("tol", o.tol);
  ok &= opt.SetNumericValue("acceptable_tol", o.acceptable_tol);
  ok &= opt.SetIntegerValue("acceptable_iter", o.acceptable_iter);
  ok &= opt.SetNumericValue("constr_viol_tol", o.constr_viol_tol);
  ok &= opt.SetIntegerValue("max_iter", o.max_iter);
  ok &= opt.SetNumericValue("max_cpu_time", o.max_cpu_time);
  ok &= opt.SetStringValue("hessian_approximation", o.exact_hessian ? "exact" : "limited-memory");
  ok &= opt.SetStringValue("mu_strategy", o.mu_strategy);
  ok &= opt.SetNumericValue("mu_init", o.mu_init);
  ok &= opt.SetNumericValue("bound_push", o.bound_push);
  ok &= opt.SetNumericValue("bound_frac", o.bound_push);
  ok &= opt.SetStringValue("linear_solver", "mumps");
  ok &= opt.SetIntegerValue("mumps_pivot_order", o.mumps_pivot_order);
  ok &= opt.SetStringValue("derivative_test", o.derivative_test);
  for (const auto& [key, value] : o.extra) {
    char* end = nullptr;
    const long iv = std::strtol(value.c_str(), &end, 10);
    if (!value.empty() && *end == '\0') {
      ok &= opt.SetIntegerValue(key, static_cast<Ipopt::Index>(iv));
      continue;
    }
    const double dv = std::strtod(value.c_str(), &end);
    if (!value.empty() && *end == '\0') {
      ok &= opt.SetNumericValue(key, dv);
    } else {
      ok &= opt.SetStringValue(key, value);
    }
  }
  // Skip reading ./ipopt.opt so a stray file cannot change results.
  const Ipopt::ApplicationReturnStatus st = impl_->app->Initialize("");
  if (!ok || st != Ipopt::Solve_Succeeded) {
    throw core::ConfigError(core::in_code("SolverOptions"), "ipopt",
                            "expected options Ipopt accepts (it rejected them: check mu_strategy, "
                            "mumps_pivot_order, tolerances)");
  }
}

IpoptSolver::~IpoptSolver() {
  std::lock_guard<std::mutex> lock(ipopt_mutex());
  impl_.reset();
}

SolveResult IpoptSolver::solve(const SparseNlp& nlp, const std::vector<double>& x0) {
  SolveResult res;
  std::lock_guard<std::mutex> lock(ipopt_mutex());
  Ipopt::SmartPtr<TnlpAdapter> tnlp = new TnlpAdapter(nlp, x0);
  const double t0 = thread_cpu_seconds();
  Ipopt::ApplicationReturnStatus st;
  try {
    st = impl_->app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(tnlp)));
  } catch (...) {
    st = Ipopt::NonIpopt_Exception_Thrown;
  }
  res.cpu_time_s = thread_cpu_seconds() - t0;
  res.ipopt_status = static_cast<int>(st);
  res.status = map_status(st);
  res.iterations = tnlp->iterations_;
  if (tnlp->finalized_) {
    res.x = std::move(tnlp->x_);
    res.cost = tnlp->cost_;
    res.constraint_violation = tnlp->violation_;
  } else {
    res.x = x0;
    res.constraint_violation = 1e300;
    if (res.status == SolveStatus::kSolved || res.status == SolveStatus::kAcceptable) {
      res.status = SolveStatus::kFailed;
    }
  }
  if (!std::isfinite(res.cost)) res.status = SolveStatus::kInvalidNumber;
  return res;
}

}  // namespace ofn::intoptoa
