// Recorded horizon problems (`guidance.intoptoa.record_problems: DIR`): each solve's parameters,
// input, obstacle surface and initial guess (and the SQP's warm-start multipliers and active set
// when it had them) as one small JSON file, so the solvers can be compared offline on the very
// problems a flight posed (bench_solvers, tests/intoptoa/test_corpus.cpp).
//
// File (format "ofnsim-horizon-problem", version 1): {"format", "version", "name", "guess",
// "params": {HorizonParams field by field, SI}, "input": {HorizonInput without the map},
// "map": null | {"type": "grid", "cells", "cell_size", "ground", "leg_angle", "origin_i",
// "origin_j", "heights": [[k, h], ...]} (the obstacle grid's filtered surface; only cells that
// differ from `ground`, k = i * cells + j), "x0": [...], "warm": null | {"lambda": [...],
// "active": [[index, upper], ...]}}. Numbers round-trip exactly, so a loaded problem evaluates
// bit for bit as the recorded one (the grid is rebuilt with ObstacleGrid::restore_filtered).
// Only the obstacle grid (or no map) can be recorded; other HeightMaps are refused.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "guidance/intoptoa/height_map.h"
#include "guidance/intoptoa/horizon_problem.h"
#include "guidance/sqp/sqp_solver.h"

namespace ofn::intoptoa {

/// A loaded problem. `input.map` points into `map` (or is null).
struct RecordedProblem {
  std::string name;   ///< the file's stem
  std::string guess;  ///< where x0 came from: straight, shifted, path, cold_retry
  HorizonParams params;
  HorizonInput input;
  std::shared_ptr<const HeightMap> map;
  std::vector<double> x0;
  bool has_warm = false;
  sqp::SqpWarmStart warm;
};

/// True if `map` can be recorded (null or the obstacle grid).
bool recordable_map(const HeightMap* map);

/// The JSON text of a problem. Throws core::ConfigError if the map cannot be recorded.
std::string problem_to_json(const std::string& name, const std::string& guess,
                            const HorizonParams& params, const HorizonInput& input,
                            const std::vector<double>& x0, const sqp::SqpWarmStart* warm);

/// Reads a problem file. Throws std::runtime_error naming the file on a bad file.
RecordedProblem load_problem(const std::filesystem::path& file);

/// The *.json files of a folder, sorted by name (empty if the folder does not exist).
std::vector<std::filesystem::path> list_problems(const std::filesystem::path& dir);

/// Writes problems into a folder as TAG_sNNNNN.json (atomically, core::AtomicFile). A file that
/// already exists is never overwritten: that record is skipped and counted.
class ProblemRecorder {
 public:
  /// Creates `dir` if needed; throws core::OutputError if it cannot be written.
  ProblemRecorder(std::filesystem::path dir, std::string tag);
  /// Records solve number `solve_index` (a cold retry of the same solve gets suffix "r").
  /// Returns false if skipped (file exists, or the map cannot be recorded).
  bool record(int solve_index, bool retry, const std::string& guess, const HorizonParams& params,
              const HorizonInput& input, const std::vector<double>& x0,
              const sqp::SqpWarmStart* warm);
  int written() const { return written_; }
  int skipped() const { return skipped_; }

 private:
  std::filesystem::path dir_;
  std::string tag_;
  int written_ = 0, skipped_ = 0;
};

}  // namespace ofn::intoptoa
