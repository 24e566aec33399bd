// Helpers shared by the sweep tests: temporary folders, files, spec text, and a CSV reader.
#pragma once

#include "tests/test_tmp.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sim/app/sweep.h"

namespace ofn::test {

/// A per-test folder under the temporary directory, emptied.
inline std::filesystem::path fresh_dir(const std::string& name) {
  return fresh_tmp_dir("sweep_" + name);
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

/// The fast base scenario of the tests (point mass, waypoint guidance, ~0.05 s a run).
inline std::string case1() {
  return std::string(OFN_SOURCE_DIR) + "/scenes/benchmark/case1.yaml";
}

/// The ofnsim executable of this build (children of local sweeps).
inline std::string ofnsim_exe() {
  return std::string(OFN_BINARY_DIR) + "/ofnsim";
}

/// The tests' base scenario, `dir/base.yaml`: case 1 with the point-mass vehicle (the default
/// vehicle is the RMAX model).
inline std::filesystem::path write_base(const std::filesystem::path& dir) {
  const auto p = dir / "base.yaml";
  write_text(p, "scene: " + case1() + "\nvehicle: {model: point_mass}\n");
  return p;
}

/// Writes `dir/spec.yaml` with `base: dir/base.yaml` followed by `body`; returns its path.
inline std::filesystem::path write_spec(const std::filesystem::path& dir, const std::string& body,
                                        const std::string& name = "spec.yaml") {
  const auto p = dir / name;
  write_text(p, "base: " + write_base(dir).string() + "\n" + body);
  return p;
}

/// Parses RFC 4180 CSV (quoted fields, doubled quotes, newlines inside quotes).
inline std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
    } else if (c == '\n') {
      row.push_back(field);
      field.clear();
      rows.push_back(row);
      row.clear();
    } else {
      field += c;
    }
  }
  return rows;
}

/// runs.csv as a list of column -> value maps (one per run); checks every row's width.
inline std::vector<std::map<std::string, std::string>> read_table(
    const std::filesystem::path& out) {
  const auto rows = parse_csv(read_text(out / "runs.csv"));
  std::vector<std::map<std::string, std::string>> t;
  if (rows.empty()) return t;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r].size(), rows[0].size()) << "row " << r;
    std::map<std::string, std::string> m;
    for (std::size_t c = 0; c < rows[0].size() && c < rows[r].size(); ++c)
      m[rows[0][c]] = rows[r][c];
    t.push_back(m);
  }
  return t;
}

/// Options of a quiet local sweep of `spec` into `out` through this build's ofnsim.
inline app::SweepOptions local_options(const std::filesystem::path& spec,
                                       const std::filesystem::path& out, int jobs = 2) {
  app::SweepOptions o;
  o.spec = spec.string();
  o.out_dir = out.string();
  o.jobs = jobs;
  o.quiet = true;
  o.exe = ofnsim_exe();
  return o;
}

}  // namespace ofn::test
