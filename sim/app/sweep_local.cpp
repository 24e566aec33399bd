// `ofnsim sweep`: runs as child processes (fork/exec), for the local sweep and for one Slurm
// array task (--worker), resumable from the output folder.
//
// One thread only: the parent forks every child from the calling thread (so PR_SET_PDEATHSIG
// kills the children when the sweep itself dies, even by kill -9) and waits for SIGCHLD with
// sigtimedwait, so it needs neither threads nor a signal handler of its own.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "core/output_dir.h"
#include "core/process.h"
#include "sim/app/app.h"
#include "sim/app/sweep.h"
#include "sim/app/sweep_parts.h"

namespace ofn::app {

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace sweep_detail;

namespace {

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

}  // namespace

namespace sweep_detail {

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

}  // namespace sweep_detail

}  // namespace ofn::app
