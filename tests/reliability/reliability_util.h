// Helpers of the reliability tests: scratch folders, file I/O, and running the ofnsim binary
// as a child process (with a timeout, stdout/stderr captured to files, signals on demand).
#pragma once

#include "tests/test_tmp.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/process.h"

namespace ofn::reltest {

namespace fs = std::filesystem;

/// An emptied per-test folder under the temporary directory.
inline fs::path fresh_dir(const std::string& name) {
  return ofn::test::fresh_tmp_dir("reliability_" + name);
}

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

inline std::string source_path(const std::string& rel) {
  return std::string(OFN_SOURCE_DIR) + "/" + rel;
}

/// The ofnsim binary of this build.
inline std::string ofnsim_binary() {
  return std::string(OFN_BINARY_DIR) + "/ofnsim";
}

/// A running child process; stdout and stderr go to files in `log_dir`.
class Child {
 public:
  Child(const std::vector<std::string>& args, const fs::path& log_dir)
      : out_(log_dir / "stdout.txt"), err_(log_dir / "stderr.txt") {
    // Started as ofnsim starts programs (core::start_process); one that cannot be started
    // counts as having exited with 127, as a shell reports it.
    const int o = ::open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int e = ::open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    ofn::core::ProcessOptions po;
    po.stdout_fd = o;
    po.stderr_fd = e;
    try {
      pid_ = ofn::core::start_process(args, po);
    } catch (const ofn::core::SpawnError&) {
      status_ = W_EXITCODE(127, 0);
      done_ = true;
    }
    if (o >= 0) ::close(o);
    if (e >= 0) ::close(e);
  }
  ~Child() {
    if (pid_ > 0 && !done_) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int sig) const {
    if (pid_ > 0) ::kill(pid_, sig);
  }
  /// True while the child has not exited (reaps it when it has).
  bool running() {
    if (done_) return false;
    if (::waitpid(pid_, &status_, WNOHANG) == pid_) done_ = true;
    return !done_;
  }
  /// Waits up to `timeout`; returns false (and kills the child) if it did not exit.
  bool wait(std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (running()) {
      if (std::chrono::steady_clock::now() > end) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status_, 0);
        done_ = true;
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }
  bool exited() const { return done_ && WIFEXITED(status_); }
  int exit_code() const { return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1; }
  bool killed_by(int sig) const {
    return done_ && WIFSIGNALED(status_) && WTERMSIG(status_) == sig;
  }
  std::string out() const { return read_text(out_); }
  std::string err() const { return read_text(err_); }

 private:
  fs::path out_, err_;
  pid_t pid_ = -1;
  int status_ = 0;
  bool done_ = false;
};

/// Runs ofnsim with `args` to completion (at most `timeout`); returns the child.
inline void run_to_end(Child& c, std::chrono::milliseconds timeout = std::chrono::minutes(5)) {
  c.wait(timeout);
}

/// Waits until `p` exists (at most `timeout`).
inline bool wait_for_file(const fs::path& p, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!fs::exists(p)) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

/// Waits until `dir` holds the temporary file of core::AtomicFile for `name`
/// (".NAME.XXXXXXXX.tmp"), at most `timeout`.
inline bool wait_for_temp_file(const fs::path& dir, const std::string& name,
                               std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  const std::string prefix = "." + name + ".";
  while (true) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string n = e.path().filename().string();
      if (n.rfind(prefix, 0) == 0 && n.ends_with(".tmp")) return true;
    }
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

/// Names of the entries of a folder, sorted.
inline std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> v;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

/// Every regular file below `dir`, relative path -> contents.
inline std::vector<std::pair<std::string, std::string>> tree_contents(const fs::path& dir) {
  std::vector<std::pair<std::string, std::string>> v;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      v.emplace_back(fs::relative(e.path(), dir).string(), read_text(e.path()));
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace ofn::reltest
