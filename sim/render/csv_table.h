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

namespace ofn::render {

/// Largest CSV file read [bytes].
inline constexpr std::size_t kMaxCsvBytes = std::size_t{2} << 30;

class CsvTable {
 public:
  /// Reads `path`. Returns false and sets `error` ("FILE:LINE: ...") if the file cannot be read,
  /// has no header, or a row has a different number of fields than the header.
  bool load(const std::filesystem::path& path, std::string* error);
  /// Parses CSV text; `origin` names it in messages.
  bool parse(std::string_view text, const std::string& origin, std::string* error);

  const std::vector<std::string>& columns() const { return names_; }
  std::size_t rows() const { return rows_; }
  bool has(std::string_view name) const { return index_of(name) >= 0; }
  /// Index of a column, -1 if absent.
  int index_of(std::string_view name) const;
  /// The raw text of a cell.
  const std::string& cell(std::size_t row, int col) const {
    return cells_[row * names_.size() + col];
  }
  /// A numeric column; nullopt and `error` set if absent or a value is not a finite number
  /// ("FILE: row R column NAME: 'abc' is not a number").
  std::optional<std::vector<double>> numbers(std::string_view name, std::string* error) const;
  /// A numeric column, or nullopt (no error) if the column is absent.
  std::optional<std::vector<double>> numbers_opt(std::string_view name, std::string* error,
                                                 bool* bad) const;
  /// A text column; nullopt if absent.
  std::optional<std::vector<std::string>> strings(std::string_view name) const;

 private:
  std::string origin_;
  std::vector<std::string> names_;
  std::vector<std::string> cells_;
  std::size_t rows_ = 0;
};

}  // namespace ofn::render
