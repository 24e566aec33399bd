// The Slurm path end to end against a real single-node Slurm (Debian's slurmctld, slurmd and
// munge) that this test starts in a temporary folder and stops again: its own munged socket,
// state and spool folders and free ports, so it touches no system configuration. If the
// daemons cannot start here (not installed, not root, ...), the test says why and is skipped.
#include <gtest/gtest.h>

#include <fcntl.h>

#include <netinet/in.h>
#include <pwd.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>

#include <chrono>
#include <cstdlib>
#include <string_view>
#include <thread>

#include "core/process.h"
#include "sim/app/app.h"
#include "sim/app/sweep.h"
#include "sweep_test_support.h"

namespace fs = std::filesystem;
using ofn::test::fresh_dir;
using ofn::test::read_table;
using ofn::test::read_text;
using ofn::test::write_spec;
using ofn::test::write_text;

namespace {

using Clock = std::chrono::steady_clock;

// A free TCP port (bound to 0 and released; a small race with other programs is accepted).
int free_port() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  int port = 0;
  if (::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) == 0)
    port = ntohs(a.sin_port);
  ::close(s);
  return port;
}

// True if `name` is an executable file in a folder of PATH (what `command -v` finds).
bool on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string_view rest = path ? path : "";
  while (true) {
    const std::size_t colon = rest.find(':');
    const std::string dir(rest.substr(0, colon));
    if (::access(((dir.empty() ? std::string(".") : dir) + "/" + name).c_str(), X_OK) == 0)
      return true;
    if (colon == std::string_view::npos) return false;
    rest.remove_prefix(colon + 1);
  }
}

// Runs `argv` (looked up on PATH) and returns its output (stdout and stderr), or why it could
// not start.
std::string output_of(const std::vector<std::string>& argv) {
  ofn::core::ProcessOptions po;
  po.search_path = true;
  std::string out;
  try {
    ofn::core::run_process_capture(argv, out, po);
  } catch (const ofn::core::SpawnError& e) {
    return e.what();
  }
  return out;
}

// Starts `argv` in a session of its own with stdout/stderr in `log`, optionally as user
// `as_user`; returns its pid, or -1 and sets `why` if it could not start.
pid_t start_daemon(const std::vector<std::string>& argv, const fs::path& log, const passwd* as_user,
                   std::string& why) {
  // A new file in the test's own folder, never one that was there.
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) {
    why = "cannot create " + log.string() + ": " + std::strerror(errno);
    return -1;
  }
  ofn::core::ProcessOptions po;
  po.stdout_fd = po.stderr_fd = fd;
  po.new_session = true;
  if (as_user) po.run_as = ofn::core::ProcessIdentity{as_user->pw_uid, as_user->pw_gid};
  pid_t pid = -1;
  try {
    pid = ofn::core::start_process(argv, po);
  } catch (const ofn::core::SpawnError& e) {
    why = e.what();
  }
  ::close(fd);
  return pid;
}

void stop_daemon(pid_t pid) {
  if (pid <= 0) return;
  ::kill(pid, SIGTERM);
  for (int i = 0; i < 100; ++i) {
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
}

std::string tail_of(const fs::path& p, std::size_t n = 600) {
  const std::string s = read_text(p);
  return s.size() > n ? s.substr(s.size() - n) : s;
}

// A single-node Slurm cluster for the length of one test.
class TestCluster {
 public:
  // Starts munged, slurmctld and slurmd; returns "" or why they could not start.
  std::string start() {
    for (const char* b : {"/usr/sbin/munged", "/usr/sbin/slurmctld", "/usr/sbin/slurmd"})
      if (::access(b, X_OK) != 0)
        return std::string(b) +
               " is not installed (apt-get install -y --no-install-recommends slurm-wlm munge)";
    if (!on_path("sbatch")) return "sbatch is not on PATH";
    if (::geteuid() != 0) return "slurmd needs root to start jobs, and this test is not root";
    const passwd* munge = ::getpwnam("munge");
    if (!munge) return "there is no munge user (the munge package makes it)";
    char tmpl[] = "/tmp/ofn_slurm_XXXXXX";
    if (!::mkdtemp(tmpl)) return "cannot make a temporary folder";
    dir_ = tmpl;
    ::chmod(dir_.c_str(), 0755);
    const fs::path md = dir_ / "munge";
    fs::create_directories(md);
    if (::chown(md.c_str(), munge->pw_uid, munge->pw_gid) != 0) return "cannot chown munge folder";
    ::chmod(md.c_str(), 0755);  // munged needs its socket folder executable by all
    socket_ = md / "munge.socket";
    std::string why;
    munged_ = start_daemon({"/usr/sbin/munged", "-F", "--socket=" + socket_.string(),
                            "--pid-file=" + (md / "munged.pid").string(),
                            "--seed-file=" + (md / "munged.seed").string(),
                            "--log-file=" + (md / "munged.log").string()},
                           dir_ / "munged.out", munge, why);
    if (munged_ < 0) return "munged did not start: " + why;
    if (!wait_for([&] { return fs::exists(socket_); }, 10))
      return "munged did not start: " + tail_of(dir_ / "munged.out");

    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    std::string h = host;
    h = h.substr(0, h.find('.'));
    for (const char* d : {"state", "spool", "log"}) fs::create_directories(dir_ / d);
    conf_ = dir_ / "slurm.conf";
    const int ctld_port = free_port(), slurmd_port = free_port();
    write_text(conf_, "ClusterName=ofntest\nSlurmctldHost=" + h +
                          "\nSlurmUser=root\nSlurmctldPort=" + std::to_string(ctld_port) +
                          "\nSlurmdPort=" + std::to_string(slurmd_port) +
                          "\nAuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" +
                          socket_.string() + "\nStateSaveLocation=" + (dir_ / "state").string() +
                          "\nSlurmdSpoolDir=" + (dir_ / "spool").string() +
                          "\nSlurmctldPidFile=" + (dir_ / "slurmctld.pid").string() +
                          "\nSlurmdPidFile=" + (dir_ / "slurmd.pid").string() +
                          "\nSlurmctldLogFile=" + (dir_ / "log/slurmctld.log").string() +
                          "\nSlurmdLogFile=" + (dir_ / "log/slurmd.log").string() +
                          "\nSelectType=select/cons_tres\nProctrackType=proctrack/linuxproc"
                          "\nTaskPlugin=task/none\nJobAcctGatherType=jobacct_gather/none"
                          "\nAccountingStorageType=accounting_storage/none\nMpiDefault=none"
                          "\nReturnToService=2\nMinJobAge=2"
                          "\nSchedulerParameters=batch_sched_delay=0"
                          "\nNodeName=" +
                          h +
                          " CPUs=2 State=UNKNOWN"
                          "\nPartitionName=sweeptest Nodes=" +
                          h + " Default=YES MaxTime=INFINITE State=UP\n");
    ::setenv("SLURM_CONF", conf_.c_str(), 1);
    ctld_ = start_daemon({"/usr/sbin/slurmctld", "-D", "-f", conf_.string()}, dir_ / "ctld.out",
                         nullptr, why);
    if (ctld_ < 0) return "slurmctld did not start: " + why;
    slurmd_ = start_daemon({"/usr/sbin/slurmd", "-D", "-f", conf_.string()}, dir_ / "slurmd.out",
                           nullptr, why);
    if (slurmd_ < 0) return "slurmd did not start: " + why;
    std::string state;
    if (!wait_for(
            [&] {
              state = output_of({"sinfo", "-h", "-o", "%T"});
              return state.find("idle") != std::string::npos;
            },
            30))
      return "slurmctld/slurmd did not reach idle in 30 s (sinfo: " + state +
             "); slurmctld: " + tail_of(dir_ / "log/slurmctld.log") +
             " slurmd: " + tail_of(dir_ / "log/slurmd.log");
    return "";
  }

  ~TestCluster() {
    stop_daemon(slurmd_);
    stop_daemon(ctld_);
    stop_daemon(munged_);
    ::unsetenv("SLURM_CONF");
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }

 private:
  template <typename F>
  static bool wait_for(F ok, int seconds) {
    const auto t0 = Clock::now();
    while (Clock::now() - t0 < std::chrono::seconds(seconds)) {
      if (ok()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return ok();
  }
  fs::path dir_, conf_, socket_;
  pid_t munged_ = -1, ctld_ = -1, slurmd_ = -1;
};

}  // namespace

TEST(SweepSlurm, ArrayJobRunsEveryRunResumesAndCollects) {
  TestCluster cluster;
  const std::string why = cluster.start();
  if (!why.empty()) GTEST_SKIP() << "Slurm test skipped: the daemons cannot start here: " << why;

  const fs::path d = fresh_dir("slurm");
  const fs::path spec = write_spec(d, R"(name: slurm test
parameters:
  - {key: guidance.cruise_speed, values: [3 m/s, 4 m/s, fast, 5 m/s, 6 m/s]}
)");
  // A folder name with a space, a quote and a '%' (a log-pattern character for sbatch): the
  // folders reach sbatch as arguments, not script text (issue 16 defect 4).
  const fs::path out = d / "out dir's %j";
  ofn::app::SweepOptions o = ofn::test::local_options(spec, out);
  o.slurm = true;
  o.wait = true;
  o.array_chunk = 2;
  o.partition = "sweeptest";
  // 5 runs in chunks of 2: 3 array tasks; the bad value fails on bad input (exit 2).
  const auto t0 = Clock::now();
  EXPECT_EQ(ofn::app::run_sweep(o, nullptr), ofn::app::kExitBadInput);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("[ slurm ] 5 runs in 3 array tasks, submitted and waited: %.1f s\n", wall);
  const std::string script = read_text(out / "slurm" / "sub-1.sbatch");
  // The array range, partition and log pattern are on sbatch's command line, not in the script.
  EXPECT_EQ(script.find("#SBATCH --array"), std::string::npos) << script;
  EXPECT_EQ(script.find("#SBATCH --partition"), std::string::npos) << script;
  EXPECT_EQ(read_text(out / "slurm" / "sub-1.tasks"), "0000 0001\n0002 0003\n0004\n");
  for (int task = 0; task < 3; ++task)
    EXPECT_TRUE(fs::exists(out / "slurm" / ("sub-1-task-" + std::to_string(task) + ".log")));
  auto t = read_table(out);
  ASSERT_EQ(t.size(), 5u);
  for (int i : {0, 1, 3, 4}) {
    EXPECT_EQ(t[i].at("state"), "done") << i;
    EXPECT_EQ(t[i].at("status"), "arrived") << i;
  }
  EXPECT_EQ(t[2].at("state"), "failed");
  EXPECT_EQ(t[2].at("exit_code"), "2");
  EXPECT_NE(t[2].at("failure").find("guidance.cruise_speed"), std::string::npos);

  // Resume: a run lost after the job (its summary removed) is the only one submitted again.
  const std::string keep = read_text(out / "runs" / "0001" / "summary.json");
  fs::remove(out / "runs" / "0003" / "summary.json");
  o.array_chunk = 1;
  o.wait = true;
  EXPECT_EQ(ofn::app::run_sweep(o, nullptr), ofn::app::kExitBadInput);
  // The failed run (bad input) and the lost one: two tasks of one run each.
  EXPECT_EQ(read_text(out / "slurm" / "sub-2.tasks"), "0002\n0003\n");
  EXPECT_EQ(read_text(out / "runs" / "0001" / "summary.json"), keep);
  EXPECT_TRUE(ofn::app::summary_complete(out / "runs" / "0003" / "summary.json", nullptr));

  // Without --wait the submission returns at once; --collect aggregates when the job is done.
  fs::remove(out / "runs" / "0004" / "summary.json");
  o.wait = false;
  EXPECT_EQ(ofn::app::run_sweep(o, nullptr), 0);
  ofn::app::SweepOptions c;
  c.collect = true;
  c.out_dir = out.string();
  c.quiet = true;
  int rc = -1;
  const auto t1 = Clock::now();
  while (Clock::now() - t1 < std::chrono::seconds(120)) {
    rc = ofn::app::run_sweep(c, nullptr);
    if (rc != ofn::app::kExitInternal) break;  // 1 while runs are still pending
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  EXPECT_EQ(rc, ofn::app::kExitBadInput);
  t = read_table(out);
  EXPECT_EQ(t[4].at("state"), "done");
  EXPECT_EQ(t[2].at("state"), "failed");
}
