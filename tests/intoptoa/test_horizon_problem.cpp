#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <set>
#include <vector>

#include "core/rng.h"
#include "guidance/intoptoa/horizon_problem.h"
#include "test_maps.h"

namespace ofn::intoptoa {
namespace {

using testing::BumpMap;

struct Fixture {
  HorizonParams params;
  BumpMap map{25.0, 60.0, 5.0, 15.0, 20.0};
  HorizonInput in;
};

HorizonInput random_input(core::Rng& rng, const HeightMap* map) {
  HorizonInput in;
  in.frame.heading = rng.uniform(-3.0, 3.0);
  in.frame.origin_W = {rng.uniform(-50, 50), rng.uniform(-50, 50), 0.0};
  in.p0_G = {rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(10, 30)};
  in.v0_G = {rng.uniform(0, 8), rng.uniform(-1, 1), rng.uniform(-1, 1)};
  in.a0_G = {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
  in.target_G = {rng.uniform(100, 300), rng.uniform(-20, 20), rng.uniform(10, 30)};
  in.target_velocity_G = {rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-1, 1)};
  in.x_final_G = in.p0_G.x() + 100.0;
  in.map = map;
  return in;
}

std::vector<double> random_point(const HorizonProblem& prob, core::Rng& rng) {
  std::vector<double> x = prob.straight_guess();
  for (int i = 0; i < prob.tf_index(); ++i) x[i] += rng.uniform(-10.0, 10.0);
  x[prob.tf_index()] = rng.uniform(6.0, 30.0);
  return x;
}

Eigen::MatrixXd dense_jacobian(const HorizonProblem& prob, const std::vector<double>& x) {
  const int nnz = prob.jacobian_nnz();
  std::vector<int> r(nnz), c(nnz);
  std::vector<double> v(nnz);
  prob.jacobian_structure(r.data(), c.data());
  EXPECT_TRUE(prob.eval_jac_g(x.data(), v.data()));
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(prob.num_constraints(), prob.num_variables());
  for (int e = 0; e < nnz; ++e) J(r[e], c[e]) += v[e];
  return J;
}

Eigen::VectorXd lagrangian_gradient(const HorizonProblem& prob, const std::vector<double>& x,
                                    double sigma, const Eigen::VectorXd& lambda) {
  Eigen::VectorXd g(prob.num_variables());
  EXPECT_TRUE(prob.eval_grad_f(x.data(), g.data()));
  return sigma * g + dense_jacobian(prob, x).transpose() * lambda;
}

void check_derivatives(const HorizonParams& params, std::uint64_t seed) {
  core::Rng rng(seed, "test.horizon.derivatives");
  BumpMap map(25.0, 60.0, 5.0, 15.0, 20.0);
  HorizonProblem prob(params);
  const int n = prob.num_variables(), m = prob.num_constraints();
  for (int trial = 0; trial < 4; ++trial) {
    HorizonInput in = random_input(rng, &map);
    // Put the bump under the path so the clearance rows have curvature.
    in.frame.origin_W = {0, 0, 0};
    in.frame.heading = 0.0;
    prob.set_input(in);
    const std::vector<double> x = random_point(prob, rng);

    // Gradient of the cost against central differences.
    Eigen::VectorXd grad(n);
    ASSERT_TRUE(prob.eval_grad_f(x.data(), grad.data()));
    for (int i = 0; i < n; ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(x[i]));
      std::vector<double> xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      double fp, fm;
      ASSERT_TRUE(prob.eval_f(xp.data(), &fp));
      ASSERT_TRUE(prob.eval_f(xm.data(), &fm));
      const double fd = (fp - fm) / (2 * h);
      EXPECT_NEAR(grad[i], fd, 1e-6 * (1.0 + std::abs(fd))) << "grad " << i;
    }

    // Jacobian against central differences, and every non-zero inside the declared structure.
    const Eigen::MatrixXd J = dense_jacobian(prob, x);
    std::set<std::pair<int, int>> structure;
    {
      std::vector<int> r(prob.jacobian_nnz()), c(prob.jacobian_nnz());
      prob.jacobian_structure(r.data(), c.data());
      for (std::size_t e = 0; e < r.size(); ++e) structure.insert({r[e], c[e]});
      EXPECT_EQ(structure.size(), r.size()) << "duplicate Jacobian entries";
    }
    for (int i = 0; i < n; ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(x[i]));
      std::vector<double> xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      Eigen::VectorXd gp(m), gm(m);
      ASSERT_TRUE(prob.eval_g(xp.data(), gp.data()));
      ASSERT_TRUE(prob.eval_g(xm.data(), gm.data()));
      const Eigen::VectorXd fd = (gp - gm) / (2 * h);
      for (int r = 0; r < m; ++r) {
        EXPECT_NEAR(J(r, i), fd[r], 1e-5 * (1.0 + std::abs(fd[r]))) << "jac " << r << "," << i;
        if (std::abs(fd[r]) > 1e-7) {
          EXPECT_TRUE(structure.count({r, i})) << "non-zero outside structure " << r << "," << i;
        }
      }
    }

    // Hessian of the Lagrangian against central differences of its analytic gradient.
    Eigen::VectorXd lambda(m);
    for (int r = 0; r < m; ++r) lambda[r] = rng.uniform(-2.0, 2.0);
    const double sigma = rng.uniform(0.5, 2.0);
    const int hnz = prob.hessian_nnz();
    std::vector<int> hr(hnz), hc(hnz);
    std::vector<double> hv(hnz);
    prob.hessian_structure(hr.data(), hc.data());
    ASSERT_TRUE(prob.eval_h(x.data(), sigma, lambda.data(), hv.data()));
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
    std::set<std::pair<int, int>> hstruct;
    for (int e = 0; e < hnz; ++e) {
      ASSERT_GE(hr[e], hc[e]) << "Hessian entries must be in the lower triangle";
      H(hr[e], hc[e]) += hv[e];
      hstruct.insert({hr[e], hc[e]});
    }
    EXPECT_EQ(hstruct.size(), static_cast<std::size_t>(hnz));
    for (int i = 0; i < n; ++i) {
      const double h = 1e-5 * std::max(1.0, std::abs(x[i]));
      std::vector<double> xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      const Eigen::VectorXd fd = (lagrangian_gradient(prob, xp, sigma, lambda) -
                                  lagrangian_gradient(prob, xm, sigma, lambda)) /
                                 (2 * h);
      for (int r = i; r < n; ++r) {
        // Tolerance: central-difference truncation plus the map's own second-difference
        // approximation (relative (step / sigma_map)^2 ~ 1e-5).
        EXPECT_NEAR(H(r, i), fd[r], 2e-4 * (1.0 + std::abs(fd[r]))) << "hess " << r << "," << i;
        if (std::abs(fd[r]) > 1e-6) {
          EXPECT_TRUE(hstruct.count({r, i}))
              << "Hessian non-zero outside structure " << r << "," << i;
        }
      }
    }
  }
}

TEST(HorizonProblem, TrackingDerivativesMatchFiniteDifferences) {
  HorizonParams p;
  p.collocation_points = 12;
  check_derivatives(p, 1);
}

TEST(HorizonProblem, DerivativesWithCommandAccelAndTerminalAccel) {
  HorizonParams p;
  p.collocation_points = 9;
  p.limit_command_accel = true;
  p.terminal_accel_zero = true;
  p.terminal_z_fixed = true;
  p.lag_tau = {0.2, 0.4, 0.6};
  check_derivatives(p, 2);
}

TEST(HorizonProblem, DerivativesWithHorizontalSpeedAndTerminalRest) {
  HorizonParams p;
  p.collocation_points = 10;
  p.speed_max_horizontal = 3.0;
  check_derivatives(p, 4);
  // The rest rows are equalities only when the input asks for rest at the goal.
  HorizonProblem prob(p);
  HorizonInput in;
  in.x_final_G = 50.0;
  in.y_final_G = 2.0;
  std::vector<double> lo(prob.num_constraints()), hi(prob.num_constraints());
  auto count_rest = [&] {
    prob.set_input(in);
    prob.constraint_bounds(lo.data(), hi.data());
    int eq = 0;
    for (std::size_t r = 0; r < prob.rows().size(); ++r) {
      const RowKind k = prob.rows()[r].kind;
      if ((k == RowKind::kFinalVelocity || k == RowKind::kFinalY || k == RowKind::kFinalAccel) &&
          lo[r] == hi[r])
        ++eq;
      if (k == RowKind::kFinalY && lo[r] == hi[r]) {
        EXPECT_EQ(lo[r], 2.0);
      }
      if (k == RowKind::kHorizontalSpeedSq) {
        EXPECT_DOUBLE_EQ(hi[r], 9.0);
      }
    }
    return eq;
  };
  EXPECT_EQ(count_rest(), 0);
  in.terminal_rest = true;
  EXPECT_EQ(count_rest(), 6);
}

TEST(HorizonProblem, TimeCostDerivativesMatchFiniteDifferences) {
  HorizonParams p;
  p.collocation_points = 8;
  p.cost = CostKind::kTime;
  check_derivatives(p, 3);
}

TEST(HorizonProblem, JacobianIsSparseAsTheBasisSupport) {
  HorizonParams p;  // thesis: 3 x 14 coefficients + t_f, N = 30
  HorizonProblem prob(p);
  EXPECT_EQ(prob.num_variables(), 43);
  // 9 initial + 29 nodes x 6 path rows + 2 terminal + 6 terminal rest rows (a, u, v, y; free
  // unless the horizon ends at rest on the goal).
  EXPECT_EQ(prob.num_constraints(), 9 + 29 * 6 + 2 + 6);
  // A clearance row touches at most 3 axes x 6 coefficients; a velocity row 6 + t_f.
  std::vector<int> r(prob.jacobian_nnz()), c(prob.jacobian_nnz());
  prob.jacobian_structure(r.data(), c.data());
  std::vector<int> per_row(prob.num_constraints(), 0);
  for (int e : r) ++per_row[e];
  for (int n : per_row) EXPECT_LE(n, 3 * 6 + 1);
  EXPECT_LE(prob.jacobian_nnz(), 9 * 7 + 29 * (18 + 3 * 7 + 19 + 19) + 8 * 7);
}

TEST(HorizonProblem, StraightGuessSatisfiesInitialPositionAndTerminalX) {
  HorizonProblem prob(HorizonParams{});
  HorizonInput in;
  in.p0_G = {3.0, -2.0, 20.0};
  in.x_final_G = 103.0;
  prob.set_input(in);
  const std::vector<double> x = prob.straight_guess();
  std::vector<double> g(prob.num_constraints()), lo(g.size()), hi(g.size());
  ASSERT_TRUE(prob.eval_g(x.data(), g.data()));
  prob.constraint_bounds(lo.data(), hi.data());
  for (std::size_t r = 0; r < g.size(); ++r) {
    const RowKind k = prob.rows()[r].kind;
    if (k == RowKind::kInitialPosition || k == RowKind::kFinalX) {
      EXPECT_NEAR(g[r], lo[r], 1e-4);  // a least-squares fit, not exact
    }
  }
  EXPECT_NEAR(x[prob.tf_index()], 10.0, 1e-12);  // 100 m at u_max = 10 m/s
}

TEST(HorizonProblem, RejectsInconsistentParams) {
  HorizonParams p;
  p.u_min = 5.0;
  p.u_max = 1.0;
  EXPECT_THROW(HorizonProblem{p}, std::invalid_argument);
  p = HorizonParams{};
  p.collocation_points = 2;
  EXPECT_THROW(HorizonProblem{p}, std::invalid_argument);
}

}  // namespace
}  // namespace ofn::intoptoa
