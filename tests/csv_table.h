// A CSV file of ofnsim (timeseries.csv, lidar_hits.csv, ...) read by column name, for tests:
// a test names the column it reads, so a new or reordered column cannot shift what it checks.
#pragma once

#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ofn::test {

struct CsvTable {
  std::vector<std::string> header;
  std::map<std::string, std::vector<double>> columns;
  std::size_t rows = 0;

  /// The column `name`; throws std::out_of_range naming it if the file has no such column.
  const std::vector<double>& column(const std::string& name) const {
    const auto it = columns.find(name);
    if (it == columns.end()) throw std::out_of_range("no column '" + name + "' in the CSV file");
    return it->second;
  }
};

/// Reads a numeric CSV file with a header line (empty cells read as NaN).
inline CsvTable read_csv_table(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  CsvTable t;
  std::string line, cell;
  if (!std::getline(in, line)) return t;
  std::stringstream hs(line);
  while (std::getline(hs, cell, ',')) t.header.push_back(cell);
  std::vector<std::vector<double>*> cols;
  for (const auto& h : t.header) cols.push_back(&t.columns[h]);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::size_t c = 0;
    while (c < cols.size()) {
      if (!std::getline(ss, cell, ',')) cell.clear();
      cols[c++]->push_back(cell.empty() ? std::numeric_limits<double>::quiet_NaN()
                                        : std::stod(cell));
    }
    ++t.rows;
  }
  return t;
}

}  // namespace ofn::test
