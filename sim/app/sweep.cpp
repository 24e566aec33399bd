// `ofnsim sweep`: runs as child processes (fork/exec), resumable from the output folder, the
// table, the progress line, and the Slurm array path. See sweep.h and docs/sweeps.md.
//
// One thread only: the parent forks every child from the calling thread (so PR_SET_PDEATHSIG
// kills the children when the sweep itself dies, even by kill -9) and waits for SIGCHLD with
// sigtimedwait, so it needs neither threads nor a signal handler of its own.
#include "sim/app/sweep.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "core/atomic_file.h"
#include "core/output_dir.h"
#include "core/process.h"
#include "core/read_file.h"
#include "core/text.h"
#include "core/version.h"
#include "sim/app/app.h"

namespace ofn::app {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ojson = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

const char* to_string(SweepRunState s) {
  switch (s) {
    case SweepRunState::kPending:
      return "pending";
    case SweepRunState::kDone:
      return "done";
    case SweepRunState::kFailed:
      return "failed";
  }
  return "pending";
}

namespace {

// The file's text, or "" if it is missing, not a regular file (never waits on a FIFO) or larger
// than `max_bytes`.
std::string read_file(const fs::path& p, std::size_t max_bytes = 64u << 20) {
  return core::read_regular_file(p, max_bytes, nullptr).value_or(std::string());
}

// The last line of a run's log that says what went wrong (ofnsim prints "ofnsim: error: ...").
std::string error_from_log(const fs::path& log) {
  std::string text = read_file(log);
  if (text.size() > 16384) text = text.substr(text.size() - 16384);
  std::vector<std::string> lines;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);)
    if (!l.empty()) lines.push_back(l);
  for (auto it = lines.rbegin(); it != lines.rend(); ++it)
    if (it->rfind("ofnsim: ", 0) == 0) {
      std::string m = it->substr(8);
      if (m.rfind("error: ", 0) == 0) m = m.substr(7);
      return m.substr(0, 1000);
    }
  return lines.empty() ? std::string("no message") : lines.back().substr(0, 1000);
}

// Writes `rel` under `dir` atomically and lists it as the sweep's (core::OutputDir).
void write_owned(const fs::path& dir, const std::string& rel, std::string_view data) {
  core::OutputDir::open(dir, "sweep", core::OutputDir::Foreign::kAllow).write(rel, data);
}

fs::path run_dir(const fs::path& out, const SweepRun& r) {
  return out / "runs" / r.id;
}

// This executable, as an absolute path (also written into sbatch scripts).
std::string self_exe(const SweepOptions& opt) {
  if (!opt.exe.empty()) return fs::absolute(opt.exe).string();
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find this executable (/proc/self/exe): " + ec.message());
  return p.string();
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string fmt_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "-";
  const long t = std::lround(s);
  char b[32];
  if (t >= 3600)
    std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(b, sizeof b, "%ld:%02ld", t / 60, t % 60);
  return b;
}

// ---- Run states and the table -------------------------------------------------------------

// What is known about one run (read from its folder, or learned when its process ended).
struct RunRecord {
  SweepRunState state = SweepRunState::kPending;
  json summary;  // done runs
  json failure;  // failed runs: exit_code, signal, error, attempts
};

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

// ---- Child processes ----------------------------------------------------------------------

// A run's process. The parent keeps SIGCHLD blocked while children run (sigtimedwait).
struct Child {
  pid_t pid = -1;
  std::size_t run = 0;
  int attempt = 1;
  Clock::time_point start;
  // The run's folder and its run.log, written by the child under a temporary name and renamed
  // into place when it has ended (finish_log).
  std::unique_ptr<core::OutputDir> dir;
  std::unique_ptr<core::OutputFile> log;
};

// Starts `exe run BASE --set ... --out DIR --quiet` with stdout and stderr in DIR/run.log.
// `child_mask` is the signal mask the child starts with. The sweep's earlier files in DIR
// (run.log, failure.json) are removed first; the run removes its own.
void spawn_run(const std::string& exe, const SweepPlan& plan, const SweepRun& run,
               const fs::path& dir, const sigset_t& child_mask, Child& c) {
  c.dir = std::make_unique<core::OutputDir>(
      core::OutputDir::open(dir, "sweep", core::OutputDir::Foreign::kRefuse, "sweep run folder"));
  c.dir->remove_previous();
  std::vector<std::string> args = {exe, "run", plan.base.string()};
  for (const auto& s : run.sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  args.insert(args.end(), {"--out", dir.string(), "--quiet"});
  c.log = std::make_unique<core::OutputFile>(c.dir->create("run.log"));
  const int fd = fileno(c.log->stream());
  core::ProcessOptions po;
  po.stdout_fd = fd;
  po.stderr_fd = fd;
  po.signal_mask = &child_mask;
  po.die_with_parent = true;
  try {
    c.pid = core::start_process(args, po);
  } catch (const core::SpawnError& e) {
    c.log.reset();
    throw core::OutputError(std::string("sweep could not start the run program: ") + e.what());
  }
}

// Puts the ended child's run.log in place.
void finish_log(Child& c) {
  if (c.log) c.log->commit();
  c.log.reset();
  c.dir.reset();
}

// How a run's process ended, classified from its wait status and its folder.
struct Outcome {
  RunRecord rec;
  bool retry = false;        // killed by a signal: worth another attempt
  bool interrupted = false;  // wrote an `interrupted` summary (SIGINT/SIGTERM)
};

Outcome classify(int status, const fs::path& dir, int attempt) {
  Outcome o;
  if (summary_complete(dir / "summary.json", &o.rec.summary)) {
    o.rec.state = SweepRunState::kDone;
    return o;
  }
  json fail;
  fail["attempts"] = attempt;
  if (WIFEXITED(status)) {
    const int code = WEXITSTATUS(status);
    fail["exit_code"] = code;
    fail["signal"] = nullptr;
    if (code == 0) {
      const std::string s = read_file(dir / "summary.json");
      const json j = json::parse(s, nullptr, false);
      if (!j.is_discarded() && j.is_object() && j.value("status", "") == "interrupted") {
        o.interrupted = true;
        return o;  // pending: retried on the next invocation
      }
      fail["error"] = "the run exited 0 without a complete summary.json";
    } else {
      fail["error"] = error_from_log(dir / "run.log");
    }
  } else if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    fail["exit_code"] = nullptr;
    fail["signal"] = sig;
    fail["error"] =
        std::string("killed by signal ") + std::to_string(sig) + " (" + ::strsignal(sig) + ")";
    o.retry = true;
  }
  o.rec.state = SweepRunState::kFailed;
  o.rec.failure = fail;
  return o;
}

void write_failure(const fs::path& dir, const json& failure) {
  write_owned(dir, "failure.json", failure.dump(2) + "\n");
}

// Blocks SIGCHLD for the lifetime of the object (restoring the previous mask afterwards).
class ChildSignals {
 public:
  ChildSignals() {
    // SIGCHLD ignored (inherited from a caller) would reap the children before waitpid.
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(SIGCHLD, &dfl, &old_action_);
    sigset_t s;
    sigemptyset(&s);
    sigaddset(&s, SIGCHLD);
    pthread_sigmask(SIG_BLOCK, &s, &old_);
  }
  ~ChildSignals() {
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
    sigaction(SIGCHLD, &old_action_, nullptr);
  }
  ChildSignals(const ChildSignals&) = delete;
  ChildSignals& operator=(const ChildSignals&) = delete;
  const sigset_t& old_mask() const { return old_; }
  // Waits up to `ms` for a SIGCHLD (or any handled signal, e.g. SIGINT).
  void wait(int ms) const {
    sigset_t s;
    sigemptyset(&s);
    sigaddset(&s, SIGCHLD);
    timespec ts{ms / 1000, static_cast<long>(ms % 1000) * 1000000L};
    ::sigtimedwait(&s, nullptr, &ts);
  }

 private:
  sigset_t old_;
  struct sigaction old_action_ {};
};

// The progress line on a terminal.
class Progress {
 public:
  Progress(bool enabled, std::size_t total) : on_(enabled), total_(total), t0_(Clock::now()) {}
  void update(const SweepCounts& c, std::size_t running, std::size_t finished_here, bool force) {
    if (!on_) return;
    const auto now = Clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double el = std::chrono::duration<double>(now - t0_).count();
    const double rate = el > 0 ? finished_here / el : 0.0;
    const std::size_t remaining = total_ - c.done - c.failed;
    char b[256];
    std::snprintf(b, sizeof b,
                  "\r\x1b[Ksweep: %zu/%zu done, %zu failed, %zu remaining (%zu running) | %.2f "
                  "runs/s | ETA %s",
                  c.done, total_, c.failed, remaining, running, rate,
                  rate > 0 ? fmt_duration(remaining / rate).c_str() : "-");
    std::fputs(b, stdout);
    std::fflush(stdout);
    shown_ = true;
  }
  void end() {
    if (on_ && shown_) std::fputs("\n", stdout);
    shown_ = false;
  }

 private:
  bool on_;
  std::size_t total_;
  Clock::time_point t0_, last_{};
  bool shown_ = false;
};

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

// Runs the runs `todo` (indices into plan.runs) with up to `jobs` children at a time, updating
// `recs` and writing failure.json files. `on_change(running, finished)` is called on every
// wake-up, with the number of runs finished (done or failed) so far by this call.
// Returns false if interrupted.
template <typename OnChange>
bool run_children(const SweepPlan& plan, const fs::path& out, const std::string& exe,
                  std::deque<std::size_t> todo, int jobs, int retries,
                  const std::atomic<int>* interrupt, std::vector<RunRecord>& recs,
                  OnChange on_change) {
  ChildSignals sig;
  std::vector<Child> running;
  std::map<std::size_t, int> attempts;
  bool stopping = false;
  std::size_t finished = 0;
  auto interrupted = [&] { return interrupt && interrupt->load() != 0; };
  while (true) {
    if (interrupted() && !stopping) {
      stopping = true;
      for (const auto& c : running) ::kill(c.pid, SIGTERM);
    }
    while (!stopping && static_cast<int>(running.size()) < jobs && !todo.empty()) {
      const std::size_t i = todo.front();
      todo.pop_front();
      Child c;
      c.run = i;
      c.attempt = ++attempts[i];
      c.start = Clock::now();
      spawn_run(exe, plan, plan.runs[i], run_dir(out, plan.runs[i]), sig.old_mask(), c);
      recs[i] = RunRecord{};  // its old failure.json is gone: pending while it runs
      running.push_back(std::move(c));
    }
    on_change(running.size(), finished);
    if (running.empty()) break;
    sig.wait(250);
    for (std::size_t k = 0; k < running.size();) {
      int status = 0;
      const pid_t r = ::waitpid(running[k].pid, &status, WNOHANG);
      if (r == 0 || (r < 0 && errno == EINTR)) {
        ++k;
        continue;
      }
      Child c = std::move(running[k]);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
      finish_log(c);
      const fs::path dir = run_dir(out, plan.runs[c.run]);
      Outcome o = classify(status, dir, c.attempt);
      if (o.retry && !stopping && c.attempt <= retries) {
        todo.push_front(c.run);
        continue;
      }
      if (o.retry && stopping) o.rec = RunRecord{};  // killed while stopping: pending
      if (o.rec.state == SweepRunState::kFailed) write_failure(dir, o.rec.failure);
      if (o.rec.state != SweepRunState::kPending) ++finished;
      recs[c.run] = std::move(o.rec);
    }
  }
  return !stopping;
}

SweepPlan load_plan_file(const fs::path& out) {
  const fs::path p = out / "plan.json";
  const std::string text = read_file(p);
  if (text.empty())
    throw core::ConfigError({p.string(), 0, 0}, "",
                            "no sweep plan here: expected the output folder of `ofnsim sweep`");
  const ojson j = ojson::parse(text, nullptr, false);
  if (j.is_discarded()) throw core::ConfigError({p.string(), 0, 0}, "", "plan.json is not JSON");
  return plan_from_json(j, p.string());
}

// Writes DIR/plan.json, or checks that the one there is the same sweep.
void establish_plan(const SweepPlan& plan, const fs::path& out) {
  core::OutputDir dir = core::OutputDir::open(out, "sweep", core::OutputDir::Foreign::kRefuse);
  const fs::path p = out / "plan.json";
  const ojson j = plan_to_json(plan);
  const std::string text = read_file(p);
  if (!text.empty()) {
    const ojson old = ojson::parse(text, nullptr, false);
    if (!old.is_discarded() && old.contains("runs") && old["runs"] == j["runs"] &&
        old.value("base", "") == j["base"])
      return;
    throw core::ConfigError(
        {plan.spec_file.string(), 0, 0}, "",
        "the output folder " + out.string() +
            " holds another sweep (its plan.json has other runs or another base); expected a "
            "new --out folder, or the spec that made this one");
  }
  dir.write("plan.json", j.dump(1) + "\n");
  dir.make_subdir("runs");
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

// ---- Local sweep ---------------------------------------------------------------------------

int sweep_local(const SweepPlan& plan, const fs::path& out, const SweepOptions& opt,
                const std::atomic<int>* interrupt) {
  const std::string exe = self_exe(opt);
  std::vector<RunRecord> recs = read_records(plan, out);
  std::deque<std::size_t> todo;
  for (std::size_t i = 0; i < recs.size(); ++i)
    if (recs[i].state != SweepRunState::kDone) todo.push_back(i);
  const std::size_t skipped = plan.runs.size() - todo.size();
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs =
      std::max(1, std::min<int>(opt.jobs > 0 ? opt.jobs : hw,
                                static_cast<int>(std::max<std::size_t>(1, todo.size()))));
  const bool tty = !opt.quiet && ::isatty(STDOUT_FILENO);
  Progress progress(tty, plan.runs.size());
  const auto t0 = Clock::now();
  auto last_write = Clock::now();
  std::size_t finished_here = 0;
  write_table(plan, out, recs);
  const bool completed =
      run_children(plan, out, exe, todo, jobs, opt.retries, interrupt, recs,
                   [&](std::size_t running, std::size_t finished) {
                     const SweepCounts c = counts_of(recs);
                     const bool changed = finished != finished_here;
                     if (changed) {
                       finished_here = finished;
                       // The table is rewritten as runs finish, at most every 0.5 s (and at the
                       // end).
                       if (Clock::now() - last_write > std::chrono::milliseconds(500)) {
                         write_table(plan, out, recs);
                         last_write = Clock::now();
                       }
                     }
                     progress.update(c, running, finished_here, changed);
                   });
  const SweepCounts c = write_table(plan, out, recs);
  progress.end();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!opt.quiet) {
    report_failures(plan, recs);
    char extra[160];
    std::snprintf(extra, sizeof extra, " (%zu skipped as done, %zu run in %.2f s with %d job%s)",
                  skipped, finished_here, wall, jobs, jobs == 1 ? "" : "s");
    print_final(plan, out, c, extra);
  }
  if (!completed) {
    std::fprintf(stderr,
                 "sweep: interrupted; finished runs are kept: run the same command again to "
                 "resume\n");
    return kExitInternal;
  }
  return exit_status(c);
}

// ---- Slurm ---------------------------------------------------------------------------------

// Runs a program with `args`, capturing its stdout and stderr; polls `tick` every 0.5 s.
template <typename Tick>
int run_program(const std::vector<std::string>& args, std::string* out_text, Tick tick) {
  char tmpl[] = "/tmp/ofnsim_sweep_outXXXXXX";
  const int fd = ::mkstemp(tmpl);
  if (fd < 0) throw std::runtime_error("cannot create a temporary file");
  ::unlink(tmpl);
  core::ProcessOptions po;
  po.stdout_fd = fd;
  po.stderr_fd = fd;
  po.search_path = true;
  pid_t pid = -1;
  try {
    pid = core::start_process(args, po);
  } catch (const core::SpawnError& e) {
    ::close(fd);
    if (out_text) *out_text = std::string(e.what()) + " (is it installed and on PATH?)";
    return 127;
  }
  int status = 0;
  while (true) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) break;
    tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  std::string text;
  ::lseek(fd, 0, SEEK_SET);
  char buf[4096];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;)
    text.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  if (out_text) *out_text = text;
  return core::exit_code_of(status);
}

std::string trim(const std::string& s) {
  return std::string(core::trim(s));
}

int sweep_slurm(const SweepPlan& plan, const fs::path& out, const SweepOptions& opt,
                const std::atomic<int>* interrupt) {
  const std::string exe = self_exe(opt);
  std::vector<RunRecord> recs = read_records(plan, out);
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < recs.size(); ++i)
    if (recs[i].state != SweepRunState::kDone) todo.push_back(i);
  if (todo.empty()) {
    const SweepCounts c = write_table(plan, out, recs);
    if (!opt.quiet) print_final(plan, out, c, " (nothing to submit)");
    return exit_status(c);
  }
  const std::size_t chunk = static_cast<std::size_t>(std::max(1, opt.array_chunk));
  const std::size_t n_tasks = (todo.size() + chunk - 1) / chunk;
  const fs::path sdir =
      core::OutputDir::open(out, "sweep", core::OutputDir::Foreign::kAllow).make_subdir("slurm");
  core::OutputDir slurm_dir =
      core::OutputDir::open(sdir, "sweep", core::OutputDir::Foreign::kAllow);
  int sub = 1;
  while (fs::exists(sdir / ("sub-" + std::to_string(sub) + ".tasks"))) ++sub;
  const std::string stem = "sub-" + std::to_string(sub);
  std::string tasks;
  for (std::size_t t = 0; t < n_tasks; ++t) {
    for (std::size_t k = t * chunk; k < std::min(todo.size(), (t + 1) * chunk); ++k)
      tasks += (k == t * chunk ? "" : " ") + plan.runs[todo[k]].id;
    tasks += "\n";
  }
  const fs::path task_list = fs::absolute(sdir / (stem + ".tasks"));
  slurm_dir.write(stem + ".tasks", tasks);
  const fs::path script = fs::absolute(sdir / (stem + ".sbatch"));
  {
    core::OutputFile f = slurm_dir.create(stem + ".sbatch");
    f.write(sbatch_script(plan, fs::absolute(out), exe, task_list));
    ::fchmod(fileno(f.stream()), 0755);
    f.commit();
  }

  const std::vector<std::string> args = sbatch_arguments(plan, fs::absolute(out), opt.sbatch,
                                                         script, n_tasks, opt.partition, opt.wait);
  const bool tty = !opt.quiet && ::isatty(STDOUT_FILENO);
  Progress progress(tty, plan.runs.size());
  std::size_t base_done = 0;
  for (const auto& r : recs) base_done += r.state == SweepRunState::kDone;
  std::string text;
  const int rc = run_program(args, &text, [&] {
    if (!tty) return;
    // Progress from the folder: a run is done once its summary.json exists.
    SweepCounts c;
    for (std::size_t i : todo)
      if (fs::exists(run_dir(out, plan.runs[i]) / "summary.json")) ++c.done;
    const std::size_t here = c.done;
    c.done += base_done;
    progress.update(c, 0, here, false);
    (void)interrupt;
  });
  progress.end();
  text = trim(text);
  if (!opt.wait) {
    if (rc != 0) {
      std::fprintf(stderr, "ofnsim: error: sbatch failed (exit %d): %s\n", rc, text.c_str());
      return kExitInternal;
    }
    const std::string job = text.substr(0, text.find(';'));
    if (!opt.quiet)
      std::printf(
          "sweep %s: submitted Slurm job %s: %zu task(s) of up to %zu run(s) (%s); when it has "
          "finished: ofnsim sweep --collect %s\n",
          plan.name.c_str(), job.c_str(), n_tasks, chunk, script.string().c_str(),
          out.string().c_str());
    return kExitOk;
  }
  const std::string job = text.substr(0, text.find_first_of(";\n"));
  recs = read_records(plan, out);
  const SweepCounts c = write_table(plan, out, recs);
  if (!opt.quiet) {
    report_failures(plan, recs);
    print_final(plan, out, c, " (Slurm job " + job + ", " + std::to_string(n_tasks) + " task(s))");
  }
  if (rc != 0 && c.pending > 0)
    std::fprintf(stderr, "ofnsim: error: sbatch --wait exited %d: %s\n", rc, text.c_str());
  return exit_status(c);
}

// An array task: runs its line of the task list, one run after another.
int sweep_worker(const SweepPlan& plan, const fs::path& out, const SweepOptions& opt,
                 const std::atomic<int>* interrupt) {
  int task = opt.task;
  if (task < 0) {
    const char* env = std::getenv("SLURM_ARRAY_TASK_ID");
    if (!env || !*env)
      throw core::ConfigError({"ofnsim sweep --worker", 0, 0}, "--task",
                              "expected --task N or $SLURM_ARRAY_TASK_ID");
    task = std::atoi(env);
  }
  const std::string lines = read_file(opt.worker);
  std::stringstream ss(lines);
  std::string line;
  for (int t = 0; t <= task; ++t)
    if (!std::getline(ss, line))
      throw core::ConfigError({opt.worker, 0, 0}, "--task",
                              "task " + std::to_string(task) + " is not in the task list");
  std::map<std::string, std::size_t> by_id;
  for (std::size_t i = 0; i < plan.runs.size(); ++i) by_id[plan.runs[i].id] = i;
  std::deque<std::size_t> todo;
  std::vector<RunRecord> recs(plan.runs.size());
  std::stringstream ids(line);
  for (std::string id; ids >> id;) {
    auto it = by_id.find(id);
    if (it == by_id.end())
      throw core::ConfigError({opt.worker, task + 1, 0}, "--task", "unknown run id " + id);
    recs[it->second] = read_record(run_dir(out, plan.runs[it->second]));
    if (recs[it->second].state != SweepRunState::kDone) todo.push_back(it->second);
  }
  const std::string exe = self_exe(opt);
  const std::vector<std::size_t> mine(todo.begin(), todo.end());
  const bool ok = run_children(plan, out, exe, todo, 1, opt.retries, interrupt, recs,
                               [](std::size_t, std::size_t) {});
  for (std::size_t i : mine)
    std::printf("run %s: %s\n", plan.runs[i].id.c_str(), to_string(recs[i].state));
  return ok ? kExitOk : kExitInternal;
}

int sweep_collect(const fs::path& out, const SweepOptions& opt) {
  const SweepPlan plan = load_plan_file(out);
  const std::vector<RunRecord> recs = read_records(plan, out);
  const SweepCounts c = write_table(plan, out, recs);
  if (!opt.quiet) {
    report_failures(plan, recs);
    print_final(plan, out, c, "");
  }
  return exit_status(c);
}

}  // namespace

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

std::string sbatch_script(const SweepPlan& plan, const fs::path& out_dir, const std::string& exe,
                          const fs::path& task_list) {
  // Comments carry the user's text only after a check for control characters (a newline there
  // would start a shell line): names and folders are refused with them at load.
  auto comment = [](std::string v) {
    for (char& c : v)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) c = '?';
    return v;
  };
  std::string s = "#!/bin/sh\n";
  s += "# Slurm array job of the ofnsim sweep " + comment(plan.name) +
       ", written and submitted by `ofnsim sweep --slurm`\n";
  s += "# (the job name, array range, working folder, log files and partition are on the sbatch\n";
  s += "# command line; see the sweep's docs). Task i runs the run ids on line i of\n";
  s += "# " + comment(task_list.string()) + ", one `ofnsim run` each, into\n";
  s += "# " + comment((out_dir / "runs").string()) +
       "/ID. Aggregate with `ofnsim sweep --collect`.\n";
  s += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n";
  s += "exec " + shell_quote(exe) + " sweep --out " + shell_quote(out_dir.string()) + " --worker " +
       shell_quote(task_list.string()) + " --task \"${SLURM_ARRAY_TASK_ID}\"\n";
  return s;
}

std::vector<std::string> sbatch_arguments(const SweepPlan& plan, const fs::path& out_dir,
                                          const std::string& sbatch, const fs::path& script,
                                          std::size_t task_count, const std::string& partition,
                                          bool wait) {
  std::string name = plan.name;
  for (char& ch : name)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_') ch = '_';
  // sbatch expands %a, %j, ... in --output; a '%' of the folder's name is written %%.
  std::string log;
  for (const char c : (out_dir / "slurm" / (script.stem().string() + "-task-")).string())
    log += c == '%' ? std::string("%%") : std::string(1, c);
  log += "%a.log";
  std::vector<std::string> a = {sbatch, "--parsable"};
  if (wait) a.push_back("--wait");
  a.push_back("--job-name=ofnsim-" + name);
  a.push_back("--array=0-" + std::to_string(task_count == 0 ? 0 : task_count - 1));
  a.push_back("--chdir=" + out_dir.string());
  a.push_back("--output=" + log);
  if (!partition.empty()) a.push_back("--partition=" + partition);
  a.push_back(script.string());
  return a;
}

int run_sweep(const SweepOptions& opt, const std::atomic<int>* interrupt) {
  const core::SourceLoc cli{"ofnsim sweep", 0, 0};
  if (opt.collect) return sweep_collect(opt.out_dir, opt);
  if (opt.out_dir.empty()) throw core::ConfigError(cli, "--out", "expected --out DIR");
  if (!opt.worker.empty())
    return sweep_worker(load_plan_file(opt.out_dir), opt.out_dir, opt, interrupt);
  if (opt.spec.empty())
    throw core::ConfigError(cli, "SPEC", "expected a sweep spec file (or --collect DIR)");
  const SweepPlan plan = load_sweep_spec(opt.spec);
  const fs::path out = opt.out_dir;
  // Everything that reaches the Slurm script or a table is plain text: no control characters.
  auto check_text = [&](const std::string& what, const std::string& v) {
    for (const char c : v)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
        throw core::ConfigError({what + " " + core::quote_value(v), 0, 0}, what,
                                "expected text without control characters (newline, tab, ...)");
  };
  check_text("--out", opt.out_dir);
  check_text("--partition", opt.partition);
  check_text("--sbatch", opt.sbatch);
  check_text("exe", opt.exe);
  establish_plan(plan, out);
  if (opt.slurm) return sweep_slurm(plan, out, opt, interrupt);
  return sweep_local(plan, out, opt, interrupt);
}

void add_sweep_options(CLI::App& sub, SweepOptions& o) {
  auto* spec = sub.add_option("SPEC", o.spec, "sweep spec YAML (docs/sweeps.md)");
  sub.add_option("--out", o.out_dir,
                 "output folder: plan.json, runs/NNNN/, runs.csv, runs.jsonl (resumable)");
  sub.add_option("--jobs,-j", o.jobs, "parallel runs (default: number of cores)")
      ->check(CLI::Range(1, 1024));
  sub.add_option("--retries", o.retries, "extra attempts for a run killed by a signal (default 1)")
      ->check(CLI::Range(0, 100));
  sub.add_flag("--quiet,-q", o.quiet, "print nothing but errors");
  auto* collect = sub.add_option("--collect", o.out_dir,
                                 "only aggregate the table of an existing output folder DIR");
  sub.add_flag("--slurm", o.slurm, "submit the runs as a Slurm array job");
  sub.add_option("--partition", o.partition, "Slurm partition (default: the cluster's)");
  sub.add_option("--array-chunk", o.array_chunk, "runs per array task (default 1)")
      ->check(CLI::Range(1, 1000000));
  sub.add_flag("--wait", o.wait, "wait for the Slurm job and aggregate the table");
  sub.add_option("--sbatch", o.sbatch, "sbatch program (default: sbatch on PATH)");
  sub.add_option("--worker", o.worker, "internal: run one array task of this task list")->group("");
  sub.add_option("--task", o.task, "internal: array task index (default $SLURM_ARRAY_TASK_ID)")
      ->group("");
  sub.add_option("--exe", o.exe, "internal: the program run for each run (default: this one)")
      ->group("");
  collect->excludes(spec);
  sub.callback([&o, collect] { o.collect = collect->count() > 0; });
}

}  // namespace ofn::app
