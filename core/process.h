// Child processes, started from an argument vector (never through a shell, so no text a user
// gave is ever parsed as a command). The one way ofnsim starts programs: the sweep's runs, the
// figures script, ffmpeg, Slurm's sbatch, the mesh importer (ofnsim-mesh-import).
#pragma once

#include <signal.h>
#include <sys/types.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ofn::core {

/// A program could not be started (not found, not executable, fork failed). what() names it.
class SpawnError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A user and group for the child (ProcessOptions::run_as).
struct ProcessIdentity {
  uid_t uid = 0;
  gid_t gid = 0;
};

/// How to start a child. File descriptors of -1 mean: stdin from /dev/null, stdout and stderr
/// inherited. The child applies them in this order: death signal, signal mask, descriptors,
/// session, working folder, identity, then exec with the environment.
struct ProcessOptions {
  int stdin_fd = -1;
  int stdout_fd = -1;
  int stderr_fd = -1;
  bool search_path = false;               ///< argv[0] may be a bare name looked up on PATH
  const sigset_t* signal_mask = nullptr;  ///< the child's signal mask (default: the caller's)
  bool die_with_parent = false;           ///< SIGKILL the child if this process dies
  bool new_session = false;  ///< the child leads a new session (setsid): no controlling terminal
  std::string working_dir;   ///< the child's working folder (empty: the caller's)
  /// "NAME=value" entries set in the child's environment, replacing the caller's entries of
  /// those names; every other entry is inherited. PATH lookups (search_path) use the caller's.
  std::vector<std::string> environment;
  /// Run as this user and group, supplementary groups cleared (needs the privilege to change).
  std::optional<ProcessIdentity> run_as;
};

/// Starts argv[0] with the arguments argv[1..]. Returns the child's pid once it has exec'd.
/// Throws SpawnError, with the program's name and the reason (the step that failed: working
/// folder, identity, exec), if it could not be started. The child runs only async-signal-safe
/// code before exec (and setgroups/setgid/setuid for run_as, system calls in the one-thread
/// child), so callers may have threads.
pid_t start_process(const std::vector<std::string>& argv, const ProcessOptions& opt = {});

/// The exit code of a wait status: the code for a normal exit, 128 + N for signal N.
int exit_code_of(int wait_status);

/// Waits for `pid` (retrying on EINTR); returns exit_code_of its status, or -1 if it cannot be
/// waited for.
int wait_process(pid_t pid);

/// start_process, then wait_process.
int run_process(const std::vector<std::string>& argv, const ProcessOptions& opt = {});

/// run_process with the child's stdout and stderr both read into `output`, in the order written
/// (through an unlinked temporary file: a child that writes much never blocks on a full pipe).
/// opt's stdout_fd and stderr_fd are replaced. Throws SpawnError as start_process, or if the
/// temporary file cannot be made.
int run_process_capture(const std::vector<std::string>& argv, std::string& output,
                        ProcessOptions opt = {});

}  // namespace ofn::core
