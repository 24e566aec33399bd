// Two SQP solves at once in one process: each thread its own HorizonProblem and SqpSolver (the SQP
// has no global state and takes no lock). Run by the TSan job (label tsan); the results must equal
// those of the same solves one after the other.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "../intoptoa/test_maps.h"
#include "guidance/intoptoa/horizon_problem.h"
#include "guidance/sqp/sqp_solver.h"

namespace ofn::sqp {
namespace {

std::vector<std::vector<double>> solve_series(double wall_x) {
  intoptoa::testing::BumpMap wall(25.0, wall_x, 0.0, 10.0, 1e4);
  intoptoa::HorizonParams p;
  p.w_max = 4.0;
  intoptoa::HorizonProblem prob(p);
  SqpSolver solver;
  std::vector<std::vector<double>> out;
  for (int k = 0; k < 8; ++k) {
    intoptoa::HorizonInput in;
    in.p0_G = {2.0 * k, 0.0, 10.0};
    in.v0_G = {5.0, 0.0, 0.0};
    in.target_G = {300.0, 0.0, 10.0};
    in.x_final_G = 100.0 + 2.0 * k;
    in.map = &wall;
    prob.set_input(in);
    const SqpResult r = solver.solve(prob, prob.straight_guess());
    EXPECT_TRUE(r.solved()) << to_string(r.status);
    out.push_back(r.x);
  }
  return out;
}

TEST(SqpParallel, TwoSolvesAtOnceGiveTheSequentialResults) {
  const auto a_seq = solve_series(60.0), b_seq = solve_series(70.0);
  std::vector<std::vector<double>> a_par, b_par;
  std::thread ta([&] { a_par = solve_series(60.0); });
  std::thread tb([&] { b_par = solve_series(70.0); });
  ta.join();
  tb.join();
  EXPECT_EQ(a_par, a_seq);
  EXPECT_EQ(b_par, b_seq);
}

}  // namespace
}  // namespace ofn::sqp
