// `ofnsim sweep`: the entry point and its options, the plan file (DIR/plan.json), --collect,
// and the helpers the sweep's files share (sweep_parts.h). Runs as child processes are in
// sweep_local.cpp, the table in sweep_table.cpp, the Slurm array path in sweep_slurm.cpp. See
// sweep.h and docs/sweeps.md.
#include "sim/app/sweep.h"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/output_dir.h"
#include "core/process.h"
#include "core/read_file.h"
#include "core/text.h"
#include "sim/app/app.h"
#include "sim/app/sweep_parts.h"

namespace ofn::app {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ojson = nlohmann::ordered_json;
using namespace sweep_detail;

const char* to_string(SweepRunState s) {
  switch (s) {
    case SweepRunState::kPending:
      return "pending";
    case SweepRunState::kDone:
      return "done";
    case SweepRunState::kFailed:
      return "failed";
  }
  return "pending";
}

namespace sweep_detail {

std::string read_file(const fs::path& p, std::size_t max_bytes) {
  core::Result<std::string> text = core::read_regular_file(p, max_bytes);
  return text ? std::move(*text) : std::string();
}

void write_owned(const fs::path& dir, const std::string& rel, std::string_view data) {
  core::OutputDir::open(dir, "sweep", core::OutputDir::Foreign::kAllow).write(rel, data);
}

fs::path run_dir(const fs::path& out, const SweepRun& r) {
  return out / "runs" / r.id;
}

std::string self_exe(const SweepOptions& opt) {
  if (!opt.exe.empty()) return fs::absolute(opt.exe).string();
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw core::SpawnError("cannot find this executable (/proc/self/exe): " + ec.message());
  return p.string();
}

std::string fmt_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "-";
  const long t = std::lround(s);
  char b[32];
  if (t >= 3600)
    std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(b, sizeof b, "%ld:%02ld", t / 60, t % 60);
  return b;
}

}  // namespace sweep_detail

namespace {

SweepPlan load_plan_file(const fs::path& out) {
  const fs::path p = out / "plan.json";
  const std::string text = read_file(p);
  if (text.empty())
    throw core::ConfigError({p.string(), 0, 0}, "",
                            "no sweep plan here: expected the output folder of `ofnsim sweep`");
  const ojson j = ojson::parse(text, nullptr, false);
  if (j.is_discarded()) throw core::ConfigError({p.string(), 0, 0}, "", "plan.json is not JSON");
  return plan_from_json(j, p.string());
}

// Writes DIR/plan.json, or checks that the one there is the same sweep.
void establish_plan(const SweepPlan& plan, const fs::path& out) {
  core::OutputDir dir = core::OutputDir::open(out, "sweep", core::OutputDir::Foreign::kRefuse);
  const fs::path p = out / "plan.json";
  const ojson j = plan_to_json(plan);
  const std::string text = read_file(p);
  if (!text.empty()) {
    const ojson old = ojson::parse(text, nullptr, false);
    if (!old.is_discarded() && old.contains("runs") && old["runs"] == j["runs"] &&
        old.value("base", "") == j["base"])
      return;
    throw core::ConfigError(
        {plan.spec_file.string(), 0, 0}, "",
        "the output folder " + out.string() +
            " holds another sweep (its plan.json has other runs or another base); expected a "
            "new --out folder, or the spec that made this one");
  }
  dir.write("plan.json", j.dump(1) + "\n");
  dir.make_subdir("runs");
}

int sweep_collect(const fs::path& out, const SweepOptions& opt) {
  const SweepPlan plan = load_plan_file(out);
  const std::vector<RunRecord> recs = read_records(plan, out);
  const SweepCounts c = write_table(plan, out, recs);
  if (!opt.quiet) {
    report_failures(plan, recs);
    print_final(plan, out, c, "");
  }
  return exit_status(c);
}

}  // namespace

int run_sweep(const SweepOptions& opt, const std::atomic<int>* interrupt) {
  const core::SourceLoc cli{"ofnsim sweep", 0, 0};
  if (opt.collect) return sweep_collect(opt.out_dir, opt);
  if (opt.out_dir.empty()) throw core::ConfigError(cli, "--out", "expected --out DIR");
  if (!opt.worker.empty())
    return sweep_worker(load_plan_file(opt.out_dir), opt.out_dir, opt, interrupt);
  if (opt.spec.empty())
    throw core::ConfigError(cli, "SPEC", "expected a sweep spec file (or --collect DIR)");
  const SweepPlan plan = load_sweep_spec(opt.spec);
  const fs::path out = opt.out_dir;
  // Everything that reaches the Slurm script or a table is plain text: no control characters.
  auto check_text = [&](const std::string& what, const std::string& v) {
    for (const char c : v)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
        throw core::ConfigError({what + " " + core::quote_value(v), 0, 0}, what,
                                "expected text without control characters (newline, tab, ...)");
  };
  check_text("--out", opt.out_dir);
  check_text("--partition", opt.partition);
  check_text("--sbatch", opt.sbatch);
  check_text("exe", opt.exe);
  establish_plan(plan, out);
  if (opt.slurm) return sweep_slurm(plan, out, opt, interrupt);
  return sweep_local(plan, out, opt, interrupt);
}

void add_sweep_options(CLI::App& sub, SweepOptions& o) {
  auto* spec = sub.add_option("SPEC", o.spec, "sweep spec YAML (docs/sweeps.md)");
  sub.add_option("--out", o.out_dir,
                 "output folder: plan.json, runs/NNNN/, runs.csv, runs.jsonl (resumable)");
  sub.add_option("--jobs,-j", o.jobs, "parallel runs (default: number of cores)")
      ->check(CLI::Range(1, 1024));
  sub.add_option("--retries", o.retries, "extra attempts for a run killed by a signal (default 1)")
      ->check(CLI::Range(0, 100));
  sub.add_flag("--quiet,-q", o.quiet, "print nothing but errors");
  auto* collect = sub.add_option("--collect", o.out_dir,
                                 "only aggregate the table of an existing output folder DIR");
  sub.add_flag("--slurm", o.slurm, "submit the runs as a Slurm array job");
  sub.add_option("--partition", o.partition, "Slurm partition (default: the cluster's)");
  sub.add_option("--array-chunk", o.array_chunk, "runs per array task (default 1)")
      ->check(CLI::Range(1, 1000000));
  sub.add_flag("--wait", o.wait, "wait for the Slurm job and aggregate the table");
  sub.add_option("--sbatch", o.sbatch, "sbatch program (default: sbatch on PATH)");
  sub.add_option("--worker", o.worker, "internal: run one array task of this task list")->group("");
  sub.add_option("--task", o.task, "internal: array task index (default $SLURM_ARRAY_TASK_ID)")
      ->group("");
  sub.add_option("--exe", o.exe, "internal: the program run for each run (default: this one)")
      ->group("");
  collect->excludes(spec);
  sub.callback([&o, collect] { o.collect = collect->count() > 0; });
}

}  // namespace ofn::app
