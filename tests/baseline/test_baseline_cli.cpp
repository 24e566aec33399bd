// `ofnsim baseline`: outputs, exit statuses.
#include "tests/test_tmp.h"
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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

std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

fs::path scene_file() {
  const fs::path dir = ofn::test::process_tmp() / "baseline_cli";
  fs::create_directories(dir);
  const fs::path f = dir / "free.yaml";
  std::ofstream(f) << "name: free\nground: {height: 0 m}\n"
                      "benchmark: {start: [0 m, 0 m, 10 m], goal: [60 m, 0 m, 10 m]}\n";
  return f;
}

TEST(BaselineCli, WritesResultAndTrajectory) {
  const fs::path out = ofn::test::process_tmp() / "baseline_cli" / "out";
  fs::remove_all(out);
  ASSERT_EQ(ofnsim({"baseline", scene_file().string(), "--out", out.string(), "-q", "--set",
                    "baseline.spline_intervals=40"}),
            0);
  const auto j = nlohmann::json::parse(read_text(out / "baseline.json"));
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_TRUE(j["check"]["passed"].get<bool>());
  // 60 m at 3.048 m/s and 0.499872 m/s^2, rest to rest: L/v + v/a.
  const double T = 60 / 3.048 + 3.048 / 0.499872;
  EXPECT_GE(j["time_s"].get<double>(), T - 1e-3);
  EXPECT_LE(j["time_s"].get<double>(), T * 1.005);
  const std::string csv = read_text(out / "trajectory.csv");
  EXPECT_EQ(csv.rfind("t_s,leg,x_m,y_m,z_m,vx_mps", 0), 0u);
}

TEST(BaselineCli, ExitStatuses) {
  // Bad setting key: bad input, nothing written.
  const fs::path out = ofn::test::process_tmp() / "baseline_cli" / "bad";
  fs::remove_all(out);
  EXPECT_EQ(ofnsim({"baseline", scene_file().string(), "--out", out.string(), "--set",
                    "baseline.spline_intervalz=40"}),
            2);
  EXPECT_FALSE(fs::exists(out / "baseline.json"));
  // No feasible solve (one Ipopt iteration): exit 1.
  EXPECT_EQ(ofnsim({"baseline", scene_file().string(), "-q", "--set", "baseline.max_iter=1"}), 1);
  // A scene without a benchmark section: bad input.
  const fs::path f = scene_file().parent_path() / "nobench.yaml";
  std::ofstream(f) << "name: x\nground: {height: 0 m}\n";
  EXPECT_EQ(ofnsim({"baseline", f.string()}), 2);
}

}  // namespace
