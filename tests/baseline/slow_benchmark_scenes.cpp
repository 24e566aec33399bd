// The six shipped benchmark scenes re-solved by the offline baseline: each reproduces the
// `offline_baseline` its file records, and the independent check passes (slow: ~1-2 min).
#include <gtest/gtest.h>

#include <string>

#include "guidance/baseline/baseline_solver.h"
#include "scenes/scene.h"

namespace ofn::baseline {
namespace {

TEST(BaselineScenes, ShippedCasesReproduceTheirRecordedBaseline) {
  const BaselineSettings st;
  for (int k = 1; k <= 6; ++k) {
    const std::string path =
        std::string(OFN_SOURCE_DIR) + "/scenes/benchmark/case" + std::to_string(k) + ".yaml";
    SCOPED_TRACE(path);
    const scenes::SceneDesc d = scenes::load_scene_file(path);
    ASSERT_TRUE(d.benchmark && d.benchmark->offline_baseline_s);
    const BaselineResult r = solve_baseline(d, st);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_TRUE(r.check.passed);
    EXPECT_NEAR(r.time_s, *d.benchmark->offline_baseline_s, 0.002);
    EXPECT_NEAR(r.time_s / *d.benchmark->published_baseline_s, 1.0, 0.015);
  }
}

}  // namespace
}  // namespace ofn::baseline
