#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <map>

#include "core/atomic_file.h"
#include "core/config.h"
#include "sim/app/app.h"
#include "sim/run_recorder.h"
#include "sim/simulation.h"
#include "test_support.h"
#include "tests/csv_table.h"

namespace fs = std::filesystem;
using ofn::test::fresh_dir;
using ofn::test::read_text;
using ofn::test::write_text;

namespace {

// A guidance plug-in that counts its calls and commands a hover at the start position.
struct Counter {
  int steps = 0;
  int samples = 0;
  double p[3] = {0, 0, 10};
};
Counter* g_counter = nullptr;  // the test owns the instance; one test at a time

void* c_create(const char*, const ofn_guidance_host*, char*, size_t) {
  return g_counter;
}
int c_step(void* self, const ofn_guidance_inputs*) {
  ++static_cast<Counter*>(self)->steps;
  return OFN_GUIDANCE_OK;
}
int c_sample(void* self, double, ofn_command_sample* out) {
  auto* c = static_cast<Counter*>(self);
  ++c->samples;
  *out = {};
  for (int i = 0; i < 3; ++i) out->p_W[i] = c->p[i];
  out->valid = 1;
  return 0;
}
int c_set(void*, const char* key, double) {
  return std::string(key) == "gain" ? 0 : 1;
}
size_t c_count(void*) {
  return 0;
}
const char* c_name(void*, size_t) {
  return "";
}
void c_values(void*, double*) {}
// A plug-in's summary names a kernel key: it must stay the plug-in's, under "guidance".
const char* c_summary(void*) {
  return R"({"status": "from_the_plugin", "counter": {"ok": true}})";
}
const char* c_err(void*) {
  return "";
}
void c_destroy(void*) {}
const ofn_guidance_api kCounterApi = {OFN_GUIDANCE_ABI_VERSION,
                                      "counter",
                                      c_create,
                                      c_step,
                                      c_sample,
                                      c_set,
                                      c_count,
                                      c_name,
                                      c_values,
                                      c_summary,
                                      c_err,
                                      c_destroy};

std::vector<ofn::guidance::BuiltinGuidance> builtins_with_counter() {
  auto b = ofn::app::builtin_guidance();
  b.push_back({"counter", &kCounterApi,
               [](ofn::core::Section&) { return nlohmann::json::object(); }, "test"});
  return b;
}

const char* kHoverScenario = R"(
scene: {ground: {height: 0 m}}
mission: {start: [0, 0, 10], waypoints: [[100, 0, 10]]}
guidance: {plugin: "builtin:counter"}
run: {duration: 0.1 s, base_step: 0.01 s, rates: {guidance: 25 Hz, control: 50 Hz, log: 100 Hz}}
)";

ofn::sim::RunResult run_text(const std::string& name, const std::string& yaml,
                             const std::vector<std::string>& sets = {}) {
  const fs::path dir = fresh_dir(name);
  write_text(dir / "scenario.yaml", yaml);
  ofn::sim::Simulation s(ofn::sim::load_scenario(dir / "scenario.yaml", sets, std::nullopt, false),
                         builtins_with_counter());
  return s.run(dir / "out", nullptr);
}

}  // namespace

TEST(KernelRates, ModuleEveryFourTicksRunsCeilNOverFourTimes) {
  for (int n : {10, 12, 13, 40}) {
    Counter c;
    g_counter = &c;
    const auto r = run_text("rates", kHoverScenario, {"run.duration=" + std::to_string(n * 0.01)});
    EXPECT_EQ(r.summary["status"], "timeout");
    EXPECT_EQ(c.steps, (n + 3) / 4) << "n = " << n;    // guidance: every 4 ticks
    EXPECT_EQ(c.samples, (n + 1) / 2) << "n = " << n;  // control: every 2 ticks
    // One timeseries row per tick (log every tick), including the final state at t = n h.
    const std::string ts = read_text(ofn::test::test_dir("rates") / "out" / "timeseries.csv");
    EXPECT_EQ(std::count(ts.begin(), ts.end(), '\n'), n + 2);  // header + n + 1 rows
  }
  g_counter = nullptr;
}

TEST(KernelRates, RateThatIsNotAWholeNumberOfTicksIsRejected) {
  Counter c;
  g_counter = &c;
  try {
    run_text("badrate", kHoverScenario, {"run.rates.guidance=30 Hz"});
    FAIL() << "expected a ConfigError";
  } catch (const ofn::core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("run.rates.guidance"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("whole number"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(ofn::test::test_dir("badrate") / "out"));
  g_counter = nullptr;
}

TEST(KernelEvents, TimedEventsApplyAtTheirTickAndAreLogged) {
  const std::string yaml = std::string(R"(
scene: {ground: {height: 0 m}}
mission: {start: [0, 0, 10], waypoints: [[200, 0, 10]]}
vehicle: {model: point_mass}
guidance: {plugin: "builtin:waypoints", cruise_speed: 4, max_accel: 1}
events:
  - {t: 10 s, set: {vehicle.max_speed_horizontal: 2.0}}
run: {duration: 30 s}
)");
  const auto r = run_text("events", yaml);
  const std::string ev = read_text(ofn::test::test_dir("events") / "out" / "events.jsonl");
  EXPECT_NE(ev.find("\"key\":\"vehicle.max_speed_horizontal\""), std::string::npos) << ev;
  EXPECT_NE(ev.find("\"tick\":1000"), std::string::npos) << ev;
  // After the event (and the limiter's settling) the speed stays at the new limit.
  const auto ts =
      ofn::test::read_csv_table(ofn::test::test_dir("events") / "out" / "timeseries.csv");
  const auto& t = ts.column("t_s");
  const auto& hs = ts.column("hspeed_mps");
  double max_late = 0;
  for (std::size_t i = 0; i < ts.rows; ++i)
    if (t[i] > 20) max_late = std::max(max_late, hs[i]);
  EXPECT_NEAR(max_late, 2.0, 0.01);
  EXPECT_EQ(r.summary["status"], "timeout");
}

TEST(KernelEvents, UnknownRunTimeKeyIsRejectedAtLoad) {
  Counter c;
  g_counter = &c;
  const std::string yaml =
      std::string(kHoverScenario) + "events:\n  - {t: 0.05 s, set: {vehicle.wingspan: 3}}\n";
  try {
    run_text("badevent", yaml);
    FAIL();
  } catch (const ofn::core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("scenario.yaml:7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("run-time key"), std::string::npos) << e.what();
  }
  try {
    run_text("badevent2", std::string(kHoverScenario) +
                              "events:\n  - {t: 0.055 s, set: {vehicle.max_accel: 3}}\n");
    FAIL();
  } catch (const ofn::core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("whole number of base steps"), std::string::npos);
  }
  g_counter = nullptr;
}

TEST(KernelOutputs, InterruptedRunWritesAnInterruptedSummary) {
  const fs::path dir = fresh_dir("interrupt");
  write_text(dir / "s.yaml", kHoverScenario);
  Counter c;
  g_counter = &c;
  ofn::sim::Simulation s(ofn::sim::load_scenario(dir / "s.yaml", {}, std::nullopt, false),
                         builtins_with_counter());
  std::atomic<int> flag{1};
  const auto r = s.run(dir / "out", &flag);
  g_counter = nullptr;
  EXPECT_EQ(r.summary["status"], "interrupted");
  const auto summary = nlohmann::json::parse(read_text(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["status"], "interrupted");
  EXPECT_NE(read_text(dir / "out" / "events.jsonl").find("\"interrupted\""), std::string::npos);
}

TEST(KernelOutputs, UnwritableOutputFolderIsAnOutputError) {
  const fs::path dir = fresh_dir("unwritable");
  write_text(dir / "s.yaml", kHoverScenario);
  write_text(dir / "file", "not a folder");
  Counter c;
  g_counter = &c;
  ofn::sim::Simulation s(ofn::sim::load_scenario(dir / "s.yaml", {}, std::nullopt, false),
                         builtins_with_counter());
  EXPECT_THROW(s.run(dir / "file" / "out", nullptr), ofn::core::OutputError);
  g_counter = nullptr;
}

TEST(KernelOutputs, PluginSummaryIsNestedAndCannotOverwriteTheKernelsKeys) {
  Counter c;
  g_counter = &c;
  const auto r = run_text("nested", kHoverScenario);
  g_counter = nullptr;
  // The counter's summary says "status": it stays the plug-in's, under "guidance".
  EXPECT_EQ(r.summary["status"], "timeout");
  EXPECT_EQ(r.summary["guidance"]["status"], "from_the_plugin");
  EXPECT_TRUE(r.summary["guidance"]["counter"]["ok"].get<bool>());
  EXPECT_FALSE(r.summary.contains("counter"));
  const auto file =
      nlohmann::json::parse(read_text(ofn::test::test_dir("nested") / "out" / "summary.json"));
  EXPECT_EQ(file, r.summary);
}

TEST(KernelOutputs, TimeseriesHeaderIsTheColumnTableThenVehicleThenGuidance) {
  // Each kernel column's name ends in its unit's suffix (README), or the unit is "1".
  const std::map<std::string, std::vector<std::string>> suffix = {
      {"s", {"_s"}},        {"m", {"_m"}},     {"m/s", {"_mps"}},
      {"m/s^2", {"_mps2"}}, {"rad", {"_rad"}}, {"1", {""}}};
  std::vector<std::string> names;
  for (const auto& col : ofn::sim::kernel_columns()) {
    names.push_back(col.name);
    ASSERT_TRUE(suffix.count(col.unit)) << col.name << " has unit " << col.unit;
    bool ok = false;
    for (const auto& sfx : suffix.at(col.unit)) ok = ok || std::string(col.name).ends_with(sfx);
    EXPECT_TRUE(ok) << col.name << " [" << col.unit << "]";
  }
  Counter c;
  g_counter = &c;
  run_text("header", kHoverScenario);
  g_counter = nullptr;
  const auto ts =
      ofn::test::read_csv_table(ofn::test::test_dir("header") / "out" / "timeseries.csv");
  ASSERT_GE(ts.header.size(), names.size());
  EXPECT_EQ(std::vector<std::string>(ts.header.begin(), ts.header.begin() + names.size()), names);
  // The values are those the table's getters read: the hover at (0, 0, 10).
  EXPECT_NEAR(ts.column("z_m").front(), 10.0, 1e-9);
  EXPECT_EQ(ts.column("cmd_valid").back(), 1.0);
  EXPECT_NEAR(ts.column("ground_height_m").front(), 0.0, 1e-12);
}
