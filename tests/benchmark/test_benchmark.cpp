// The benchmark's closed loop, end to end: every case arrives with no collision, and the report
// carries the ratios, the limit exceedances and the solver statistics (issue 8 item 3).
//
// What is checked is the safety and completeness of the run, not the time target
// (<= 1.02 x ofnsim's own baseline), which ofnsim does not meet yet (1.06-1.11, docs/benchmark.md):
// a test that passed at today's ratios would only record them. The time inside the clearance
// box is bounded at 3 s per case, the tolerance docs/benchmark.md states (measured 0-2.3 s).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "sim/app/app.h"
#include "test_support.h"

namespace {

using ofn::test::fresh_dir;
using ofn::test::read_text;

int ofnsim(std::vector<std::string> args) {
  args.insert(args.begin(), "ofnsim");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return ofn::app::main_with_args(static_cast<int>(argv.size()), argv.data());
}

TEST(BenchmarkE2E, EveryCaseArrivesWithoutCollisionAndTheReportIsComplete) {
  const auto out = fresh_dir("benchmark_e2e");
  ASSERT_EQ(ofnsim({"bench", "--jobs", "2", "--no-images", "--out", out.string()}), 0);
  const auto report = nlohmann::json::parse(read_text(out / "bench.json"));
  ASSERT_EQ(report["cases"].size(), 6u);
  for (const auto& c : report["cases"]) {
    SCOPED_TRACE("case " + std::to_string(c["case"].get<int>()));
    const auto& s = c["summary"];
    EXPECT_EQ(c["status"], "arrived");
    EXPECT_EQ(s["collisions"].get<int>(), 0);
    // A guard, not the target (0.2 s, not met: docs/benchmark.md). Back at 3.0 s since
    // the rotor-speed hedge's deadband (docs/controller.md): without it the governor's droop
    // transients (up to 0.32 %) put case 4 3.93 s in the box; with it 0.56 s.
    EXPECT_LE(s["clearance_violation_s"].get<double>(), 3.0);
    EXPECT_EQ(s["vehicle"], "rmax");
    // Ratios against both baselines, and the solver's statistics.
    ASSERT_TRUE(c["ratio_to_offline_baseline"].is_number());
    ASSERT_TRUE(c["ratio_to_published_baseline"].is_number());
    EXPECT_GE(c["ratio_to_offline_baseline"].get<double>(), 0.98);  // no faster than optimal
    EXPECT_GT(s["guidance"]["solver"]["solves"].get<int>(), 20);
    EXPECT_TRUE(s["guidance"]["solver"]["median_ms"].is_number());
    // The measured limits: the vehicle cannot beat the optimal time by breaking them much.
    EXPECT_LT(c["limits"]["max_horizontal_speed_mps"].get<double>(), 1.15 * 3.048);
    EXPECT_LT(c["limits"]["max_vertical_speed_mps"].get<double>(), 1.15 * 1.524);
  }
  const std::string md = read_text(out / "bench.md");
  EXPECT_NE(md.find("vs ofnsim baseline"), std::string::npos);
  EXPECT_NE(md.find("median [ms]"), std::string::npos);
}

// The images of the report: one case flown with images on; bench.md links the still and the
// three trajectory figures, and each link points at a PNG that exists and is not empty.
TEST(BenchmarkE2E, ImagesAreMadeAndLinkedFromTheReport) {
  const auto out = fresh_dir("benchmark_images");
  ASSERT_EQ(ofnsim({"bench", "--cases", "2", "--out", out.string()}), 0);
  const std::string md = read_text(out / "bench.md");
  for (const char* rel : {"case2/render/still_iso.png", "case2/plots/top.png",
                          "case2/plots/side.png", "case2/plots/history.png"}) {
    SCOPED_TRACE(rel);
    EXPECT_NE(md.find(std::string("(") + rel + ")"), std::string::npos) << md;
    const std::string png = read_text(out / rel);
    ASSERT_GT(png.size(), 10000u);  // a real figure, not an empty or truncated file
    EXPECT_EQ(png.substr(1, 3), "PNG");
  }
  EXPECT_EQ(md.find("no still"), std::string::npos);
  EXPECT_EQ(md.find("figures failed"), std::string::npos);
}

// Issue 16 defect 3: the figures went through std::system with the folder in single quotes, so
// an apostrophe in --out ran a command. Now an argument vector: the folder is only a folder.
// Point mass and waypoint follower keep it fast; the figures are drawn as in every bench.
TEST(BenchmarkE2E, AnOutputFolderNameIsNeverRunAsACommand) {
  const auto dir = fresh_dir("benchmark_injection");
  const std::string marker = (dir / "PWNED").string();
  const std::filesystem::path out = dir / ("b';touch " + marker + ";echo '");
  ASSERT_EQ(ofnsim({"bench", "--cases", "1", "--vehicle", "point_mass", "--guidance",
                    "builtin:waypoints", "--out", out.string()}),
            0);
  EXPECT_FALSE(std::filesystem::exists(marker));
  EXPECT_FALSE(std::filesystem::exists("PWNED"));
  const std::string md = read_text(out / "bench.md");
  EXPECT_EQ(md.find("figures failed"), std::string::npos) << md;
  EXPECT_GT(read_text(out / "case1" / "plots" / "top.png").size(), 10000u);
  // A second bench into the same folder replaces its own report and figures.
  ASSERT_EQ(ofnsim({"bench", "--cases", "1", "--vehicle", "point_mass", "--guidance",
                    "builtin:waypoints", "--no-images", "--out", out.string()}),
            0);
  EXPECT_FALSE(std::filesystem::exists(out / "case1" / "plots" / "top.png"));
}

// Issue 16 defect 10: bad input to bench exited 2 but wrote bench.json and bench.md, with the
// message in the stdout table. Every case is checked before anything is written.
TEST(BenchmarkE2E, BadInputWritesNothingAndNamesTheKey) {
  const auto dir = fresh_dir("benchmark_bad_input");
  const std::vector<std::vector<std::string>> bad = {
      {"--vehicle", "bogus"},
      {"--guidance", "builtin:nothing"},
      {"--set", "run.duration=-1"},
  };
  for (const auto& extra : bad) {
    SCOPED_TRACE(extra[1]);
    const auto out = dir / "out";
    std::vector<std::string> args = {"bench", "--cases", "1", "--no-images", "--out", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    testing::internal::CaptureStderr();
    const int rc = ofnsim(args);
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(rc, 2);
    EXPECT_NE(err.find("ofnsim: error: "), std::string::npos) << err;
    EXPECT_NE(err.find("key '"), std::string::npos) << err;
    EXPECT_FALSE(std::filesystem::exists(out)) << "written on bad input";
  }
}

}  // namespace
