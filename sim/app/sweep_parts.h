// The pieces of `ofnsim sweep` shared by its source files (internal to sim/app):
//   sweep.cpp        entry point, options, the plan file, shared helpers;
//   sweep_table.cpp  run states read from the folder, the table (runs.csv, runs.jsonl), reports;
//   sweep_local.cpp  runs as child processes: the local sweep and the Slurm array task (worker);
//   sweep_slurm.cpp  the Slurm array job: script, sbatch command line, submission.
#pragma once

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "sim/app/sweep.h"

namespace ofn::app::sweep_detail {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

// ---- Helpers (sweep.cpp) --------------------------------------------------------------------

// The file's text, or "" if it is missing, not a regular file (never waits on a FIFO) or larger
// than `max_bytes`.
std::string read_file(const std::filesystem::path& p, std::size_t max_bytes = 64u << 20);

// Writes `rel` under `dir` atomically and lists it as the sweep's (core::OutputDir).
void write_owned(const std::filesystem::path& dir, const std::string& rel, std::string_view data);

std::filesystem::path run_dir(const std::filesystem::path& out, const SweepRun& r);

// This executable, as an absolute path (also written into sbatch scripts).
std::string self_exe(const SweepOptions& opt);

std::string fmt_duration(double s);

// The progress line on a terminal.
class Progress {
 public:
  Progress(bool enabled, std::size_t total) : on_(enabled), total_(total), t0_(Clock::now()) {}
  void update(const SweepCounts& c, std::size_t running, std::size_t finished_here, bool force) {
    if (!on_) return;
    const auto now = Clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double el = std::chrono::duration<double>(now - t0_).count();
    const double rate = el > 0 ? finished_here / el : 0.0;
    const std::size_t remaining = total_ - c.done - c.failed;
    char b[256];
    std::snprintf(b, sizeof b,
                  "\r\x1b[Ksweep: %zu/%zu done, %zu failed, %zu remaining (%zu running) | %.2f "
                  "runs/s | ETA %s",
                  c.done, total_, c.failed, remaining, running, rate,
                  rate > 0 ? fmt_duration(remaining / rate).c_str() : "-");
    std::fputs(b, stdout);
    std::fflush(stdout);
    shown_ = true;
  }
  void end() {
    if (on_ && shown_) std::fputs("\n", stdout);
    shown_ = false;
  }

 private:
  bool on_;
  std::size_t total_;
  Clock::time_point t0_, last_{};
  bool shown_ = false;
};

// ---- Run states and the table (sweep_table.cpp) ---------------------------------------------

// What is known about one run (read from its folder, or learned when its process ended).
struct RunRecord {
  SweepRunState state = SweepRunState::kPending;
  json summary;  // done runs
  json failure;  // failed runs: exit_code, signal, error, attempts
};

RunRecord read_record(const std::filesystem::path& dir);
std::vector<RunRecord> read_records(const SweepPlan& plan, const std::filesystem::path& out);
SweepCounts counts_of(const std::vector<RunRecord>& recs);

// Writes runs.csv and runs.jsonl from the records (atomically, each file whole or not at all).
SweepCounts write_table(const SweepPlan& plan, const std::filesystem::path& out,
                        const std::vector<RunRecord>& recs);

// 1 while runs are pending, else 2 if a run failed on bad input, 1 on another failure, else 0.
int exit_status(const SweepCounts& c);

void report_failures(const SweepPlan& plan, const std::vector<RunRecord>& recs);
void print_final(const SweepPlan& plan, const std::filesystem::path& out, const SweepCounts& c,
                 const std::string& extra);

// ---- Runs as child processes (sweep_local.cpp) ----------------------------------------------

int sweep_local(const SweepPlan& plan, const std::filesystem::path& out, const SweepOptions& opt,
                const std::atomic<int>* interrupt);

// An array task: runs its line of the task list, one run after another.
int sweep_worker(const SweepPlan& plan, const std::filesystem::path& out, const SweepOptions& opt,
                 const std::atomic<int>* interrupt);

// ---- Slurm (sweep_slurm.cpp) ----------------------------------------------------------------

int sweep_slurm(const SweepPlan& plan, const std::filesystem::path& out, const SweepOptions& opt,
                const std::atomic<int>* interrupt);

}  // namespace ofn::app::sweep_detail
