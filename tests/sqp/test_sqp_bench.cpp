// `ofnsim bench --jobs 2` with the SQP backend: the two workers solve at once (the SQP takes no
// lock), and every case folder equals the one-worker run's byte for byte (label tsan: the TSan job
// checks the concurrency too).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sim/app/app.h"

namespace {

namespace fs = std::filesystem;

int ofnsim(std::vector<std::string> args) {
  args.insert(args.begin(), "ofnsim");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return ofn::app::main_with_args(static_cast<int>(argv.size()), argv.data());
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The first 20 s of each ~40 s flight: the closest approach is in them, and both workers solve
// all that time. Under ThreadSanitizer (30x slower) the first 8 s: the two workers solve side by
// side with the obstacle in the map from t = 1 s, which is what the race check needs; the whole
// flights took 85 s of the TSan job's 94 s of tests, with one core idle.
#if defined(__SANITIZE_THREAD__)
constexpr const char* kFlight = "run.duration=8 s";
#else
constexpr const char* kFlight = "run.duration=20 s";
#endif

TEST(SqpBench, TwoWorkersMatchOneWorker) {
  const fs::path dir = fs::path(OFN_BINARY_DIR) / "test_out" / "sqp_bench";
  fs::remove_all(dir);
  for (const char* jobs : {"2", "1"}) {
    ASSERT_EQ(ofnsim({"bench", "--cases", "2,3", "--jobs", jobs, "--no-images", "--out",
                      (dir / jobs).string(), "--set", "guidance.intoptoa.solver.backend=sqp",
                      "--set", "run.record_wall_time=false",
                      // 2 Hz replanning (bench.yaml's is 10 Hz): a fifth of the solves under TSan.
                      "--set", "run.rates.guidance=2", "--set", kFlight}),
              0);
  }
  for (const char* c : {"case2", "case3"}) {
    for (const char* f : {"timeseries.csv", "summary.json", "events.jsonl"}) {
      const std::string a = read(dir / "1" / c / f), b = read(dir / "2" / c / f);
      EXPECT_FALSE(a.empty()) << c << "/" << f;
      EXPECT_TRUE(a == b) << c << "/" << f << " differs between 1 and 2 workers";
    }
    EXPECT_NE(read(dir / "1" / c / "summary.json").find("\"backend\": \"sqp\""), std::string::npos);
  }
}

}  // namespace
