// Bad timed-event values are bad input at load (not a failed run), for the vehicle and for the
// guidance plug-in; `vehicle.file` selects the vehicle's parameter file.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/config.h"
#include "sim/app/app.h"
#include "sim/simulation.h"
#include "test_support.h"

namespace fs = std::filesystem;
using ofn::test::fresh_dir;
using ofn::test::read_text;
using ofn::test::source_path;
using ofn::test::write_text;

namespace {

const char* kScenario = R"(
scene: {ground: {height: 0 m}}
mission: {start: [0, 0, 10], waypoints: [[30, 0, 10]]}
run: {duration: 2 s}
)";

ofn::sim::Simulation make(const fs::path& file) {
  return ofn::sim::Simulation(ofn::sim::load_scenario(file, {}, std::nullopt, false),
                              ofn::app::builtin_guidance());
}

// Builds the simulation and returns the ConfigError's message ("" if none was thrown).
std::string load_error(const std::string& name, const std::string& yaml) {
  const fs::path dir = fresh_dir(name);
  write_text(dir / "s.yaml", yaml);
  try {
    make(dir / "s.yaml");
  } catch (const ofn::core::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(EventValues, VehicleValueOutOfRangeIsRejectedAtLoadWithItsLine) {
  for (const char* v : {"-1", "5"}) {
    SCOPED_TRACE(v);
    const std::string e = load_error(
        "ev_power", std::string(kScenario) +
                        "events:\n  - {t: 1 s, set: {vehicle.available_power_fraction: " + v +
                        "}}\n");
    EXPECT_NE(e.find("s.yaml:6"), std::string::npos) << e;
    EXPECT_NE(e.find("events.set.vehicle.available_power_fraction"), std::string::npos) << e;
    EXPECT_NE(e.find("[0, 2]"), std::string::npos) << e;
  }
  EXPECT_EQ(load_error("ev_power_ok", std::string(kScenario) +
                                          "events:\n  - {t: 1 s, set: "
                                          "{vehicle.available_power_fraction: 0.55}}\n"),
            "");
}

TEST(EventValues, PointMassLimitMustStayPositive) {
  const std::string e =
      load_error("ev_pm", std::string(kScenario) +
                              "vehicle: {model: point_mass}\n"
                              "events:\n  - {t: 1 s, set: {vehicle.max_accel: 0}}\n");
  EXPECT_NE(e.find("limit > 0"), std::string::npos) << e;
}

TEST(EventValues, GuidanceKeyThePlugInRefusesIsRejectedAtLoad) {
  const std::string e = load_error(
      "ev_guid", std::string(kScenario) + "events:\n  - {t: 1 s, set: {guidance.nonsense: 1}}\n");
  EXPECT_NE(e.find("events.set.guidance.nonsense"), std::string::npos) << e;
  EXPECT_NE(e.find("builtin:waypoints"), std::string::npos) << e;
}

TEST(VehicleFile, FileIsTheBaseOfTheSectionAndTheResolvedScenarioRepeatsIt) {
  const fs::path dir = fresh_dir("vehicle_file");
  write_text(dir / "heavy.yaml", "include: " + source_path("vehicle/data/rmax.yaml") +
                                     "\nmass_properties: {mass: 250 lb}\n");
  write_text(dir / "default.yaml", kScenario);
  write_text(dir / "heavy_s.yaml", std::string(kScenario) + "vehicle: {file: heavy.yaml}\n");
  // The section's own keys override the file.
  write_text(
      dir / "over_s.yaml",
      std::string(kScenario) + "vehicle: {file: heavy.yaml, mass_properties: {mass: 90.718}}\n");
  const auto run = [&](const std::string& f, const std::string& out) {
    auto s = make(dir / f);
    EXPECT_EQ(s.run(dir / out, nullptr).summary["status"], "timeout");
    return read_text(dir / out / "timeseries.csv");
  };
  const std::string def = run("default.yaml", "o_def");
  const std::string heavy = run("heavy_s.yaml", "o_heavy");
  const std::string over = run("over_s.yaml", "o_over");
  // (EXPECT_TRUE, not EXPECT_EQ: a failure would print two whole time series.)
  EXPECT_TRUE(heavy != def);  // 250 lb flies differently from 200 lb
  EXPECT_TRUE(over == def);   // ... and the default mass (90.718 kg) over the file is the default
  const std::string resolved = read_text(dir / "o_heavy" / "scenario.resolved.yaml");
  EXPECT_EQ(resolved.find("file:"), std::string::npos) << "the file is inlined";
  EXPECT_NE(resolved.find("250 lb"), std::string::npos);
  EXPECT_TRUE(run("o_heavy/scenario.resolved.yaml", "o_again") == heavy);
}

TEST(VehicleFile, MissingFileNamesTheKey) {
  const std::string e =
      load_error("vehicle_file_missing", std::string(kScenario) + "vehicle: {file: nope.yaml}\n");
  EXPECT_NE(e.find("vehicle.file"), std::string::npos) << e;
  EXPECT_NE(e.find("nope.yaml"), std::string::npos) << e;
}
