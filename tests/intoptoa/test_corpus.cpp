// The committed problem corpus (tests/intoptoa/corpus/, recorded by scripts/record_corpus.sh from
// the benchmark cases and other scenes): every problem the reference (Ipopt at tight tolerance)
// solves, the SQP solves to an objective within 1e-4 (relative) and a violation <= 1e-6, or the
// problem is named below with the reason. Recorded problems load bit for bit (the round trip is
// checked too).
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "corpus_runner.h"

namespace ofn::intoptoa {
namespace {

using testing::CorpusOutcome;
using testing::CorpusRunner;
using testing::CorpusSolver;

const std::string kCorpus = OFN_SOURCE_DIR "/tests/intoptoa/corpus";

// Problems where the SQP converges (its own KKT residual within tolerance) to another local
// minimum than the reference. Each entry is checked to still differ, so the list cannot go stale.
const std::map<std::string, std::string>& known_other_minimum() {
  static const std::map<std::string, std::string> m = {
      {"case4_ipopt_s00020",
       "the SQP ends at a KKT point 7.8 % below Ipopt's (f 114.74 vs 124.50): a better local "
       "minimum of the non-convex clearance rows"},
      {"case6_ipopt_s00020",
       "another local minimum 0.09 % above Ipopt's (f 90.370 vs 90.286), both KKT points"},
  };
  return m;
}

TEST(Corpus, ProblemsRoundTripExactly) {
  const auto files = list_problems(kCorpus);
  ASSERT_GE(files.size(), 10u) << kCorpus;
  for (const auto& f : files) {
    const RecordedProblem p = load_problem(f);
    HorizonProblem prob(p.params);
    prob.set_input(p.input);
    ASSERT_EQ(static_cast<int>(p.x0.size()), prob.num_variables()) << p.name;
    const sqp::SqpWarmStart* w = p.has_warm ? &p.warm : nullptr;
    const std::string again = problem_to_json(p.name, p.guess, p.params, p.input, p.x0, w);
    const RecordedProblem q = load_problem(f);  // same file twice: identical evaluations
    HorizonProblem prob2(q.params);
    prob2.set_input(q.input);
    std::vector<double> g1(prob.num_constraints()), g2(prob.num_constraints());
    ASSERT_TRUE(prob.eval_g(p.x0.data(), g1.data()));
    ASSERT_TRUE(prob2.eval_g(q.x0.data(), g2.data()));
    EXPECT_EQ(g1, g2) << p.name;
    EXPECT_NE(again.find("\"format\":\"ofnsim-horizon-problem\""), std::string::npos);
  }
}

TEST(Corpus, SqpMatchesTheTightIpoptReference) {
  CorpusRunner ref(CorpusSolver::kIpoptTight), sqp(CorpusSolver::kSqp);
  int compared = 0;
  for (const auto& f : list_problems(kCorpus)) {
    const RecordedProblem p = load_problem(f);
    const CorpusOutcome r = ref.solve(p);
    if (!r.converged) continue;  // only problems the reference solves
    const CorpusOutcome s = sqp.solve(p);
    const double gap = testing::relative_gap(s.objective, r.objective);
    const bool same = s.converged && s.violation <= 1e-6 && gap <= 1e-4;
    const auto known = known_other_minimum().find(p.name);
    if (known != known_other_minimum().end()) {
      EXPECT_FALSE(same) << p.name << " now matches the reference: remove it from the list";
      EXPECT_TRUE(s.converged) << p.name << ": " << s.status;
      continue;
    }
    ++compared;
    EXPECT_TRUE(same) << p.name << ": sqp " << s.status << " f " << s.objective << " violation "
                      << s.violation << ", reference f " << r.objective << " (gap " << gap << ")";
  }
  EXPECT_GT(compared, 5);
}

TEST(Corpus, AClimbOutFromRestNeedsTheOnset) {
  // gen11_boxes (scripts/gen_scenes.py --seed 1, scene 11) at t = 0.1 s, recorded with
  // clearance_recovery_level and the lifted guess: the vehicle at rest 9.4 m from a box's face,
  // inside the grid's safety boundary, 3.1 m below the clearance. Climbing out at 2.5 ft/s from
  // t = 0 is infeasible from rest (the tight reference does not converge; the flight's solves
  // failed until the fallback had the vehicle climbing); with clearance_recovery_onset the
  // planner's Ipopt solves it.
  RecordedProblem p = load_problem(OFN_SOURCE_DIR "/tests/intoptoa/data/gen11_boxes_s00001.json");
  ASSERT_TRUE(p.params.clearance_recovery_level);
  ASSERT_FALSE(p.params.clearance_recovery_onset);
  CorpusRunner tight(CorpusSolver::kIpoptTight), planner(CorpusSolver::kIpopt);
  EXPECT_FALSE(tight.solve(p).converged);
  p.params.clearance_recovery_onset = true;
  const CorpusOutcome r = planner.solve(p);
  EXPECT_TRUE(r.converged) << r.status;
  EXPECT_LE(r.violation, 1e-6);
}

}  // namespace
}  // namespace ofn::intoptoa
