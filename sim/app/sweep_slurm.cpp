// `ofnsim sweep --slurm`: the runs as a Slurm array job (the task lists, the sbatch script and
// command line, the submission and, with --wait, the table).
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#include "core/atomic_file.h"
#include "core/output_dir.h"
#include "core/process.h"
#include "core/text.h"
#include "sim/app/app.h"
#include "sim/app/sweep.h"
#include "sim/app/sweep_parts.h"

namespace ofn::app {

namespace fs = std::filesystem;
using namespace sweep_detail;

namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs a program with `args`, capturing its stdout and stderr; polls `tick` every 0.5 s.
template <typename Tick>
int run_program(const std::vector<std::string>& args, std::string* out_text, Tick tick) {
  char tmpl[] = "/tmp/ofnsim_sweep_outXXXXXX";
  const int fd = ::mkstemp(tmpl);
  if (fd < 0) throw core::OutputError("cannot create a temporary file");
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

}  // namespace

namespace sweep_detail {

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
  text = std::string(core::trim(text));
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

}  // namespace sweep_detail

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

}  // namespace ofn::app
