// A small reader for the run's CSV files (timeseries.csv, lidar_hits.csv, guidance/*.csv):
// a header row of column names (with unit suffixes, e.g. "t_s", "x_m"), then rows of values.
// Columns are looked up by name; unknown columns are ignored by the callers. No quoting: fields
// are split at commas and trimmed; empty lines and lines starting with '#' are skipped.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"

namespace ofn::render {

/// Largest CSV file read [bytes].
inline constexpr std::size_t kMaxCsvBytes = std::size_t{2} << 30;

class CsvTable {
 public:
  /// Reads `path`. Fails ("FILE:LINE: ...") if the file cannot be read, has no header, or a row
  /// has a different number of fields than the header.
  core::Status load(const std::filesystem::path& path);
  /// Parses CSV text; `origin` names it in messages.
  core::Status parse(std::string_view text, const std::string& origin);

  const std::vector<std::string>& columns() const { return names_; }
  std::size_t rows() const { return rows_; }
  bool has(std::string_view name) const { return index_of(name) >= 0; }
  /// Index of a column, -1 if absent.
  int index_of(std::string_view name) const;
  /// The raw text of a cell.
  const std::string& cell(std::size_t row, int col) const {
    return cells_[row * names_.size() + col];
  }
  /// A numeric column. Fails if it is absent ("FILE: missing column 'NAME'") or a value is not a
  /// finite number ("FILE: row R column NAME: 'abc' is not a finite number").
  core::Result<std::vector<double>> numbers(std::string_view name) const;
  /// An optional numeric column: nullopt if the column is absent (not a failure), its values if
  /// present; fails only if it is present and a value is not a finite number (as numbers()).
  core::Result<std::optional<std::vector<double>>> numbers_opt(std::string_view name) const;
  /// A text column; nullopt if absent.
  std::optional<std::vector<std::string>> strings(std::string_view name) const;

 private:
  std::string origin_;
  std::vector<std::string> names_;
  std::vector<std::string> cells_;
  std::size_t rows_ = 0;
};

}  // namespace ofn::render
