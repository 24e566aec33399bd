// sim::Simulation's stepping (begin / step / finish): run() is that loop, so a run stepped in
// chunks of any size writes the same files; the state read between ticks; the misuse errors;
// a scenario given as text.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <stdexcept>

#include "sim/app/app.h"
#include "sim/simulation.h"
#include "test_support.h"
#include "tests/csv_table.h"

namespace fs = std::filesystem;
using ofn::test::fresh_dir;
using ofn::test::read_text;
using ofn::test::tree_of;
using ofn::test::write_text;

namespace {

// The waypoint follower on a point mass, with a LIDAR looking at a wall: every module steps.
const char* kSteppingScenario = R"(
scene:
  ground: {height: 0 m}
  objects:
    - {name: wall, shape: box, class: wall, center: [40, 0, 10], size: [1, 20, 20]}
mission: {start: [0, 0, 10], waypoints: [[30, 0, 10]]}
vehicle: {model: point_mass}
sensors: {lidar: {max_range: 60}}
guidance: {plugin: "builtin:waypoints", cruise_speed: 4, max_accel: 1}
run: {duration: 20 s, record_wall_time: false}
)";

ofn::sim::Simulation build(const fs::path& dir, const std::vector<std::string>& sets = {}) {
  write_text(dir / "s.yaml", kSteppingScenario);
  return ofn::sim::Simulation(ofn::sim::load_scenario(dir / "s.yaml", sets, std::nullopt, false),
                              ofn::app::builtin_guidance());
}

}  // namespace

TEST(KernelStepping, SteppedInChunksIsTheRunByteForByte) {
  const fs::path dir = fresh_dir("stepping");
  const auto whole = build(dir).run(dir / "whole", nullptr);
  ASSERT_EQ(whole.summary["status"], "arrived");
  for (const ofn::core::Tick chunk : {1, 7, 250, 100000}) {
    ofn::sim::Simulation s = build(dir);
    const fs::path out = dir / ("chunk" + std::to_string(chunk));
    s.begin(out, nullptr);
    EXPECT_EQ(s.tick(), 0);
    ofn::core::Tick calls = 0;
    while (s.step(chunk)) {
      ++calls;
      EXPECT_EQ(s.tick(), calls * chunk);
      EXPECT_DOUBLE_EQ(s.time_s(), static_cast<double>(s.tick()) * 0.01);
    }
    EXPECT_TRUE(s.done());
    EXPECT_FALSE(s.step(1));  // an ended run stays ended
    const auto r = s.finish();
    EXPECT_EQ(r.summary, whole.summary) << "chunk " << chunk;
    EXPECT_EQ(tree_of(out), tree_of(dir / "whole")) << "chunk " << chunk;
  }
}

TEST(KernelStepping, StateAndLidarBetweenTicks) {
  const fs::path dir = fresh_dir("stepping_state");
  const auto whole = build(dir).run(dir / "whole", nullptr);
  const auto ts = ofn::test::read_csv_table(dir / "whole" / "timeseries.csv");
  ofn::sim::Simulation s = build(dir);
  s.begin(dir / "stepped", nullptr);
  s.keep_lidar(true);
  std::size_t hits = 0;
  // 100 steps of 10 ticks: t = 10 s, the log row of t = 10 s (rows every 0.1 s).
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(s.step(10));
    for (const auto& p : s.recent_lidar()) {
      EXPECT_LE(p.t_s, s.time_s() + 1e-9);
      hits += p.hit ? 1 : 0;
    }
  }
  EXPECT_EQ(s.state().p_W.x(), ts.column("x_m")[100]);
  EXPECT_EQ(s.state().v_W.x(), ts.column("vx_mps")[100]);
  EXPECT_TRUE(s.bus().command.valid);
  EXPECT_GT(hits, 0u);  // the wall is seen
  // Finished before its end: interrupted, at the tick it stopped, with its files.
  const auto r = s.finish();
  EXPECT_EQ(r.summary["status"], "interrupted");
  EXPECT_EQ(r.summary["ticks"], 1000);
  EXPECT_NE(read_text(dir / "stepped" / "events.jsonl").find("\"interrupted\""), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "stepped" / "summary.json"));
}

TEST(KernelStepping, MisuseIsALogicError) {
  const fs::path dir = fresh_dir("stepping_misuse");
  ofn::sim::Simulation s = build(dir);
  EXPECT_THROW(s.step(1), std::logic_error);
  EXPECT_THROW(s.finish(), std::logic_error);
  s.begin(dir / "out", nullptr);
  EXPECT_THROW(s.begin(dir / "out2", nullptr), std::logic_error);
  s.finish();
  EXPECT_THROW(s.step(1), std::logic_error);
  EXPECT_THROW(s.finish(), std::logic_error);
}

TEST(KernelStepping, ScenarioAsTextIsTheScenarioFile) {
  const fs::path dir = fresh_dir("stepping_text");
  const auto from_file = build(dir).run(dir / "file", nullptr);
  ofn::sim::Simulation t(
      ofn::sim::load_scenario_text(kSteppingScenario, "<text>", {}, std::nullopt, false),
      ofn::app::builtin_guidance());
  const auto from_text = t.run(dir / "text", nullptr);
  EXPECT_EQ(read_text(dir / "file" / "timeseries.csv"), read_text(dir / "text" / "timeseries.csv"));
  EXPECT_EQ(from_file.summary["status"], from_text.summary["status"]);
  try {
    ofn::sim::load_scenario_text("run: {duration: -1 s}\nscene: {ground: {height: 0}}\n", "<text>",
                                 {}, std::nullopt, false);
    FAIL() << "expected a ConfigError";
  } catch (const ofn::core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("<text>:1:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("run.duration"), std::string::npos) << e.what();
  }
}
