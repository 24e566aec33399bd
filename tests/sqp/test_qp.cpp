// The Goldfarb–Idnani QP solver against a brute-force active-set enumeration (small random QPs:
// general, degenerate, infeasible) and against Ipopt (larger random QPs); warm starts, KKT
// conditions of the returned multipliers, rejection of non-convex and non-finite data.
#include <gtest/gtest.h>

#include <random>

#include "guidance/intoptoa/ipopt/ipopt_solver.h"
#include "guidance/sqp/qp_solver.h"
#include "qp_reference.h"

namespace ofn::sqp {
namespace {

using testing::brute_force;
using testing::Qp;
using testing::random_qp;

QpStatus solve(const Qp& q, QpResult* r, const std::vector<ActiveConstraint>* warm = nullptr) {
  QpSolver s(q.n(), q.m());
  if (!s.factorize(q.G)) return QpStatus::kNotConvex;
  return s.solve(q.a, q.C, q.lo, q.hi, q.lb, q.ub, warm, r);
}

// Stationarity, signs and complementarity of the returned multipliers.
void expect_kkt(const Qp& q, const QpResult& r) {
  const Eigen::VectorXd grad = q.G * r.x + q.a + q.C * r.lambda + r.z;
  EXPECT_LT(grad.lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + q.a.lpNorm<Eigen::Infinity>()));
  const Eigen::VectorXd cx = q.C.transpose() * r.x;
  for (int i = 0; i < q.m(); ++i) {
    if (r.lambda[i] > 0.0) {
      EXPECT_NEAR(cx[i], q.hi[i], 1e-8 * (1.0 + std::abs(q.hi[i])));
    }
    if (r.lambda[i] < 0.0) {
      EXPECT_NEAR(cx[i], q.lo[i], 1e-8 * (1.0 + std::abs(q.lo[i])));
    }
  }
  for (int j = 0; j < q.n(); ++j) {
    if (r.z[j] > 0.0) {
      EXPECT_NEAR(r.x[j], q.ub[j], 1e-8 * (1.0 + std::abs(q.ub[j])));
    }
    if (r.z[j] < 0.0) {
      EXPECT_NEAR(r.x[j], q.lb[j], 1e-8 * (1.0 + std::abs(q.lb[j])));
    }
  }
}

// Solves `count` random QPs of a kind and compares each with the enumeration.
void compare_with_brute_force(int kind, int count, unsigned seed, int* infeasible_seen) {
  std::mt19937 rng(seed);
  for (int k = 0; k < count; ++k) {
    const int n = 2 + k % 3, m = 2 + (k / 3) % 4;
    const Qp q = random_qp(rng, n, m, kind);
    const testing::BruteForce bf = brute_force(q);
    QpResult r;
    const QpStatus st = solve(q, &r);
    SCOPED_TRACE("kind " + std::to_string(kind) + " problem " + std::to_string(k));
    if (!bf.feasible) {
      ++*infeasible_seen;
      EXPECT_EQ(st, QpStatus::kInfeasible) << to_string(st);
      continue;
    }
    ASSERT_EQ(st, QpStatus::kOptimal) << to_string(st);
    EXPECT_LT((r.x - bf.x).lpNorm<Eigen::Infinity>(),
              1e-7 * (1.0 + bf.x.lpNorm<Eigen::Infinity>()));
    EXPECT_NEAR(r.objective, bf.objective, 1e-8 * (1.0 + std::abs(bf.objective)));
    EXPECT_LE(q.violation(r.x), 1e-9 * (1.0 + r.x.lpNorm<Eigen::Infinity>()));
    expect_kkt(q, r);
  }
}

TEST(QpSolver, RandomQpsMatchTheBruteForceEnumeration) {
  int infeasible = 0;
  compare_with_brute_force(0, 240, 1, &infeasible);
  // Some general random QPs are infeasible too; both kinds of answer must occur.
  EXPECT_GT(infeasible, 0);
  EXPECT_LT(infeasible, 200);
}

TEST(QpSolver, DegenerateVerticesMatchTheBruteForceEnumeration) {
  // Three rows through one point (two of them identical), the unconstrained minimum outside.
  int infeasible = 0;
  compare_with_brute_force(1, 120, 2, &infeasible);
}

TEST(QpSolver, InconsistentRowsAreReportedInfeasible) {
  int infeasible = 0;
  compare_with_brute_force(2, 60, 3, &infeasible);
  EXPECT_EQ(infeasible, 60);
}

TEST(QpSolver, MatchesIpoptOnLargerRandomQps) {
  std::mt19937 rng(4);
  intoptoa::SolverOptions o;
  o.tol = 1e-11;
  o.acceptable_tol = 1e-11;
  o.constr_viol_tol = 1e-10;
  o.max_iter = 500;
  o.extra = {{"bound_relax_factor", "0.0"}};  // Ipopt relaxes bounds by 1e-8 by default
  intoptoa::IpoptSolver ipopt(o);
  int compared = 0;
  for (int k = 0; k < 12; ++k) {
    const Qp q = random_qp(rng, 20, 30, 0);
    QpResult r;
    const QpStatus st = solve(q, &r);
    const testing::QpAsNlp nlp(q);
    const intoptoa::SolveResult ref = ipopt.solve(nlp, std::vector<double>(q.n(), 0.0));
    SCOPED_TRACE("problem " + std::to_string(k));
    if (st == QpStatus::kInfeasible) {
      EXPECT_FALSE(ref.usable()) << "Ipopt solved a QP reported infeasible";
      continue;
    }
    ASSERT_EQ(st, QpStatus::kOptimal) << to_string(st);
    ASSERT_TRUE(ref.usable()) << intoptoa::to_string(ref.status);
    ++compared;
    const Eigen::Map<const Eigen::VectorXd> xr(ref.x.data(), q.n());
    EXPECT_NEAR(r.objective, ref.cost, 1e-7 * (1.0 + std::abs(ref.cost)));
    EXPECT_LT((r.x - xr).lpNorm<Eigen::Infinity>(), 1e-5 * (1.0 + xr.lpNorm<Eigen::Infinity>()));
    expect_kkt(q, r);
  }
  EXPECT_GT(compared, 3);
}

TEST(QpSolver, WarmStartGivesTheSameSolution) {
  std::mt19937 rng(5);
  int fewer = 0, tried = 0;
  for (int k = 0; k < 40; ++k) {
    const Qp q = random_qp(rng, 12, 16, 0);
    QpResult cold, warm, wrong;
    if (solve(q, &cold) != QpStatus::kOptimal) continue;
    ++tried;
    const std::vector<ActiveConstraint> set = cold.active;
    ASSERT_EQ(solve(q, &warm, &set), QpStatus::kOptimal);
    EXPECT_LT((warm.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + cold.x.norm()));
    fewer += warm.changes <= cold.changes;
    // A wrong working set (every row's other side, where it exists) gives the same answer.
    std::vector<ActiveConstraint> bad;
    for (int i = 0; i < q.m(); ++i) bad.push_back({i, i % 2 == 0});
    bad.push_back({q.m() + 100, false});  // out of range: ignored
    ASSERT_EQ(solve(q, &wrong, &bad), QpStatus::kOptimal);
    EXPECT_LT((wrong.x - cold.x).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + cold.x.norm()));
  }
  EXPECT_GT(tried, 5);
  EXPECT_EQ(fewer, tried);  // the optimal set needs no more work than a cold start
}

TEST(QpSolver, UnboundedOrSingularHessianIsRejected) {
  // G = diag(1, 0): min x0^2/2 - x1 with x1 free above is unbounded; the solver needs a
  // strictly convex QP and says so instead of returning a point.
  Qp q;
  q.G = Eigen::Vector2d(1.0, 0.0).asDiagonal();
  q.a = Eigen::Vector2d(0.0, -1.0);
  q.C = Eigen::MatrixXd::Zero(2, 1);
  q.C(0, 0) = 1.0;
  q.lo = Eigen::VectorXd::Constant(1, -1.0);
  q.hi = Eigen::VectorXd::Constant(1, 1.0);
  q.lb = Eigen::VectorXd::Constant(2, -testing::kInf);
  q.ub = Eigen::VectorXd::Constant(2, testing::kInf);
  QpSolver s(2, 1);
  EXPECT_FALSE(s.factorize(q.G));
  QpResult r;
  EXPECT_EQ(s.solve(q.a, q.C, q.lo, q.hi, q.lb, q.ub, nullptr, &r), QpStatus::kNotConvex);
  // Indefinite too.
  q.G(1, 1) = -1.0;
  EXPECT_FALSE(s.factorize(q.G));
}

TEST(QpSolver, NonFiniteDataIsReported) {
  std::mt19937 rng(6);
  Qp q = random_qp(rng, 3, 3, 0);
  q.a[1] = std::nan("");
  QpResult r;
  EXPECT_EQ(solve(q, &r), QpStatus::kNumericalError);
}

TEST(QpSolver, EqualityAndBoundOnlyProblemsHaveClosedForms) {
  // min 1/2 |x|^2 - x0 s.t. x0 + x1 = 1, x1 <= 0.2: x = (0.8, 0.2) is not optimal for the equality
  // alone (that is (1, 0)), so x1 <= 0.2 is inactive: x = (1, 0).
  Qp q;
  q.G = Eigen::Matrix2d::Identity();
  q.a = Eigen::Vector2d(-1.0, 0.0);
  q.C = Eigen::Matrix<double, 2, 1>(1.0, 1.0);
  q.lo = Eigen::VectorXd::Constant(1, 1.0);
  q.hi = Eigen::VectorXd::Constant(1, 1.0);
  q.lb = Eigen::VectorXd::Constant(2, -testing::kInf);
  q.ub = Eigen::Vector2d(testing::kInf, 0.2);
  QpResult r;
  ASSERT_EQ(solve(q, &r), QpStatus::kOptimal);
  EXPECT_NEAR(r.x[0], 1.0, 1e-14);
  EXPECT_NEAR(r.x[1], 0.0, 1e-14);
  // With x1 >= 0.2 instead the bound is active: x = (0.8, 0.2), z1 = -(x1 + lambda) = ...
  q.ub[1] = testing::kInf;
  q.lb[1] = 0.2;
  ASSERT_EQ(solve(q, &r), QpStatus::kOptimal);
  EXPECT_NEAR(r.x[0], 0.8, 1e-14);
  EXPECT_NEAR(r.x[1], 0.2, 1e-14);
  EXPECT_LT(r.z[1], 0.0);  // lower bound active: negative in the NLP convention
  expect_kkt(q, r);
}

}  // namespace
}  // namespace ofn::sqp
