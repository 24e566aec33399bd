// Process-level faults of the ofnsim binary: SIGINT/SIGTERM write an `interrupted` summary;
// kill -9 leaves no file that claims completeness; an unwritable or full output folder gives a
// clear error, exit status 1 and no summary.json.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstring>

#include "tests/reliability/reliability_util.h"

namespace {

using namespace ofn::reltest;
using namespace std::chrono_literals;

// Benchmark case 1 flown on after arrival (point-mass vehicle, whatever the default): about
// 20000 s of simulated time, far longer than any test waits, so the run is always mid-flight
// when it is signalled.
std::vector<std::string> long_run_args(const fs::path& out) {
  return {ofnsim_binary(), source_path("scenes/benchmark/case1.yaml"),
          "--out",         out.string(),
          "--set",         "run.stop_on_arrival=false",
          "--set",         "run.duration=20000 s",
          "--set",         "vehicle.model=point_mass",
          "--quiet"};
}

std::vector<std::string> with_run(std::vector<std::string> a) {
  a.insert(a.begin() + 1, "run");
  return a;
}

// True for the names a run may leave behind without claiming completeness.
bool is_temporary(const std::string& name) {
  return name.size() > 5 && name.front() == '.' && name.ends_with(".tmp");
}

void expect_interrupted_summary(int sig) {
  const fs::path dir = fresh_dir(std::string("signal_") + strsignal(sig));
  const fs::path out = dir / "out";
  Child c(with_run(long_run_args(out)), dir);
  // The step loop has started once the timeseries file is open (the signal handlers are
  // installed before the scenario is loaded).
  ASSERT_TRUE(wait_for_temp_file(out, "timeseries.csv", 60s)) << c.err();
  std::this_thread::sleep_for(300ms);
  ASSERT_TRUE(c.running()) << "the run ended before it was signalled: " << c.err();
  c.signal(sig);
  ASSERT_TRUE(c.wait(60s)) << "ofnsim did not stop within 60 s of the signal";
  EXPECT_TRUE(c.exited()) << "ofnsim was killed by the signal instead of handling it";
  EXPECT_EQ(c.exit_code(), 0) << c.err();
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  const auto s = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(s["status"], "interrupted");
  // What it had: a positive simulated time short of the duration, and the rows up to it.
  const double t = s["sim_time_s"].get<double>();
  EXPECT_GT(t, 0.0);
  EXPECT_LT(t, 20000.0);
  const std::string ts = read_text(out / "timeseries.csv");
  EXPECT_GT(std::count(ts.begin(), ts.end(), '\n'), 2);
  EXPECT_NE(read_text(out / "events.jsonl").find("\"interrupted\""), std::string::npos);
  for (const auto& name : entries(out)) EXPECT_FALSE(is_temporary(name)) << name << " left over";
}

TEST(ProcessFaults, SigintWritesAnInterruptedSummary) {
  expect_interrupted_summary(SIGINT);
}

TEST(ProcessFaults, SigtermWritesAnInterruptedSummary) {
  expect_interrupted_summary(SIGTERM);
}

TEST(ProcessFaults, SighupWritesAnInterruptedSummary) {
  // Issue 16: closing the terminal left .tmp files and no summary.
  expect_interrupted_summary(SIGHUP);
}

TEST(ProcessFaults, Kill9MidRunLeavesNoPartialGuidanceFile) {
  // Issue 16 defect 5: INTOPTOA's grid.csv, global_path.csv, cuboids.csv and grid_snapshots.bin
  // were written under their final names; kill -9 mid-run left them partial.
  const fs::path dir = fresh_dir("kill9_guidance");
  const fs::path out = dir / "out";
  Child c({ofnsim_binary(), "run", source_path("scenes/benchmark/run_case3.yaml"), "--out",
           out.string(), "--set", "guidance.perception.grid.snapshot_binary=true", "--quiet"},
          dir);
  ASSERT_TRUE(wait_for_temp_file(out / "guidance", "grid.csv", 120s)) << c.err();
  // Some guidance steps in, with rows written to the logs.
  ASSERT_TRUE(wait_for_file(out / "guidance" / "cuboids.json", 120s)) << c.err();
  ASSERT_TRUE(c.running()) << c.err();
  c.signal(SIGKILL);
  ASSERT_TRUE(c.wait(30s));
  for (const char* f :
       {"grid.csv", "global_path.csv", "cuboids.csv", "grid_snapshots.bin", "solves.csv"})
    EXPECT_FALSE(fs::exists(out / "guidance" / f)) << f << " left by a killed run";
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  // cuboids.json is placed mid-run (rewritten as the database grows). It was claimed before it
  // was placed, so the killed run's copy is listed and a new run into the folder (a sweep's
  // retry) replaces it; unlisted, it would be refused as a file ofnsim did not write.
  ASSERT_TRUE(fs::exists(out / "guidance" / "cuboids.json"));
  EXPECT_NE(read_text(out / ".ofnsim-manifest.json").find("guidance/cuboids.json"),
            std::string::npos);
  Child again({ofnsim_binary(), "run", source_path("scenes/benchmark/run_case3.yaml"), "--out",
               out.string(), "--set", "run.duration=2 s", "--quiet"},
              dir);
  ASSERT_TRUE(again.wait(120s));
  EXPECT_EQ(again.exit_code(), 0) << again.err();
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

TEST(ProcessFaults, Kill9LeavesNoFileClaimingCompleteness) {
  const fs::path dir = fresh_dir("kill9");
  const fs::path out = dir / "out";
  // A completed run first: its summary must not survive the killed run that follows.
  {
    Child first({ofnsim_binary(), "run", source_path("scenes/benchmark/case1.yaml"), "--out",
                 out.string(), "--quiet"},
                dir);
    ASSERT_TRUE(first.wait(120s));
    ASSERT_EQ(first.exit_code(), 0) << first.err();
    ASSERT_TRUE(fs::exists(out / "summary.json"));
  }
  const fs::path out2 = dir / "out2";
  for (const fs::path& o : {out, out2}) {
    Child c(with_run(long_run_args(o)), dir);
    ASSERT_TRUE(wait_for_temp_file(o, "timeseries.csv", 60s)) << c.err();
    std::this_thread::sleep_for(300ms);
    ASSERT_TRUE(c.running());
    c.signal(SIGKILL);
    ASSERT_TRUE(c.wait(30s));
    EXPECT_TRUE(c.killed_by(SIGKILL));
    EXPECT_FALSE(fs::exists(o / "summary.json")) << o;
  }
  // In a fresh folder, only the resolved scenario (the input, written before the run), the
  // manifest that lists it, and temporary files may exist.
  for (const auto& name : entries(out2))
    EXPECT_TRUE(is_temporary(name) || name == "scenario.resolved.yaml" ||
                name == ".ofnsim-manifest.json")
        << name;
  EXPECT_FALSE(fs::exists(out2 / "timeseries.csv"));
  EXPECT_FALSE(fs::exists(out2 / "events.jsonl"));
}

// Runs case 1 into `out` (with `extra` arguments) and expects exit status 1, an "ofnsim: error:"
// message containing `what`, and no summary.json.
void expect_output_error_with(const fs::path& out, const fs::path& log_dir, const std::string& what,
                              const std::vector<std::string>& extra) {
  std::vector<std::string> args = {
      ofnsim_binary(), "run",        source_path("scenes/benchmark/case1.yaml"),
      "--out",         out.string(), "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  Child c(args, log_dir);
  ASSERT_TRUE(c.wait(120s));
  EXPECT_EQ(c.exit_code(), 1) << c.err();
  const std::string err = c.err();
  EXPECT_NE(err.find("ofnsim: error: "), std::string::npos) << err;
  EXPECT_NE(err.find(what), std::string::npos) << err;
  std::error_code ec;
  EXPECT_FALSE(fs::exists(out / "summary.json", ec));
}

void expect_output_error(const fs::path& out, const fs::path& log_dir, const std::string& what) {
  expect_output_error_with(out, log_dir, what, {});
}

TEST(ProcessFaults, OutputFolderUnderARegularFileIsAClearError) {
  // Works as root too: no permission bit is involved.
  const fs::path dir = fresh_dir("under_file");
  write_text(dir / "file", "a regular file\n");
  expect_output_error(dir / "file" / "out", dir, "cannot create output folder");
}

TEST(ProcessFaults, OutputFolderInProcIsAClearError) {
  // /proc refuses new entries even to root.
  const fs::path dir = fresh_dir("in_proc");
  expect_output_error("/proc/ofn_reliability_out", dir, "/proc/ofn_reliability_out");
}

// A tmpfs mounted at `at` for the life of the object (mount needs CAP_SYS_ADMIN).
class TmpfsMount {
 public:
  TmpfsMount(const fs::path& at, const char* options, unsigned long flags = 0) : at_(at) {
    fs::create_directories(at);
    if (::mount("tmpfs", at.c_str(), "tmpfs", flags, options) == 0)
      ok_ = true;
    else
      error_ = std::strerror(errno);
  }
  ~TmpfsMount() {
    if (ok_) ::umount2(at_.c_str(), MNT_DETACH);
  }
  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }

 private:
  fs::path at_;
  bool ok_ = false;
  std::string error_;
};

TEST(ProcessFaults, ReadOnlyFileSystemIsAClearError) {
  const fs::path dir = fresh_dir("read_only");
  TmpfsMount m(dir / "ro", "size=64k", MS_RDONLY);
  if (!m.ok())
    GTEST_SKIP() << "cannot mount a read-only tmpfs here (" << m.error()
                 << "); needs root with CAP_SYS_ADMIN";
  expect_output_error(dir / "ro", dir, "not writable");
  expect_output_error(dir / "ro" / "sub", dir, "cannot create output folder");
}

TEST(ProcessFaults, FullFileSystemIsAClearError) {
  const fs::path dir = fresh_dir("full_fs");
  TmpfsMount m(dir / "small", "size=64k");
  if (!m.ok())
    GTEST_SKIP() << "cannot mount a 64 KiB tmpfs here (" << m.error()
                 << "); needs root with CAP_SYS_ADMIN";
  // Case 1 logs about 800 rows of ~40 columns: far more than 64 KiB. The timeseries is written in
  // 64 KiB blocks, so the disk fills mid-run, after the step loop has started.
  const fs::path out = dir / "small" / "out";
  expect_output_error(out, dir, "No space left on device");
  for (const auto& name : entries(out))
    EXPECT_TRUE(name == "scenario.resolved.yaml" || name == ".ofnsim-manifest.json")
        << name << " left in a full folder";
}

TEST(ProcessFaults, PlantedSymlinksAreNeverFollowed) {
  // Issue 16 defect 2: the temporary name was predictable (DIR/.NAME.tmp) and opened with
  // fopen("wb"), so a planted symlink there truncated its target. Every predictable name is
  // planted here, old and new style, pointing at a victim file that must stay as it was.
  const fs::path dir = fresh_dir("planted_symlinks");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  write_text(dir / "victim", "precious\n");
  for (const char* f : {"timeseries.csv", "events.jsonl", "summary.json", "scenario.resolved.yaml",
                        ".ofnsim-manifest.json"})
    fs::create_symlink(dir / "victim", out / (std::string(".") + f + ".tmp"));
  Child c({ofnsim_binary(), "run", source_path("scenes/benchmark/case1.yaml"), "--out",
           out.string(), "--force-out", "--set", "run.duration=2 s", "--quiet"},
          dir);
  ASSERT_TRUE(c.wait(120s));
  EXPECT_EQ(c.exit_code(), 0) << c.err();
  EXPECT_EQ(read_text(dir / "victim"), "precious\n");
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  // A symlink at a final name is not replaced either (it is not in the manifest): the run is an
  // output error and the victim is untouched.
  const fs::path out2 = dir / "out2";
  fs::create_directories(out2);
  fs::create_symlink(dir / "victim", out2 / "timeseries.csv");
  expect_output_error_with(out2, dir, "refusing to replace", {"--force-out"});
  EXPECT_EQ(read_text(dir / "victim"), "precious\n");
  EXPECT_TRUE(fs::is_symlink(out2 / "timeseries.csv"));
}

}  // namespace
