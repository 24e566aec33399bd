#include "core/csv.h"

#include <charconv>
#include <cmath>

namespace ofn::core {

void append_number(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
    return;
  }
  if (v == 0.0) v = 0.0;  // no "-0"
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

std::string format_number(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

void append_csv_row(std::string& out, std::span<const double> values) {
  bool first = true;
  for (double v : values) {
    if (!first) out += ',';
    first = false;
    append_number(out, v);
  }
  out += '\n';
}

}  // namespace ofn::core
