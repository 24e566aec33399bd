// Regression tests for issue 16's hostile-input probe: each defect's reproduction, made to fail
// on the code before the fix. (Output-folder and process defects are in test_process_faults.cpp,
// tests/sim/test_cli.cpp, tests/benchmark and tests/sweep; limits in test_limits.cpp.)
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <chrono>
#include <future>
#include <sstream>

#include "core/config.h"
#include "core/interrupt.h"
#include "scenes/scene.h"
#include "sim/app/app.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "tests/reliability/reliability_util.h"

namespace {

using namespace ofn::reltest;
using namespace std::chrono_literals;

// Runs `ofnsim ARGS` in this process; returns the exit status and the captured stderr.
int ofnsim(std::vector<std::string> args, std::string* err = nullptr) {
  args.insert(args.begin(), "ofnsim");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  const int rc = ofn::app::main_with_args(static_cast<int>(argv.size()), argv.data());
  const std::string e = testing::internal::GetCapturedStderr();
  testing::internal::GetCapturedStdout();
  if (err) *err = e;
  return rc;
}

const char* kScene =
    "scene: {ground: {height: 0 m}}\nmission: {start: [0, 0, 10], "
    "waypoints: [[50, 0, 10]]}\nrun: {duration: 5 s}\n";

TEST(HostileInputs, RunTimeKeysHaveTheRangesOfTheirFileKeys) {
  // Defect 8: `sensors.lidar.latency_s: 1e9` by timed event bypassed the [0, 60] s range of the
  // file key; held scans then grew memory without bound.
  const fs::path d = fresh_dir("hostile_runtime_range");
  const std::string base =
      std::string(kScene) + "sensors: {lidar: {rate: 10 Hz, fov: 90 deg, resolution: 1 deg}}\n";
  struct Case {
    const char* event;
    const char* expected;
  };
  const Case cases[] = {
      {"sensors.lidar.latency_s: 1e9", "[0, 60] s"},
      {"sensors.lidar.latency_s: -1", "[0, 60] s"},
      {"sensors.lidar.dropout_probability: 2", "[0, 1]"},
      {"sensors.lidar.max_range_m: 1e300", "max_range"},
      {"sensors.nav.latency_s: 1e9", "[0, 60] s"},
      {"sensors.nav.position_noise_sigma_m: 1e12", "[0, 100] m"},
      {"sensors.lidar.no_such_key: 1", "latency_s [0, 60] s"},  // the valid keys are listed
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.event);
    write_text(d / "s.yaml", base + "events:\n  - {t: 1 s, set: {" + c.event + "}}\n");
    std::string err;
    EXPECT_EQ(ofnsim({"run", (d / "s.yaml").string(), "--out", (d / "out").string()}, &err), 2);
    EXPECT_NE(err.find(c.expected), std::string::npos) << err;
    EXPECT_NE(err.find("s.yaml:"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(d / "out"));
  }
  write_text(d / "s.yaml", base + "events:\n  - {t: 1 s, set: {sensors.lidar.latency_s: 0.5}}\n");
  EXPECT_EQ(ofnsim({"run", (d / "s.yaml").string(), "--out", (d / "out").string()}), 0);
}

TEST(HostileInputs, MeshWhoseMaterialLibraryIsAFifoLoadsWithoutIt) {
  // Defect 9: an OBJ whose `mtllib` names a FIFO blocked each mesh load for 270 s.
  const fs::path d = fresh_dir("hostile_mtllib_fifo");
  ASSERT_EQ(::mkfifo((d / "m.mtl").c_str(), 0600), 0);
  write_text(d / "m.obj",
             "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\n"
             "f 2 3 4\n");
  auto load = std::async(std::launch::async, [&] {
    return ofn::scenes::load_mesh_file(d / "m.obj", {"scene.yaml", 1, 1}, "objects.0.file");
  });
  // A hang check, not a speed target: the old code blocked in open() for minutes.
  ASSERT_EQ(load.wait_for(60s), std::future_status::ready) << "the mesh load blocked on a FIFO";
  EXPECT_EQ(load.get().triangles.size(), 4u);
  // A FIFO as the mesh itself is named as one.
  ASSERT_EQ(::mkfifo((d / "f.obj").c_str(), 0600), 0);
  try {
    ofn::scenes::load_mesh_file(d / "f.obj", {"scene.yaml", 1, 1}, "objects.0.file");
    ADD_FAILURE() << "a FIFO mesh loaded";
  } catch (const ofn::core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("FIFO"), std::string::npos) << e.what();
  }
}

TEST(HostileInputs, AnInterruptStopsALongLoad) {
  // Defect 9: SIGINT/SIGTERM were ignored while a mesh or a 100,000-object scene loaded. The
  // signal handlers set core::interrupt_flag(); loads poll it.
  const fs::path d = fresh_dir("hostile_interrupt_load");
  write_text(d / "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  ofn::core::interrupt_flag().store(1);
  EXPECT_THROW(ofn::scenes::load_mesh_file(d / "m.obj", {"scene.yaml", 1, 1}, "objects.0.file"),
               ofn::core::Interrupted);
  std::string objects = "objects:\n";
  for (int i = 0; i < 1000; ++i)
    objects += "  - {name: b" + std::to_string(i) + ", shape: box, center: [" +
               std::to_string(3 * i) + ", 0, 1], size: [1, 1, 1], class: building}\n";
  write_text(d / "scene.yaml", "ground: {height: 0 m}\n" + objects);
  write_text(d / "s.yaml",
             "scene: scene.yaml\nmission: {start: [0, 0, 10], waypoints: [[50, 0, "
             "10]]}\n");
  std::string err;
  const int rc = ofnsim({"validate", (d / "s.yaml").string()}, &err);
  ofn::core::interrupt_flag().store(0);
  EXPECT_EQ(rc, ofn::app::kExitInterrupted) << err;
  EXPECT_NE(err.find("interrupted while loading the scene"), std::string::npos) << err;
  EXPECT_EQ(ofnsim({"validate", (d / "s.yaml").string()}, &err), 0) << err;
}

TEST(HostileInputs, AbsurdValuesAndWeakSpotsAreClearErrors) {
  const fs::path d = fresh_dir("hostile_weak_spots");
  write_text(d / "s.yaml", kScene);
  const std::string s = (d / "s.yaml").string();
  struct Case {
    std::vector<std::string> args;
    int rc;
    const char* expected;
  };
  const Case cases[] = {
      // Defect 13: trim accepted a negative, zero or absurd weight, power and speed.
      {{"trim", "--weight", "-5"}, 2, "--weight"},
      {{"trim", "--weight", "0"}, 2, "(0, 1000] kg"},
      {{"trim", "--power", "0"}, 2, "--power"},
      {{"trim", "--speed", "1e300"}, 2, "[0, 100] m/s"},
      // Defect 16: kp = 1e300 overflowed the command norm and the vehicle never moved.
      {{"validate", s, "--set", "vehicle={model: point_mass, kp: 1e300}"}, 2, "[0, 10000]"},
      // Absurd numbers: a wind of 1e6 m/s, a rate of 1e-300 Hz.
      {{"validate", s, "--set", "vehicle.wind.steady=[1e6, 0, 0]"}, 2, "[-1000, 1000]"},
      {{"validate", s, "--set", "run.rates.log=1e-300"}, 2, "[0.001, 100000]"},
      // Messages: --seed -1 was 18446744073709551615; an unknown subcommand was not named;
      // a quoted 'true' was "expected true or false, got 'true'".
      {{"run", s, "--seed", "-1", "--out", (d / "o").string()}, 2, "got '-1'"},
      {{"frobnicate"}, 2, "unknown subcommand 'frobnicate'"},
      // `validate` without a file was "internal error: FILE is required", exit 1.
      {{"validate"}, 2, "expected a scenario file (or --schema)"},
      {{"validate", s, "--set", "run.realtime='true'"}, 2, "quoted text 'true'"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args[0] + " " + (c.args.size() > 1 ? c.args.back() : ""));
    std::string err;
    EXPECT_EQ(ofnsim(c.args, &err), c.rc) << err;
    EXPECT_NE(err.find(c.expected), std::string::npos) << err;
  }
  EXPECT_FALSE(fs::exists(d / "o"));
  // TRUE is YAML's spelling too.
  EXPECT_EQ(ofnsim({"validate", s, "--set", "run.realtime=TRUE"}), 0);
  // A two-file include cycle names both files.
  write_text(d / "a.yaml", "extends: b.yaml\n");
  write_text(d / "b.yaml", "extends: a.yaml\n");
  std::string err;
  EXPECT_EQ(ofnsim({"validate", (d / "a.yaml").string()}, &err), 2);
  EXPECT_NE(err.find("a.yaml includes " + (d / "b.yaml").string() + " includes"), std::string::npos)
      << err;
}

TEST(HostileInputs, SceneByOverrideAndWaypointsWithoutAStart) {
  // Defect 15: `--set scene=PATH` was refused ("expected a map"). Defect 18: waypoints without a
  // start started at (0, 0, 0), in the ground of case 1, not at the scene's benchmark start.
  const std::string case3 = source_path("scenes/benchmark/run_case3.yaml");
  std::string err;
  EXPECT_EQ(
      ofnsim({"validate", case3, "--set", "scene=" + source_path("scenes/benchmark/case4.yaml")},
             &err),
      0)
      << err;
  const fs::path d = fresh_dir("hostile_no_start");
  ASSERT_EQ(ofnsim({"run", source_path("scenes/benchmark/case1.yaml"), "--set",
                    "mission.waypoints=[[30, 0, 10]]", "--set", "run.duration=2 s", "--out",
                    (d / "o").string()},
                   &err),
            0)
      << err;
  const std::string ts = read_text(d / "o" / "timeseries.csv");
  const std::string first = ts.substr(ts.find('\n') + 1, ts.find('\n', ts.find('\n') + 1));
  // Case 1 starts at 33 ft (10.06 m) up; the first row's z_m (4th column) is that height.
  std::stringstream row(first);
  std::string t, x, y, z;
  std::getline(row, t, ',');
  std::getline(row, x, ',');
  std::getline(row, y, ',');
  std::getline(row, z, ',');
  EXPECT_NEAR(std::stod(z), 10.0584, 0.05) << first;
  EXPECT_EQ(read_text(d / "o" / "summary.json").find("\"collision\""), std::string::npos);
}

}  // namespace
