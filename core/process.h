// Child processes, started from an argument vector (never through a shell, so no text a user
// gave is ever parsed as a command). The one way ofnsim starts programs: the sweep's runs, the
// figures script, ffmpeg, Slurm's sbatch, the mesh importer (ofnsim-mesh-import).
#pragma once

#include <signal.h>
#include <sys/types.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace ofn::core {

/// A program could not be started (not found, not executable, fork failed). what() names it.
class SpawnError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How to start a child. File descriptors of -1 mean: stdin from /dev/null, stdout and stderr
/// inherited.
struct ProcessOptions {
  int stdin_fd = -1;
  int stdout_fd = -1;
  int stderr_fd = -1;
  bool search_path = false;               ///< argv[0] may be a bare name looked up on PATH
  const sigset_t* signal_mask = nullptr;  ///< the child's signal mask (default: the caller's)
  bool die_with_parent = false;           ///< SIGKILL the child if this process dies
};

/// Starts argv[0] with the arguments argv[1..]. Returns the child's pid once it has exec'd.
/// Throws SpawnError, with the program's name and the reason, if it could not be started.
/// The child runs only async-signal-safe code before exec, so callers may have threads.
pid_t start_process(const std::vector<std::string>& argv, const ProcessOptions& opt = {});

/// The exit code of a wait status: the code for a normal exit, 128 + N for signal N.
int exit_code_of(int wait_status);

/// Waits for `pid` (retrying on EINTR); returns exit_code_of its status, or -1 if it cannot be
/// waited for.
int wait_process(pid_t pid);

/// start_process, then wait_process.
int run_process(const std::vector<std::string>& argv, const ProcessOptions& opt = {});

}  // namespace ofn::core
