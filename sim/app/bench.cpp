#include "sim/app/bench.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/output_dir.h"
#include "core/process.h"
#include "core/version.h"
#include "sim/app/app.h"
#include "sim/render/csv_table.h"
#include "sim/render/run_replay.h"
#include "sim/simulation.h"

namespace ofn::app {

const std::vector<PublishedCase>& published_cases() {
  static const std::vector<PublishedCase> c = {
      {1, "out and back", 78.8, 84.5, 80.0}, {2, "point", 39.3, 49.2, 40.0},
      {3, "wall", 39.3, 54.1, 40.0},         {4, "cube", 42.1, 52.2, 42.0},
      {5, "wall baffle", 41.7, 52.5, 42.0},  {6, "cube baffle", 39.8, 51.9, 40.0}};
  return c;
}

std::vector<int> parse_case_list(const std::string& text) {
  std::vector<int> out;
  if (text.empty()) {
    for (const auto& c : published_cases()) out.push_back(c.number);
    return out;
  }
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || v < 1 || v > 6)
      throw core::ConfigError(
          {"--cases " + text, 0, 0}, "cases",
          "expected case numbers 1-6 separated by commas, got " + core::quote_value(item));
    if (std::find(out.begin(), out.end(), static_cast<int>(v)) == out.end())
      out.push_back(static_cast<int>(v));
  }
  return out;
}

std::string data_dir() {
  if (const char* d = std::getenv("OFNSIM_DATA_DIR"); d && *d) return d;
  return OFN_DATA_DIR;
}

namespace {

// The benchmark's limits (reproduction.md §1) [SI].
constexpr double kFt = 0.3048;
constexpr double kLimitHSpeed = 10.0 * kFt;  // horizontal speed
constexpr double kLimitVSpeed = 5.0 * kFt;   // vertical speed, up and down
constexpr double kLimitAccel = 1.64 * kFt;   // acceleration norm
constexpr double kLimitTolerance = 0.01;     // "over the limit": more than 1 % above it

// Exceedance of the benchmark's limits, from the run's timeseries.csv (log rate).
struct LimitStats {
  double max_hspeed = 0.0, max_vspeed = 0.0, max_accel = 0.0;  // [m/s], [m/s], [m/s^2]
  double over_hspeed_s = 0.0, over_vspeed_s = 0.0, over_accel_s = 0.0;
  bool ok = false;
};

LimitStats limit_stats(const std::string& csv_path) {
  LimitStats L;
  render::CsvTable csv;
  if (!csv.load(csv_path)) return L;
  const auto t = csv.numbers("t_s"), hs = csv.numbers("hspeed_mps"), vz = csv.numbers("vz_mps"),
             a = csv.numbers("accel_mps2");
  if (!t || !hs || !vz || !a) return L;
  for (std::size_t i = 0; i < t->size(); ++i) {
    const double dt = i == 0 ? 0.0 : (*t)[i] - (*t)[i - 1];
    const double v = std::abs((*vz)[i]);
    L.max_hspeed = std::max(L.max_hspeed, (*hs)[i]);
    L.max_vspeed = std::max(L.max_vspeed, v);
    L.max_accel = std::max(L.max_accel, (*a)[i]);
    if ((*hs)[i] > kLimitHSpeed * (1 + kLimitTolerance)) L.over_hspeed_s += dt;
    if (v > kLimitVSpeed * (1 + kLimitTolerance)) L.over_vspeed_s += dt;
    if ((*a)[i] > kLimitAccel * (1 + kLimitTolerance)) L.over_accel_s += dt;
  }
  L.ok = true;
  return L;
}

struct CaseResult {
  int number = 0;
  bool ok = false;
  std::optional<double> offline_baseline_s;  ///< from the scene file (ofnsim baseline)
  std::string error;
  nlohmann::json summary;
  double wall_s = 0.0;
};

// A YAML single-quoted scalar: any text, quotes doubled.
std::string yaml_quote(const std::string& v) {
  std::string q = "'";
  for (const char c : v) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

std::string fmt(double v, int prec = 1) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

// Draws a case's figures with scripts/plot_run.py (RUN/plots/{top,side,history}.png, its output
// in RUN/plots.log) and lists them in the run folder's manifest as the bench's. True on success.
bool plot_figures(const std::filesystem::path& run_dir) {
  core::OutputDir dir = core::OutputDir::open(run_dir, "bench", core::OutputDir::Foreign::kAllow);
  std::error_code ec;
  const bool plots_existed = std::filesystem::exists(run_dir / "plots", ec);
  core::OutputFile log = dir.create("plots.log");
  // The figures are listed before the plotting script writes them (a bench killed while it
  // plots leaves them listed, so the next bench replaces them); a figure's name taken by a file
  // ofnsim did not write stops the plotting, since the script would replace it.
  if (!plots_existed) dir.record_dir("plots");
  const std::vector<std::string> figures = {"plots/top.png", "plots/side.png", "plots/history.png"};
  if (!dir.claim_all(figures)) {
    log.write("not plotted: a file in " + (run_dir / "plots").string() +
              " named top.png, side.png or history.png exists and ofnsim did not write it\n");
    log.commit();
    return false;
  }
  int rc = -1;
  try {
    std::fflush(log.stream());
    const int fd = fileno(log.stream());
    core::ProcessOptions po;
    po.stdout_fd = fd;
    po.stderr_fd = fd;
    rc = core::run_process(
        {"/usr/bin/python3", data_dir() + "/scripts/plot_run.py", run_dir.string()}, po);
  } catch (const core::SpawnError& e) {
    log.write(std::string(e.what()) + "\n");
  }
  log.commit();
  return rc == 0;
}

}  // namespace

int run_bench(const BenchOptions& opt, const std::vector<guidance::BuiltinGuidance>& builtins,
              const std::atomic<int>* interrupt) {
  const std::vector<int> cases = opt.cases.empty() ? parse_case_list("") : opt.cases;
  const int jobs = std::max(
      1, std::min<int>(static_cast<int>(cases.size()),
                       opt.jobs > 0
                           ? opt.jobs
                           : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))));
  // Every case is loaded and checked before anything is written: bad input (a --set, --vehicle
  // or --guidance value) is exit 2 with its file, line and key, and no report.
  std::vector<std::string> sets = opt.sets;
  if (!opt.vehicle.empty()) sets.push_back("vehicle.model=" + opt.vehicle);
  // Another plug-in replaces the whole guidance section (the files' keys are INTOPTOA's).
  if (!opt.guidance.empty()) sets.push_back("guidance={plugin: " + yaml_quote(opt.guidance) + "}");
  std::vector<CaseResult> results(cases.size());
  std::vector<std::unique_ptr<sim::Simulation>> sims(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string file =
        data_dir() + "/scenes/benchmark/run_case" + std::to_string(cases[i]) + ".yaml";
    sims[i] = std::make_unique<sim::Simulation>(sim::load_scenario(file, sets, std::nullopt, false),
                                                builtins);
    results[i].number = cases[i];
    if (sims[i]->scene().benchmark)
      results[i].offline_baseline_s = sims[i]->scene().benchmark->offline_baseline_s;
  }
  core::OutputDir out = core::OutputDir::open(
      opt.out_dir, "bench",
      opt.force_out ? core::OutputDir::Foreign::kAllow : core::OutputDir::Foreign::kRefuse);
  out.remove_previous();
  for (const int c : cases) {
    const std::string sub = "case" + std::to_string(c);
    const bool ours = out.listed(sub + "/");
    out.make_subdir(sub);
    // The figures an earlier bench drew into the case's folder.
    if (ours)
      core::OutputDir::open(out / sub, "bench", core::OutputDir::Foreign::kAllow).remove_previous();
  }
  std::mutex mu;
  std::size_t next = 0;
  auto worker = [&] {
    while (true) {
      std::size_t i;
      {
        std::lock_guard<std::mutex> lock(mu);
        if (next >= cases.size()) return;
        i = next++;
      }
      CaseResult& r = results[i];
      const auto t0 = std::chrono::steady_clock::now();
      try {
        r.summary = sims[i]
                        ->run(out / ("case" + std::to_string(r.number)), interrupt, opt.force_out)
                        .summary;
        r.ok = true;
      } catch (const std::exception& e) {
        r.error = e.what();
      }
      sims[i].reset();
      r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Images, one case at a time (one OSMesa context at a time): an iso still of the flown run and
  // the trajectory figures of scripts/plot_run.py.
  std::vector<std::string> image_md(results.size());
  if (opt.images) {
    for (std::size_t i = 0; i < results.size(); ++i) {
      const CaseResult& r = results[i];
      if (!r.ok) continue;
      const std::filesystem::path dir = out / ("case" + std::to_string(r.number));
      render::RenderOptions ro;
      ro.run_dir = dir;
      std::string links;
      if (const core::Result<render::RenderSummary> rendered = render::render_run(ro); rendered)
        links += "![case " + std::to_string(r.number) + "](case" + std::to_string(r.number) +
                 "/render/still_iso.png)";
      else
        links += "(no still: " + rendered.error() + ")";
      if (plot_figures(dir)) {
        for (const char* f : {"top", "side", "history"})
          links +=
              " [" + std::string(f) + "](case" + std::to_string(r.number) + "/plots/" + f + ".png)";
      } else {
        links += " (figures failed: see case" + std::to_string(r.number) + "/plots.log)";
      }
      image_md[i] = links;
    }
  }

  nlohmann::json report;
  report["version"] = core::kVersion;
  report["jobs"] = jobs;
  report["wall_time_s"] = wall;
  report["units"] = "SI: seconds, metres, metres per second";
  report["limits"] = {{"horizontal_speed_mps", kLimitHSpeed},
                      {"vertical_speed_mps", kLimitVSpeed},
                      {"accel_mps2", kLimitAccel},
                      {"over_limit_tolerance", kLimitTolerance}};
  nlohmann::json rows = nlohmann::json::array();
  std::string md =
      "# ofnsim benchmark report\n\nCases 1-6 of thesis §6.1-6.3 (after Mettler et al. 2010), "
      "run headless by `ofnsim bench`: each `scenes/benchmark/run_caseN.yaml` (the settings of "
      "`bench.yaml` over the case's scene). Times in seconds, distances in metres, speeds in m/s.\n"
      "`ofnsim baseline` is ofnsim's offline time-optimal baseline on the same scene (recorded in "
      "the scene file); the published columns are the thesis's Table 4. Ratios are ofnsim's time "
      "to goal divided by a baseline.\n\n"
      "| case | obstacle | status | time to goal [s] | ofnsim baseline [s] | vs ofnsim baseline | "
      "published baseline [s] | vs published | INTOPTOA (thesis) [s] | MPA+RHC [s] | "
      "min clearance [m] | in clearance box [s] | collisions |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::string md2 =
      "\n## Limits, solver, speed\n\nThe benchmark's limits: horizontal speed " +
      fmt(kLimitHSpeed, 3) + " m/s (10 ft/s), vertical " + fmt(kLimitVSpeed, 3) +
      " m/s (5 ft/s), acceleration norm " + fmt(kLimitAccel, 3) +
      " m/s^2 (1.64 ft/s^2), measured on the flown vehicle from `timeseries.csv` (log rate); "
      "`over` is the time more than 1 % above a limit. Solver times are CPU time per solve.\n\n"
      "| case | max h-speed [m/s] | over [s] | max v-speed [m/s] | over [s] | max accel [m/s^2] | "
      "over [s] | solves | failures | iterations | median [ms] | p95 [ms] | max [ms] | wall [s] "
      "| realtime factor |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::printf("%-5s %-13s %-8s %8s %8s %6s %8s %6s %8s %8s %6s\n", "case", "obstacle", "status",
              "t_goal_s", "base_s", "ratio", "publ_s", "ratio", "min_clr_m", "in_box_s", "wall_s");
  int exit_code = kExitOk;
  auto num = [](const nlohmann::json& j, int prec) {
    return j.is_number() ? fmt(j.get<double>(), prec) : std::string("-");
  };
  for (const auto& r : results) {
    const PublishedCase* pc = nullptr;
    for (const auto& c : published_cases())
      if (c.number == r.number) pc = &c;
    nlohmann::json row = {{"case", r.number},
                          {"obstacle", pc->name},
                          {"published_baseline_s", pc->baseline_s},
                          {"published_intoptoa_s", pc->intoptoa_s},
                          {"published_mpa_rhc_s", pc->mpa_rhc_s},
                          {"wall_time_s", r.wall_s}};
    row["offline_baseline_s"] =
        r.offline_baseline_s ? nlohmann::json(*r.offline_baseline_s) : nlohmann::json(nullptr);
    if (!r.ok) {
      row["status"] = "error";
      row["error"] = r.error;
      exit_code = kExitInternal;
      std::printf("%-5d %-13s %-8s %s\n", r.number, pc->name, "error", r.error.c_str());
      md += "| " + std::to_string(r.number) + " | " + pc->name + " | error: " + r.error +
            " ||||||||||\n";
      rows.push_back(row);
      continue;
    }
    const auto& s = r.summary;
    row["summary"] = s;
    row["status"] = s["status"];
    const bool arrived = !s["time_to_goal_s"].is_null();
    const double tg = arrived ? s["time_to_goal_s"].get<double>() : 0.0;
    row["time_to_goal_s"] = s["time_to_goal_s"];
    row["ratio_to_published_baseline"] =
        arrived ? nlohmann::json(tg / pc->baseline_s) : nlohmann::json(nullptr);
    const bool have_base = arrived && r.offline_baseline_s;
    row["ratio_to_offline_baseline"] =
        have_base ? nlohmann::json(tg / *r.offline_baseline_s) : nlohmann::json(nullptr);
    const LimitStats L =
        limit_stats(opt.out_dir + "/case" + std::to_string(r.number) + "/timeseries.csv");
    if (L.ok) {
      row["limits"] = {{"max_horizontal_speed_mps", L.max_hspeed},
                       {"max_vertical_speed_mps", L.max_vspeed},
                       {"max_accel_mps2", L.max_accel},
                       {"over_horizontal_speed_s", L.over_hspeed_s},
                       {"over_vertical_speed_s", L.over_vspeed_s},
                       {"over_accel_s", L.over_accel_s}};
    }
    rows.push_back(row);
    const std::string tgs = arrived ? fmt(tg) : "-";
    const std::string ratio = arrived ? fmt(tg / pc->baseline_s, 3) : "-";
    const std::string base = r.offline_baseline_s ? fmt(*r.offline_baseline_s) : "-";
    const std::string bratio = have_base ? fmt(tg / *r.offline_baseline_s, 3) : "-";
    std::printf("%-5d %-13s %-8s %8s %8s %6s %8.1f %6s %8.2f %8.2f %6.1f\n", r.number, pc->name,
                s["status"].get<std::string>().c_str(), tgs.c_str(), base.c_str(), bratio.c_str(),
                pc->baseline_s, ratio.c_str(), s["min_clearance_m"].get<double>(),
                s["clearance_violation_s"].get<double>(), r.wall_s);
    const std::string rtf =
        s["realtime_factor"].is_null() ? "-" : fmt(s["realtime_factor"].get<double>(), 1);
    md += "| " + std::to_string(r.number) + " | " + pc->name + " | " +
          s["status"].get<std::string>() + " | " + tgs + " | " + base + " | " + bratio + " | " +
          fmt(pc->baseline_s) + " | " + ratio + " | " + fmt(pc->intoptoa_s) + " | " +
          fmt(pc->mpa_rhc_s) + " | " + fmt(s["min_clearance_m"].get<double>(), 2) + " | " +
          fmt(s["clearance_violation_s"].get<double>(), 2) + " | " +
          std::to_string(s["collisions"].get<int>()) + " |\n";
    const nlohmann::json solver = s.contains("guidance") && s["guidance"].contains("solver")
                                      ? s["guidance"]["solver"]
                                      : nlohmann::json::object();
    auto sv = [&](const char* k, int prec) {
      return solver.contains(k) ? num(solver[k], prec) : std::string("-");
    };
    md2 += "| " + std::to_string(r.number) + " | " +
           (L.ok ? fmt(L.max_hspeed, 2) + " | " + fmt(L.over_hspeed_s, 1) + " | " +
                       fmt(L.max_vspeed, 2) + " | " + fmt(L.over_vspeed_s, 1) + " | " +
                       fmt(L.max_accel, 2) + " | " + fmt(L.over_accel_s, 1)
                 : std::string("- | - | - | - | - | -")) +
           " | " + sv("solves", 0) + " | " + sv("failures", 0) + " | " + sv("mean_iterations", 1) +
           " | " + sv("median_ms", 1) + " | " + sv("p95_ms", 1) + " | " + sv("max_ms", 1) + " | " +
           fmt(r.wall_s, 1) + " | " + rtf + " |\n";
  }
  md += md2;
  report["cases"] = rows;
  if (opt.images) {
    md +=
        "\n## Images\n\nIso still of each flown run (`ofnsim render`) and its figures "
        "(`scripts/plot_run.py`: top and side projections with the clearance boxes, time "
        "histories).\n\n";
    for (std::size_t i = 0; i < results.size(); ++i)
      md += "### Case " + std::to_string(results[i].number) + "\n\n" + image_md[i] + "\n\n";
  }
  md += "\nTotal wall time " + fmt(wall, 2) + " s with " + std::to_string(jobs) +
        " parallel run(s). Each case's outputs are in `caseN/`.\n";
  out.write("bench.json", report.dump(2) + "\n");
  out.write("bench.md", md);
  std::printf("wrote %s/bench.json and %s/bench.md (%.2f s wall, %d job(s))\n", opt.out_dir.c_str(),
              opt.out_dir.c_str(), wall, jobs);
  return exit_code;
}

}  // namespace ofn::app
