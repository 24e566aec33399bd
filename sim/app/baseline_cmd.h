// `ofnsim baseline SCENE [--out DIR] [--set K=V]...`: the offline time-optimal baseline of a
// benchmark scene (guidance/baseline/baseline_solver.h), printed, and written as
// DIR/baseline.json and DIR/trajectory.csv.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace ofn::app {

/// Options of `ofnsim baseline`.
struct BaselineOptions {
  std::string scene;
  std::string out_dir;  ///< empty: print only
  std::vector<std::string> sets;
  bool quiet = false;
};

/// Adds the subcommand to `app`; returns it (check ->parsed()).
CLI::App* add_baseline_subcommand(CLI::App& app, BaselineOptions& opt);

/// Runs it. Exit status: 0 solved and the independent check passed, 1 no feasible solution or
/// the check failed (or an output error), 2 bad input (core::ConfigError thrown to the caller).
int run_baseline(const BaselineOptions& opt);

}  // namespace ofn::app
