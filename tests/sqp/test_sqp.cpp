// The SQP method on small NLPs: HS071 against Ipopt, the Maratos example (second-order
// correction), an infeasible problem, a non-finite start, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "guidance/intoptoa/ipopt/ipopt_solver.h"
#include "guidance/intoptoa/nlp.h"
#include "guidance/sqp/sqp_solver.h"

namespace ofn::sqp {
namespace {

// Hock–Schittkowski 71: min x0 x3 (x0 + x1 + x2) + x2, x0 x1 x2 x3 >= 25, |x|^2 = 40, 1 <= x <= 5.
class Hs071 final : public intoptoa::SparseNlp {
 public:
  int num_variables() const override { return 4; }
  int num_constraints() const override { return 2; }
  int jacobian_nnz() const override { return 8; }
  int hessian_nnz() const override { return 10; }
  void variable_bounds(double* lo, double* hi) const override {
    for (int i = 0; i < 4; ++i) {
      lo[i] = 1.0;
      hi[i] = 5.0;
    }
  }
  void constraint_bounds(double* lo, double* hi) const override {
    lo[0] = 25.0;
    hi[0] = 2e19;
    lo[1] = hi[1] = 40.0;
  }
  void jacobian_structure(int* r, int* c) const override {
    for (int k = 0; k < 8; ++k) {
      r[k] = k / 4;
      c[k] = k % 4;
    }
  }
  void hessian_structure(int* r, int* c) const override {
    int k = 0;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j <= i; ++j, ++k) {
        r[k] = i;
        c[k] = j;
      }
    }
  }
  bool eval_f(const double* x, double* f) const override {
    *f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
    return true;
  }
  bool eval_grad_f(const double* x, double* g) const override {
    g[0] = x[3] * (2 * x[0] + x[1] + x[2]);
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1;
    g[3] = x[0] * (x[0] + x[1] + x[2]);
    return true;
  }
  bool eval_g(const double* x, double* g) const override {
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
    return true;
  }
  bool eval_jac_g(const double* x, double* v) const override {
    v[0] = x[1] * x[2] * x[3];
    v[1] = x[0] * x[2] * x[3];
    v[2] = x[0] * x[1] * x[3];
    v[3] = x[0] * x[1] * x[2];
    for (int i = 0; i < 4; ++i) v[4 + i] = 2 * x[i];
    return true;
  }
  bool eval_h(const double* x, double s, const double* l, double* v) const override {
    // Lower triangle, row-major: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3).
    v[0] = s * 2 * x[3] + l[1] * 2;
    v[1] = s * x[3] + l[0] * x[2] * x[3];
    v[2] = l[1] * 2;
    v[3] = s * x[3] + l[0] * x[1] * x[3];
    v[4] = l[0] * x[0] * x[3];
    v[5] = l[1] * 2;
    v[6] = s * (2 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2];
    v[7] = s * x[0] + l[0] * x[0] * x[2];
    v[8] = s * x[0] + l[0] * x[0] * x[1];
    v[9] = l[1] * 2;
    return true;
  }
};

// Nocedal & Wright Example 15.4 (the Maratos effect): min 2 (x0^2 + x1^2 - 1) - x0 on the unit
// circle; solution (1, 0), multiplier -3/2.
class Maratos final : public intoptoa::SparseNlp {
 public:
  explicit Maratos(double infeasible_radius = 0.0) : r_(infeasible_radius) {}
  int num_variables() const override { return 2; }
  int num_constraints() const override { return r_ > 0.0 ? 2 : 1; }
  int jacobian_nnz() const override { return 2 * num_constraints(); }
  int hessian_nnz() const override { return 2; }
  void variable_bounds(double* lo, double* hi) const override {
    lo[0] = lo[1] = -2e19;
    hi[0] = hi[1] = 2e19;
  }
  void constraint_bounds(double* lo, double* hi) const override {
    lo[0] = hi[0] = 1.0;
    if (r_ > 0.0) {  // also |x|^2 >= r^2 > 1: no common point
      lo[1] = r_ * r_;
      hi[1] = 2e19;
    }
  }
  void jacobian_structure(int* r, int* c) const override {
    for (int k = 0; k < jacobian_nnz(); ++k) {
      r[k] = k / 2;
      c[k] = k % 2;
    }
  }
  void hessian_structure(int* r, int* c) const override {
    r[0] = c[0] = 0;
    r[1] = c[1] = 1;
  }
  bool eval_f(const double* x, double* f) const override {
    *f = 2 * (x[0] * x[0] + x[1] * x[1] - 1) - x[0];
    return std::isfinite(*f);
  }
  bool eval_grad_f(const double* x, double* g) const override {
    g[0] = 4 * x[0] - 1;
    g[1] = 4 * x[1];
    return true;
  }
  bool eval_g(const double* x, double* g) const override {
    for (int i = 0; i < num_constraints(); ++i) g[i] = x[0] * x[0] + x[1] * x[1];
    return std::isfinite(g[0]);
  }
  bool eval_jac_g(const double* x, double* v) const override {
    for (int i = 0; i < num_constraints(); ++i) {
      v[2 * i] = 2 * x[0];
      v[2 * i + 1] = 2 * x[1];
    }
    return true;
  }
  bool eval_h(const double*, double s, const double* l, double* v) const override {
    double sum = 0.0;
    for (int i = 0; i < num_constraints(); ++i) sum += l[i];
    v[0] = v[1] = 4 * s + 2 * sum;
    return true;
  }

 private:
  double r_;
};

TEST(SqpSolver, Hs071MatchesIpopt) {
  const Hs071 nlp;
  const std::vector<double> x0 = {1, 5, 5, 1};
  SqpOptions so;
  so.tol = 1e-10;
  so.feasibility_tol = 1e-10;
  SqpSolver sqp(so);
  const SqpResult r = sqp.solve(nlp, x0);
  ASSERT_TRUE(r.solved()) << to_string(r.status);
  intoptoa::SolverOptions o;
  o.tol = 1e-10;
  o.extra = {{"bound_relax_factor", "0.0"}};
  intoptoa::IpoptSolver ipopt(o);
  const intoptoa::SolveResult ref = ipopt.solve(nlp, x0);
  ASSERT_TRUE(ref.usable());
  // HS071 optimum from the literature (Hock & Schittkowski), independent of ofnsim.
  EXPECT_NEAR(r.objective, 17.0140173, 1e-6);
  EXPECT_NEAR(r.objective, ref.cost, 1e-7);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.x[i], ref.x[i], 1e-5);
  EXPECT_LE(r.violation, 1e-10);
  EXPECT_LE(r.kkt_residual, 1e-10);
  EXPECT_LT(r.iterations, 20);
}

TEST(SqpSolver, MaratosExampleConvergesWithTheCorrection) {
  // From (cos t, sin t), t small: the full SQP step increases the l1 merit (Maratos); with the
  // merit line search the second-order correction is what takes the full step.
  const Maratos nlp;
  const double t = 0.3;
  const std::vector<double> x0 = {std::cos(t), std::sin(t)};
  for (bool filter : {false, true}) {
    SqpOptions o;
    o.filter = filter;
    SqpSolver s(o);
    const SqpResult r = s.solve(nlp, x0, nullptr);
    ASSERT_TRUE(r.solved()) << to_string(r.status) << " filter " << filter;
    EXPECT_NEAR(r.x[0], 1.0, 1e-7);
    EXPECT_NEAR(r.x[1], 0.0, 1e-7);
    EXPECT_NEAR(r.lambda[0], -1.5, 1e-6);
    EXPECT_LT(r.iterations, 12);
    if (!filter) {
      EXPECT_GT(r.second_order_corrections, 0);
    }
    // Without the correction the merit search needs shorter steps (more iterations) or stalls.
    o.second_order_correction = false;
    SqpSolver plain(o);
    const SqpResult p = plain.solve(nlp, x0, nullptr);
    if (!filter && p.solved()) {
      EXPECT_GE(p.iterations, r.iterations);
    }
  }
}

TEST(SqpSolver, InfeasibleProblemIsNeverReportedSolved) {
  // |x|^2 = 1 and |x|^2 >= 4: inconsistent; the elastic QP takes over and the solve stops with a
  // failure status at a point that is not feasible.
  const Maratos nlp(2.0);
  SqpSolver s;
  const SqpResult r = s.solve(nlp, {0.5, 0.5});
  EXPECT_FALSE(r.solved());
  EXPECT_GT(r.violation, 1e-3);
  EXPECT_GT(r.elastic_iterations, 0);
}

TEST(SqpSolver, NonFiniteStartIsAnInvalidNumber) {
  const Maratos nlp;
  SqpSolver s;
  const SqpResult r = s.solve(nlp, {std::nan(""), 0.0});
  EXPECT_EQ(r.status, SqpStatus::kInvalidNumber);
  EXPECT_EQ(r.x.size(), 2u);
}

TEST(SqpSolver, SolvesAreDeterministicAndIndependentOfHistory) {
  const Hs071 a;
  const Maratos b;
  SqpSolver s, fresh;
  const SqpResult r1 = s.solve(a, {1, 5, 5, 1});
  s.solve(b, {0.9, 0.4});
  const SqpResult r2 = s.solve(a, {1, 5, 5, 1});
  const SqpResult r3 = fresh.solve(a, {1, 5, 5, 1});
  EXPECT_EQ(r1.x, r2.x);
  EXPECT_EQ(r1.x, r3.x);
  EXPECT_EQ(r1.iterations, r3.iterations);
}

TEST(SqpSolver, WarmStartFromTheSolutionConvergesAtOnce) {
  const Hs071 nlp;
  SqpSolver s;
  const SqpResult r = s.solve(nlp, {1, 5, 5, 1});
  ASSERT_TRUE(r.solved());
  SqpWarmStart w{r.lambda, r.active};
  const SqpResult again = s.solve(nlp, r.x, &w);
  ASSERT_TRUE(again.solved());
  EXPECT_LE(again.iterations, 2);
  EXPECT_NEAR(again.objective, r.objective, 1e-9);
}

}  // namespace
}  // namespace ofn::sqp
