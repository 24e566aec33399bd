// The run recorder: every file a run writes into its folder, and the one table of the
// timeseries columns.
//
// A run folder holds scenario.resolved.yaml (written when the recorder opens the folder),
// timeseries.csv, lidar_hits.csv (if a LIDAR is fitted and run.log_lidar), events.jsonl,
// the plug-in's files under guidance/ and summary.json, last. Each is written atomically and
// listed in the folder's manifest (core::OutputDir); the files an earlier run listed are removed
// when the recorder opens the folder, and nothing else.
//
// The timeseries columns are one table (kernel_columns()): each column's name, its unit and how
// its value is read from a Sample. The vehicle's and the plug-in's own columns follow them.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/output_dir.h"
#include "core/types.h"
#include "scenes/scene_world.h"

namespace ofn::sim {

/// What the log phase reads at t_k: the state, the command held on the bus, and what the
/// monitor phase measured.
struct Sample {
  double t_s = 0.0;
  const core::VehicleState* x = nullptr;
  const core::CommandSample* command = nullptr;
  scenes::Clearance clearance;
  double clearance_m = 0.0;  ///< distance to the nearest obstacle, or the query range if none
  bool in_clearance_box = false;
  double ground_height_m = 0.0;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;  ///< ZYX Euler angles of x->q_WB [rad] (set_attitude)

  /// Fills roll, pitch, yaw from the state's attitude (one rotation matrix per logged row).
  void set_attitude();
};

/// One timeseries column: its name (which ends in its unit, as the README lists), its unit
/// ("1" for dimensionless values and 0/1 flags) and how its value is read.
struct Column {
  const char* name;
  const char* unit;
  double (*value)(const Sample&);
};

/// The kernel's timeseries columns, in file order.
const std::vector<Column>& kernel_columns();

class RunRecorder {
 public:
  /// Opens the run folder (core::OutputDir, tool "run"): a non-empty folder without a manifest
  /// is refused (core::ConfigError, nothing written) unless `force_out`. Removes the earlier
  /// run's files and writes scenario.resolved.yaml. Throws core::OutputError if the folder
  /// cannot be written.
  RunRecorder(const std::filesystem::path& dir, bool force_out, const std::string& resolved_yaml);

  /// The folder the plug-in writes its own files into (`DIR/guidance`).
  const std::filesystem::path& guidance_dir() const { return guidance_dir_; }
  /// Lists `guidance/REL` in the run folder's manifest before the plug-in places that file
  /// (ofn_guidance_host::claim_output). False if REL is unsafe or a file there is not ofnsim's.
  bool claim_guidance_file(const std::string& rel);

  /// Starts timeseries.csv: the kernel's columns, then `vehicle_columns`, then the plug-in's
  /// columns prefixed "guidance_".
  void begin_timeseries(const std::vector<std::string>& vehicle_columns,
                        const std::vector<std::string>& guidance_columns);
  /// One timeseries row: the kernel's columns read from `s`, then `extra` (the vehicle's and
  /// the plug-in's values, in their column order).
  void log_row(const Sample& s, const std::vector<double>& extra);

  /// Starts lidar_hits.csv (sensors::lidar_hits_csv_header).
  void begin_lidar_log();
  bool lidar_log_open() const { return lidar_.has_value(); }
  /// The hits of one delivered scan (sensors::append_hits_csv), if the log is open.
  void log_scan(const core::LidarScan& scan);

  /// Finishes the run: commits timeseries.csv and lidar_hits.csv, writes events.jsonl (one JSON
  /// object per line), lists the plug-in's new files under guidance/, and writes summary.json.
  void finish(const std::vector<std::string>& event_lines, const nlohmann::json& summary);

 private:
  core::OutputDir out_;
  std::filesystem::path guidance_dir_;
  bool guidance_existed_ = false;
  std::vector<std::filesystem::path> guidance_before_;
  std::optional<core::OutputFile> timeseries_;
  std::optional<core::OutputFile> lidar_;
  std::string row_;
};

}  // namespace ofn::sim
