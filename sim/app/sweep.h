// `ofnsim sweep`: parameter sweeps over a base scenario, run as child processes
// (`ofnsim run BASE --set K=V ... --out DIR/runs/NNNN`) locally in parallel or as a Slurm array
// job, resumable, with one table of every run's parameters and summary (docs/sweeps.md).
//
// The output folder is the only state: DIR/plan.json (the expanded runs), DIR/runs/NNNN/ (one
// run's outputs, its run.log and, when it failed, failure.json), DIR/runs.csv and
// DIR/runs.jsonl (the table), DIR/slurm/ (array scripts, task lists and task logs).
#pragma once

#include <nlohmann/json.hpp>

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include "core/config.h"

namespace CLI {
class App;
}

namespace ofn::app {

/// One varied parameter (one table column).
struct SweepParam {
  std::string key;     ///< scenario key, e.g. "guidance.cruise_speed"
  std::string column;  ///< table column: key plus the SI unit suffix, "guidance.cruise_speed_mps"
  std::string source;  ///< "grid", "zip" or "sample"
};

/// One run of a sweep.
struct SweepRun {
  std::string id;                 ///< zero-padded index: "0000", "0001", ...
  std::vector<std::string> sets;  ///< KEY=VALUE overrides: the spec's fixed `set`, then params
  nlohmann::ordered_json params;  ///< column -> value (SI number, or the text given)
};

/// A sweep expanded from its spec: everything needed to run it or to collect its table.
struct SweepPlan {
  std::filesystem::path spec_file;  ///< absolute
  std::filesystem::path base;       ///< absolute path of the base scenario
  std::string name;                 ///< the spec's `name` (or the spec file's stem)
  std::vector<SweepParam> params;
  std::vector<SweepRun> runs;
};

/// Limits on a spec (a typo in a range must not start a million runs).
inline constexpr std::size_t kMaxSweepRuns = 100000;

/// Reads and expands a sweep spec file (YAML, docs/sweeps.md). Throws core::ConfigError naming
/// the file, line, key and what was expected.
SweepPlan load_sweep_spec(const std::filesystem::path& spec_file);

/// Expands an already-parsed spec tree; `spec_file` resolves `base` and names locations.
SweepPlan expand_sweep_spec(const core::ConfigNode& root, const std::filesystem::path& spec_file);

/// The plan as JSON (DIR/plan.json) and back. `plan_from_json` throws core::ConfigError naming
/// `where` if the JSON is not a plan.
nlohmann::ordered_json plan_to_json(const SweepPlan& plan);
SweepPlan plan_from_json(const nlohmann::ordered_json& j, const std::string& where);

/// State of one run as found in its folder.
enum class SweepRunState {
  kPending,  ///< not run, interrupted, or killed: will be (re)tried
  kDone,     ///< summary.json present and complete (status arrived/collision/timeout/error)
  kFailed,   ///< the run's process failed (failure.json: exit code, signal, error message)
};
const char* to_string(SweepRunState s);

/// True if `summary_path` holds a complete summary (parses; its status is a final one: arrived,
/// collision, timeout or error; `interrupted` and partial files are not complete).
bool summary_complete(const std::filesystem::path& summary_path, nlohmann::json* summary);

/// Options of `ofnsim sweep`.
struct SweepOptions {
  std::string spec;               ///< spec file (not needed with collect/worker)
  std::string out_dir;            ///< output folder (required)
  int jobs = 0;                   ///< parallel runs; 0: number of cores
  int retries = 1;                ///< extra attempts in one invocation for a run killed by a signal
  bool quiet = false;             ///< no progress line and no final line
  std::string exe;                ///< program run for each run; empty: this executable
  bool collect = false;           ///< only aggregate DIR's table (`--collect DIR`)
  bool slurm = false;             ///< submit as a Slurm array job instead of running locally
  std::string partition;          ///< Slurm partition (empty: the cluster's default)
  int array_chunk = 1;            ///< runs per array task
  bool wait = false;              ///< wait for the array job and aggregate
  std::string sbatch = "sbatch";  ///< sbatch program (PATH lookup)
  std::string worker;             ///< internal: a task list written by --slurm (run by array tasks)
  int task = -1;                  ///< internal: the array task index (default $SLURM_ARRAY_TASK_ID)
};

/// Counts of a sweep's runs by state.
struct SweepCounts {
  std::size_t done = 0, failed = 0, pending = 0;
  std::size_t failed_bad_input = 0;  ///< failed runs whose process exited 2
};

/// Runs `ofnsim sweep` and returns its exit status: 0 every run done; 1 runs still pending
/// (interrupted, or a Slurm job not finished at --collect); else 2 if a run failed on bad input
/// (its `ofnsim run` exited 2) or the spec or options are bad; else 1 if a run failed otherwise
/// (crash, internal error). Interrupt (may be null) is polled: when set, running children get
/// SIGTERM, no more are started, and the table is written.
int run_sweep(const SweepOptions& opt, const std::atomic<int>* interrupt);

/// Declares the options of the `sweep` subcommand on `sub`, writing into `o` (used by app.cpp).
void add_sweep_options(CLI::App& sub, SweepOptions& o);

/// Reads every run's state from DIR and writes DIR/runs.csv and DIR/runs.jsonl atomically.
SweepCounts write_sweep_table(const SweepPlan& plan, const std::filesystem::path& out_dir);

/// Text of the sbatch array script for tasks reading `task_list`. Its #SBATCH lines hold only
/// fixed values; every value that comes from the user (the sweep's name, folders, partition) is
/// either shell-quoted on the exec line or passed by sbatch_arguments, never as script text.
std::string sbatch_script(const SweepPlan& plan, const std::filesystem::path& out_dir,
                          const std::string& exe, const std::filesystem::path& task_list);

/// The sbatch command line (an argument vector, no shell) that submits `script` as an array of
/// `task_count` tasks: job name, array, working folder, log pattern ('%' escaped), partition.
std::vector<std::string> sbatch_arguments(const SweepPlan& plan,
                                          const std::filesystem::path& out_dir,
                                          const std::string& sbatch,
                                          const std::filesystem::path& script,
                                          std::size_t task_count, const std::string& partition,
                                          bool wait);

}  // namespace ofn::app
