#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <set>
#include <vector>

#include "core/config.h"
#include "core/rng.h"
#include "guidance/intoptoa/horizon_problem.h"
#include "guidance/intoptoa/trajectory.h"
#include "test_maps.h"
#include "tests/nlp_check.h"

namespace ofn::intoptoa {
namespace {

using testing::BumpMap;
using testing::RampMap;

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

void check_derivatives(const HorizonParams& params, std::uint64_t seed) {
  core::Rng rng(seed, "test.horizon.derivatives");
  BumpMap map(25.0, 60.0, 5.0, 15.0, 20.0);
  HorizonProblem prob(params);
  const int m = prob.num_constraints();
  for (int trial = 0; trial < 4; ++trial) {
    HorizonInput in = random_input(rng, &map);
    // Put the bump under the path so the clearance rows have curvature.
    in.frame.origin_W = {0, 0, 0};
    in.frame.heading = 0.0;
    prob.set_input(in);
    const std::vector<double> x = random_point(prob, rng);
    std::vector<double> lambda(m);
    for (int r = 0; r < m; ++r) lambda[r] = rng.uniform(-2.0, 2.0);
    const double sigma = rng.uniform(0.5, 2.0);
    // Hessian tolerance: central-difference truncation plus the map's own second-difference
    // curvature (relative (step / sigma_map)^2 ~ 1e-5), the harness's default.
    test::expect_nlp_derivatives(prob, x, lambda, sigma, "trial " + std::to_string(trial));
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

TEST(HorizonProblem, ClearanceRecoveryRaisesTheBoundFromABelowClearanceStartOnly) {
  // clearance_recovery_rate: from a start 4 m above a 20 m plateau (clearance 6 m) the clearance
  // rows' bound is min(6, 4 + rate t_j), t_j = tau_j x 100 m / u_max; from a start that meets
  // the clearance the bounds are exactly those of rate 0. Without a map the rows stay free.
  BumpMap plateau(20.0, 0.0, 0.0, 1e4, 1e4);
  HorizonParams p0;
  HorizonParams p1 = p0;
  p1.clearance_recovery_rate = 0.5;
  HorizonInput in;
  in.map = &plateau;
  in.x_final_G = 100.0;
  const auto bounds = [&](const HorizonParams& p, double z0) {
    HorizonProblem prob(p);
    in.p0_G = {0.0, 0.0, z0};
    prob.set_input(in);
    std::vector<double> lo(prob.num_constraints()), hi(prob.num_constraints());
    prob.constraint_bounds(lo.data(), hi.data());
    std::vector<double> clr;
    for (std::size_t r = 0; r < prob.rows().size(); ++r) {
      if (prob.rows()[r].kind == RowKind::kClearance) clr.push_back(lo[r]);
    }
    return std::make_pair(lo, clr);
  };
  EXPECT_EQ(bounds(p0, 27.0).first, bounds(p1, 27.0).first);
  EXPECT_EQ(bounds(p0, 24.0).second, bounds(p0, 27.0).second);  // rate 0: the bound holds
  const std::vector<double> c = bounds(p1, 24.0).second;
  ASSERT_EQ(c.size(), 29u);  // nodes 1..29 (no clearance points between nodes)
  const double h = plateau.sample(0.0, 0.0).h;
  const double t_lb = 100.0 / p1.u_max;
  for (int j = 1; j <= 29; ++j) {
    const double tau = j / 29.0;
    EXPECT_NEAR(c[j - 1], std::min(6.0, (24.0 - h) + 0.5 * tau * t_lb), 1e-9) << "node " << j;
  }
  EXPECT_LT(c.front(), 6.0);
  EXPECT_EQ(c.back(), 6.0);  // reached within the horizon: 4 m + 0.5 m/s x 10 s = 9 m > 6 m
  in.map = nullptr;
  for (double l : bounds(p1, 24.0).second) EXPECT_LE(l, -1e19);  // Ipopt's -infinity
}

TEST(HorizonProblem, ClearanceRecoveryOnsetStartsTheClimbFromTheStartsClimbRate) {
  // clearance_recovery_onset: 4 m above a 20 m plateau (clearance 6 m), rate 0.5 m/s, a_z = 1.5
  // m/s^2. From rest the bound stays at 4 m until t_d = 2 x 0.5 / 1.5 s, then rises at the rate;
  // descending at 1 m/s it first falls by at most 1^2 / 1.5 m and rises from t_d = 2 x 1.5 / 1.5
  // s; climbing at the rate or faster the bounds are those without the option.
  BumpMap plateau(20.0, 0.0, 0.0, 1e4, 1e4);
  HorizonParams p0;
  p0.clearance_recovery_rate = 0.5;
  HorizonParams p1 = p0;
  p1.clearance_recovery_onset = true;
  HorizonInput in;
  in.map = &plateau;
  in.x_final_G = 100.0;
  in.p0_G = {0.0, 0.0, 24.0};
  const auto bounds = [&](const HorizonParams& p, double w0) {
    HorizonProblem prob(p);
    in.v0_G = {0.0, 0.0, w0};
    prob.set_input(in);
    std::vector<double> lo(prob.num_constraints()), hi(prob.num_constraints());
    prob.constraint_bounds(lo.data(), hi.data());
    std::vector<std::pair<double, double>> clr;  // (t_j, bound)
    for (std::size_t r = 0; r < prob.rows().size(); ++r) {
      if (prob.rows()[r].kind != RowKind::kClearance) continue;
      clr.emplace_back(prob.node_tau(prob.rows()[r].node) * 100.0 / p.u_max, lo[r]);
    }
    return clr;
  };
  const double c0 = 24.0 - plateau.sample(0.0, 0.0).h;
  const auto rest = bounds(p1, 0.0);
  ASSERT_EQ(rest.size(), 29u);
  for (const auto& [t, l] : rest) {
    const double t_d = 2.0 * 0.5 / 1.5;
    EXPECT_NEAR(l, std::min(6.0, c0 + 0.5 * std::max(0.0, t - t_d)), 1e-9) << "t = " << t;
  }
  EXPECT_EQ(rest.front().second, c0);  // node 1 at 0.34 s: before the onset
  EXPECT_EQ(rest.back().second, 6.0);
  const auto down = bounds(p1, -1.0);
  for (const auto& [t, l] : down) {
    EXPECT_NEAR(l, std::min(6.0, c0 + 0.5 * std::max(0.0, t - 2.0) + std::max(-t, -1.0 / 1.5)),
                1e-9)
        << "t = " << t;
  }
  EXPECT_LT(down.front().second, c0);
  EXPECT_EQ(bounds(p1, 0.5), bounds(p0, 0.5));
  EXPECT_EQ(bounds(p1, 2.0), bounds(p0, 2.0));
}

TEST(HorizonProblem, ClearanceRecoveryLevelWithdrawsTheAllowanceOverHigherGround) {
  // clearance_recovery_level: a start 4 m above a 10 m floor (clearance 6 m) that rises to 20 m
  // between x = 30 and 40 m. Over the floor the row carries the climb-out's allowance (row minus
  // the clearance equals row minus the climb-out's bound without the option); over the 20 m
  // ground it carries none (the row is the height above the surface, against the clearance).
  RampMap ramp(10.0, 20.0, 30.0, 10.0);
  HorizonParams p0;
  p0.clearance_recovery_rate = 0.5;
  HorizonParams p1 = p0;
  p1.clearance_recovery_level = true;
  HorizonInput in;
  in.map = &ramp;
  in.x_final_G = 100.0;
  in.p0_G = {0.0, 0.0, 14.0};
  in.target_G = {100.0, 0.0, 14.0};
  HorizonProblem a(p0), b(p1);
  a.set_input(in);
  b.set_input(in);
  const std::vector<double> x = a.straight_guess();
  const int m = a.num_constraints();
  std::vector<double> ga(m), gb(m), la(m), lb(m), ha(m), hb(m);
  ASSERT_TRUE(a.eval_g(x.data(), ga.data()));
  ASSERT_TRUE(b.eval_g(x.data(), gb.data()));
  a.constraint_bounds(la.data(), ha.data());
  b.constraint_bounds(lb.data(), hb.data());
  const Trajectory traj = make_trajectory(a, x, 0.0);
  int low = 0, high = 0;
  for (std::size_t r = 0; r < a.rows().size(); ++r) {
    if (a.rows()[r].kind != RowKind::kClearance) {
      EXPECT_EQ(ga[r], gb[r]);
      EXPECT_EQ(la[r], lb[r]);
      continue;
    }
    EXPECT_EQ(lb[r], 6.0);
    const double tau = a.node_tau(a.rows()[r].node);
    const Eigen::Vector3d pw = traj.sample(tau * x[a.tf_index()]).p_W;
    const double h = ramp.sample(pw.x(), pw.y()).h;
    EXPECT_NEAR(ga[r], pw.z() - h, 1e-6);
    if (h <= 10.0) {
      EXPECT_NEAR(gb[r] - lb[r], ga[r] - la[r], 1e-9) << "x = " << pw.x();
      if (la[r] < 6.0) ++low;
    } else if (h >= 10.0 + (6.0 - la[r])) {
      EXPECT_EQ(gb[r], ga[r]) << "x = " << pw.x();
      if (la[r] < 6.0) ++high;
    }
  }
  EXPECT_GT(low, 0);
  EXPECT_GT(high, 0);
}

TEST(HorizonProblem, ClearanceRecoveryDerivativesMatchFiniteDifferences) {
  // Every start below a 40 m clearance: the climb-out is active, the allowance is withdrawn
  // over the bump (the smoothstep's interior is met: measured, 2,421 of the first 3,000 row
  // evaluations with the surface between the start's and the withdrawal's end) and the onset holds
  // from the start's random climb rate.
  HorizonParams p;
  p.collocation_points = 10;
  p.clearance = 40.0;
  p.clearance_recovery_rate = 0.5;
  p.clearance_recovery_level = true;
  p.clearance_recovery_onset = true;
  check_derivatives(p, 7);
}

TEST(HorizonProblem, TimeCostDerivativesMatchFiniteDifferences) {
  HorizonParams p;
  p.collocation_points = 8;
  p.cost = CostKind::kTime;
  check_derivatives(p, 3);
}

TEST(HorizonProblem, GradedNodesFollowTheSplinesGradingAndKeepTheCostAnIntegral) {
  HorizonParams p;
  p.spline.grading = 1.5;
  p.clearance_subdivisions = 1;
  HorizonProblem prob(p);
  const int N = prob.num_nodes();
  for (int j = 0; j < N; ++j) {
    EXPECT_DOUBLE_EQ(prob.node_tau(j), std::pow(j / (N - 1.0), 1.5)) << "node " << j;
  }
  // One clearance point halfway between each pair of nodes.
  for (int j = N; j < prob.num_points(); ++j) {
    const int i = j - N;
    EXPECT_DOUBLE_EQ(prob.node_tau(j), 0.5 * (prob.node_tau(i) + prob.node_tau(i + 1)));
  }
  // The weights are the trapezoidal rule on the graded nodes: a straight flight whose target
  // drifts sideways, 4 m + 1 m/s * t off, costs the integral T / R_y^2 (16 + 4 T + T^2 / 3).
  // (Uniform weights on these nodes would weigh the dense start too much: 18 % low at T = 10 s.)
  HorizonInput in;
  in.p0_G = {0.0, 0.0, 20.0};
  in.x_final_G = 100.0;
  in.target_G = {0.0, 4.0, 20.0};
  in.target_velocity_G = {p.u_max, 1.0, 0.0};
  prob.set_input(in);
  const std::vector<double> x = prob.straight_guess();
  double f = 0.0;
  ASSERT_TRUE(prob.eval_f(x.data(), &f));
  const double T = x[prob.tf_index()], Ry = p.cost_scale.y();
  EXPECT_NEAR(f, T / (Ry * Ry) * (16.0 + 4.0 * T + T * T / 3.0), 5e-3 * f);
}

TEST(HorizonProblem, GradedDerivativesMatchFiniteDifferences) {
  HorizonParams p;
  p.collocation_points = 11;
  p.spline.grading = 1.7;
  p.clearance_subdivisions = 1;
  check_derivatives(p, 5);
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
  EXPECT_THROW(HorizonProblem{p}, ofn::core::ConfigError);
  p = HorizonParams{};
  p.collocation_points = 2;
  EXPECT_THROW(HorizonProblem{p}, ofn::core::ConfigError);
}

}  // namespace
}  // namespace ofn::intoptoa
