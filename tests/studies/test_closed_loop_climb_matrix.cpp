// Thesis Fig. 42 and Fig. 47 (§4.2-4.3) by the thesis's mechanism, held across solver and
// controller settings: scenes/studies/climb_limit_ch3.yaml (detector off) must collide because
// the vehicle cannot make the 30 ft/s climb the chapter-3 plan asks for, and
// climb_limit_ch3_detect.yaml (detector on) must lower w_U, re-plan and clear the block, at
// solver max_iter 100 and 300 (the mode's Ipopt solves and the receding-horizon solver's key),
// K_r 0, 0.1 and 0.2, and both solver back-ends (guidance.intoptoa.solver.backend ipopt|sqp).
// The chapter-3 planner solves with ofn::chapter3 (Ipopt) whatever the back-end key: the
// back-end is set so that a change of that default cannot change the outcome either.
// 24 closed-loop flights of 40-60 s: label slow.
#include <gtest/gtest.h>
#include "tests/test_tmp.h"

#include <cstdio>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/app/app.h"
#include "sim/scenario.h"
#include "sim/simulation.h"

namespace {

namespace fs = std::filesystem;
constexpr double kFt = 0.3048;

using Setting = std::tuple<bool, int, double, std::string>;  // detector, max_iter, K_r, backend

class ClimbLimitMatrix : public ::testing::TestWithParam<Setting> {};

TEST_P(ClimbLimitMatrix, OutcomeHoldsByTheThesissMechanism) {
  const auto [detector, max_iter, kr, backend] = GetParam();
  const fs::path scene = fs::path(OFN_SOURCE_DIR) / "scenes/studies" /
                         (detector ? "climb_limit_ch3_detect.yaml" : "climb_limit_ch3.yaml");
  char name[128];
  std::snprintf(name, sizeof name, "climb_%s_%d_%03d_%s", detector ? "fig47" : "fig42", max_iter,
                static_cast<int>(kr * 100 + 0.5), backend.c_str());
  const fs::path out = ofn::test::fresh_tmp_dir(name);
  fs::remove_all(out);
  const std::vector<std::string> sets = {
      "run.record_wall_time=false",
      "guidance.intoptoa.time_optimal.solver.max_iter=" + std::to_string(max_iter),
      "guidance.intoptoa.solver.max_iter=" + std::to_string(max_iter),
      "guidance.intoptoa.solver.backend=" + backend,
      "vehicle.controller.nn.robust_gain=" + std::to_string(kr)};
  ofn::sim::Simulation s(ofn::sim::load_scenario(scene, sets, std::nullopt, false),
                         ofn::app::builtin_guidance());
  const ofn::sim::RunResult r = s.run(out, nullptr);
  const nlohmann::json& sum = r.summary;
  ASSERT_TRUE(sum.contains("guidance") && sum.at("guidance").contains("mode")) << sum.dump();
  const nlohmann::json& mode = sum.at("guidance").at("mode");
  const double limit_min = mode.value("climb_limit_min_mps", 0.0);
  std::printf(
      "[%s] status %s, min clearance %.2f m, max climb %.2f ft/s, limit min %.2f ft/s, "
      "re-plans %d, avoidances %zu, last %s\n",
      name, sum.at("status").get<std::string>().c_str(), sum.at("min_clearance_m").get<double>(),
      sum.at("max_climb_rate_mps").get<double>() / kFt, limit_min / kFt,
      mode.value("climb_replans", -1), mode.at("avoidances").size(),
      mode.at("avoidances").empty()
          ? "-"
          : mode.at("avoidances").back().at("direction").get<std::string>().c_str());
  ASSERT_GE(mode.at("avoidances").size(), 1u);  // the time-optimal avoidance was planned
  const nlohmann::json& first = mode.at("avoidances").at(0);
  EXPECT_EQ(first.at("status").get<std::string>(), "solved");
  EXPECT_NEAR(first.at("w_max_mps").get<double>(), 30 * kFt, 1e-9);  // planned for 30 ft/s
  // The vehicle cannot climb at 30 ft/s at this power (steady vertical limit 18 ft/s).
  EXPECT_LT(sum.at("max_climb_rate_mps").get<double>(), 24 * kFt);
  if (!detector) {
    EXPECT_EQ(sum.at("status").get<std::string>(), "collision");
    EXPECT_GE(sum.at("collisions").get<int>(), 1);
    EXPECT_EQ(mode.value("climb_replans", -1), 0);
  } else {
    EXPECT_EQ(sum.at("status").get<std::string>(), "arrived");
    EXPECT_EQ(sum.at("collisions").get<int>(), 0);
    EXPECT_GT(sum.at("min_clearance_m").get<double>(), 1.9);  // beyond the collision sphere
    // The detector lowered w_U by at least the re-planning step (1 ft/s). How far it goes
    // depends on the settings: when a vertical re-plan is not solved (max_iter 100) the
    // planner turns (Fig. 11) and the climb, and with it the lowering, ends early.
    EXPECT_LT(limit_min, 29 * kFt + 1e-9);
    EXPECT_GE(mode.value("climb_replans", 0), 1);  // and the planner re-planned
  }
}

std::string setting_name(const ::testing::TestParamInfo<Setting>& i) {
  const auto [d, it, kr, be] = i.param;
  return std::string(d ? "Fig47" : "Fig42") + "_iter" + std::to_string(it) + "_Kr" +
         std::to_string(static_cast<int>(kr * 100 + 0.5)) + "_" + be;
}

INSTANTIATE_TEST_SUITE_P(StudiesClimbLimit, ClimbLimitMatrix,
                         ::testing::Combine(::testing::Bool(), ::testing::Values(100, 300),
                                            ::testing::Values(0.0, 0.1, 0.2),
                                            ::testing::Values(std::string("ipopt"),
                                                              std::string("sqp"))),
                         setting_name);

}  // namespace
