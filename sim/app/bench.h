// `ofnsim bench`: the benchmark cases 1-6 (thesis §6.1-6.3, reproduction.md §1) run headless in
// parallel, with a table on stdout and bench.json / bench.md in the output folder.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "guidance/plugin_host.h"

namespace ofn::app {

struct BenchOptions {
  std::vector<int> cases;  ///< empty: all six
  int jobs = 0;            ///< 0: hardware concurrency
  std::string out_dir = "bench-out";
  std::vector<std::string> sets;  ///< --set overrides applied to every case
  std::string vehicle;            ///< override vehicle.model when non-empty
  std::string guidance;           ///< override guidance.plugin when non-empty
  bool images = true;             ///< render an iso still and the figures of every case
  bool force_out = false;         ///< accept a non-empty folder ofnsim did not write
};

/// Published times of the thesis's Table 4 (reproduction.md §1) [s].
struct PublishedCase {
  int number;
  const char* name;
  double baseline_s;  ///< offline time-optimal baseline (Mettler et al.)
  double mpa_rhc_s;   ///< OFN peer planner MPA + RHC
  double intoptoa_s;  ///< INTOPTOA simulation
};
const std::vector<PublishedCase>& published_cases();

/// "1,3,5" -> {1, 3, 5}; empty -> all. Throws core::ConfigError naming --cases on bad input.
std::vector<int> parse_case_list(const std::string& text);

/// Folder holding scenes/ (compile-time source folder, or $OFNSIM_DATA_DIR).
std::string data_dir();

/// Runs the cases; returns the exit status.
int run_bench(const BenchOptions& opt, const std::vector<guidance::BuiltinGuidance>& builtins,
              const std::atomic<int>* interrupt);

}  // namespace ofn::app
