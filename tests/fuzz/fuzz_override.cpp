// Fuzz target: the `--set KEY=VALUE` syntax (core::apply_override) on a small scenario tree,
// then the contract that a resolved tree written with to_yaml() parses again to the same text
// (scenario.resolved.yaml must repeat a run), checked when OFN_FUZZ_ROUNDTRIP is set.
//
// Input: one assignment per line (at most 16 lines are applied).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "tests/fuzz/fuzz_util.h"

namespace {

constexpr const char* kBase =
    "mission:\n  start: [0, 0, 10]\n  waypoints: [[100, 0, 10], [100, 50, 10 ft]]\n"
    "run: {duration: 20 s, rates: {log: 10 Hz}}\n"
    "events:\n  - {t: 1 s, set: {vehicle.max_speed_horizontal: 2 m/s}}\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ofn::core::ConfigNode root = ofn::core::parse_yaml(kBase, "base.yaml");
  std::size_t pos = 0;
  for (int n = 0; n < 16 && pos < text.size(); ++n) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ofn::fuzz::expect_load_or_config_error([&] { ofn::core::apply_override(root, line); });
  }
  // Round trip (OFN_FUZZ_ROUNDTRIP=1 only: open findings in tests/fuzz/known_failures/): the
  // emitted YAML must load again and emit the same text.
  static const bool round_trip = std::getenv("OFN_FUZZ_ROUNDTRIP") != nullptr;
  if (!round_trip) return 0;
  const std::string once = root.to_yaml();
  try {
    const std::string twice = ofn::core::parse_yaml(once, "resolved.yaml").to_yaml();
    if (twice != once) {
      std::fprintf(stderr, "ofn fuzz: to_yaml round trip differs:\n--- once\n%s--- twice\n%s",
                   once.c_str(), twice.c_str());
      std::abort();
    }
  } catch (const ofn::core::ConfigError& e) {
    std::fprintf(stderr, "ofn fuzz: to_yaml output does not parse: %s\n--- text\n%s", e.what(),
                 once.c_str());
    std::abort();
  }
  return 0;
}
