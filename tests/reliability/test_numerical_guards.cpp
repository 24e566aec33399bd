// Numerical guards (issue 12, item 3), in-process through `ofnsim run`: a NaN injected into
// the dynamics, the controller, the obstacle grid or the optimiser (the `debug_nan_*` run-time
// keys, docs/reliability.md) stops the run with status `error`, and summary.json's `error` and
// the `error` event in events.jsonl name the module and the tick.
#include <gtest/gtest.h>

#include "sim/simulation.h"
#include "tests/reliability/faults_util.h"

namespace {

using namespace ofn::reltest;

// Checks an error stop: status `error`, the module and tick in summary.error and in an `error`
// event, the run ended right there (sim_time_s), and no further rows after the error.
void expect_error_stop(const RunOutput& r, const std::string& module, long tick_min, long tick_max,
                       const std::string& message_part) {
  ASSERT_EQ(r.exit_code, 0);
  ASSERT_TRUE(r.summary.is_object());
  EXPECT_EQ(r.summary["status"], "error") << r.summary.dump(2);
  ASSERT_TRUE(r.summary.contains("error")) << r.summary.dump(2);
  const json& e = r.summary["error"];
  EXPECT_EQ(e["module"], module) << e.dump();
  const long tick = e["tick"].get<long>();
  EXPECT_GE(tick, tick_min) << e.dump();
  EXPECT_LE(tick, tick_max) << e.dump();
  EXPECT_DOUBLE_EQ(e["t_s"].get<double>(), 0.01 * static_cast<double>(tick));
  EXPECT_NE(e["message"].get<std::string>().find(message_part), std::string::npos) << e.dump();
  const auto errs = r.of("error");
  ASSERT_EQ(errs.size(), 1u);
  EXPECT_EQ(errs[0]["module"], module);
  EXPECT_EQ(errs[0]["tick"].get<long>(), tick);
  EXPECT_EQ(errs[0]["source"], "kernel");
  ASSERT_FALSE(r.of("run_end").empty());
  EXPECT_EQ(r.of("run_end").back()["status"], "error");
  // The injection is in the events, applied, before the error.
  const auto te = r.of("timed_event");
  ASSERT_FALSE(te.empty());
  EXPECT_TRUE(te[0]["applied"].get<bool>());
  EXPECT_LE(te[0]["tick"].get<long>(), tick);
  EXPECT_LE(r.summary["sim_time_s"].get<double>(), 0.01 * static_cast<double>(tick) + 1e-9);
}

// A level flight 60 m along x with the waypoint follower, an event at t = 1 s (tick 100).
std::string waypoint_flight(const std::string& model, const std::string& event_key) {
  return "scene: {ground: {height: 0 m}}\n"
         "vehicle: {model: " +
         model +
         "}\n"
         "mission: {start: [0, 0, 10], waypoints: [[60, 0, 10]]}\n"
         "events: [{t: 1 s, set: {" +
         event_key +
         ": 1}}]\n"
         "run: {duration: 20 s, record_wall_time: false}\n";
}

// ---- Numerical guards (item 3) ----

TEST(NumericalGuards, NanFromTheDynamicsStopsTheRunNamingDynamicsAndTheTick) {
  // The event applies at tick 100; the point mass's state goes NaN in that tick's integration,
  // so the error is dated at the end of the step, tick 101.
  expect_error_stop(
      run_scenario("nan_dynamics_pm", waypoint_flight("point_mass", "vehicle.debug_nan_dynamics")),
      "dynamics", 101, 101, "non-finite point-mass state");
}

TEST(NumericalGuards, NanFromTheRmaxDynamicsStopsTheRun) {
  // A NaN wind enters the rotor aerodynamics: ARKODE's right-hand side is non-finite.
  expect_error_stop(
      run_scenario("nan_dynamics_rmax", waypoint_flight("rmax", "vehicle.debug_nan_dynamics")),
      "dynamics", 101, 101, "rmax: non-finite");
}

TEST(NumericalGuards, NanFromTheControllerStopsTheRunNamingControllerAndTheTick) {
  expect_error_stop(run_scenario("nan_controller_pm",
                                 waypoint_flight("point_mass", "vehicle.debug_nan_controller")),
                    "controller", 100, 100, "non-finite acceleration command");
}

TEST(NumericalGuards, NanInTheRmaxControllerStopsTheRun) {
  // The adaptive controller is fed a NaN velocity; its own output guard reports it.
  expect_error_stop(
      run_scenario("nan_controller_rmax", waypoint_flight("rmax", "vehicle.debug_nan_controller")),
      "controller", 100, 100, "controller: non-finite");
}

TEST(NumericalGuards, InfinityInTheObstacleGridStopsTheRun) {
  // A return 1e308 m high enters the grid at t = 1 s; its averaging filter overflows at the
  // next grid update and the grid's guard stops the plug-in.
  const RunOutput r = run_scenario(
      "nan_grid",
      intoptoa_flight(false, "events: [{t: 1 s, set: {guidance.debug_nan_grid: 1}}]\n"));
  expect_error_stop(r, "guidance", 100, 150, "perception: non-finite obstacle grid height");
}

TEST(NumericalGuards, NanInTheOptimiserStopsTheRun) {
  // From t = 1 s the horizon problem evaluates NaN surface heights: Ipopt stops with
  // invalid_number, which the plug-in reports as a numerical error, not a solver failure.
  const RunOutput r = run_scenario(
      "nan_optimiser",
      intoptoa_flight(false, "events: [{t: 1 s, set: {guidance.debug_nan_optimiser: 1}}]\n"));
  expect_error_stop(r, "guidance", 100, 110, "optimiser: non-finite value in the horizon problem");
  bool failed = false;
  for (const auto& e : r.of("solve_failed")) failed |= e["detail"] == "invalid_number";
  EXPECT_TRUE(failed) << "the solve_failed event with invalid_number is logged too";
}

TEST(NumericalGuards, DebugKeysAreOrdinaryRunTimeKeysAndUnknownOnesAreRejectedAtLoad) {
  const RunOutput r =
      run_scenario("nan_bad_key", waypoint_flight("point_mass", "vehicle.debug_nan_x"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.summary.is_null());
}

// A plug-in whose command turns NaN at t >= 1 s: the kernel's own check of every valid command
// (for plug-ins built out of tree, which the host cannot trust) stops the run.
void* nan_create(const char*, const ofn_guidance_host*, char*, size_t) {
  static int instance = 0;
  return &instance;
}
int nan_step(void*, const ofn_guidance_inputs*) {
  return OFN_GUIDANCE_OK;
}
int nan_sample(void*, double t, ofn_command_sample* out) {
  *out = {};
  out->p_W[2] = t >= 1.0 ? std::nan("") : 10.0;
  out->valid = 1;
  return 0;
}
int nan_set(void*, const char*, double) {
  return 1;
}
size_t nan_count(void*) {
  return 0;
}
const char* nan_name(void*, size_t) {
  return "";
}
void nan_values(void*, double*) {}
const char* nan_text(void*) {
  return "";
}
void nan_destroy(void*) {}
const ofn_guidance_api kNanApi = {OFN_GUIDANCE_ABI_VERSION,
                                  "nan_command",
                                  nan_create,
                                  nan_step,
                                  nan_sample,
                                  nan_set,
                                  nan_count,
                                  nan_name,
                                  nan_values,
                                  nan_text,
                                  nan_text,
                                  nan_destroy};

TEST(NumericalGuards, NonFiniteCommandFromAPlugInStopsTheRunNamingGuidance) {
  const fs::path dir = fresh_dir("faults_nan_command");
  write_text(dir / "scenario.yaml",
             "scene: {ground: {height: 0 m}}\n"
             "vehicle: {model: point_mass}\n"
             "mission: {start: [0, 0, 10], waypoints: [[60, 0, 10]]}\n"
             "guidance: {plugin: builtin:nan_command}\n"
             "run: {duration: 5 s, record_wall_time: false}\n");
  auto builtins = ofn::app::builtin_guidance();
  builtins.push_back({"nan_command", &kNanApi,
                      [](ofn::core::Section&) { return nlohmann::json::object(); }, "test"});
  ofn::sim::Simulation sim(ofn::sim::load_scenario(dir / "scenario.yaml", {}, std::nullopt, false),
                           builtins);
  const auto res = sim.run(dir / "out", nullptr);
  EXPECT_EQ(res.status, ofn::sim::RunStatus::kError);
  const json s = json::parse(read_text(dir / "out" / "summary.json"));
  EXPECT_EQ(s["error"]["module"], "guidance");
  EXPECT_EQ(s["error"]["tick"], 100);  // the first control tick at t = 1 s
  EXPECT_EQ(s["error"]["message"], "non-finite command from guidance 'nan_command'");
  EXPECT_NE(read_text(dir / "out" / "events.jsonl").find("\"module\":\"guidance\""),
            std::string::npos);
}

}  // namespace
