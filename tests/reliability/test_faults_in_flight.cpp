// Faults in flight (issue 12, item 4), in-process through `ofnsim run`: engine power loss
// mid-climb, a LIDAR blackout, a burst of false returns, the solver failing at every solve, and
// an obstacle that appears inside the clearance distance. Each run goes on safely or ends with a
// clear status (never `error`), and events.jsonl records what happened. The figures of each
// run are printed (docs/reliability.md). INTOPTOA flights take tens of seconds: labelled slow.
#include <gtest/gtest.h>

#include "tests/reliability/faults_util.h"

namespace {

using namespace ofn::reltest;

void print_outcome(const char* name, const RunOutput& r) {
  const json& s = r.summary;
  std::printf(
      "%s: status %s, sim %.2f s, collisions %d, min clearance %.2f m, max climb %.2f m/s, "
      "solves %d, failures %d, fallback events %zu, climb_limit events %zu\n",
      name, s["status"].get<std::string>().c_str(), s["sim_time_s"].get<double>(),
      s["collisions"].get<int>(), s["min_clearance_m"].get<double>(),
      s["max_climb_rate_mps"].get<double>(),
      s["guidance"].contains("solver") ? s["guidance"]["solver"]["solves"].get<int>() : 0,
      s["guidance"].contains("solver") ? s["guidance"]["solver"]["failures"].get<int>() : 0,
      r.of("fallback").size(), r.of("climb_limit").size());
}

// Every timed event is logged, applied, at its time.
void expect_timed_events(const RunOutput& r, const std::vector<double>& times) {
  const auto te = r.of("timed_event");
  ASSERT_EQ(te.size(), times.size());
  for (std::size_t i = 0; i < te.size(); ++i) {
    EXPECT_TRUE(te[i]["applied"].get<bool>()) << te[i].dump();
    EXPECT_DOUBLE_EQ(te[i]["t_s"].get<double>(), times[i]) << te[i].dump();
  }
}

TEST(FaultsInFlight, EnginePowerLossMidClimbEndsWithAClearStatus) {
  // RMAX under INTOPTOA climbing from 10 m towards 40 m over 120 m; at t = 6 s, mid-climb at
  // about 3 m/s, the available power drops to 60 %. The power bound takes over the collective
  // (ctrl_power_limited) and the climb stalls near 29 m. The run must end with a clear status
  // (never `error`), with the loss and any collision in the events.
  //
  // Measured on the working tree of 2026-12-13 (docs/reliability.md): the waypoint is out of
  // reach, the solves fail from t = 24.6 s, the command goes invalid at t = 25.4 s without a
  // fallback event, and the RMAX sinks into the ground (status collision at t = 35.25 s). That
  // is a planner finding for issue 7, so this check asserts the clear status, not a safe
  // outcome.
  const std::string yaml =
      "scene: {ground: {height: 0 m}}\n"
      "vehicle: {model: rmax}\n"
      "guidance: {plugin: builtin:intoptoa}\n"
      "mission: {start: [0, 0, 10], waypoints: [[120, 0, 40]], arrival_tolerance: 3 m, "
      "arrival_speed: 2 m/s}\n"
      "events: [{t: 6 s, set: {vehicle.available_power_fraction: 0.6}}]\n"
      "run: {duration: 60 s, record_wall_time: false}\n";
  const RunOutput r = run_scenario("power_loss", yaml);
  ASSERT_EQ(r.exit_code, 0);
  print_outcome("power loss", r);
  const std::string status = r.summary["status"];
  EXPECT_TRUE(status == "arrived" || status == "collision" || status == "timeout") << status;
  expect_timed_events(r, {6.0});
  EXPECT_EQ(r.of("timed_event")[0]["key"], "vehicle.available_power_fraction");
  if (status == "collision") {
    EXPECT_FALSE(r.of("collision").empty());
  }
  // The fault bit: the power bound limits the collective after the loss, not before.
  const auto t = r.column("t_s");
  const auto limited = r.column("ctrl_power_limited");
  const auto valid = r.column("cmd_valid");
  ASSERT_EQ(t.size(), limited.size());
  bool before = false, after = false;
  for (std::size_t i = 0; i < t.size(); ++i) (t[i] < 6.0 ? before : after) |= limited[i] > 0.5;
  EXPECT_FALSE(before);
  EXPECT_TRUE(after);
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] > 6.0 && valid[i] < 0.5) {
      std::printf("power loss: the command is invalid from t = %.2f s\n", t[i]);
      break;
    }
  }
}

TEST(FaultsInFlight, LidarBlackoutOfFourSecondsIsFlownSafely) {
  // Every LIDAR return is lost from t = 3 s to t = 7 s of a 10 m/s flight over flat ground.
  const RunOutput r =
      run_scenario("lidar_blackout",
                   intoptoa_flight(false,
                                   "events:\n"
                                   "  - {t: 3 s, set: {sensors.lidar.dropout_probability: 1}}\n"
                                   "  - {t: 7 s, set: {sensors.lidar.dropout_probability: 0}}\n"));
  ASSERT_EQ(r.exit_code, 0);
  print_outcome("lidar blackout", r);
  EXPECT_EQ(r.summary["status"], "arrived") << r.summary.dump(2);
  EXPECT_EQ(r.summary["collisions"], 0);
  expect_timed_events(r, {3.0, 7.0});
}

TEST(FaultsInFlight, BurstOfFalseReturnsNearTheSensorIsFlownSafely) {
  // For 2 s, half of the beams return a false echo within 8 m of the sensor (pollen). The
  // phantom obstacles enter the grid right ahead of the vehicle; it goes on and arrives.
  const RunOutput r =
      run_scenario("false_returns",
                   intoptoa_flight(false,
                                   "events:\n"
                                   "  - {t: 3 s, set: {sensors.lidar.pollen_max_range_m: 8, "
                                   "sensors.lidar.pollen_probability: 0.5}}\n"
                                   "  - {t: 5 s, set: {sensors.lidar.pollen_probability: 0}}\n"));
  ASSERT_EQ(r.exit_code, 0);
  print_outcome("false returns", r);
  EXPECT_EQ(r.summary["status"], "arrived") << r.summary.dump(2);
  EXPECT_EQ(r.summary["collisions"], 0);
  expect_timed_events(r, {3.0, 3.0, 5.0});
}

TEST(FaultsInFlight, SolverFailingAtEverySolveFallsBackToAHover) {
  // One Ipopt iteration and no early iterate accepted: every solve fails. The fallback holds
  // the vehicle at its start; the run times out without collision, and the events say why.
  const RunOutput r = run_scenario(
      "solver_fails", intoptoa_flight(false, "", 10.0),
      {"guidance.intoptoa.solver.max_iter=1", "guidance.intoptoa.accept_feasible_violation=-1"});
  ASSERT_EQ(r.exit_code, 0);
  print_outcome("solver fails", r);
  EXPECT_EQ(r.summary["status"], "timeout") << r.summary.dump(2);
  EXPECT_EQ(r.summary["collisions"], 0);
  const json& solver = r.summary["guidance"]["solver"];
  EXPECT_GE(solver["solves"].get<int>(), 50);
  EXPECT_EQ(solver["failures"], solver["solves"]);
  EXPECT_EQ(r.of("solve_failed").size(), solver["solves"].get<std::size_t>());
  ASSERT_FALSE(r.of("fallback").empty());
  EXPECT_EQ(r.of("fallback")[0]["tick"], 0);
  EXPECT_LT(r.summary["max_speed_mps"].get<double>(), 0.5);
}

TEST(FaultsInFlight, WallAppearingInsideTheClearanceDistanceEndsWithAClearStatus) {
  // At 2 m/s the LIDAR sees nothing until t = 17 s, when the vehicle is about 5 m from a 15 m
  // wall (inside the 7.6 m benchmark clearance): the wall "appears". The run must end with a
  // clear status (arrived, or collision with the collision in the events), never `error`.
  const RunOutput r =
      run_scenario("appearing_obstacle",
                   intoptoa_flight(true,
                                   "events:\n"
                                   "  - {t: 0 s, set: {sensors.lidar.dropout_probability: 1}}\n"
                                   "  - {t: 17 s, set: {sensors.lidar.dropout_probability: 0}}\n",
                                   60.0),
                   {"guidance.intoptoa.horizon.u_max=2"});
  ASSERT_EQ(r.exit_code, 0);
  print_outcome("appearing obstacle", r);
  const std::string status = r.summary["status"];
  EXPECT_TRUE(status == "arrived" || status == "collision") << status;
  expect_timed_events(r, {0.0, 17.0});
  if (status == "collision") {
    ASSERT_FALSE(r.of("collision").empty());
    EXPECT_EQ(r.of("collision")[0]["object"], "wall");
    EXPECT_GT(r.of("collision")[0]["t_s"].get<double>(), 17.0);
  }
}

}  // namespace
