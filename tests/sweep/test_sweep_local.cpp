// Local sweeps end to end: every run is a child `ofnsim run` of this build (benchmark case 1,
// point mass, ~0.05 s a run). Resume after kill -9, failed runs in the table, re-invocation.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "core/process.h"
#include "sim/app/app.h"
#include "sim/app/sweep.h"
#include "sweep_test_support.h"

namespace fs = std::filesystem;
using ofn::app::run_sweep;
using ofn::test::fresh_dir;
using ofn::test::local_options;
using ofn::test::read_table;
using ofn::test::read_text;
using ofn::test::write_spec;

namespace {

// Number of runs in `out` with a complete summary.
std::size_t count_done(const fs::path& out) {
  std::size_t n = 0;
  std::error_code ec;
  if (!fs::exists(out / "runs")) return 0;
  for (const auto& e : fs::directory_iterator(out / "runs", ec))
    n += ofn::app::summary_complete(e.path() / "summary.json", nullptr);
  return n;
}

// Pids of processes whose command line mentions `needle` (other than this one).
std::vector<int> processes_mentioning(const std::string& needle) {
  std::vector<int> pids;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || !std::isdigit(static_cast<unsigned char>(name[0]))) continue;
    std::string cmd = read_text(e.path() / "cmdline");
    for (char& c : cmd)
      if (c == '\0') c = ' ';
    if (cmd.find(needle) != std::string::npos && std::stoi(name) != ::getpid())
      pids.push_back(std::stoi(name));
  }
  return pids;
}

}  // namespace

TEST(SweepLocal, RunsEveryCombinationWithItsResolvedScenarioAndWritesTheTable) {
  const fs::path d = fresh_dir("local_grid");
  const fs::path spec = write_spec(d, R"(name: speeds
parameters:
  - {key: guidance.cruise_speed, values: [2 m/s, 3 m/s, 4 m/s]}
)");
  const fs::path out = d / "out";
  ASSERT_EQ(run_sweep(local_options(spec, out), nullptr), 0);
  const auto t = read_table(out);
  ASSERT_EQ(t.size(), 3u);
  double last_time = 1e9;
  for (std::size_t i = 0; i < 3; ++i) {
    const fs::path rd = out / "runs" / ("000" + std::to_string(i));
    EXPECT_EQ(t[i].at("run"), "000" + std::to_string(i));
    EXPECT_EQ(t[i].at("state"), "done");
    EXPECT_EQ(t[i].at("exit_code"), "0");
    EXPECT_EQ(t[i].at("status"), "arrived");
    EXPECT_DOUBLE_EQ(std::stod(t[i].at("guidance.cruise_speed_mps")), 2.0 + i);
    // The run's own resolved scenario holds the override.
    const std::string resolved = read_text(rd / "scenario.resolved.yaml");
    EXPECT_NE(resolved.find("cruise_speed: " + std::to_string(2 + i) + " m/s"), std::string::npos)
        << resolved.substr(0, 2000);
    // Faster cruise, shorter out-and-back (330 ft twice at 2-4 m/s: 100-25 s plus turns).
    const double tg = std::stod(t[i].at("time_to_goal_s"));
    EXPECT_LT(tg, last_time);
    EXPECT_GT(tg, 2 * 100.584 / (2.0 + i));
    last_time = tg;
  }
  // runs.jsonl has the same runs with nested summaries.
  std::stringstream js(read_text(out / "runs.jsonl"));
  std::size_t lines = 0;
  for (std::string l; std::getline(js, l); ++lines) {
    const auto j = nlohmann::json::parse(l);
    EXPECT_EQ(j["state"], "done");
    EXPECT_EQ(j["summary"]["status"], "arrived");
    EXPECT_TRUE(j["params"].contains("guidance.cruise_speed_mps"));
  }
  EXPECT_EQ(lines, 3u);

  // A second invocation skips every finished run: the summaries are untouched.
  const std::string before = read_text(out / "runs" / "0001" / "summary.json");
  const auto mtime = fs::last_write_time(out / "runs" / "0001" / "summary.json");
  ASSERT_EQ(run_sweep(local_options(spec, out), nullptr), 0);
  EXPECT_EQ(read_text(out / "runs" / "0001" / "summary.json"), before);
  EXPECT_EQ(fs::last_write_time(out / "runs" / "0001" / "summary.json"), mtime);

  // Another spec into the same folder is refused (exit 2 from the CLI).
  const fs::path other = write_spec(d, R"(parameters:
  - {key: guidance.cruise_speed, values: [5 m/s]}
)",
                                    "other.yaml");
  EXPECT_THROW(run_sweep(local_options(other, out), nullptr), ofn::core::ConfigError);
}

TEST(SweepLocal, AFailingRunIsInTheTableWithItsErrorAndTheOthersComplete) {
  const fs::path d = fresh_dir("local_fail");
  const fs::path spec = write_spec(d, R"(parameters:
  - {key: guidance.cruise_speed, values: [3 m/s, fast, 5 m/s]}
)");
  const fs::path out = d / "out";
  // A run that failed on bad input makes the sweep exit 2, after every other run finished.
  EXPECT_EQ(run_sweep(local_options(spec, out), nullptr), ofn::app::kExitBadInput);
  const auto t = read_table(out);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].at("state"), "done");
  EXPECT_EQ(t[2].at("state"), "done");
  EXPECT_EQ(t[1].at("state"), "failed");
  EXPECT_EQ(t[1].at("exit_code"), "2");
  EXPECT_EQ(t[1].at("guidance.cruise_speed_mps"), "fast");  // the column of the listed values
  // The message of `ofnsim run` itself: origin, key and what was expected.
  const std::string& f = t[1].at("failure");
  EXPECT_NE(f.find("guidance.cruise_speed"), std::string::npos) << f;
  EXPECT_NE(f.find("fast"), std::string::npos) << f;
  EXPECT_NE(f.find("expected a number"), std::string::npos) << f;
  EXPECT_TRUE(t[1].at("status").empty());
  EXPECT_TRUE(fs::exists(out / "runs" / "0001" / "failure.json"));
  // Collect gives the same table and the same status.
  ofn::app::SweepOptions c;
  c.collect = true;
  c.out_dir = out.string();
  c.quiet = true;
  EXPECT_EQ(run_sweep(c, nullptr), ofn::app::kExitBadInput);
  EXPECT_EQ(read_table(out), t);
}

TEST(SweepLocal, InterruptedAndKilledRunsAreRetriedAndFinishedOnesKept) {
  const fs::path d = fresh_dir("local_retry");
  const fs::path spec = write_spec(d, R"(parameters:
  - {key: run.seed, range: {start: 1, stop: 4, step: 1}}
)");
  const fs::path out = d / "out";
  ASSERT_EQ(run_sweep(local_options(spec, out), nullptr), 0);
  // Run 0001 as if interrupted (SIGTERM writes status interrupted), run 0002 as if killed
  // before its summary (a temporary file left behind).
  const fs::path r1 = out / "runs" / "0001" / "summary.json";
  const fs::path r2 = out / "runs" / "0002" / "summary.json";
  ofn::test::write_text(r1, R"({"status": "interrupted"})");
  fs::rename(r2, out / "runs" / "0002" / ".summary.json.tmp");
  const std::string keep0 = read_text(out / "runs" / "0000" / "summary.json");
  const std::string keep3 = read_text(out / "runs" / "0003" / "summary.json");
  {
    const auto t = read_table(out);  // the table from before, all done
    EXPECT_EQ(t[1].at("state"), "done");
  }
  ofn::app::SweepOptions c;
  c.collect = true;
  c.out_dir = out.string();
  c.quiet = true;
  EXPECT_EQ(run_sweep(c, nullptr), ofn::app::kExitInternal);  // two pending
  {
    const auto t = read_table(out);
    EXPECT_EQ(t[1].at("state"), "pending");
    EXPECT_EQ(t[2].at("state"), "pending");
  }
  ASSERT_EQ(run_sweep(local_options(spec, out), nullptr), 0);
  EXPECT_TRUE(ofn::app::summary_complete(r1, nullptr));
  EXPECT_TRUE(ofn::app::summary_complete(r2, nullptr));
  EXPECT_EQ(read_text(out / "runs" / "0000" / "summary.json"), keep0);
  EXPECT_EQ(read_text(out / "runs" / "0003" / "summary.json"), keep3);
  for (const auto& row : read_table(out)) EXPECT_EQ(row.at("state"), "done");
}

// kill -9 of the sweep mid-way: the runs it had finished stay finished (byte for byte: they are
// not run again, since wall_time_s would differ), its running children die with it
// (PR_SET_PDEATHSIG), and the next invocation completes the rest.
TEST(SweepLocal, KillNineMidwayLosesNoFinishedRunAndResumeCompletesTheRest) {
  const fs::path d = fresh_dir("local_kill9");
  const int n_runs = 60;
  const fs::path spec = write_spec(d, "parameters:\n  - {key: run.seed, range: {start: 1, stop: " +
                                          std::to_string(n_runs) + ", step: 1}}\n");
  const fs::path out = d / "out";
  const pid_t pid = ofn::core::start_process({ofn::test::ofnsim_exe(), "sweep", spec.string(),
                                              "--out", out.string(), "--jobs", "2", "--quiet"});
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t done = 0;
  while ((done = count_done(out)) < 4 &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_GE(done, 4u) << "the sweep did not finish 4 runs in 120 s";

  // Its children are gone within a second (they get SIGKILL when their parent dies).
  std::vector<int> left;
  for (int i = 0; i < 100; ++i) {
    left = processes_mentioning(out.string() + "/runs/");
    if (left.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(left.empty()) << left.size() << " run process(es) outlived the killed sweep";

  std::map<std::string, std::string> finished;
  for (const auto& e : fs::directory_iterator(out / "runs"))
    if (ofn::app::summary_complete(e.path() / "summary.json", nullptr))
      finished[e.path().filename().string()] = read_text(e.path() / "summary.json");
  ASSERT_GE(finished.size(), 4u);
  ASSERT_LT(finished.size(), static_cast<std::size_t>(n_runs))
      << "every run finished before the kill: the test proves nothing";

  ASSERT_EQ(run_sweep(local_options(spec, out), nullptr), 0);
  for (const auto& [id, text] : finished)
    EXPECT_EQ(read_text(out / "runs" / id / "summary.json"), text) << "run " << id << " re-ran";
  const auto t = read_table(out);
  ASSERT_EQ(t.size(), static_cast<std::size_t>(n_runs));
  for (int i = 0; i < n_runs; ++i) {
    EXPECT_EQ(t[i].at("state"), "done") << i;
    EXPECT_EQ(std::stoi(t[i].at("run.seed")), i + 1);
    EXPECT_EQ(std::stoi(t[i].at("seed")), i + 1);  // the run used its own seed
  }
}

TEST(SweepLocal, TheCliRunsASweepAndCollectsAndRejectsABadSpecWithExitTwo) {
  const fs::path d = fresh_dir("local_cli");
  const fs::path spec = write_spec(d, R"(parameters:
  - {key: guidance.cruise_speed, values: [3 m/s, 4 m/s]}
)");
  const fs::path out = d / "out";
  auto cli = [](std::vector<std::string> args) {
    args.insert(args.begin(), "ofnsim");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    testing::internal::CaptureStdout();
    testing::internal::CaptureStderr();
    const int rc = ofn::app::main_with_args(static_cast<int>(argv.size()), argv.data());
    const std::string o = testing::internal::GetCapturedStdout();
    const std::string e = testing::internal::GetCapturedStderr();
    return std::make_tuple(rc, o, e);
  };
  auto [rc, o, e] = cli({"sweep", spec.string(), "--out", out.string(), "--jobs", "2", "--exe",
                         ofn::test::ofnsim_exe()});
  EXPECT_EQ(rc, 0) << e;
  // Not a terminal: no progress line, one final line.
  EXPECT_EQ(o.find('\r'), std::string::npos);
  EXPECT_NE(o.find("2 runs: 2 done, 0 failed, 0 pending"), std::string::npos) << o;
  std::tie(rc, o, e) = cli({"sweep", "--collect", out.string()});
  EXPECT_EQ(rc, 0) << e;
  EXPECT_NE(o.find("2 done"), std::string::npos) << o;

  ofn::test::write_text(d / "bad.yaml", "base: " + ofn::test::case1() + "\nparameters: 3\n");
  ASSERT_TRUE(fs::exists(d / "bad.yaml"));
  std::tie(rc, o, e) = cli({"sweep", (d / "bad.yaml").string(), "--out", (d / "o2").string()});
  EXPECT_EQ(rc, 2);
  EXPECT_NE(e.find("bad.yaml:2"), std::string::npos) << e;
  std::tie(rc, o, e) = cli({"sweep", "--collect", (d / "nothing").string()});
  EXPECT_EQ(rc, 2);
  EXPECT_NE(e.find("no sweep plan"), std::string::npos) << e;
  std::tie(rc, o, e) = cli({"sweep", spec.string()});
  EXPECT_EQ(rc, 2);
  EXPECT_NE(e.find("--out"), std::string::npos) << e;
}
