// The receding-horizon command trajectories of a run (thesis Fig. 65) as `guidance/solves.csv`
// in the run folder, the file `ofnsim render` draws as its dashed "commands" layer
// (docs/rendering.md). Written by the INTOPTOA plug-in like the perception files (an AtomicFile
// opened at the first guidance step, flushed at the end of the run); format in docs/intoptoa.md.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string_view>

#include "core/atomic_file.h"
#include "guidance/intoptoa/trajectory.h"

namespace ofn::core {
class Section;
}

namespace ofn::intoptoa {

/// `guidance.intoptoa.log_solves` (docs/intoptoa.md).
struct SolveLogParams {
  bool enabled = true;  ///< write guidance/solves.csv
  /// Decimation: at most one accepted solve per interval, the first whose solve time is at or
  /// after the next multiple k * interval [s]; 0: every accepted solve.
  double interval = 1.0;
  double spacing = 0.2;  ///< time between samples along a trajectory [s] (its end is added)
};

/// Reads SolveLogParams from its section; the caller calls finish(). Throws core::ConfigError.
SolveLogParams parse_solve_log_params(core::Section& s);

/// `solves.csv`: solve,t_solve_s,x_m,y_m,z_m,t_s,t_active_s,status; one row per sample of each
/// logged trajectory (world frame W, z up, as timeseries.csv), rows of a solve together in
/// increasing t_s. solve = the solve's number in the run (0-based, failed solves counted),
/// t_solve_s = its start time (the trajectory's t = 0, the nav state it starts from), t_s = the
/// sample's time, t_active_s = when it became the command, status = the solver status.
/// Fixed-precision numbers: the same inputs give byte-identical files. Written through
/// core::AtomicFile: the file appears at finish() (a run that never gets there leaves none).
/// Throws core::OutputError if the folder is unwritable or a write fails.
class SolveLog {
 public:
  /// `claim`, if given, is called with "solves.csv" before it is written (see PerceptionLog).
  SolveLog(const std::filesystem::path& dir, const SolveLogParams& params,
           const std::function<void(const std::string&)>& claim = {});
  /// A trajectory that became the command at t_active_s; written if the decimation lets it.
  void record(const Trajectory& traj, int solve_index, std::string_view status, double t_active_s);
  /// Renames the file into place (once; later calls do nothing).
  void finish();
  long long written() const { return written_; }

 private:
  SolveLogParams params_;
  std::optional<core::AtomicFile> out_;  ///< empty once finished
  double next_ = 0.0;                    ///< the next decimation instant [s]
  long long written_ = 0;
};

}  // namespace ofn::intoptoa
