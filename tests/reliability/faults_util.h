// Helpers of the numerical-guard and faults-in-flight tests: a scenario run in-process through
// `ofnsim run` (app::main_with_args), its summary and events, and an INTOPTOA flight scenario.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "sim/app/app.h"
#include "tests/reliability/reliability_util.h"

namespace ofn::reltest {

using nlohmann::json;

struct RunOutput {
  int exit_code = -1;
  json summary;
  std::vector<json> events;
  std::string timeseries;
  /// Events of `type`.
  std::vector<json> of(const std::string& type) const {
    std::vector<json> v;
    for (const auto& e : events)
      if (e.value("type", "") == type) v.push_back(e);
    return v;
  }
  /// One column of timeseries.csv by its name (empty if absent).
  std::vector<double> column(const std::string& name) const {
    std::istringstream in(timeseries);
    std::string line, cell;
    std::getline(in, line);
    std::istringstream h(line);
    int index = -1;
    for (int i = 0; std::getline(h, cell, ','); ++i)
      if (cell == name) index = i;
    std::vector<double> v;
    if (index < 0) return v;
    while (std::getline(in, line)) {
      std::istringstream row(line);
      for (int i = 0; std::getline(row, cell, ','); ++i)
        if (i == index) v.push_back(std::strtod(cell.c_str(), nullptr));
    }
    return v;
  }
};

/// Writes `yaml` as a scenario and runs it with `ofnsim run ... --quiet` in this process.
inline RunOutput run_scenario(const std::string& name, const std::string& yaml,
                              const std::vector<std::string>& sets = {}) {
  const fs::path dir = fresh_dir("faults_" + name);
  write_text(dir / "scenario.yaml", yaml);
  std::vector<std::string> args = {
      "ofnsim", "run", (dir / "scenario.yaml").string(), "--out", (dir / "out").string(),
      "--quiet"};
  for (const auto& s : sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  RunOutput r;
  r.exit_code = ofn::app::main_with_args(static_cast<int>(argv.size()), argv.data());
  if (fs::exists(dir / "out" / "summary.json"))
    r.summary = json::parse(read_text(dir / "out" / "summary.json"));
  std::istringstream ev(read_text(dir / "out" / "events.jsonl"));
  for (std::string line; std::getline(ev, line);)
    if (!line.empty()) r.events.push_back(json::parse(line));
  r.timeseries = read_text(dir / "out" / "timeseries.csv");
  return r;
}

// INTOPTOA on the point mass with a LIDAR: 80 m along x at 10 m over flat ground, an optional
// wall across the line at x = 40 m, and `extra` appended (events, ...).
inline std::string intoptoa_flight(bool wall, const std::string& extra, double duration_s = 60.0) {
  std::string s = "scene:\n  ground: {height: 0 m}\n";
  if (wall)
    s += "  objects:\n"
         "    - {name: wall, shape: wall, class: wall, from: [40, -30, 0], to: [40, 30, 0], "
         "height: 15 m, thickness: 1 m}\n";
  s += "vehicle: {model: point_mass}\n"
       "sensors: {lidar: {max_range: 40 m}}\n"
       "guidance: {plugin: builtin:intoptoa}\n"
       "mission: {start: [0, 0, 10], waypoints: [[80, 0, 10]], arrival_tolerance: 2 m, "
       "arrival_speed: 1 m/s}\n"
       "run: {duration: " +
       std::to_string(duration_s) + " s, record_wall_time: false, log: {lidar: false}}\n" + extra;
  return s;
}

}  // namespace ofn::reltest
