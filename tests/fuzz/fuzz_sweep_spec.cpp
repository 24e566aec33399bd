// Fuzz target: a sweep spec through core::parse_yaml and app::expand_sweep_spec (grid, zip and
// seeded samples, units, ranges, fixed `set` overrides), then the contracts of an accepted spec:
// its plan is written as DIR/plan.json and read back by a resumed sweep (plan_to_json, dump,
// parse, plan_from_json give the same runs; for a plan of more than 4096 runs, its first and
// last 2048), and the first 64 runs' `--set KEY=VALUE` are accepted by core::apply_override
// (else every run of the sweep would fail after the spec was accepted).
//
// Input: the spec file's text, parsed as scratch/sweep.yaml next to base.yaml (a small valid
// scenario, for `base: base.yaml`) and the links scenes/ and vehicle/ into the repository.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "sim/app/sweep.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

constexpr const char* kBase =
    "scene: {ground: {height: 0}}\n"
    "mission: {start: [0, 0, 10], waypoints: [[100, 0, 10]]}\n"
    "run: {duration: 20 s}\n";

// Runs whose overrides are checked (a spec may expand to 100000 runs).
constexpr std::size_t kCheckedRuns = 64;
// Runs of the plan.json round trip: a larger plan is checked on its first and last
// kRoundTripRuns / 2 runs (the last holds each range's and sample's far end). A grid of 91,091
// runs took 9 to 16 s under ASan for the whole round trip, near libFuzzer's -timeout=10 (a
// timeout stops a campaign); each run's entry is written and read on its own, so the runs in
// between repeat what the checked ones show.
constexpr std::size_t kRoundTripRuns = 4096;

// The plan whose plan.json is checked: `plan` itself, or a copy with its first and last runs.
const ofn::app::SweepPlan& round_trip_subset(const ofn::app::SweepPlan& plan,
                                             ofn::app::SweepPlan& storage) {
  if (plan.runs.size() <= kRoundTripRuns) return plan;
  storage.spec_file = plan.spec_file;
  storage.base = plan.base;
  storage.name = plan.name;
  storage.params = plan.params;
  storage.runs.assign(plan.runs.begin(), plan.runs.begin() + kRoundTripRuns / 2);
  storage.runs.insert(storage.runs.end(), plan.runs.end() - kRoundTripRuns / 2, plan.runs.end());
  return storage;
}

[[noreturn]] void contract_failed(const std::string& what) {
  std::fprintf(stderr, "ofn fuzz: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  static const fs::path spec = [] {
    const fs::path d = ofn::fuzz::scratch_dir("sweep_spec");
    ofn::fuzz::write_bytes(d / "base.yaml", kBase);
    return d / "sweep.yaml";
  }();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  ofn::fuzz::expect_load_or_config_error([&] {
    const ofn::core::ConfigNode root = ofn::core::parse_yaml(text, spec.string());
    const ofn::app::SweepPlan full = ofn::app::expand_sweep_spec(root, spec);
    ofn::app::SweepPlan storage;
    const ofn::app::SweepPlan& plan = round_trip_subset(full, storage);
    // plan.json, as written and as read back by `ofnsim sweep` resuming in the folder.
    std::string written;
    try {
      written = ofn::app::plan_to_json(plan).dump(2);
    } catch (const std::exception& e) {
      contract_failed(std::string("plan.json cannot be written: ") + e.what());
    }
    const auto j = nlohmann::ordered_json::parse(written, nullptr, false);
    if (j.is_discarded()) contract_failed("plan.json does not parse:\n" + written);
    ofn::app::SweepPlan back;
    try {
      back = ofn::app::plan_from_json(j, "plan.json");
    } catch (const ofn::core::ConfigError& e) {
      contract_failed(std::string("plan.json is not read back: ") + e.what());
    }
    if (back.runs.size() != plan.runs.size() || back.name != plan.name)
      contract_failed("plan.json read back differs (run count or name)");
    for (std::size_t i = 0; i < plan.runs.size(); ++i)
      if (back.runs[i].id != plan.runs[i].id || back.runs[i].sets != plan.runs[i].sets ||
          back.runs[i].params != plan.runs[i].params)
        contract_failed("plan.json read back differs at run " + plan.runs[i].id);
    // Every override the sweep will pass to `ofnsim run --set`.
    for (std::size_t i = 0; i < plan.runs.size() && i < kCheckedRuns; ++i) {
      ofn::core::ConfigNode tree = ofn::core::ConfigNode::map({});
      for (const std::string& s : plan.runs[i].sets) {
        try {
          ofn::core::apply_override(tree, s);
        } catch (const ofn::core::ConfigError& e) {
          contract_failed("run " + plan.runs[i].id + ": the accepted spec gives the override '" +
                          s + "', which --set rejects: " + e.what());
        }
      }
    }
  });
  return 0;
}
