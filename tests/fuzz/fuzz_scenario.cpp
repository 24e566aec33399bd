// Fuzz target: a whole scenario through sim::load_scenario (YAML parsing, extends/include
// composition, `--set` overrides, the run/events sections) and the Simulation constructor (the
// Section reads of the scene, vehicle, sensors and guidance sections). Nothing is run.
//
// Input: leading lines "#set KEY=VALUE" (at most 8) become --set overrides; the whole input
// is the scenario file s.yaml in the scratch folder, next to base.yaml (a small valid scenario
// it may `extends:`) and the links scenes/ and vehicle/ into the repository.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "guidance/waypoint_follower.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

constexpr const char* kBase =
    "scene: {ground: {height: 0}, objects: [{name: b, shape: box, center: [50, 0, 5], "
    "size: [10, 10, 10]}]}\n"
    "mission: {start: [0, 0, 10], waypoints: [[100, 0, 10]]}\n"
    "run: {duration: 20 s}\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  static const fs::path dir = [] {
    const fs::path d = ofn::fuzz::scratch_dir("scenario");
    ofn::fuzz::write_bytes(d / "base.yaml", kBase);
    return d;
  }();
  std::vector<std::string> sets;
  std::size_t pos = 0;
  while (sets.size() < 8 && text.substr(pos, 5) == "#set ") {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    sets.emplace_back(text.substr(pos + 5, end - pos - 5));
    pos = end + 1 > text.size() ? text.size() : end + 1;
  }
  const fs::path file = dir / "s.yaml";
  ofn::fuzz::write_bytes(file, text);
  ofn::fuzz::expect_load_or_config_error([&] {
    ofn::sim::Scenario sc = ofn::sim::load_scenario(file, sets, std::nullopt, false);
    ofn::sim::Simulation sim(std::move(sc), {ofn::guidance::waypoint_guidance_builtin()});
  });
  return 0;
}
