// Tests that exercise threads, run under ThreadSanitizer by scripts/tsan.sh (label tsan):
// `ofnsim bench` runs cases on parallel worker threads; with two workers the case folders must
// equal those of one worker, and TSan must report nothing (TSAN_OPTIONS=halt_on_error=1).
// A real-time INTOPTOA run solves in a thread beside the loop (planner.h, threaded mode).
#include <gtest/gtest.h>

#include "sim/app/app.h"
#include "tests/reliability/reliability_util.h"

namespace {

using namespace ofn::reltest;

int ofnsim(std::vector<std::string> args) {
  args.insert(args.begin(), "ofnsim");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return ofn::app::main_with_args(static_cast<int>(argv.size()), argv.data());
}

TEST(Threads, BenchTwoWorkersMatchesOneWorker) {
  const fs::path dir = fresh_dir("threads_bench");
  for (const char* jobs : {"2", "1"})
    ASSERT_EQ(ofnsim({"bench", "--cases", "1,2,3,4", "--jobs", jobs, "--no-images", "--vehicle",
                      "point_mass", "--guidance", "builtin:waypoints", "--out",
                      (dir / jobs).string(), "--set", "run.record_wall_time=false"}),
              0);
  for (int k = 1; k <= 4; ++k) {
    const std::string name = "case" + std::to_string(k);
    const auto a = tree_contents(dir / "1" / name);
    const auto b = tree_contents(dir / "2" / name);
    ASSERT_EQ(a.size(), b.size()) << name;
    ASSERT_GE(a.size(), 4u) << name;
    for (std::size_t i = 0; i < a.size(); ++i)
      EXPECT_TRUE(a[i] == b[i]) << name << "/" << a[i].first << " differs";
  }
}

TEST(Threads, RealtimeIntoptoaSolvesInAThreadBesideTheLoop) {
  // --realtime: each solve runs in its own thread on a copy of the obstacle grid while the
  // loop (LIDAR, perception, controller) goes on; 8 s of real time over a wall.
  const fs::path dir = fresh_dir("threads_realtime");
  write_text(dir / "s.yaml",
             "scene:\n"
             "  ground: {height: 0 m}\n"
             "  objects:\n"
             "    - {name: wall, shape: box, class: wall, center: [40, 0, 5], size: [1, 30, 10]}\n"
             "vehicle: {model: point_mass}\n"
             "sensors: {lidar: {}}\n"
             "guidance:\n"
             "  plugin: builtin:intoptoa\n"
             "  intoptoa: {horizon: {clearance: 3, u_max: 3, speed_max_horizontal: 3}}\n"
             "  perception: {grid: {safety_margin: 5}}\n"
             "mission: {start: [0, 0, 8], waypoints: [[70, 0, 8]]}\n"
             "run: {duration: 8 s}\n");
  ASSERT_EQ(ofnsim({"run", (dir / "s.yaml").string(), "--realtime", "--out", (dir / "out").string(),
                    "-q"}),
            0);
  const std::string summary = read_text(dir / "out" / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"timeout\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"collisions\": 0"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("\"solves\": 0"), std::string::npos) << summary;
}

}  // namespace
