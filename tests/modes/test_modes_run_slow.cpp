// End to end, slow (~10 s each): the terrain_following flight mode (scenes/modes/tf_*.yaml),
// RMAX, adaptive controller, LIDAR: it engages on the first contour seen, hands the final
// approach back to the base planner, arrives, and holds its limits.
#include <gtest/gtest.h>
#include "tests/test_tmp.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "tests/modes/run_util.h"

namespace ofn::modes_test {
namespace {

namespace fs = std::filesystem;
constexpr double kFt = 0.3048;

// Fig. 39-40: over a row of ~25 ft trees at 10 ft/s with a 50 ft clearance.
TEST(ModesRunSlow, TerrainFollowingOverTheTreeRow) {
  const fs::path out = ofn::test::process_tmp() / "modes_trees";
  const auto sum = fly("tf_fig39_trees", out);
  EXPECT_EQ(sum["status"], "arrived");
  EXPECT_EQ(sum["collisions"], 0);
  const auto& m = sum["guidance"]["mode"];
  EXPECT_EQ(m["kind"], "terrain_following");
  ASSERT_EQ(m["switches"].size(), 2u);
  EXPECT_EQ(m["switches"][0]["to"], "follow");
  EXPECT_EQ(m["switches"][1]["to"], "approach");
  EXPECT_EQ(m["failures"], 0);
  // Eq. 81: x_f within [x + horizon_min, x + R].
  EXPECT_GE(m["x_f_rel_min_m"].get<double>(), 100 * kFt - 1e-3);
  EXPECT_LE(m["x_f_rel_max_m"].get<double>(), 200 * kFt + 1e-3);
  // The command holds climb <= 20 ft/s and descent <= 15 ft/s, and rises over the trees.
  const auto cvz = column(out, "cmd_vz_mps"), cz = column(out, "cmd_z_m"), x = column(out, "x_m");
  EXPECT_LE(*std::max_element(cvz.begin(), cvz.end()), 20 * kFt + 1e-3);
  EXPECT_GE(*std::min_element(cvz.begin(), cvz.end()), -15 * kFt - 1e-3);
  double over = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] > 330 * kFt && x[i] < 450 * kFt) over = std::max(over, cz[i]);
  }
  EXPECT_GT(over, (22 + 50) * kFt);  // above the lowest tree top + clearance
  // Flown: away from the crowns by more than half the clearance (measured 36.9 ft).
  EXPECT_GT(sum["min_clearance_m"].get<double>(), 25 * kFt);
  fs::remove_all(out);
}

// Fig. 35-38: over one 60 ft tree seen only from 100 ft, at 10 ft/s with a 20 ft clearance
// (tf_fig35_tree.yaml: the thesis gives neither speed nor clearance for this test).
TEST(ModesRunSlow, TerrainFollowingOverTheSixtyFootTree) {
  const fs::path out = ofn::test::process_tmp() / "modes_tree60";
  const auto sum = fly("tf_fig35_tree", out);
  EXPECT_EQ(sum["status"], "arrived");
  EXPECT_EQ(sum["collisions"], 0);
  const auto& m = sum["guidance"]["mode"];
  ASSERT_EQ(m["switches"].size(), 2u);
  EXPECT_EQ(m["switches"][0]["to"], "follow");
  EXPECT_EQ(m["switches"][1]["to"], "approach");
  EXPECT_EQ(m["failures"], 0);
  const auto cvz = column(out, "cmd_vz_mps"), cz = column(out, "cmd_z_m"), x = column(out, "x_m");
  const auto z = column(out, "z_m"), vz = column(out, "vz_mps");
  // The horizon's rows hold at its nodes only (Eq. 82 as the thesis writes it, docs/intoptoa.md):
  // between them the command exceeds the limits slightly (measured 20.03 / 15.01 ft/s).
  EXPECT_LE(*std::max_element(cvz.begin(), cvz.end()), 20 * kFt * 1.005);
  EXPECT_GE(*std::min_element(cvz.begin(), cvz.end()), -15 * kFt * 1.005);
  // Over the crown (385-415 ft) the command is above the top + clearance, and the vehicle above
  // the top; after it, back down towards the 30 ft of the mission.
  double over_cmd = 0.0, over = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] > 385 * kFt && x[i] < 415 * kFt) {
      over_cmd = std::max(over_cmd, cz[i]);
      over = std::max(over, z[i]);
    }
  }
  EXPECT_GT(over_cmd, (60 + 20) * kFt);
  EXPECT_GT(over, 60 * kFt);
  EXPECT_LT(z.back(), 45 * kFt);
  // Flown: the descent after the tree follows the command (the thesis's vehicle sank at the
  // second trial, Fig. 37): within 1 ft/s of the 15 ft/s limit (measured 15.2 ft/s).
  EXPECT_GE(*std::min_element(vz.begin(), vz.end()), -16 * kFt);
  // Away from the crown by more than half the clearance (measured 13.7 ft).
  EXPECT_GT(sum["min_clearance_m"].get<double>(), 10 * kFt);
  fs::remove_all(out);
}

// Fig. 32 at 20 ft/s over the hills and buildings: arrives without collision, x_f free.
TEST(ModesRunSlow, TerrainFollowingFig32Arrives) {
  const fs::path out = ofn::test::process_tmp() / "modes_fig32";
  const auto sum = fly("tf_fig32_20ftps", out);
  EXPECT_EQ(sum["status"], "arrived");
  EXPECT_EQ(sum["collisions"], 0);
  EXPECT_GT(sum["guidance"]["mode"]["solves"].get<int>(), 40);
  // Eq. 81: x_f free in [x + 150 ft, x + 300 ft] (tf_base.yaml), and the time-optimal choice
  // is a short horizon: the median stays in the lower fifth of the range (<= 180 ft). PIN
  // history (all measured): 150.0 ft with the oracle power bound; 157.0 ft with the sensed-power
  // controller of issue 20; 168.4 ft since the rotor-speed hedge's deadband (the flight is 3 s
  // faster: 72.9 s against 75.9 s; 157.0 ft again with rotor_speed_hedge_deadband=0).
  const double x_f_med = sum["guidance"]["mode"]["x_f_rel_median_m"].get<double>();
  EXPECT_GE(x_f_med, 150 * kFt - 1e-3);
  EXPECT_LE(x_f_med, 180 * kFt);
  const auto z = column(out, "z_m"), g = column(out, "ground_height_m");
  double lo = 1e9;
  for (std::size_t i = 0; i < z.size(); ++i) lo = std::min(lo, z[i] - g[i]);
  EXPECT_GT(lo, 5 * kFt);
  fs::remove_all(out);
}

}  // namespace
}  // namespace ofn::modes_test
