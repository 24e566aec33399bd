// bench_qp: the Goldfarb–Idnani QP solver on random strictly convex QPs of the horizon problem's
// size (43 variables, 191 two-sided rows), cold and warm-started from the optimal active set.
//   build/tests/sqp/bench_qp
#include <benchmark/benchmark.h>

#include <random>

#include "../sqp/qp_reference.h"
#include "guidance/sqp/qp_solver.h"

namespace ofn::sqp {
namespace {

testing::Qp horizon_sized_qp(unsigned seed) {
  std::mt19937 rng(seed);
  return testing::random_qp(rng, 43, 191, 0);
}

// range(0): 0 cold, 1 warm (the cold solve's active set).
void BM_QpSolve(benchmark::State& state) {
  testing::Qp q = horizon_sized_qp(7);
  // Keep the QP feasible: loosen the rows around the unconstrained minimiser's values.
  const Eigen::VectorXd x0 = -q.G.ldlt().solve(q.a) * 0.5;
  const Eigen::VectorXd cx = q.C.transpose() * x0;
  for (int i = 0; i < q.m(); ++i) {
    if (q.lo[i] > -1e19) q.lo[i] = std::min(q.lo[i], cx[i]);
    if (q.hi[i] < 1e19) q.hi[i] = std::max(q.hi[i], cx[i]);
  }
  q.lb.setConstant(-testing::kInf);
  q.ub.setConstant(testing::kInf);
  QpSolver s(q.n(), q.m());
  s.factorize(q.G);
  QpResult r;
  s.solve(q.a, q.C, q.lo, q.hi, q.lb, q.ub, nullptr, &r);
  const std::vector<ActiveConstraint> set = r.active;
  const bool warm = state.range(0) == 1;
  long changes = 0, solves = 0, failures = 0;
  for (auto _ : state) {
    const QpStatus st = s.solve(q.a, q.C, q.lo, q.hi, q.lb, q.ub, warm ? &set : nullptr, &r);
    changes += r.changes;
    failures += st != QpStatus::kOptimal;
    ++solves;
    benchmark::DoNotOptimize(r.x.data());
  }
  state.counters["active"] = static_cast<double>(set.size());
  state.counters["changes"] = static_cast<double>(changes) / solves;
  state.counters["failures"] = static_cast<double>(failures);
}
BENCHMARK(BM_QpSolve)->ArgName("warm")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_QpFactorize(benchmark::State& state) {
  const testing::Qp q = horizon_sized_qp(8);
  QpSolver s(q.n(), q.m());
  for (auto _ : state) benchmark::DoNotOptimize(s.factorize(q.G));
}
BENCHMARK(BM_QpFactorize)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ofn::sqp

BENCHMARK_MAIN();
