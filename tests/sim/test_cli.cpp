#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "sim/app/app.h"
#include "test_support.h"

namespace fs = std::filesystem;
using ofn::test::fresh_dir;
using ofn::test::read_text;
using ofn::test::source_path;
using ofn::test::write_text;

namespace {

// Runs `ofnsim ARGS` in-process and captures stderr.
int ofnsim(std::vector<std::string> args, std::string* err = nullptr) {
  args.insert(args.begin(), "ofnsim");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  testing::internal::CaptureStderr();
  const int rc = ofn::app::main_with_args(static_cast<int>(argv.size()), argv.data());
  const std::string e = testing::internal::GetCapturedStderr();
  if (err) *err = e;
  return rc;
}

struct BadInput {
  const char* name;
  const char* yaml;      // scenario text
  const char* expected;  // fragments the message must hold, separated by '|'
};

const char* kGood = R"(scene: {ground: {height: 0 m}}
mission: {start: [0, 0, 10], waypoints: [[50, 0, 10]]}
run: {duration: 5 s}
)";

}  // namespace

// One case per class of validation error: each exits 2, names file, line and key, and writes
// nothing.
TEST(CliValidation, EachClassOfBadInputExitsTwoWithLocationAndWritesNothing) {
  const std::vector<BadInput> cases = {
      {"unknown_top", "scene: {ground: {height: 0 m}}\nmision: {}\n",
       "s.yaml:2|mision|unknown key|mission"},
      {"unknown_nested", "scene: {ground: {height: 0 m}}\nrun: {duraton: 3}\n",
       "s.yaml:2|run.duraton|unknown key|duration"},
      {"wrong_type", "scene: {ground: {height: 0 m}}\nrun: {duration: long}\n",
       "s.yaml:2|run.duration|expected a number|long"},
      {"out_of_range", "scene: {ground: {height: 0 m}}\nrun: {base_step: 0.05}\n",
       "s.yaml:2|run.base_step|out of range"},
      {"not_whole_ticks", "scene: {ground: {height: 0 m}}\nrun: {rates: {log: 7 Hz}}\n",
       "s.yaml:2|run.rates.log|whole number"},
      {"missing_file", "scene: nowhere/scene.yaml\n", "s.yaml:1|scene|file not found"},
      {"bad_unit", "scene: {ground: {height: 0 m}}\nrun: {duration: 5 furlongs}\n",
       "s.yaml:2|run.duration|unit"},
      {"bad_choice",
       "scene: {ground: {height: 0 m}}\nvehicle: {model: blimp}\nmission: {waypoints: [[1,0,1]]}\n",
       "s.yaml:2|vehicle.model|one of"},
      {"syntax", "scene: {ground: {height: 0 m}\n", "s.yaml:|YAML syntax error"},
      {"no_waypoints", "scene: {ground: {height: 0 m}}\n", "mission.waypoints|waypoints"},
      {"bad_plugin",
       "scene: {ground: {height: 0 m}}\nguidance: {plugin: builtin:nope}\n"
       "mission: {waypoints: [[1,0,1]]}\n",
       "s.yaml:2|guidance.plugin|unknown built-in"},
      {"bad_guidance_key",
       "scene: {ground: {height: 0 m}}\nmission: {waypoints: [[1,0,1]]}\n"
       "guidance: {cruise_sped: 3}\n",
       "s.yaml:3|guidance.cruise_sped|unknown key|cruise_speed"},
  };
  for (const auto& c : cases) {
    const fs::path dir = fresh_dir(std::string("bad_") + c.name);
    write_text(dir / "s.yaml", c.yaml);
    std::string err;
    const int rc =
        ofnsim({"run", (dir / "s.yaml").string(), "--out", (dir / "out").string()}, &err);
    EXPECT_EQ(rc, 2) << c.name << ": " << err;
    std::string frags = c.expected;
    std::size_t pos = 0;
    while (pos != std::string::npos) {
      const std::size_t bar = frags.find('|', pos);
      const std::string f = frags.substr(pos, bar == std::string::npos ? bar : bar - pos);
      EXPECT_NE(err.find(f), std::string::npos)
          << c.name << ": '" << err << "' lacks '" << f << "'";
      pos = bar == std::string::npos ? bar : bar + 1;
    }
    EXPECT_FALSE(fs::exists(dir / "out")) << c.name << ": output written on bad input";
  }
}

TEST(CliRun, ARunRemovesTheOutputsOfAnEarlierRunInItsFolder) {
  // Stale perception logs of an earlier INTOPTOA run would be drawn by `ofnsim render`: a run
  // removes what the earlier run listed in the folder's manifest, and nothing else.
  const fs::path dir = fresh_dir("stale_outputs");
  write_text(dir / "s.yaml", kGood);
  const fs::path out = dir / "out";
  ASSERT_EQ(ofnsim({"run", (dir / "s.yaml").string(), "--out", out.string(), "-q"}), 0);
  ASSERT_TRUE(fs::exists(out / ".ofnsim-manifest.json"));
  // Pretend the earlier run was INTOPTOA's: a guidance file it listed, and a note of the user's.
  fs::create_directories(out / "guidance");
  write_text(out / "guidance" / "cuboids.csv", "stale\n");
  write_text(out / "notes.txt", "mine\n");
  {
    auto m = nlohmann::json::parse(read_text(out / ".ofnsim-manifest.json"));
    m["written"]["run"].push_back("guidance/");
    m["written"]["run"].push_back("guidance/cuboids.csv");
    write_text(out / ".ofnsim-manifest.json", m.dump());
  }
  write_text(out / "events.jsonl", "stale\n");
  ASSERT_EQ(ofnsim({"run", (dir / "s.yaml").string(), "--out", out.string(), "-q"}), 0);
  EXPECT_FALSE(fs::exists(out / "guidance" / "cuboids.csv"));
  EXPECT_FALSE(fs::exists(out / "guidance"));
  EXPECT_EQ(read_text(out / "events.jsonl").find("stale"), std::string::npos);
  EXPECT_EQ(read_text(out / "notes.txt"), "mine\n");
}

TEST(CliRun, NeverDeletesWhatItDidNotWrite) {
  // Issue 16 defect 1: `--out DIR` removed DIR/summary.json, timeseries.csv, events.jsonl,
  // lidar_hits.csv and, recursively, DIR/guidance/, whatever the folder was (`--out .` in a
  // clone deleted the guidance/ source tree).
  const fs::path dir = fresh_dir("foreign_out");
  write_text(dir / "s.yaml", kGood);
  const fs::path out = dir / "x";
  fs::create_directories(out / "guidance" / "src");
  write_text(out / "guidance" / "src" / "notes.txt", "keep\n");
  write_text(out / "summary.json", "my own summary\n");
  const auto before = ofn::test::tree_of(out);
  // A non-empty folder ofnsim did not write is refused: exit 2, nothing written or removed.
  std::string err;
  EXPECT_EQ(ofnsim({"run", (dir / "s.yaml").string(), "--out", out.string(), "-q"}, &err), 2);
  EXPECT_NE(err.find("--force-out"), std::string::npos) << err;
  EXPECT_EQ(ofn::test::tree_of(out), before);
  // --force-out adds the run's files beside the user's, but a name taken by the user's file is
  // not replaced: the run fails on that file (exit 1) and the user's files stay.
  EXPECT_EQ(
      ofnsim({"run", (dir / "s.yaml").string(), "--out", out.string(), "--force-out", "-q"}, &err),
      1);
  EXPECT_NE(err.find("refusing to replace"), std::string::npos) << err;
  EXPECT_EQ(read_text(out / "summary.json"), "my own summary\n");
  EXPECT_EQ(read_text(out / "guidance" / "src" / "notes.txt"), "keep\n");
  // Without the clash it runs, and a second run (the folder now has a manifest) removes only
  // the first run's files.
  fs::remove(out / "summary.json");
  ASSERT_EQ(
      ofnsim({"run", (dir / "s.yaml").string(), "--out", out.string(), "--force-out", "-q"}, &err),
      0)
      << err;
  ASSERT_EQ(ofnsim({"run", (dir / "s.yaml").string(), "--out", out.string(), "-q"}, &err), 0)
      << err;
  EXPECT_EQ(read_text(out / "guidance" / "src" / "notes.txt"), "keep\n");
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  // `--out` naming a file is bad input.
  write_text(dir / "afile", "x\n");
  EXPECT_EQ(ofnsim({"run", (dir / "s.yaml").string(), "--out", (dir / "afile").string()}, &err), 2);
  EXPECT_EQ(read_text(dir / "afile"), "x\n");
}

TEST(CliValidation, BadOverrideAndBadOptionExitTwo) {
  const fs::path dir = fresh_dir("bad_set");
  write_text(dir / "s.yaml", kGood);
  std::string err;
  EXPECT_EQ(ofnsim({"run", (dir / "s.yaml").string(), "--out", (dir / "out").string(), "--set",
                    "run.duration=-3"},
                   &err),
            2);
  EXPECT_NE(err.find("--set run.duration=-3"), std::string::npos) << err;
  EXPECT_EQ(
      ofnsim({"run", (dir / "s.yaml").string(), "--out", (dir / "out").string(), "--seed", "abc"},
             &err),
      2);
  EXPECT_EQ(ofnsim({"validate", (dir / "s.yaml").string()}), 0);
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_EQ(ofnsim({"bench", "--cases", "7"}, &err), 2);
  EXPECT_NE(err.find("--cases"), std::string::npos);
}

TEST(CliRun, WritesTheFourFilesAndTheResolvedScenarioRepeatsTheRun) {
  const fs::path dir = fresh_dir("repeat");
  ASSERT_EQ(ofnsim({"run", source_path("scenes/benchmark/case4.yaml"), "--out",
                    (dir / "a").string(), "--set", "run.record_wall_time=false", "-q"}),
            0);
  for (const char* f : {"summary.json", "timeseries.csv", "events.jsonl", "scenario.resolved.yaml"})
    EXPECT_TRUE(fs::exists(dir / "a" / f)) << f;
  ASSERT_EQ(ofnsim({"run", (dir / "a" / "scenario.resolved.yaml").string(), "--out",
                    (dir / "b").string(), "-q"}),
            0);
  for (const char* f : {"summary.json", "timeseries.csv", "events.jsonl", "scenario.resolved.yaml"})
    EXPECT_EQ(read_text(dir / "a" / f), read_text(dir / "b" / f)) << f;
}

TEST(CliRun, SameSeedGivesByteIdenticalOutputs) {
  const fs::path dir = fresh_dir("determinism");
  for (const char* sub : {"a", "b"})
    ASSERT_EQ(
        ofnsim({"run", source_path("scenes/benchmark/case3.yaml"), "--out", (dir / sub).string(),
                "--seed", "7", "--set", "run.record_wall_time=false", "-q"}),
        0);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir / "a")) {
    if (!e.is_regular_file()) continue;
    ++files;
    EXPECT_EQ(read_text(e.path()), read_text(dir / "b" / e.path().filename()))
        << e.path().filename();
  }
  EXPECT_GE(files, 4u);
  // With wall time recorded, only wall_time_s and realtime_factor may differ.
  ASSERT_EQ(ofnsim({"run", source_path("scenes/benchmark/case3.yaml"), "--out",
                    (dir / "c").string(), "--seed", "7", "-q"}),
            0);
  auto a = nlohmann::json::parse(read_text(dir / "a" / "summary.json"));
  auto c = nlohmann::json::parse(read_text(dir / "c" / "summary.json"));
  EXPECT_TRUE(c["wall_time_s"].is_number());
  // (scenario_sha256 differs too: run c's resolved scenario lacks the record_wall_time key.)
  for (auto* j : {&a, &c}) {
    j->erase("wall_time_s");
    j->erase("realtime_factor");
    j->erase("scenario_sha256");
  }
  EXPECT_EQ(a, c);
}

// End-to-end: every benchmark scene with the waypoint follower (no avoidance). The straight line
// collides in cases 2-5; in case 6 the cubes intrude into the clearance corridor without
// touching the line (reproduction.md §1), so it arrives with time inside the clearance box.
TEST(CliRunE2E, BenchmarkScenesWithTheWaypointFollower) {
  for (int c = 1; c <= 6; ++c) {
    const fs::path out = fresh_dir("e2e") / ("case" + std::to_string(c));
    // The point-mass vehicle, so case 1 can be checked against the closed form.
    ASSERT_EQ(ofnsim({"run", source_path("scenes/benchmark/case" + std::to_string(c) + ".yaml"),
                      "--out", out.string(), "--set", "vehicle.model=point_mass", "-q"}),
              0);
    const auto s = nlohmann::json::parse(read_text(out / "summary.json"));
    if (c == 1) {
      EXPECT_EQ(s["status"], "arrived");
      // Two rest-to-rest legs of 330 ft at 10 ft/s and 1.64 ft/s^2: 2 (L/v + v/a) = 78.2 s.
      EXPECT_NEAR(s["time_to_goal_s"].get<double>(), 2 * (100.584 / 3.048 + 3.048 / 0.5), 0.05);
      EXPECT_EQ(s["clearance_violation_s"].get<double>(), 0.0);
    } else if (c == 6) {
      EXPECT_GT(s["clearance_violation_s"].get<double>(), 1.0) << "case " << c;
    } else {
      EXPECT_EQ(s["status"], "collision") << "case " << c;
      EXPECT_GE(s["collisions"].get<int>(), 1);
      EXPECT_NE(read_text(out / "events.jsonl").find("\"collision\""), std::string::npos);
    }
  }
}

namespace {

// Issue 16 defect 11: a failed rename was reported as "Success" (the clean-up overwrote the
// error code). Here summary.json of an earlier run has become a folder with a file in it.
TEST(CliRun, AFailedRenameNamesTheRealError) {
  const fs::path dir = fresh_dir("rename_error");
  write_text(dir / "s.yaml", kGood);
  const fs::path out = dir / "d";
  ASSERT_EQ(ofnsim({"run", (dir / "s.yaml").string(), "--out", out.string(), "-q"}), 0);
  fs::remove(out / "summary.json");
  write_text(out / "summary.json" / "x", "a file in a folder\n");
  std::string err;
  EXPECT_EQ(ofnsim({"run", (dir / "s.yaml").string(), "--out", out.string(), "-q"}, &err), 1);
  EXPECT_NE(err.find("summary.json"), std::string::npos) << err;
  EXPECT_EQ(err.find("Success"), std::string::npos) << err;
  // It is no longer a file the earlier run wrote: not removed, not replaced.
  EXPECT_NE(err.find("refusing to replace"), std::string::npos) << err;
  EXPECT_EQ(read_text(out / "summary.json" / "x"), "a file in a folder\n");
}

// Issue 16 defect 12: messages quoted whole values (`scene: /etc/passwd` printed the file; a
// 2.6 MB line a 2.6 MB message). Quoted values are cut to about 80 bytes.
TEST(CliValidation, MessagesQuoteValuesShort) {
  const fs::path dir = fresh_dir("long_values");
  write_text(dir / "s.yaml", std::string("scene: {ground: {height: 0 m}}\nrun: {duration: ") +
                                 std::string(100000, '7') + "x}\n");
  std::string err;
  EXPECT_EQ(ofnsim({"validate", (dir / "s.yaml").string()}, &err), 2);
  EXPECT_LT(err.size(), 600u) << err.substr(0, 600);
  EXPECT_NE(err.find("bytes)"), std::string::npos) << err;
  // A scalar file where a map is expected (like /etc/passwd as a scene) is quoted short too.
  std::string lines;
  for (int i = 0; i < 2000; ++i) lines += "root:x:0:0:root:/root:/bin/bash\n";
  write_text(dir / "scene.txt", lines);
  write_text(dir / "t.yaml", "scene: " + (dir / "scene.txt").string() + "\n");
  EXPECT_EQ(ofnsim({"validate", (dir / "t.yaml").string()}, &err), 2);
  EXPECT_LT(err.size(), 1000u) << err.substr(0, 1000);
}

}  // namespace

namespace {

// Issue 16: the resolved scenario held only the keys the files gave. It now holds every
// effective value, and replayed by the same version repeats the run byte for byte (resolved
// scenario included), on every benchmark scenario (short runs; the full stack on case 3).
TEST(CliRun, ResolvedScenarioIsCompleteAndRepeatsTheRun) {
  const fs::path dir = fresh_dir("resolved_complete");
  for (const char* f : {"scenes/benchmark/run_case3.yaml", "scenes/benchmark/case2.yaml",
                        "scenes/village_course_faults.yaml"}) {
    SCOPED_TRACE(f);
    const fs::path a = dir / (fs::path(f).stem().string() + "_a");
    const fs::path b = dir / (fs::path(f).stem().string() + "_b");
    ASSERT_EQ(ofnsim({"run", source_path(f), "--set", "run.duration=4 s", "--set",
                      "run.record_wall_time=false", "--out", a.string(), "-q"}),
              0);
    const std::string resolved = read_text(a / "scenario.resolved.yaml");
    // Defaults are written with their units: the kernel's base step and the arrival tolerance.
    EXPECT_NE(resolved.find("base_step: 0.01 s"), std::string::npos) << resolved;
    EXPECT_NE(resolved.find("arrival_tolerance: "), std::string::npos);
    std::string err;
    ASSERT_EQ(
        ofnsim({"run", (a / "scenario.resolved.yaml").string(), "--out", b.string(), "-q"}, &err),
        0)
        << err;
    EXPECT_EQ(ofn::test::tree_of(a), ofn::test::tree_of(b));
  }
  // validate --resolved prints the same text without running.
  testing::internal::CaptureStdout();
  ASSERT_EQ(ofnsim({"validate", "--resolved", source_path("scenes/benchmark/run_case3.yaml"),
                    "--set", "run.duration=4 s", "--set", "run.record_wall_time=false"}),
            0);
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_EQ(printed, read_text(dir / "run_case3_a" / "scenario.resolved.yaml"));
}

}  // namespace
