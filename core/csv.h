// The one number writer of ofnsim's text outputs (CSV tables, resolved scenarios, reports):
// the shortest text that reads back to the same double (std::to_chars), so outputs are exact and
// deterministic. Zero is written "0" (never "-0"); non-finite values as nan, inf and -inf.
#pragma once

#include <span>
#include <string>

namespace ofn::core {

/// Appends the shortest round-trip text of `v` to `out`.
void append_number(std::string& out, double v);
/// The shortest round-trip text of `v`.
std::string format_number(double v);
/// Appends `values` as one CSV row: ','-separated, ending in '\n'.
void append_csv_row(std::string& out, std::span<const double> values);

}  // namespace ofn::core
