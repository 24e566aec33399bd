// The study scenarios (scenes/studies/study_*.yaml, docs/studies.md) on the chapter-3 core
// (studies.h): run_study_file reads one, solves its cases and writes result.json and the CSVs.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>

namespace ofn::studies {

/// Runs the study in `file` into `out_dir` (created); returns the summary JSON (also written to
/// out_dir/result.json). Solve times (`solve_ms`, measured CPU) are null unless record_timing,
/// so that result.json can be byte-identical between runs. Throws core::ConfigError for bad
/// input (file, line, key).
nlohmann::json run_study_file(const std::filesystem::path& file,
                              const std::filesystem::path& out_dir, bool record_timing = true);

}  // namespace ofn::studies
