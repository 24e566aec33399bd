// The references of guidance/studies/reference.h, checked against each other and the closed
// form, and the phases transcription with the lagged command against them.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "guidance/studies/reference.h"
#include "guidance/studies/studies.h"
#include "guidance/studies/terrain.h"
#include "tests/nlp_check.h"

namespace ofn::studies {
namespace {

constexpr double kFt = 0.3048, kG = 9.80665;

intoptoa::SolverOptions fine_options() {
  intoptoa::SolverOptions o;
  o.tol = 1e-10;
  o.acceptable_tol = 1e-8;
  o.constr_viol_tol = 1e-9;
  o.max_iter = 3000;
  return o;
}

TEST(References, ShootingMeetsItsEndConditionsAndTendsToTheClosedFormAsTauVanishes) {
  const ClimbProblem c{170 * kFt, 0.5 * kG, 30 * kFt, 0.3};
  const ShootingResult s = lag_climb_shooting(c);
  ASSERT_TRUE(s.ok) << s.detail;
  EXPECT_LT(s.end_residual, 1e-12);
  // The long-arc limit: t_f = t_f(no lag) + 2 tau ln 2 within the transient's e^(-t1/tau).
  const double t0 = bang_coast_bang_time(c.dz, c.accel, c.accel, c.w_max);
  EXPECT_NEAR(s.t_f, t0 + 2 * c.tau * std::log(2.0), 1e-3);
  EXPECT_NEAR(s.arcs[1], c.tau * std::log(2.0), 1e-3);
  ClimbProblem small = c;
  small.tau = 1e-3;
  EXPECT_NEAR(lag_climb_shooting(small).t_f, t0, 2e-3);
  // A climb too short to reach w_max is not covered (no coast arc).
  ClimbProblem shortc = c;
  shortc.dz = 20 * kFt;
  EXPECT_FALSE(lag_climb_shooting(shortc).ok);
  EXPECT_FALSE(lag_climb_shooting(ClimbProblem{c.dz, c.accel, c.w_max, 0.0}).ok);
}

// The fine collocation assumes no switching structure: it reproduces the closed form without
// lag and the shooting with lag, converging as the grid is refined.
TEST(References, FineCollocationCrossChecksTheClosedFormAndTheShooting) {
  const ClimbProblem c{210 * kFt, 0.5 * kG, 30 * kFt, 0.3};
  const CollocationResult z = climb_collocation({c.dz, c.accel, c.w_max, 0.0}, 500, fine_options());
  ASSERT_TRUE(z.ok) << z.status;
  const double tc = bang_coast_bang_time(c.dz, c.accel, c.accel, c.w_max);
  EXPECT_GT(z.t_f, tc);
  EXPECT_LT(z.t_f / tc - 1.0, 3e-3);  // measured 2.0e-3 at 500 intervals (the switches)
  const ShootingResult s = lag_climb_shooting(c);
  ASSERT_TRUE(s.ok);
  double prev = 1.0;
  for (int n : {200, 500}) {
    const CollocationResult r = climb_collocation(c, n, fine_options());
    ASSERT_TRUE(r.ok) << r.status;
    const double d = std::abs(r.t_f / s.t_f - 1.0);
    EXPECT_LT(d, prev);
    prev = d;
  }
  EXPECT_LT(prev, 1e-4);  // measured 4.3e-5 at 500 intervals
}

// With the lagged command (Eq. 71, Eq. 75 on a_c) the default phases are within 0.1 % of the
// shooting reference, with the chapter-3 solver options. tau = 0.1 s failed on the z0 = 10 ft
// climb before their acceptable termination (restoration failed next to the optimum).
TEST(References, PhasesWithTheLaggedCommandAreWithinOneTenthPercentOfTheShooting) {
  const intoptoa::SolverOptions opt = chapter3_solver_options();
  for (double tau : {0.1, 0.2, 0.3, 0.5}) {
    for (double z0 : {10.0, 50.0}) {
      FreeStart s;
      s.z = z0 * kFt;
      s.speed = 40 * kFt;
      Limits lim;
      lim.accel_max = {0.3 * kG, 0.3 * kG, 0.5 * kG};
      lim.u_max = s.speed;
      lim.v_min = lim.v_max = 0.0;
      lim.lag_tau = tau;
      lim.limit_command_accel = true;
      EndCondition e{680 * kFt, 0.0, 220 * kFt, nullptr, true};
      const ShootingResult ref = lag_climb_shooting({e.z - s.z, lim.accel_max[2], lim.w_max, tau});
      ASSERT_TRUE(ref.ok);
      const Solution sol = solve_time_optimal(s, {e}, {}, lim, Discretisation{}, opt);
      ASSERT_TRUE(sol.ok) << sol.status << " tau " << tau << " z0 " << z0;
      EXPECT_EQ(sol.phase_t.size(), 9u);
      // Every row is on control points, so the NLP is conservative: never below the optimum.
      EXPECT_GT(sol.t_f, ref.t_f * (1.0 - 1e-7));
      EXPECT_LT(sol.t_f / ref.t_f - 1.0, 1e-3) << "tau " << tau << " z0 " << z0;
    }
  }
}

// Eq. 81 with x_f free: over flat ground the positive Eq. 79 integrand puts x_f on its lower
// bound; with terminal_x range it is at the range.
TEST(TerrainHorizon, FreeTerminalXSitsOnItsLowerBound) {
  const MonotoneCubic flat({-100.0, 0.0, 100.0, 200.0}, {0.0, 0.0, 0.0, 0.0});
  TfHorizonParams p;
  p.range = 91.44;
  p.horizon_min = 40.0;
  p.lim.w_min = -15 * kFt;
  p.lim.w_max = 20 * kFt;
  p.lim.u_max = 6.096;
  intoptoa::SolverOptions o;
  o.tol = 1e-7;
  o.max_iter = 500;
  intoptoa::IpoptSolver solver(o);
  const std::array<double, 9> st{10.0, 0.0, 12.0, 6.096, 0, 0, 0, 0, 0};
  const TfHorizon free = solve_terrain_horizon(st, flat, p, solver);
  ASSERT_TRUE(free.result.usable()) << to_string(free.result.status);
  EXPECT_NEAR(free.x_f - st[kX], p.horizon_min, 1e-3);
  p.x_f_free = false;
  const TfHorizon fixed = solve_terrain_horizon(st, flat, p, solver);
  ASSERT_TRUE(fixed.result.usable());
  EXPECT_NEAR(fixed.x_f - st[kX], p.range, 1e-6);
  // Clearance (Eq. 82) along the solution.
  for (int j = 0; j <= 50; ++j) {
    EXPECT_GE(fixed.at(fixed.t_f * j / 50)[kZ], p.clearance - 0.3);
  }
}

}  // namespace
}  // namespace ofn::studies

namespace ofn::studies {
namespace {

// The collocation NLP's derivatives (hyper-dual defects) through the one finite-difference
// harness, with and without the lag, at its start point moved off the profile.
TEST(References, CollocationDerivativesMatchFiniteDifferences) {
  for (const double tau : {0.0, 0.3}) {
    const ClimbProblem c{30.0, 2.0, 3.0, tau};
    const std::unique_ptr<intoptoa::SparseNlp> nlp = climb_collocation_nlp(c, 12);
    std::vector<double> x = climb_collocation_start(c, 12);
    ASSERT_EQ(static_cast<int>(x.size()), nlp->num_variables());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] += 0.05 * std::sin(1.3 * i);
    std::vector<double> lambda(nlp->num_constraints());
    for (std::size_t j = 0; j < lambda.size(); ++j) lambda[j] = 0.4 + 0.3 * std::cos(0.7 * j);
    test::expect_nlp_derivatives(*nlp, x, lambda, 0.8,
                                 "climb collocation, tau " + std::to_string(tau));
  }
}

}  // namespace
}  // namespace ofn::studies
