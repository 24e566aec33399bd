#include "tests/modes/run_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "sim/app/app.h"
#include "sim/scenario.h"
#include "sim/simulation.h"

namespace ofn::modes_test {

nlohmann::json fly(const std::string& name, const std::filesystem::path& out,
                   const std::vector<std::string>& sets) {
  const auto scene = std::filesystem::path(OFN_SOURCE_DIR) / "scenes/modes" / (name + ".yaml");
  std::filesystem::remove_all(out);
  std::vector<std::string> s = sets;
  s.push_back("run.record_wall_time=false");
  sim::Simulation sim(sim::load_scenario(scene, s, std::nullopt, false), app::builtin_guidance());
  return sim.run(out, nullptr).summary;
}

std::vector<double> column(const std::filesystem::path& out, const std::string& name) {
  std::ifstream in(out / "timeseries.csv");
  std::string line, cell;
  std::getline(in, line);
  std::stringstream hs(line);
  int idx = -1;
  for (int i = 0; std::getline(hs, cell, ','); ++i) {
    if (cell == name) idx = i;
  }
  EXPECT_GE(idx, 0) << name;
  std::vector<double> v;
  while (idx >= 0 && std::getline(in, line)) {
    std::stringstream ls(line);
    for (int i = 0; std::getline(ls, cell, ','); ++i) {
      if (i == idx) {
        v.push_back(cell.empty() ? std::nan("") : std::stod(cell));
        break;
      }
    }
  }
  return v;
}

std::vector<nlohmann::json> events(const std::filesystem::path& out, const std::string& type) {
  std::ifstream in(out / "events.jsonl");
  std::string line;
  std::vector<nlohmann::json> r;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j.value("type", "") == type) r.push_back(j);
  }
  return r;
}

}  // namespace ofn::modes_test
