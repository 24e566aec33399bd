// core/process.h, the one way ofnsim starts programs: exit codes, start failures named by step,
// captured output, and the child's working folder, environment, session and identity.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/process.h"
#include "tests/test_tmp.h"

namespace {

namespace fs = std::filesystem;
using ofn::core::ProcessOptions;
using ofn::core::run_process;
using ofn::core::run_process_capture;
using ofn::core::SpawnError;

// The output of argv (stdout and stderr), expecting exit code 0.
std::string process_output(const std::vector<std::string>& argv, const ProcessOptions& po = {}) {
  std::string out;
  EXPECT_EQ(run_process_capture(argv, out, po), 0) << out;
  return out;
}

bool has_line(const std::string& text, const std::string& line) {
  return ("\n" + text).find("\n" + line + "\n") != std::string::npos;
}

TEST(Process, ExitCodesOfNormalExitsAndSignals) {
  EXPECT_EQ(run_process({"/bin/sh", "-c", "exit 0"}), 0);
  EXPECT_EQ(run_process({"/bin/sh", "-c", "exit 3"}), 3);
  EXPECT_EQ(run_process({"/bin/sh", "-c", "kill -9 $$"}), 128 + 9);
}

TEST(Process, AProgramThatCannotStartThrowsNamingIt) {
  const std::string missing = (ofn::test::process_tmp() / "no such program").string();
  try {
    run_process({missing});
    ADD_FAILURE() << "no SpawnError";
  } catch (const SpawnError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  EXPECT_THROW(run_process({}), SpawnError);
  ProcessOptions po;
  po.search_path = true;
  EXPECT_THROW(run_process({"ofn-no-such-program-on-path"}, po), SpawnError);
  EXPECT_EQ(run_process({"true"}, po), 0);
}

TEST(Process, CaptureReadsStdoutAndStderrInOrder) {
  std::string out = "left over";
  EXPECT_EQ(run_process_capture({"/bin/sh", "-c", "printf a; printf b >&2; printf c; exit 4"}, out),
            4);
  EXPECT_EQ(out, "abc");
  // More than a pipe holds: the capture goes through a file, so the child never blocks.
  out = process_output({"/usr/bin/head", "-c", "300000", "/dev/zero"});
  EXPECT_EQ(out.size(), 300000u);
  EXPECT_EQ(out.find_first_not_of('\0'), std::string::npos);
  // The caller's descriptors are replaced, not written.
  ProcessOptions po;
  po.stdout_fd = po.stderr_fd = 1;
  EXPECT_EQ(process_output({"/bin/echo", "captured"}, po), "captured\n");
}

TEST(Process, WorkingFolderIsTheChildsOwn) {
  const fs::path d = ofn::test::fresh_tmp_dir("process_cwd");
  ProcessOptions po;
  po.working_dir = d.string();
  EXPECT_EQ(process_output({"/bin/pwd", "-P"}, po), fs::canonical(d).string() + "\n");
  EXPECT_EQ(run_process({"/bin/sh", "-c", "touch here"}, po), 0);
  EXPECT_TRUE(fs::exists(d / "here"));
  EXPECT_NE(fs::current_path(), fs::canonical(d));
  po.working_dir = (d / "missing").string();
  try {
    run_process({"/bin/true"}, po);
    ADD_FAILURE() << "no SpawnError";
  } catch (const SpawnError& e) {
    EXPECT_NE(std::string(e.what()).find("working folder " + po.working_dir), std::string::npos)
        << e.what();
  }
}

TEST(Process, EnvironmentEntriesAreSetOnTopOfTheCallers) {
  ::setenv("OFN_PROCESS_TEST_KEEP", "kept", 1);
  ::setenv("OFN_PROCESS_TEST_SET", "old", 1);
  ProcessOptions po;
  po.environment = {"OFN_PROCESS_TEST_SET=new value", "OFN_PROCESS_TEST_NEW=1"};
  for (bool path : {false, true}) {
    SCOPED_TRACE(path ? "execvpe" : "execve");
    po.search_path = path;
    const std::string env = process_output({path ? "env" : "/usr/bin/env"}, po);
    EXPECT_TRUE(has_line(env, "OFN_PROCESS_TEST_KEEP=kept")) << env;
    EXPECT_TRUE(has_line(env, "OFN_PROCESS_TEST_SET=new value")) << env;
    EXPECT_FALSE(has_line(env, "OFN_PROCESS_TEST_SET=old")) << env;
    EXPECT_TRUE(has_line(env, "OFN_PROCESS_TEST_NEW=1")) << env;
  }
  // The caller's own environment is unchanged; without entries the child inherits it.
  EXPECT_STREQ(::getenv("OFN_PROCESS_TEST_SET"), "old");
  EXPECT_TRUE(has_line(process_output({"/usr/bin/env"}), "OFN_PROCESS_TEST_SET=old"));
  po.environment = {"NO_EQUALS_SIGN"};
  EXPECT_THROW(run_process({"/usr/bin/env"}, po), SpawnError);
  po.environment = {"=value"};
  EXPECT_THROW(run_process({"/usr/bin/env"}, po), SpawnError);
  ::unsetenv("OFN_PROCESS_TEST_KEEP");
  ::unsetenv("OFN_PROCESS_TEST_SET");
}

TEST(Process, NewSessionMakesTheChildASessionLeader) {
  // Field 6 of /proc/PID/stat is the session id; a session leader's equals its pid.
  const std::vector<std::string> argv = {"/bin/sh", "-c", "echo $$ $(cut -d' ' -f6 /proc/$$/stat)"};
  const auto leads = [](const std::string& out) {
    const auto sp = out.find(' ');
    return sp != std::string::npos && out.substr(0, sp) + "\n" == out.substr(sp + 1);
  };
  const std::string inherited = process_output(argv);
  EXPECT_FALSE(leads(inherited)) << inherited;
  ProcessOptions po;
  po.new_session = true;
  const std::string own = process_output(argv, po);
  EXPECT_TRUE(leads(own)) << own;
}

TEST(Process, RunAsChangesUserAndGroupOrFailsNamingTheStep) {
  ProcessOptions po;
  po.run_as = ofn::core::ProcessIdentity{65534, 65534};  // nobody / nogroup
  if (::geteuid() == 0) {
    EXPECT_EQ(process_output({"/usr/bin/id", "-u"}, po), "65534\n");
    EXPECT_EQ(process_output({"/usr/bin/id", "-g"}, po), "65534\n");
    EXPECT_EQ(process_output({"/usr/bin/id", "-G"}, po), "65534\n");  // supplementary cleared
  } else {
    try {
      run_process({"/usr/bin/id"}, po);
      ADD_FAILURE() << "no SpawnError without the privilege";
    } catch (const SpawnError& e) {
      EXPECT_NE(std::string(e.what()).find("as uid 65534 gid 65534"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
