// Determinism of whole runs through the ofnsim binary: the same scenario and seed give
// byte-identical run folders across runs, and `ofnsim bench` gives the same case folders with
// one worker as with two (wall-clock keys off: run.record_wall_time=false).
#include <gtest/gtest.h>

#include "tests/reliability/reliability_util.h"

namespace {

using namespace ofn::reltest;
using namespace std::chrono_literals;

void expect_same_tree(const fs::path& a, const fs::path& b) {
  const auto ta = tree_contents(a);
  const auto tb = tree_contents(b);
  ASSERT_EQ(ta.size(), tb.size());
  ASSERT_GE(ta.size(), 4u) << "expected at least summary, timeseries, events, resolved scenario";
  for (std::size_t i = 0; i < ta.size(); ++i) {
    EXPECT_EQ(ta[i].first, tb[i].first);
    EXPECT_TRUE(ta[i].second == tb[i].second)
        << ta[i].first << " differs between " << a << " and " << b;
  }
}

TEST(Determinism, BenchmarkCaseTwiceIsByteIdentical) {
  // A full benchmark case (case 3, to the goal) with a noisy navigation sensor, so the random
  // streams are exercised too.
  const fs::path dir = fresh_dir("determinism_runs");
  for (const char* o : {"a", "b"}) {
    Child c({ofnsim_binary(), "run", source_path("scenes/benchmark/case3.yaml"), "--out",
             (dir / o).string(), "--seed", "7", "--set", "run.record_wall_time=false", "--set",
             "sensors.nav.position_noise_sigma=0.05", "--quiet"},
            dir);
    ASSERT_TRUE(c.wait(300s));
    ASSERT_EQ(c.exit_code(), 0) << c.err();
  }
  expect_same_tree(dir / "a", dir / "b");
  EXPECT_NE(read_text(dir / "a" / "summary.json").find("\"wall_time_s\": null"), std::string::npos);
}

// The first 20 s of each ~40 s flight: the closest approach to the obstacle is in them (9.1 m
// and 8.2 m; 9.0 m and 8.0 m over the whole flights), and the two workers solve side by side all
// that time. Under AddressSanitizer the first 8 s: the workers still solve side by side with the
// obstacle in the map from t = 1 s, which is what the memory check needs (20 s took 108 s there,
// the ASan job's longest test; the whole flights 170 s).
#if defined(__SANITIZE_ADDRESS__)
constexpr const char* kBenchFlight = "run.duration=8 s";
#else
constexpr const char* kBenchFlight = "run.duration=20 s";
#endif

TEST(Determinism, BenchOneWorkerEqualsTwoWorkers) {
  const fs::path dir = fresh_dir("determinism_bench");
  for (const char* jobs : {"1", "2"}) {
    // INTOPTOA on two cases (the point-mass vehicle keeps it short under ASan): two workers
    // solve at the same time (their Ipopt calls take turns, ipopt_solver.cpp) and must give the
    // same bytes as one.
    Child c({ofnsim_binary(), "bench", "--cases", "2,3", "--jobs", jobs, "--no-images", "--vehicle",
             "point_mass", "--out", (dir / jobs).string(), "--set", "run.record_wall_time=false",
             // 2 Hz replanning (bench.yaml's is 10 Hz): a fifth of the solves under ASan.
             "--set", "run.rates.guidance=2", "--set", kBenchFlight},
            dir);
    ASSERT_TRUE(c.wait(600s));
    ASSERT_EQ(c.exit_code(), 0) << c.err();
  }
  for (int k = 2; k <= 3; ++k) {
    const std::string name = "case" + std::to_string(k);
    SCOPED_TRACE(name);
    expect_same_tree(dir / "1" / name, dir / "2" / name);
  }
}

}  // namespace
