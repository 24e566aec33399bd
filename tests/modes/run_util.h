// Helpers of the flight-mode end-to-end tests: fly a scenario through the kernel and read its
// outputs back.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ofn::modes_test {

/// Flies scenes/modes/NAME.yaml (with --set style overrides) into a temporary folder; returns
/// summary.json. The folder is `out`.
nlohmann::json fly(const std::string& name, const std::filesystem::path& out,
                   const std::vector<std::string>& sets = {});
/// The column `name` of out/timeseries.csv (NaN for empty cells).
std::vector<double> column(const std::filesystem::path& out, const std::string& name);
/// The events of out/events.jsonl of a type.
std::vector<nlohmann::json> events(const std::filesystem::path& out, const std::string& type);

}  // namespace ofn::modes_test
