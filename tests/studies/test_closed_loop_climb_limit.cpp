// Thesis Fig. 47 (§4.3.3) as a closed-loop run: scenes/studies/climb_limit_detect.yaml (RMAX
// under the adaptive controller at 0.828 of rated power, the vertical LIDAR, INTOPTOA with the
// climb-rate limit detector on, a 180 ft block). The vehicle must get over the block without a
// collision, and the detector must have lowered the optimiser's 30 ft/s climb-rate limit.
// Slow (~30 s of wall time: a 51 s flight with ~250 Ipopt solves).
#include "tests/test_tmp.h"
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/app/app.h"
#include "sim/scenario.h"
#include "sim/simulation.h"

namespace {

namespace fs = std::filesystem;
constexpr double kFt = 0.3048;

// The column `name` of a run's timeseries.csv.
std::vector<double> column(const fs::path& csv, const std::string& name) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  std::string cell;
  int idx = -1;
  for (int i = 0; std::getline(hs, cell, ','); ++i) {
    if (cell == name) idx = i;
  }
  EXPECT_GE(idx, 0) << name << " not in " << csv;
  std::vector<double> v;
  while (idx >= 0 && std::getline(in, line)) {
    std::stringstream ls(line);
    for (int i = 0; std::getline(ls, cell, ','); ++i) {
      if (i == idx) {
        v.push_back(cell.empty() ? std::nan("") : std::stod(cell));
        break;
      }
    }
  }
  return v;
}

TEST(StudiesClosedLoop, Fig47DetectorLowersTheClimbLimitAndTheBlockIsCleared) {
  const fs::path scene = fs::path(OFN_SOURCE_DIR) / "scenes/studies/climb_limit_detect.yaml";
  const fs::path out = ofn::test::process_tmp() / "studies_fig47";
  fs::remove_all(out);
  ofn::sim::Simulation s(
      ofn::sim::load_scenario(scene, {"run.record_wall_time=false"}, std::nullopt, false),
      ofn::app::builtin_guidance());
  const ofn::sim::RunResult r = s.run(out, nullptr);
  const nlohmann::json& sum = r.summary;
  EXPECT_EQ(sum.at("status").get<std::string>(), "arrived");
  EXPECT_EQ(sum.at("collisions").get<int>(), 0);
  // Centre-to-surface distance above the vehicle's 1.9 m collision sphere.
  EXPECT_GT(sum.at("min_clearance_m").get<double>(), 1.9);

  const std::vector<double> limit =
      column(out / "timeseries.csv", "guidance_intoptoa_climb_limit_mps");
  ASSERT_FALSE(limit.empty());
  EXPECT_NEAR(limit.front(), 30.0 * kFt, 1e-6);  // nominal: the thesis's 30 ft/s
  const double lowest = *std::min_element(limit.begin(), limit.end());
  // Lowered well below the nominal value, towards the saturated climb (~16 ft/s here).
  EXPECT_LT(lowest, 20.0 * kFt);
  EXPECT_GT(lowest, 0.5 - 1e-9);  // never below the detector's min_limit

  // The planner logged the lowering as an event.
  std::ifstream ev(out / "events.jsonl");
  std::string line;
  int lowered = 0;
  while (std::getline(ev, line)) {
    if (nlohmann::json::parse(line).value("type", "") == "climb_limit") ++lowered;
  }
  EXPECT_GE(lowered, 1);
}

}  // namespace
