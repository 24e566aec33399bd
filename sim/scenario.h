// Scenario files: loading, composition, overrides, and the kernel's own sections (`run`,
// `mission`, `events`). Module sections (`scene`, `vehicle`, `sensors`, `guidance`) are parsed
// by their modules when the Simulation is built. Everything is validated before anything runs.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/types.h"

namespace ofn::sim {

/// Integer rate divisors on the base tick, checked at load (JSBSim's `execrate`).
struct Rates {
  core::Tick control = 1;    ///< controller update every `control` ticks
  core::Tick guidance = 10;  ///< guidance (plug-in) step
  core::Tick nav = 1;        ///< navigation sensor
  core::Tick log = 10;       ///< one timeseries row
};

/// The `run` section.
struct RunParams {
  double h = 0.01;             ///< base step [s]
  double duration = 300.0;     ///< maximum simulated time [s]
  core::Tick n_ticks = 30000;  ///< duration / h
  std::uint64_t seed = 1;
  Rates rates;
  bool stop_on_arrival = true;
  bool stop_on_collision = true;
  bool realtime = false;                      ///< pace to the wall clock (--realtime)
  bool record_wall_time = true;               ///< false: wall-clock keys in summary.json are null
  double clearance_horizontal = 25 * 0.3048;  ///< clearance box [m]
  double clearance_vertical = 19.8 * 0.3048;
  double clearance_query_range = 60.0;  ///< distance searched for min clearance [m]
  bool log_lidar = true;                ///< write lidar_hits.csv when a LIDAR is fitted
};

/// The `mission` section (or the scene's benchmark mission / course when not given).
struct MissionParams {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  ///< [m]
  double start_yaw = 0.0;                           ///< [rad]
  bool start_on_ground = false;
  std::vector<Eigen::Vector3d> waypoints;
  double arrival_tolerance = 1.0;  ///< [m]
  double arrival_speed = 0.3;      ///< [m/s]
  std::string source;              ///< "mission", "scene.benchmark" or "scene.course"
};

/// A timed event: at `tick`, set `module`'s run-time key to `value`.
struct TimedEvent {
  core::Tick tick = 0;
  double t_s = 0.0;
  std::string target;  ///< full key, e.g. "vehicle.available_power_fraction"
  std::string module;  ///< "vehicle", "sensors.lidar", "sensors.nav", "guidance"
  std::string key;     ///< key within the module
  double value = 0.0;  ///< SI
  core::SourceLoc loc;
};

/// A loaded scenario: the resolved tree plus the kernel's parsed sections.
struct Scenario {
  core::ConfigNode root;       ///< after includes and overrides (module sections unparsed)
  std::filesystem::path file;  ///< the file given on the command line
  RunParams run;
  std::vector<TimedEvent> events;
  /// The defaults every module took for the keys the files did not give (filled while the
  /// scenario and the simulation are read); the resolved scenario writes them too.
  std::shared_ptr<core::DefaultsRecorder> defaults = std::make_shared<core::DefaultsRecorder>();
};

/// Loads FILE, applies `--set` overrides (in order) and an optional seed, and parses `run` and
/// `events`. A file without a `scene` key whose keys are those of a scene (objects, ground,
/// terrain, benchmark, course, ...) is run as the scene of a default scenario. Throws
/// core::ConfigError.
Scenario load_scenario(const std::filesystem::path& file, const std::vector<std::string>& sets,
                       std::optional<std::uint64_t> seed, bool realtime);
/// The same for a scenario given as YAML (or JSON) text named `name` in messages; relative
/// paths in it (`scene`, `extends`, ...) are taken from the current folder.
Scenario load_scenario_text(std::string_view text, const std::string& name,
                            const std::vector<std::string>& sets, std::optional<std::uint64_t> seed,
                            bool realtime);

/// Parses the `run` section (rates checked to be whole ticks).
RunParams parse_run(core::Section& s);
/// Parses the `events` list against the base step.
std::vector<TimedEvent> parse_events(core::Section& root, double h);

/// Parses a number with any known unit ("55%", "0.2 s", "6300 lbf*ft/s").
std::optional<double> parse_any_quantity(std::string_view text);

/// The top-level keys a scenario may have.
const std::vector<std::string>& scenario_keys();

}  // namespace ofn::sim
