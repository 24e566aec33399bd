#include "sim/render/csv_table.h"
#include "core/read_file.h"
#include "core/text.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace ofn::render {
namespace {

using ofn::core::trim;

void split(std::string_view line, std::vector<std::string>* out) {
  out->clear();
  std::size_t pos = 0;
  while (true) {
    const std::size_t c = line.find(',', pos);
    out->emplace_back(trim(line.substr(pos, c == std::string_view::npos ? line.npos : c - pos)));
    if (c == std::string_view::npos) break;
    pos = c + 1;
  }
}

bool to_double(const std::string& s, double* v) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = b + s.size();
  if (*b == '+') ++b;
  const auto r = std::from_chars(b, e, *v);
  if (r.ec == std::errc() && r.ptr == e) return std::isfinite(*v);
  // from_chars does not take "inf"/"nan": those are rejected as not finite anyway.
  return false;
}

}  // namespace

core::Status CsvTable::load(const std::filesystem::path& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return core::failure(path.string() + ": cannot read (" + ec.message() + ")");
  if (size > kMaxCsvBytes)
    return core::failure(path.string() + ": larger than the CSV limit of 2 GiB");
  if (const core::Status st = core::is_readable_regular_file(path); !st)
    return core::failure(path.string() + ": " + st.what);
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::failure(path.string() + ": cannot open");
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  return parse(text, path.string());
}

core::Status CsvTable::parse(std::string_view text, const std::string& origin) {
  origin_ = origin;
  names_.clear();
  cells_.clear();
  rows_ = 0;
  std::vector<std::string> fields;
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string_view line = text.substr(pos, nl == text.npos ? text.npos : nl - pos);
    pos = nl == text.npos ? text.size() : nl + 1;
    ++line_no;
    line = trim(line);
    if (line.empty() || line.front() == '#') continue;
    split(line, &fields);
    if (names_.empty()) {
      names_ = fields;
      continue;
    }
    if (fields.size() != names_.size())
      return core::failure(origin + ":" + std::to_string(line_no) + ": " +
                           std::to_string(fields.size()) + " fields, the header has " +
                           std::to_string(names_.size()));
    for (auto& f : fields) cells_.push_back(std::move(f));
    ++rows_;
  }
  if (names_.empty()) return core::failure(origin + ": no header row");
  return {};
}

int CsvTable::index_of(std::string_view name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  return -1;
}

core::Result<std::vector<double>> CsvTable::numbers(std::string_view name) const {
  core::Result<std::optional<std::vector<double>>> v = numbers_opt(name);
  if (!v) return core::failure(v.error());
  if (!*v) return core::failure(origin_ + ": missing column '" + std::string(name) + "'");
  return std::move(**v);
}

core::Result<std::optional<std::vector<double>>> CsvTable::numbers_opt(
    std::string_view name) const {
  const int c = index_of(name);
  if (c < 0) return std::optional<std::vector<double>>();
  std::vector<double> out(rows_);
  for (std::size_t r = 0; r < rows_; ++r)
    if (!to_double(cell(r, c), &out[r]))
      return core::failure(origin_ + ": row " + std::to_string(r + 1) + " column " +
                           std::string(name) + ": '" + cell(r, c) + "' is not a finite number");
  return std::optional<std::vector<double>>(std::move(out));
}

std::optional<std::vector<std::string>> CsvTable::strings(std::string_view name) const {
  const int c = index_of(name);
  if (c < 0) return std::nullopt;
  std::vector<std::string> out(rows_);
  for (std::size_t r = 0; r < rows_; ++r) out[r] = cell(r, c);
  return out;
}

}  // namespace ofn::render
