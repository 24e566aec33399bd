// `ofnsim sweep`: run states read from the output folder and the table of every run's
// parameters and summary (DIR/runs.csv, DIR/runs.jsonl), with the final report.
#include <cstdio>
#include <map>
#include <utility>

#include "core/output_dir.h"
#include "sim/app/app.h"
#include "sim/app/sweep.h"
#include "sim/app/sweep_parts.h"

namespace ofn::app {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ojson = nlohmann::ordered_json;
using namespace sweep_detail;

namespace {

void flatten(const json& j, const std::string& prefix,
             std::vector<std::pair<std::string, json>>& out) {
  if (j.is_object() && !j.empty()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
    return;
  }
  out.emplace_back(prefix, j);
}

std::string csv_field(const json& v) {
  std::string s;
  if (v.is_null()) return "";
  if (v.is_string())
    s = v.get<std::string>();
  else
    s = v.dump();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

namespace sweep_detail {

RunRecord read_record(const fs::path& dir) {
  RunRecord r;
  if (summary_complete(dir / "summary.json", &r.summary)) {
    r.state = SweepRunState::kDone;
    return r;
  }
  r.summary = nullptr;
  const std::string f = read_file(dir / "failure.json");
  if (!f.empty()) {
    json j = json::parse(f, nullptr, false);
    if (!j.is_discarded() && j.is_object()) {
      r.state = SweepRunState::kFailed;
      r.failure = std::move(j);
    }
  }
  return r;
}

// Writes runs.csv and runs.jsonl from the records (atomically, each file whole or not at all).
SweepCounts write_table(const SweepPlan& plan, const fs::path& out,
                        const std::vector<RunRecord>& recs) {
  SweepCounts c;
  std::vector<std::string> sum_cols;
  std::map<std::string, bool> seen;
  std::vector<std::vector<std::pair<std::string, json>>> flat(recs.size());
  for (std::size_t i = 0; i < recs.size(); ++i) {
    if (recs[i].state == SweepRunState::kDone) flatten(recs[i].summary, "", flat[i]);
    for (const auto& [k, v] : flat[i])
      if (!seen[k]) {
        seen[k] = true;
        sum_cols.push_back(k);
      }
  }
  std::string csv = "run,state,exit_code,failure";
  for (const auto& p : plan.params) csv += "," + csv_field(p.column);
  for (const auto& k : sum_cols) csv += "," + csv_field(k);
  csv += "\n";
  std::string jsonl;
  for (std::size_t i = 0; i < recs.size(); ++i) {
    const RunRecord& r = recs[i];
    const SweepRun& run = plan.runs[i];
    json exit_code = nullptr, failure = nullptr;
    if (r.state == SweepRunState::kDone) {
      ++c.done;
      exit_code = 0;
    } else if (r.state == SweepRunState::kFailed) {
      ++c.failed;
      exit_code = r.failure.value("exit_code", json(nullptr));
      failure = r.failure.value("error", json("failed"));
      if (exit_code == json(kExitBadInput)) ++c.failed_bad_input;
    } else {
      ++c.pending;
    }
    csv +=
        run.id + "," + to_string(r.state) + "," + csv_field(exit_code) + "," + csv_field(failure);
    for (const auto& p : plan.params) csv += "," + csv_field(run.params.value(p.column, ojson()));
    std::map<std::string, const json*> row;
    for (const auto& [k, v] : flat[i]) row[k] = &v;
    for (const auto& k : sum_cols) {
      auto it = row.find(k);
      csv += "," + (it == row.end() ? std::string() : csv_field(*it->second));
    }
    csv += "\n";
    ojson line;
    line["run"] = run.id;
    line["state"] = to_string(r.state);
    line["exit_code"] = exit_code;
    line["failure"] = failure;
    line["params"] = run.params;
    line["summary"] = r.state == SweepRunState::kDone ? ojson(r.summary) : ojson(nullptr);
    jsonl += line.dump() + "\n";
  }
  core::OutputDir dir = core::OutputDir::open(out, "sweep", core::OutputDir::Foreign::kAllow);
  dir.write("runs.csv", csv);
  dir.write("runs.jsonl", jsonl);
  return c;
}

// 1 while runs are pending, else 2 if a run failed on bad input, 1 on another failure, else 0.
int exit_status(const SweepCounts& c) {
  if (c.pending > 0) return kExitInternal;
  if (c.failed_bad_input > 0) return kExitBadInput;
  if (c.failed > 0) return kExitInternal;
  return kExitOk;
}

SweepCounts counts_of(const std::vector<RunRecord>& recs) {
  SweepCounts c;
  for (const auto& r : recs) {
    if (r.state == SweepRunState::kDone) ++c.done;
    if (r.state == SweepRunState::kFailed) {
      ++c.failed;
      if (r.failure.value("exit_code", json(nullptr)) == json(kExitBadInput)) ++c.failed_bad_input;
    }
    if (r.state == SweepRunState::kPending) ++c.pending;
  }
  return c;
}

std::vector<RunRecord> read_records(const SweepPlan& plan, const fs::path& out) {
  std::vector<RunRecord> recs;
  recs.reserve(plan.runs.size());
  for (const auto& r : plan.runs) recs.push_back(read_record(run_dir(out, r)));
  return recs;
}

void report_failures(const SweepPlan& plan, const std::vector<RunRecord>& recs) {
  std::size_t shown = 0, failed = 0;
  for (std::size_t i = 0; i < recs.size(); ++i) {
    if (recs[i].state != SweepRunState::kFailed) continue;
    if (++failed > 10) continue;
    ++shown;
    std::fprintf(stderr, "sweep: run %s failed: %s\n", plan.runs[i].id.c_str(),
                 recs[i].failure.value("error", std::string("failed")).c_str());
  }
  if (failed > shown) std::fprintf(stderr, "sweep: ... and %zu more failed runs\n", failed - shown);
}

void print_final(const SweepPlan& plan, const fs::path& out, const SweepCounts& c,
                 const std::string& extra) {
  std::printf("sweep %s: %zu runs: %zu done, %zu failed, %zu pending%s; table %s\n",
              plan.name.c_str(), plan.runs.size(), c.done, c.failed, c.pending, extra.c_str(),
              (out / "runs.csv").string().c_str());
  std::fflush(stdout);
}

}  // namespace sweep_detail

bool summary_complete(const fs::path& summary_path, json* summary) {
  const std::string text = read_file(summary_path);
  if (text.empty()) return false;
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("status") || !j["status"].is_string())
    return false;
  const std::string s = j["status"].get<std::string>();
  if (s != "arrived" && s != "collision" && s != "timeout" && s != "error") return false;
  if (summary) *summary = std::move(j);
  return true;
}

SweepCounts write_sweep_table(const SweepPlan& plan, const fs::path& out_dir) {
  return write_table(plan, out_dir, read_records(plan, out_dir));
}

}  // namespace ofn::app
