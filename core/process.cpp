#include "core/process.h"

#include <fcntl.h>
#include <grp.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string_view>

extern char** environ;

namespace ofn::core {

namespace {

// What a child that could not exec reports through the status pipe: the step and its errno.
enum class ChildStep : int { kExec, kWorkingDir, kIdentity };
struct ChildFailure {
  ChildStep step = ChildStep::kExec;
  int error = 0;
};

// The child's environment: the caller's entries not named in `set`, then `set`'s. Empty if
// `set` is (the child then inherits the caller's environment as it is).
std::vector<char*> child_environment(const std::vector<std::string>& argv,
                                     const std::vector<std::string>& set) {
  std::vector<char*> env;
  if (set.empty()) return env;
  for (const auto& e : set)
    if (e.empty() || e.front() == '=' || e.find('=') == std::string::npos)
      throw SpawnError("cannot start " + argv[0] + ": environment entry '" + e +
                       "' is not NAME=value");
  const auto named_in_set = [&](std::string_view entry) {
    const std::string_view name = entry.substr(0, entry.find('=') + 1);  // with the '='
    for (const auto& e : set)
      if (std::string_view(e).substr(0, name.size()) == name) return true;
    return false;
  };
  for (char** e = environ; e && *e; ++e)
    if (!named_in_set(*e)) env.push_back(*e);
  for (const auto& e : set) env.push_back(const_cast<char*>(e.c_str()));
  env.push_back(nullptr);
  return env;
}

std::string failure_text(const std::vector<std::string>& argv, const ProcessOptions& opt,
                         const ChildFailure& f) {
  std::string what = "cannot start " + argv[0] + ": ";
  if (f.step == ChildStep::kWorkingDir) what += "working folder " + opt.working_dir + ": ";
  if (f.step == ChildStep::kIdentity && opt.run_as)
    what += "as uid " + std::to_string(opt.run_as->uid) + " gid " +
            std::to_string(opt.run_as->gid) + ": ";
  return what + std::strerror(f.error);
}

}  // namespace

pid_t start_process(const std::vector<std::string>& argv, const ProcessOptions& opt) {
  if (argv.empty() || argv[0].empty()) throw SpawnError("no program to start");
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::vector<char*> env = child_environment(argv, opt.environment);
  // The child reports a failed exec through this pipe (closed on a successful exec).
  int status_pipe[2];
  if (::pipe2(status_pipe, O_CLOEXEC) != 0)
    throw SpawnError("cannot start " + argv[0] + ": pipe: " + std::strerror(errno));
  const int null_fd = opt.stdin_fd < 0 ? ::open("/dev/null", O_RDONLY | O_CLOEXEC) : -1;
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Child: async-signal-safe calls only until exec (and the identity's system calls).
    const auto fail = [&](ChildStep step) {
      const ChildFailure f{step, errno};
      [[maybe_unused]] const auto n = ::write(status_pipe[1], &f, sizeof f);
      ::_exit(127);
    };
    if (opt.die_with_parent) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);
    }
    if (opt.signal_mask) ::sigprocmask(SIG_SETMASK, opt.signal_mask, nullptr);
    const int in = opt.stdin_fd >= 0 ? opt.stdin_fd : null_fd;
    if (in >= 0) ::dup2(in, 0);
    if (opt.stdout_fd >= 0) ::dup2(opt.stdout_fd, 1);
    if (opt.stderr_fd >= 0) ::dup2(opt.stderr_fd, 2);
    if (opt.new_session) ::setsid();  // cannot fail: a fork's child leads no process group
    if (!opt.working_dir.empty() && ::chdir(opt.working_dir.c_str()) != 0)
      fail(ChildStep::kWorkingDir);
    if (opt.run_as && (::setgroups(0, nullptr) != 0 || ::setgid(opt.run_as->gid) != 0 ||
                       ::setuid(opt.run_as->uid) != 0))
      fail(ChildStep::kIdentity);
    if (!env.empty()) {
      if (opt.search_path)
        ::execvpe(args[0], args.data(), env.data());
      else
        ::execve(args[0], args.data(), env.data());
    } else if (opt.search_path) {
      ::execvp(args[0], args.data());
    } else {
      ::execv(args[0], args.data());
    }
    fail(ChildStep::kExec);
  }
  const int fork_errno = errno;
  if (null_fd >= 0) ::close(null_fd);
  ::close(status_pipe[1]);
  if (pid < 0) {
    ::close(status_pipe[0]);
    throw SpawnError("cannot start " + argv[0] + ": fork: " + std::strerror(fork_errno));
  }
  ChildFailure failure;
  ssize_t n;
  while ((n = ::read(status_pipe[0], &failure, sizeof failure)) < 0 && errno == EINTR) {
  }
  ::close(status_pipe[0]);
  if (n == static_cast<ssize_t>(sizeof failure)) {
    wait_process(pid);
    throw SpawnError(failure_text(argv, opt, failure));
  }
  return pid;
}

int exit_code_of(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

int wait_process(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return exit_code_of(status);
}

int run_process(const std::vector<std::string>& argv, const ProcessOptions& opt) {
  return wait_process(start_process(argv, opt));
}

int run_process_capture(const std::vector<std::string>& argv, std::string& output,
                        ProcessOptions opt) {
  output.clear();
  std::error_code ec;
  const std::filesystem::path tmp = std::filesystem::temp_directory_path(ec);
  std::string name = (ec ? std::filesystem::path("/tmp") : tmp) / "ofn_capture_XXXXXX";
  const int fd = ::mkostemp(name.data(), O_CLOEXEC);
  if (fd < 0)
    throw SpawnError("cannot start " + (argv.empty() ? std::string("a program") : argv[0]) +
                     ": temporary file " + name + ": " + std::strerror(errno));
  ::unlink(name.c_str());
  opt.stdout_fd = fd;
  opt.stderr_fd = fd;
  int rc = -1;
  try {
    rc = run_process(argv, opt);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::lseek(fd, 0, SEEK_SET) == 0) {
    char buf[4096];
    ssize_t n;
    while ((n = ::read(fd, buf, sizeof buf)) > 0 || (n < 0 && errno == EINTR))
      if (n > 0) output.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return rc;
}

}  // namespace ofn::core
