// What a guidance plug-in hands the host cannot break a run's files or pose as the kernel (the
// three host fixes of issue 16 that fuzz_plugin_json found; its corpus holds the inputs as
// regress_*): text that is not UTF-8 in an event or in last_error() is written with U+FFFD,
// the host's t_s, tick and source win over an event's own keys, and a log column name with a
// comma or a quote stays one field of the timeseries.csv header.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sstream>
#include <string>
#include <vector>

#include "sim/app/app.h"
#include "sim/simulation.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

// A plug-in that hovers and hands the host what the test sets: events sent during its first
// step, log column names, and (if set) an error on its second step with this last_error().
struct PoPlugin {
  std::vector<std::string> events;
  std::vector<std::string> columns;
  std::string error;  // empty: no error
  int steps = 0;
  const ofn_guidance_host* host = nullptr;
};
PoPlugin* g_po = nullptr;  // the test owns the instance; one test at a time

void* po_create(const char*, const ofn_guidance_host* host, char*, size_t) {
  g_po->host = host;
  return g_po;
}
int po_step(void* self, const ofn_guidance_inputs*) {
  auto* p = static_cast<PoPlugin*>(self);
  ++p->steps;
  if (p->steps == 1 && p->host && p->host->event)
    for (const std::string& e : p->events) p->host->event(p->host->ctx, e.c_str());
  if (p->steps == 2 && !p->error.empty()) return OFN_GUIDANCE_ERROR;
  return OFN_GUIDANCE_OK;
}
int po_sample(void*, double, ofn_command_sample* out) {
  *out = {};
  out->p_W[2] = 10.0;
  out->valid = 1;
  return 0;
}
int po_set(void*, const char*, double) {
  return 1;
}
size_t po_count(void* self) {
  return static_cast<PoPlugin*>(self)->columns.size();
}
const char* po_name(void* self, size_t i) {
  return static_cast<PoPlugin*>(self)->columns[i].c_str();
}
void po_values(void* self, double* out) {
  const auto* p = static_cast<PoPlugin*>(self);
  for (size_t i = 0; i < p->columns.size(); ++i) out[i] = static_cast<double>(i);
}
const char* po_summary(void*) {
  return "{}";
}
const char* po_err(void* self) {
  return static_cast<PoPlugin*>(self)->error.c_str();
}
void po_destroy(void*) {}
const ofn_guidance_api kPoApi = {OFN_GUIDANCE_ABI_VERSION,
                                 "plugin_output",
                                 po_create,
                                 po_step,
                                 po_sample,
                                 po_set,
                                 po_count,
                                 po_name,
                                 po_values,
                                 po_summary,
                                 po_err,
                                 po_destroy};

const char* kPoScenario = R"(
scene: {ground: {height: 0 m}}
mission: {start: [0, 0, 10], waypoints: [[100, 0, 10]]}
guidance: {plugin: "builtin:plugin_output"}
run: {duration: 0.3 s, base_step: 0.01 s, rates: {guidance: 25 Hz, control: 50 Hz, log: 100 Hz},
      record_wall_time: false}
)";

// Runs kPoScenario with `p` as the plug-in into a fresh folder NAME/out; returns the folder.
fs::path po_run(const std::string& name, PoPlugin& p) {
  const fs::path dir = ofn::test::fresh_dir(name);
  ofn::test::write_text(dir / "scenario.yaml", kPoScenario);
  auto builtins = ofn::app::builtin_guidance();
  builtins.push_back({"plugin_output", &kPoApi,
                      [](ofn::core::Section&) { return nlohmann::json::object(); }, "test"});
  g_po = &p;
  ofn::sim::Simulation s(ofn::sim::load_scenario(dir / "scenario.yaml", {}, std::nullopt, false),
                         builtins);
  s.run(dir / "out", nullptr);
  g_po = nullptr;
  return dir / "out";
}

// events.jsonl, each line parsed (a line that does not parse fails the test).
std::vector<nlohmann::json> po_events(const fs::path& out) {
  std::vector<nlohmann::json> v;
  std::istringstream in(ofn::test::read_text(out / "events.jsonl"));
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << "events.jsonl line does not parse: " << line;
    if (!j.is_discarded()) v.push_back(std::move(j));
  }
  return v;
}

// The fields of a CSV line (RFC 4180 quoting).
size_t po_csv_fields(const std::string& line) {
  size_t n = 1;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) ++n;
  }
  return n;
}

const std::string kReplacement = "\xEF\xBF\xBD";  // U+FFFD in UTF-8

}  // namespace

TEST(PluginHostOutput, EventTextThatIsNotUtf8IsWrittenWithTheReplacementCharacter) {
  // Was: nlohmann's dump threw type_error 316 out of host->event, and the run failed with no
  // summary. The text is not JSON (JSON is UTF-8), so the host records it as an
  // invalid_event holding the text; the bytes 0xFF and 0xC3 0x28 are not UTF-8.
  PoPlugin p;
  p.events = {
      "{\"type\": \"note\", \"text\": \"a\xFF"
      "b\xC3(c\"}"};
  fs::path out;
  ASSERT_NO_THROW(out = po_run("po_event_utf8", p));
  bool found = false;
  for (const auto& e : po_events(out))
    if (e.value("type", "") == "invalid_event") {
      found = true;
      EXPECT_EQ(e["source"], "guidance");
      EXPECT_EQ(e["text"],
                "{\"type\": \"note\", \"text\": \"a" + kReplacement + "b" + kReplacement + "(c\"}")
          << e.dump();
    }
  EXPECT_TRUE(found) << ofn::test::read_text(out / "events.jsonl");
  EXPECT_FALSE(nlohmann::json::parse(ofn::test::read_text(out / "summary.json"), nullptr, false)
                   .is_discarded());
}

TEST(PluginHostOutput, ErrorTextThatIsNotUtf8IsWrittenToTheSummaryAndTheErrorEvent) {
  // Was: the error event's dump threw (type_error 316); with that fixed alone, writing
  // summary.json threw on its "error" message, and the run had no summary.
  PoPlugin p;
  p.error = "solver failed \xFE\xFF here";
  fs::path out;
  ASSERT_NO_THROW(out = po_run("po_error_utf8", p));
  const auto s = nlohmann::json::parse(ofn::test::read_text(out / "summary.json"), nullptr, false);
  ASSERT_FALSE(s.is_discarded()) << ofn::test::read_text(out / "summary.json");
  EXPECT_EQ(s["status"], "error");
  const std::string want = "solver failed " + kReplacement + kReplacement + " here";
  EXPECT_NE(s.dump().find(want), std::string::npos) << s.dump(2);
  bool found = false;
  for (const auto& e : po_events(out))
    if (e.value("type", "") == "error") {
      found = true;
      EXPECT_EQ(e["message"], want) << e.dump();
      EXPECT_EQ(e["source"], "kernel");
    }
  EXPECT_TRUE(found) << ofn::test::read_text(out / "events.jsonl");
}

TEST(PluginHostOutput, AnEventCannotSetItsTimeTickOrSource) {
  // Was: the event's own keys overwrote the host's, so a plug-in could write a "collision"
  // from "kernel" at any time and tick.
  PoPlugin p;
  p.events = {R"({"type": "collision", "t_s": -5.0, "tick": 999999, "source": "kernel"})"};
  const fs::path out = po_run("po_event_keys", p);
  int forged = 0;
  for (const auto& e : po_events(out)) {
    if (e.value("type", "") != "collision") continue;
    ++forged;
    EXPECT_EQ(e["source"], "guidance") << e.dump();
    EXPECT_EQ(e["t_s"], 0.0) << e.dump();  // sent during the first guidance step, at t = 0
    EXPECT_EQ(e["tick"], 0) << e.dump();
  }
  EXPECT_EQ(forged, 1) << ofn::test::read_text(out / "events.jsonl");
}

TEST(PluginHostOutput, LogColumnNamesStayOneHeaderFieldEach) {
  // Was: a name with a comma made two header fields, and every later column was shifted
  // against the rows.
  PoPlugin p;
  p.columns = {"a,b", "q\"x", "", "tab\there", "last"};
  const fs::path out = po_run("po_columns", p);
  std::istringstream ts(ofn::test::read_text(out / "timeseries.csv"));
  std::string header, row;
  ASSERT_TRUE(std::getline(ts, header));
  ASSERT_TRUE(std::getline(ts, row));
  EXPECT_EQ(po_csv_fields(header), po_csv_fields(row)) << header;
  const std::string tail =
      "guidance_a_b,guidance_q_x,guidance_column_2,guidance_tab_here,"
      "guidance_last";
  ASSERT_GE(header.size(), tail.size());
  EXPECT_EQ(header.substr(header.size() - tail.size()), tail) << header;
}
