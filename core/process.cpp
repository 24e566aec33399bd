#include "core/process.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace ofn::core {

pid_t start_process(const std::vector<std::string>& argv, const ProcessOptions& opt) {
  if (argv.empty() || argv[0].empty()) throw SpawnError("no program to start");
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // The child reports a failed exec through this pipe (closed on a successful exec).
  int status_pipe[2];
  if (::pipe2(status_pipe, O_CLOEXEC) != 0)
    throw SpawnError("cannot start " + argv[0] + ": pipe: " + std::strerror(errno));
  const int null_fd = opt.stdin_fd < 0 ? ::open("/dev/null", O_RDONLY | O_CLOEXEC) : -1;
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Child: async-signal-safe calls only until exec.
    if (opt.die_with_parent) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);
    }
    if (opt.signal_mask) ::sigprocmask(SIG_SETMASK, opt.signal_mask, nullptr);
    const int in = opt.stdin_fd >= 0 ? opt.stdin_fd : null_fd;
    if (in >= 0) ::dup2(in, 0);
    if (opt.stdout_fd >= 0) ::dup2(opt.stdout_fd, 1);
    if (opt.stderr_fd >= 0) ::dup2(opt.stderr_fd, 2);
    if (opt.search_path)
      ::execvp(args[0], args.data());
    else
      ::execv(args[0], args.data());
    const int e = errno;
    [[maybe_unused]] const auto n = ::write(status_pipe[1], &e, sizeof e);
    ::_exit(127);
  }
  const int fork_errno = errno;
  if (null_fd >= 0) ::close(null_fd);
  ::close(status_pipe[1]);
  if (pid < 0) {
    ::close(status_pipe[0]);
    throw SpawnError("cannot start " + argv[0] + ": fork: " + std::strerror(fork_errno));
  }
  int child_errno = 0;
  ssize_t n;
  while ((n = ::read(status_pipe[0], &child_errno, sizeof child_errno)) < 0 && errno == EINTR) {
  }
  ::close(status_pipe[0]);
  if (n == static_cast<ssize_t>(sizeof child_errno)) {
    wait_process(pid);
    throw SpawnError("cannot start " + argv[0] + ": " + std::strerror(child_errno));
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

}  // namespace ofn::core
