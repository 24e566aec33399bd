// Sweep throughput and overhead (Google Benchmark; not run by ctest).
//
//   build/tests/sweep/bench_sweep                      (or --benchmark_filter=Scaling)
//
// BM_SweepScaling/K, per iteration, interleaved so that a change in machine load hits them all:
//   plain   the 8 `ofnsim run` commands of the sweep run one after another by fork/exec, no sweep
//   plain2  the same 8 commands two at a time (fork/exec, no sweep): what the machine itself
//           gives two processes of this length, the ceiling for the sweep's speedup
//   j1      `ofnsim sweep` of the same 8 runs (benchmark case 1, seeds 1-8) with --jobs 1
//   j2      the same with --jobs 2
// K selects the run: 0 = the point-mass vehicle (~40 ms a run), 1 = the RMAX model under the
// adaptive controller (~120 ms a run); both fly case 1 with the waypoint guidance.
// Counters: speedup = j1 / j2 wall time; machine_speedup = plain / plain2; overhead_ms_per_run =
// (j1 - plain) / 8, what the sweep adds to a shell loop (expansion, folders, logs, waiting,
// reading summaries, the table).
// BM_SweepBookkeeping: the in-process part alone (expanding a spec, writing the table) per run.
#include <benchmark/benchmark.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/process.h"
#include "sim/app/sweep.h"

namespace fs = std::filesystem;

namespace {

constexpr int kRuns = 8;

fs::path bench_dir() {
  return fs::temp_directory_path() / "ofn_bench_sweep";
}

std::string exe() {
  return std::string(OFN_BINARY_DIR) + "/ofnsim";
}

std::string case1() {
  return std::string(OFN_SOURCE_DIR) + "/scenes/benchmark/case1.yaml";
}

fs::path write_spec(bool rmax = false) {
  fs::create_directories(bench_dir());
  const std::string tag = rmax ? "rmax" : "pm";
  const fs::path p = bench_dir() / ("spec_" + tag + ".yaml");
  const fs::path base = bench_dir() / ("base_" + tag + ".yaml");
  std::ofstream(base) << "scene: " << case1() << "\n"
                      << (rmax ? "" : "vehicle: {model: point_mass}\n");
  std::ofstream(p) << "base: " << base.string() << "\n"
                   << "parameters:\n  - {key: run.seed, range: {start: 1, stop: " << kRuns
                   << ", step: 1}}\n";
  return p;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The sweep's runs without the sweep: core::start_process (fork/exec) and wait, `width` at a
// time.
double plain_loop(const ofn::app::SweepPlan& plan, int width = 1) {
  const auto t0 = std::chrono::steady_clock::now();
  int in_flight = 0;
  for (const auto& r : plan.runs) {
    if (in_flight == width) {
      int st = 0;
      ::wait(&st);
      --in_flight;
    }
    const std::string out = (bench_dir() / ("plain" + std::to_string(width)) / r.id).string();
    std::vector<std::string> args = {exe(), "run", plan.base.string()};
    for (const auto& s : r.sets) args.insert(args.end(), {"--set", s});
    args.insert(args.end(), {"--out", out, "--quiet"});
    ofn::core::start_process(args);
    ++in_flight;
  }
  for (; in_flight > 0; --in_flight) {
    int st = 0;
    ::wait(&st);
  }
  return seconds_since(t0);
}

double sweep(const fs::path& spec, int jobs) {
  const fs::path out = bench_dir() / (spec.stem().string() + "_j" + std::to_string(jobs));
  fs::remove_all(out);
  ofn::app::SweepOptions o;
  o.spec = spec.string();
  o.out_dir = out.string();
  o.jobs = jobs;
  o.quiet = true;
  o.exe = exe();
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = ofn::app::run_sweep(o, nullptr);
  const double t = seconds_since(t0);
  if (rc != 0) throw std::runtime_error("sweep failed");
  return t;
}

void BM_SweepScaling(benchmark::State& state) {
  const fs::path spec = write_spec(state.range(0) == 1);
  const ofn::app::SweepPlan plan = ofn::app::load_sweep_spec(spec);
  double sum_plain = 0, sum_plain2 = 0, sum_j1 = 0, sum_j2 = 0;
  int n = 0;
  for (auto _ : state) {
    fs::remove_all(bench_dir() / "plain1");
    fs::remove_all(bench_dir() / "plain2");
    const double tp = plain_loop(plan, 1);
    const double tp2 = plain_loop(plan, 2);
    const double t1 = sweep(spec, 1);
    const double t2 = sweep(spec, 2);
    sum_plain += tp;
    sum_plain2 += tp2;
    sum_j1 += t1;
    sum_j2 += t2;
    ++n;
    state.SetIterationTime(t1 + t2 + tp + tp2);
  }
  state.counters["plain_s"] = sum_plain / n;
  state.counters["plain2_s"] = sum_plain2 / n;
  state.counters["machine_speedup"] = sum_plain / sum_plain2;
  state.counters["j1_s"] = sum_j1 / n;
  state.counters["j2_s"] = sum_j2 / n;
  state.counters["speedup"] = sum_j1 / sum_j2;
  state.counters["overhead_ms_per_run"] = 1000.0 * (sum_j1 - sum_plain) / (n * kRuns);
  state.counters["runs_per_s_j2"] = n * kRuns / sum_j2;
}
BENCHMARK(BM_SweepScaling)
    ->Arg(0)
    ->Arg(1)
    ->UseManualTime()
    ->Iterations(5)
    ->Unit(benchmark::kMillisecond);

// The sweep's in-process work per run: expanding the spec and writing runs.csv / runs.jsonl
// from 8 finished run folders (left by BM_SweepScaling's j2 sweep, or made here).
void BM_SweepBookkeeping(benchmark::State& state) {
  const fs::path spec = write_spec();
  const fs::path out = bench_dir() / (spec.stem().string() + "_j2");
  if (!fs::exists(out / "runs" / "0007" / "summary.json")) sweep(spec, 2);
  for (auto _ : state) {
    const ofn::app::SweepPlan plan = ofn::app::load_sweep_spec(spec);
    const auto c = ofn::app::write_sweep_table(plan, out);
    benchmark::DoNotOptimize(c.done);
  }
  state.SetItemsProcessed(state.iterations() * kRuns);
}
BENCHMARK(BM_SweepBookkeeping)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
