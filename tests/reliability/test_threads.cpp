// Tests that exercise threads, run under ThreadSanitizer by scripts/tsan.sh (label tsan):
// `ofnsim bench` runs cases on parallel worker threads; with two workers the case folders must
// equal those of one worker, and TSan must report nothing (TSAN_OPTIONS=halt_on_error=1).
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

}  // namespace
