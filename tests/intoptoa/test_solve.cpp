// Horizon solves with each backend (Ipopt and the dense SQP, parametrised): analytic limits, a
// wall, failure behaviour; every returned trajectory is checked by the independent feasibility
// checker.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <vector>

#include "core/config.h"
#include "guidance/intoptoa/horizon_problem.h"
#include "guidance/intoptoa/ipopt/ipopt_solver.h"
#include "guidance/intoptoa/planner.h"
#include "guidance/intoptoa/trajectory.h"
#include "guidance/sqp/sqp_solver.h"
#include "test_maps.h"

namespace ofn::intoptoa {
namespace {

using testing::BumpMap;
using testing::FlatMap;
using testing::RampMap;

// Tolerances of the fine-grid check: constraints are enforced at N = 30 nodes only, so between
// nodes a quintic spline can exceed a bound by a small fraction (measured < 1 %); the checks
// allow 0.3 m clearance, 0.1 m/s rates, 3 % of the acceleration ellipsoid, 1e-3 on the
// boundary conditions (Ipopt's constr_viol_tol is 1e-4).
void expect_feasible(const Trajectory& traj, const HorizonParams& p, const HorizonInput& in) {
  const FeasibilityReport r = check_feasibility(traj, p, in, 1000);
  EXPECT_TRUE(r.ok(0.3, 0.1, 0.03, 1e-3))
      << "worst " << r.worst << " at t=" << r.worst_time_s << ": clearance " << r.clearance_m
      << " velocity " << r.velocity_mps << " speed " << r.speed_mps << " accel " << r.accel_ratio
      << " initial " << r.initial << " terminal " << r.terminal;
}

// A solver of either backend with the planner's defaults and an iteration bound.
class BackendSolver {
 public:
  BackendSolver(SolverBackend b, int max_iter = 100) : backend_(b) {
    if (b == SolverBackend::kIpopt) {
      SolverOptions o;
      o.max_iter = max_iter;
      ipopt_ = std::make_unique<IpoptSolver>(o);
    } else {
      sqp::SqpOptions o;
      o.max_iterations = max_iter;
      sqp_ = std::make_unique<sqp::SqpSolver>(o);
    }
  }
  SolveResult solve(const SparseNlp& nlp, const std::vector<double>& x0) {
    if (ipopt_) return ipopt_->solve(nlp, x0);
    return to_solve_result(sqp_->solve(nlp, x0));
  }

 private:
  SolverBackend backend_;
  std::unique_ptr<IpoptSolver> ipopt_;
  std::unique_ptr<sqp::SqpSolver> sqp_;
};

class HorizonSolve : public ::testing::TestWithParam<SolverBackend> {};

std::string backend_name(const ::testing::TestParamInfo<SolverBackend>& info) {
  return to_string(info.param);
}

HorizonInput cruise_input(const HeightMap* map) {
  HorizonInput in;
  in.p0_G = {0.0, 0.0, 10.0};
  in.v0_G = {5.0, 0.0, 0.0};
  in.target_G = {300.0, 0.0, 10.0};
  in.x_final_G = 100.0;
  in.map = map;
  return in;
}

TEST_P(HorizonSolve, LevelFlightOverFlatGroundIsFeasible) {
  FlatMap ground(0.0);
  HorizonParams p;
  HorizonProblem prob(p);
  const HorizonInput in = cruise_input(&ground);
  prob.set_input(in);
  BackendSolver solver(GetParam());
  const SolveResult res = solver.solve(prob, prob.straight_guess());
  ASSERT_TRUE(res.usable()) << to_string(res.status);
  EXPECT_GT(res.iterations, 0);
  const Trajectory traj = make_trajectory(prob, res.x, 0.0);
  expect_feasible(traj, p, in);
  // Nothing to avoid: the path stays on the leg's line and height (the target is on it).
  for (int i = 0; i <= 50; ++i) {
    const TrajectorySample s = traj.sample(traj.duration() * i / 50);
    EXPECT_NEAR(s.p_W.y(), 0.0, 1e-3);
    EXPECT_NEAR(s.p_W.z(), 10.0, 1e-3);
  }
  EXPECT_NEAR(traj.sample(traj.t_end()).p_W.x(), 100.0, 1e-3);
}

TEST_P(HorizonSolve, FinalHorizonEndsAtRestOnTheGoalWithinTheHorizontalSpeedLimit) {
  // The benchmark's last horizon: from 5 m/s along the leg, stop at (100, 4) with u = v = 0 and
  // a = 0; the horizontal speed limit (3 m/s, lower than u_max 10 and v_max 5) holds between
  // nodes too (fine-grid check, small tolerance for the collocation).
  FlatMap ground(0.0);
  HorizonParams p;
  p.speed_max_horizontal = 3.0;
  HorizonProblem prob(p);
  HorizonInput in = cruise_input(&ground);
  in.v0_G = {2.5, 0.0, 0.0};
  in.terminal_rest = true;
  in.y_final_G = 4.0;
  in.target_G = {100.0, 4.0, 10.0};
  prob.set_input(in);
  BackendSolver solver(GetParam());
  const SolveResult res = solver.solve(prob, prob.straight_guess());
  ASSERT_TRUE(res.usable()) << to_string(res.status);
  const Trajectory traj = make_trajectory(prob, res.x, 0.0);
  const TrajectorySample end = traj.sample(traj.t_end());
  EXPECT_NEAR(end.p_W.x(), 100.0, 1e-4);
  EXPECT_NEAR(end.p_W.y(), 4.0, 1e-4);
  EXPECT_LT(end.v_W.norm(), 1e-4);
  EXPECT_LT(end.a_W.norm(), 1e-4);
  double hmax = 0.0;
  for (int i = 0; i <= 1000; ++i) {
    const TrajectorySample q = traj.sample(traj.duration() * i / 1000);
    hmax = std::max(hmax, q.v_W.head<2>().norm());
  }
  EXPECT_LT(hmax, 3.0 * 1.01);
  EXPECT_GT(hmax, 3.0 * 0.95);  // the limit is what bounds a tracking solve
  // Held after the end: the sample stays at the goal.
  EXPECT_NEAR(traj.sample(traj.t_end() + 5.0).p_W.x(), 100.0, 1e-3);
}

TEST_P(HorizonSolve, TerminalZAtGoalEndsTheLastHorizonOnTheGoalsHeight) {
  // The last horizon, 3 m above the goal, tracking a target at its own height: z(t_f) is tracked
  // by the cost, not fixed, so it ends near 13 m; with terminal_z_at_goal it ends on the goal's
  // height (10 m), at rest, within the limits. Not at rest at the goal, the flag's row is
  // unbounded and z(t_f) stays where the cost puts it.
  FlatMap ground(0.0);
  const auto end_z = [&](bool at_goal, bool rest) {
    HorizonParams p;
    p.terminal_z_at_goal = at_goal;
    HorizonProblem prob(p);
    HorizonInput in = cruise_input(&ground);
    in.p0_G = {0.0, 0.0, 13.0};
    in.v0_G = {2.5, 0.0, 0.0};
    in.terminal_rest = rest;
    in.y_final_G = 0.0;
    in.target_G = {100.0, 0.0, 13.0};
    in.z_final_G = 10.0;
    prob.set_input(in);
    BackendSolver solver(GetParam());
    const SolveResult res = solver.solve(prob, prob.straight_guess());
    EXPECT_TRUE(res.usable()) << to_string(res.status);
    const Trajectory traj = make_trajectory(prob, res.x, 0.0);
    // The stop rides the acceleration ellipsoid, which holds at the nodes: between them it is
    // exceeded by up to 3.4 % here (measured), so this check allows 5 %; the terminal error
    // includes z(t_f) - z_final when the flag applies.
    const FeasibilityReport r = check_feasibility(traj, p, in, 1000);
    EXPECT_TRUE(r.ok(0.3, 0.1, 0.05, 1e-3)) << "worst " << r.worst << " accel " << r.accel_ratio;
    return traj.sample(traj.t_end()).p_W.z();
  };
  EXPECT_NEAR(end_z(false, true), 13.0, 0.05);
  EXPECT_NEAR(end_z(true, true), 10.0, 1e-4);
  EXPECT_NEAR(end_z(true, false), 13.0, 0.05);
}

TEST_P(HorizonSolve, ClearanceRecoveryClimbsOutFromBelowTheClearance) {
  // A start 2 m above a wide 20 m plateau with a 6 m clearance (the vehicle inside the grid's
  // safety boundary): node 1 cannot be 4 m higher 0.34 s later, so the rows of rate 0 are
  // infeasible. With clearance_recovery_rate 0.76 m/s (2.5 ft/s) the solve succeeds, holds the
  // rising bound at every node and ends the horizon at the full clearance.
  BumpMap plateau(20.0, 0.0, 0.0, 1e4, 1e4);
  HorizonParams p;
  const auto solve = [&](double rate, Trajectory* out) {
    HorizonParams q = p;
    q.clearance_recovery_rate = rate;
    HorizonProblem prob(q);
    HorizonInput in = cruise_input(&plateau);
    in.p0_G = {0.0, 0.0, 22.0};
    in.target_G = {100.0, 0.0, 22.0};
    prob.set_input(in);
    BackendSolver solver(GetParam());
    const SolveResult res = solver.solve(prob, prob.straight_guess());
    if (out && res.usable()) *out = make_trajectory(prob, res.x, 0.0);
    return res.usable();
  };
  EXPECT_FALSE(solve(0.0, nullptr));
  Trajectory traj;
  ASSERT_TRUE(solve(0.762, &traj));
  const double t_lb = 100.0 / p.u_max;
  for (int i = 1; i <= 100; ++i) {
    const double t = traj.duration() * i / 100;
    const double c = traj.sample(t).p_W.z() - 20.0;
    const double tau = t / traj.duration();
    // The bound holds at the nodes; between them the check allows the collocation's 0.3 m.
    EXPECT_GT(c, std::min(6.0, 2.0 + 0.762 * tau * t_lb) - 0.3) << "t = " << t;
  }
  EXPECT_GT(traj.sample(traj.t_end()).p_W.z() - 20.0, 6.0 - 1e-3);
}

TEST_P(HorizonSolve, ClearanceRecoveryOnsetClimbsOutFromRest) {
  // The benchmark's limits (a sphere of 0.5 m/s^2, |w| <= 1.524 m/s, u <= 3.05 m/s): from rest
  // 2 m above a wide plateau (clearance 6 m), rate 0.762 m/s. With clearance_recovery_onset the
  // climb starts at t_d = 2 x 0.762 / 0.5 s and the solve holds that bound at every node. (On
  // this analytic plateau the solve from t = 0 succeeds too, by an acceleration over the limit
  // between the first nodes; the recorded flight problem where it does not is test
  // Corpus.AClimbOutFromRestNeedsTheOnset.)
  BumpMap plateau(20.0, 0.0, 0.0, 1e4, 1e4);
  HorizonParams p;
  p.accel_max = {0.5, 0.5, 0.5};
  p.u_max = 3.05;
  p.v_min = -3.05;
  p.v_max = 3.05;
  p.w_min = -1.524;
  p.w_max = 1.524;
  p.clearance_recovery_rate = 0.762;
  const auto solve = [&](bool onset, Trajectory* out) {
    HorizonParams q = p;
    q.clearance_recovery_onset = onset;
    HorizonProblem prob(q);
    HorizonInput in = cruise_input(&plateau);
    in.p0_G = {0.0, 0.0, 22.0};
    in.v0_G = Eigen::Vector3d::Zero();
    in.target_G = {100.0, 0.0, 22.0};
    prob.set_input(in);
    BackendSolver solver(GetParam());
    const SolveResult res = solver.solve(prob, prob.straight_guess());
    if (out && res.usable()) *out = make_trajectory(prob, res.x, 0.0);
    return res.usable();
  };
  Trajectory traj;
  ASSERT_TRUE(solve(true, &traj));
  const double t_lb = 100.0 / p.u_max, t_d = 2.0 * 0.762 / 0.5;
  for (int i = 1; i <= 100; ++i) {
    const double t = traj.duration() * i / 100;
    const double c = traj.sample(t).p_W.z() - 20.0;
    const double tn = t / traj.duration() * t_lb;  // the rows' nominal time
    EXPECT_GT(c, std::min(6.0, 2.0 + 0.762 * std::max(0.0, tn - t_d)) - 0.3) << "t = " << t;
  }
  EXPECT_GT(traj.sample(traj.t_end()).p_W.z() - 20.0, 6.0 - 1e-3);
}

TEST_P(HorizonSolve, ClearanceRecoveryLevelKeepsTheDeficitOffHigherGround) {
  // From rest 2 m above a 10 m floor that rises to 20 m between x = 3 and 7 m (clearance 6
  // m): with clearance_recovery_level the plan may be below the clearance over the floor only;
  // over the 20 m ground it is at least 6 m above it (the checker's 0.3 m between nodes).
  // Without the option the plan carries the start's 4 m deficit onto the 20 m ground: it is
  // lower there than the clearance allows (measured: 3.66 m above it, 2.3 m under the clearance;
  // with the option 5.73 m with Ipopt, 5.80 m with the SQP).
  RampMap ramp(10.0, 20.0, 3.0, 4.0);
  const auto lowest_over_the_high_ground = [&](bool level) {
    HorizonParams p;
    p.clearance_subdivisions = 1;
    p.clearance_recovery_rate = 0.762;
    p.clearance_recovery_level = level;
    p.clearance_recovery_onset = true;
    HorizonProblem prob(p);
    HorizonInput in = cruise_input(&ramp);
    in.p0_G = {0.0, 0.0, 12.0};
    in.v0_G = Eigen::Vector3d::Zero();
    in.target_G = {100.0, 0.0, 12.0};
    prob.set_input(in);
    BackendSolver solver(GetParam());
    const SolveResult res = solver.solve(prob, lifted_guess(prob));
    EXPECT_TRUE(res.usable()) << to_string(res.status);
    const Trajectory traj = make_trajectory(prob, res.x, 0.0);
    double lowest = 1e9;
    int over = 0;
    for (int i = 0; i <= 400; ++i) {
      const TrajectorySample s = traj.sample(traj.duration() * i / 400);
      if (s.p_W.x() < 7.0) continue;
      ++over;
      lowest = std::min(lowest, s.p_W.z() - 20.0);
    }
    EXPECT_GT(over, 100);
    return lowest;
  };
  EXPECT_GT(lowest_over_the_high_ground(true), 6.0 - 0.3);
  EXPECT_LT(lowest_over_the_high_ground(false), 6.0 - 1.0);
}

TEST_P(HorizonSolve, SingleWallIsCrossedOver) {
  // A 25 m high wall across the leg (long in y), 6 m clearance: the optimum climbs over it.
  BumpMap wall(25.0, 60.0, 0.0, 10.0, 1e4);
  HorizonParams p;
  p.w_max = 4.0;
  HorizonProblem prob(p);
  const HorizonInput in = cruise_input(&wall);
  prob.set_input(in);
  BackendSolver solver(GetParam());
  const SolveResult res = solver.solve(prob, prob.straight_guess());
  ASSERT_TRUE(res.usable()) << to_string(res.status);
  const Trajectory traj = make_trajectory(prob, res.x, 0.0);
  expect_feasible(traj, p, in);
  // At the crest the trajectory is at least 25 + 6 m high (within the checker's tolerance).
  double z_at_crest = 0.0;
  for (int i = 0; i <= 2000; ++i) {
    const TrajectorySample s = traj.sample(traj.duration() * i / 2000);
    if (std::abs(s.p_W.x() - 60.0) < 0.5) z_at_crest = std::max(z_at_crest, s.p_W.z());
  }
  EXPECT_GT(z_at_crest, 31.0 - 0.3);
}

TEST_P(HorizonSolve, TimeOptimalClimbMatchesBangCoastBang) {
  // Lag -> 0, vertical-only: rest-to-rest climb of H with |a_z| <= A, w <= W. Closed form:
  // t = H / W + W / A when H >= W^2 / A. A spline cannot switch the acceleration instantly, so
  // its time is a little longer; enforcing the bounds only at the nodes can make it a little
  // shorter. 10 intervals and 60 nodes: measured within a few percent.
  const double H = 30.0, W = 3.0, A = 1.5;
  HorizonParams p;
  p.spline = {6, 4, 10};
  p.collocation_points = 60;
  p.cost = CostKind::kTime;
  p.lag_tau = {0.0, 0.0, 0.0};
  // Near-zero horizontal speed bounds (exact zeros would be more equalities than variables).
  p.u_min = p.v_min = -0.01;
  p.u_max = p.v_max = 0.01;
  p.w_min = -W;
  p.w_max = W;
  p.speed_max = 10.0;
  p.accel_max = {100.0, 100.0, A};
  p.terminal_accel_zero = true;
  p.terminal_z_fixed = true;
  HorizonProblem prob(p);
  HorizonInput in;
  in.p0_G = {0.0, 0.0, 0.0};
  in.x_final_G = 0.0;
  in.z_final_G = H;
  prob.set_input(in);
  // Guess: a straight climb at W.
  std::vector<double> t, z;
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i <= 40; ++i) {
    t.push_back(1.5 * H / W * i / 40);
    pts.push_back({0.0, 0.0, H * i / 40.0});
  }
  BackendSolver solver(GetParam(), 300);
  const SolveResult res = solver.solve(prob, prob.guess_from_samples(t, pts));
  ASSERT_TRUE(res.usable()) << to_string(res.status);
  const double t_closed = H / W + W / A;
  const double t_f = res.x[prob.tf_index()];
  EXPECT_GT(t_f, 0.98 * t_closed);
  EXPECT_LT(t_f, 1.06 * t_closed);
  expect_feasible(make_trajectory(prob, res.x, 0.0), p, in);
}

TEST_P(HorizonSolve, ForcedFailureReportsStatusAndKeepsIterate) {
  BumpMap wall(25.0, 60.0, 0.0, 10.0, 1e4);
  HorizonProblem prob(HorizonParams{});
  prob.set_input(cruise_input(&wall));
  BackendSolver solver(GetParam(), 1);
  const std::vector<double> x0 = prob.straight_guess();
  const SolveResult res = solver.solve(prob, x0);
  EXPECT_EQ(res.status, SolveStatus::kMaxIterations);
  EXPECT_FALSE(res.usable());
  EXPECT_EQ(res.x.size(), x0.size());
  EXPECT_LE(res.iterations, 1);
}

TEST_P(HorizonSolve, SolvesAreDeterministic) {
  BumpMap wall(25.0, 60.0, 0.0, 10.0, 1e4);
  HorizonProblem prob(HorizonParams{});
  prob.set_input(cruise_input(&wall));
  BackendSolver a(GetParam()), b(GetParam());
  const SolveResult ra = a.solve(prob, prob.straight_guess());
  const SolveResult rb = b.solve(prob, prob.straight_guess());
  const SolveResult ra2 = a.solve(prob, prob.straight_guess());
  EXPECT_EQ(ra.x, rb.x);
  EXPECT_EQ(ra.x, ra2.x);
  EXPECT_EQ(ra.iterations, rb.iterations);
}

INSTANTIATE_TEST_SUITE_P(Backends, HorizonSolve,
                         ::testing::Values(SolverBackend::kIpopt, SolverBackend::kSqp),
                         backend_name);

}  // namespace
}  // namespace ofn::intoptoa

namespace ofn::intoptoa {
namespace {

TEST(HorizonSolveIpopt, RejectsUnknownExtraIpoptOption) {
  SolverOptions o;
  o.extra = {{"no_such_option", "1"}};
  EXPECT_THROW(IpoptSolver{o}, ofn::core::ConfigError);
  o.extra = {{"mu_linear_decrease_factor", "0.1"}, {"mu_oracle", "loqo"}, {"max_soc", "2"}};
  EXPECT_NO_THROW(IpoptSolver{o});
}

}  // namespace
}  // namespace ofn::intoptoa
