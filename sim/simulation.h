// The simulation kernel: builds every module from a validated scenario and runs the fixed step.
//
// Time is k * h with integer k. Inside tick k, in this order (written once, here):
//   0. events   timed events whose tick is k are applied and logged;
//   1. sense    navigation sensor (every rates.nav ticks); LIDAR beams of [t_{k-1}, t_k) cast
//               with the pose interpolated between the two ticks; delivered scans collected;
//   2. plan     guidance plug-in step (every rates.guidance ticks) with the scans since the
//               last step;
//   3. control  command sampled from the guidance and the controller updated (every
//               rates.control ticks);
//   4. monitor  collision, clearance and envelope statistics on the state at t_k;
//   5. log      one timeseries row (every rates.log ticks);
//   6. stop     arrival, collision, numerical error, interruption, or the end of the run;
//   7. integrate the vehicle dynamics from t_k to t_{k+1}.
// Each phase is one function of the run loop (simulation.cpp, RunLoop::step lists them); every
// phase of tick k reads the vehicle state as it was at the start of the tick. The files a run
// writes are the run recorder's (sim/run_recorder.h).
// Each module's output is held on the bus until its next update (zero-order hold). Loggers
// never feed back. Nothing reads the wall clock except --realtime pacing and the reported
// wall_time_s.
#pragma once

#include <nlohmann/json.hpp>

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "guidance/plugin_host.h"
#include "scenes/scene.h"
#include "scenes/scene_world.h"
#include "sim/scenario.h"
#include "vehicle/vehicle.h"

namespace ofn::sensors {
class Lidar;
class NavSensor;
}  // namespace ofn::sensors

namespace ofn::sim {

/// Final status of a run, as written to summary.json.
enum class RunStatus { kArrived, kCollision, kTimeout, kError, kInterrupted };
const char* to_string(RunStatus s);

/// What a finished run reports (also the content of summary.json).
struct RunResult {
  RunStatus status = RunStatus::kTimeout;
  nlohmann::json summary;
};

/// The bus: each module's latest output, held until its next update.
struct Bus {
  core::NavState nav;
  core::CommandSample command;
  std::vector<ofn_lidar_point> pending_points;  ///< returns delivered since the last plan step
  std::size_t scans_delivered = 0;
};

/// A built, runnable simulation. Construction parses and validates every module's section and
/// throws core::ConfigError on bad input; nothing is written until run().
class Simulation {
 public:
  Simulation(Scenario scenario, const std::vector<guidance::BuiltinGuidance>& builtins);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Runs to the end and writes the run outputs into `out_dir` (created if needed):
  /// scenario.resolved.yaml, timeseries.csv, events.jsonl, lidar_hits.csv (if a LIDAR is
  /// fitted) and summary.json last, each atomically, and lists them (with the plug-in's files
  /// under `guidance/`) in the folder's manifest (core::OutputDir). `interrupt` (may be null) is
  /// polled every tick; when it becomes non-zero the run stops with status `interrupted`. The
  /// files an earlier run listed in the folder's manifest are removed first, and nothing else.
  /// A non-empty folder without a manifest is refused (core::ConfigError, nothing written)
  /// unless `force_out`; even then no file there is removed or replaced. Throws
  /// core::OutputError if the folder cannot be written.
  RunResult run(const std::filesystem::path& out_dir, const std::atomic<int>* interrupt,
                bool force_out = false);

  // Stepping: run() is begin(), step() until it returns false, then finish(); a caller (the
  // Python package) may stop between ticks to read the state. One run per Simulation.

  /// Opens the run folder as run() does (same files, same checks and exceptions), resets the
  /// vehicle to the mission's start. Throws std::logic_error if a run was begun before.
  void begin(const std::filesystem::path& out_dir, const std::atomic<int>* interrupt,
             bool force_out = false);
  /// Runs up to `n_ticks` ticks of the step; returns false once the run has ended (arrival,
  /// collision, error, interruption, or the end of the run), true while it goes on.
  bool step(core::Tick n_ticks = 1);
  /// True once the run has ended (step() returned false, or it ended at begin()).
  bool done() const;
  /// Writes the remaining files (timeseries.csv, events.jsonl, summary.json last, as run() does)
  /// and returns the result. A run that has not ended yet ends here with status `interrupted`
  /// (and an `interrupted` event), as if interrupted before tick(). Call once, after begin().
  RunResult finish();

  /// The tick the next step() runs (0 after begin()), and its time [s].
  core::Tick tick() const;
  double time_s() const;
  /// The vehicle's true state now (at time_s(); a copy), the bus (navigation solution, held
  /// command) as the last tick left it.
  core::VehicleState state() const;
  const Bus& bus() const;
  /// The LIDAR points of the scans delivered during the last step() call (every scan's returns,
  /// in order), when keep_lidar(true) was set before it; else empty.
  const std::vector<ofn_lidar_point>& recent_lidar() const;
  void keep_lidar(bool keep);

  /// The whole configuration after includes and overrides, as YAML.
  std::string resolved_yaml() const { return resolved_yaml_; }
  const Scenario& scenario() const { return sc_; }
  const MissionParams& mission() const { return mission_; }
  const scenes::SceneDesc& scene() const { return scene_; }

  /// The built modules and the run's event log (defined in simulation.cpp only).
  struct Impl;

 private:
  Scenario sc_;
  MissionParams mission_;
  scenes::SceneDesc scene_;
  std::string resolved_yaml_;
  std::unique_ptr<Impl> impl_;
  struct Running;  ///< the recorder and the run loop of a begun run
  std::unique_ptr<Running> running_;
};

/// Parses the `mission` section, falling back to the scene's benchmark mission or course.
MissionParams parse_mission(core::Section& s, const scenes::SceneDesc& scene);

}  // namespace ofn::sim
