// Fuzz target: what a guidance plug-in hands the host, through a short run with an output
// folder: its summary_json() text (GuidanceInstance::summary, into summary.json), the event JSON
// it passes to host->event (into events.jsonl), its log column names (the timeseries.csv
// header) and its last_error() text (the error event and summary when step() fails). The
// plug-in is a builtin ("builtin:fuzz") that returns the input's parts; the scenario is a small
// valid one (no scene objects, no sensors) flown for 0.3 s with the point-mass vehicle (the
// RMAX's trim, controller design and 6-DOF integration took about 55 % of an input's time and
// are not what this target tests: the host's handling of the plug-in's texts is the same for
// every vehicle).
//
// Input: leading lines "#col NAME" (at most 8) are log column names; a leading line
// "#error TEXT" makes the second step() fail with last_error() TEXT. The rest is split at lines
// "--": the first part is the summary JSON, every other part one event JSON (all sent during
// the first step).
//
// Contracts: the run finishes (a ConfigError is an accepted rejection); summary.json parses and
// holds the kernel's keys; every events.jsonl line parses, and each event the plug-in sent is
// there with "source": "guidance" (a plug-in cannot pose as the kernel); the timeseries.csv
// header has as many columns as its rows.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "guidance/plugin_host.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

constexpr const char* kScenario =
    "scene: {ground: {height: 0}}\n"
    "mission: {start: [0, 0, 10], waypoints: [[100, 0, 10]]}\n"
    "vehicle: {model: point_mass}\n"
    "guidance: {plugin: 'builtin:fuzz'}\n"
    "run: {duration: 0.3 s, record_wall_time: false}\n";

// The current input, split (the plug-in reads it: create() gets no input of ours).
struct Parts {
  std::vector<std::string> columns;
  std::optional<std::string> error;
  std::string summary;
  std::vector<std::string> events;
};
Parts g_parts;

struct Instance {
  const ofn_guidance_host* host = nullptr;
  int steps = 0;
};

void* fz_create(const char*, const ofn_guidance_host* host, char*, std::size_t) {
  return new Instance{host, 0};
}
int fz_step(void* self, const ofn_guidance_inputs*) {
  auto* inst = static_cast<Instance*>(self);
  ++inst->steps;
  if (inst->steps == 1 && inst->host && inst->host->event)
    for (const std::string& e : g_parts.events) inst->host->event(inst->host->ctx, e.c_str());
  if (inst->steps == 2 && g_parts.error) return OFN_GUIDANCE_ERROR;
  return OFN_GUIDANCE_OK;
}
int fz_sample(void*, double, ofn_command_sample* out) {
  *out = {};
  out->p_W[2] = 10.0;
  out->valid = 1;
  return 0;
}
int fz_set_runtime(void*, const char*, double) {
  return 1;
}
std::size_t fz_count(void*) {
  return g_parts.columns.size();
}
const char* fz_name(void*, std::size_t i) {
  return g_parts.columns[i].c_str();
}
void fz_values(void*, double* out) {
  for (std::size_t i = 0; i < g_parts.columns.size(); ++i) out[i] = static_cast<double>(i);
}
const char* fz_summary(void*) {
  return g_parts.summary.c_str();
}
const char* fz_last_error(void*) {
  return g_parts.error ? g_parts.error->c_str() : "";
}
void fz_destroy(void* self) {
  delete static_cast<Instance*>(self);
}

const ofn_guidance_api kFuzzApi = {OFN_GUIDANCE_ABI_VERSION,
                                   "fuzz",
                                   fz_create,
                                   fz_step,
                                   fz_sample,
                                   fz_set_runtime,
                                   fz_count,
                                   fz_name,
                                   fz_values,
                                   fz_summary,
                                   fz_last_error,
                                   fz_destroy};

Parts split(std::string_view text) {
  Parts p;
  std::size_t pos = 0;
  auto line_at = [&](std::size_t at) {
    std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    return std::pair{text.substr(at, end - at), end + 1 > text.size() ? text.size() : end + 1};
  };
  while (pos < text.size()) {
    const auto [line, next] = line_at(pos);
    if (line.substr(0, 5) == "#col " && p.columns.size() < 8) {
      p.columns.emplace_back(line.substr(5));
    } else if (line.substr(0, 7) == "#error " && !p.error) {
      p.error = std::string(line.substr(7));
    } else {
      break;
    }
    pos = next;
  }
  std::vector<std::string> chunks(1);
  while (pos < text.size()) {
    const auto [line, next] = line_at(pos);
    if (line == "--") {
      chunks.emplace_back();
    } else {
      chunks.back().append(line);
      if (next > pos + line.size()) chunks.back() += '\n';
    }
    pos = next;
  }
  p.summary = chunks.front();
  p.events.assign(chunks.begin() + 1, chunks.end());
  return p;
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

[[noreturn]] void contract_failed(const std::string& what) {
  std::fprintf(stderr, "ofn fuzz: %s\n", what.c_str());
  std::abort();
}

// Fields of a CSV line (RFC 4180 quoting).
std::size_t csv_fields(std::string_view line) {
  std::size_t n = 1;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) ++n;
  }
  return n;
}

void check_outputs(const std::filesystem::path& out) {
  using nlohmann::json;
  const json s = json::parse(read_text(out / "summary.json"), nullptr, false);
  if (s.is_discarded() || !s.is_object()) contract_failed("summary.json does not parse");
  for (const char* k : {"status", "sim_time_s", "scenario_sha256"})
    if (!s.contains(k)) contract_failed(std::string("summary.json lacks the kernel's key ") + k);
  std::istringstream events(read_text(out / "events.jsonl"));
  std::size_t from_guidance = 0;
  for (std::string line; std::getline(events, line);) {
    const json e = json::parse(line, nullptr, false);
    if (e.is_discarded() || !e.is_object())
      contract_failed("events.jsonl line does not parse: " + line);
    if (!e.contains("t_s") || !e["t_s"].is_number())
      contract_failed("events.jsonl line without a numeric t_s: " + line);
    if (e.value("source", "") == "guidance") ++from_guidance;
  }
  if (from_guidance < g_parts.events.size())
    contract_failed("events.jsonl: " + std::to_string(from_guidance) +
                    " events with source guidance, the plug-in sent " +
                    std::to_string(g_parts.events.size()));
  std::istringstream ts(read_text(out / "timeseries.csv"));
  std::string header, row;
  std::getline(ts, header);
  if (std::getline(ts, row) && csv_fields(header) != csv_fields(row))
    contract_failed("timeseries.csv: the header has " + std::to_string(csv_fields(header)) +
                    " columns, a row " + std::to_string(csv_fields(row)) + ":\n" + header);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  static const fs::path dir = [] {
    const fs::path d = ofn::fuzz::scratch_dir("plugin_json");
    ofn::fuzz::write_bytes(d / "s.yaml", kScenario);
    return d;
  }();
  static const std::vector<ofn::guidance::BuiltinGuidance> builtins = {
      {"fuzz", &kFuzzApi, [](ofn::core::Section&) { return nlohmann::json::object(); },
       "fuzz target's plug-in"}};
  g_parts = split(std::string_view(reinterpret_cast<const char*>(data), size));
  const fs::path out = dir / "out";
  bool finished = false;
  ofn::fuzz::expect_load_or_config_error([&] {
    ofn::sim::Scenario sc = ofn::sim::load_scenario(dir / "s.yaml", {}, std::nullopt, false);
    ofn::sim::Simulation sim(std::move(sc), builtins);
    sim.run(out, nullptr, true);
    finished = true;
  });
  if (finished) check_outputs(out);
  return 0;
}
