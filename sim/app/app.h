// The ofnsim command line: subcommands as functions so tests can call them.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "guidance/plugin_host.h"

namespace ofn::app {

/// Exit statuses of every subcommand.
inline constexpr int kExitOk = 0;        ///< completed (whatever the run's status)
inline constexpr int kExitInternal = 1;  ///< internal error (e.g. an output folder unwritable)
inline constexpr int kExitBadInput = 2;  ///< bad input: scenario, scene, mesh, option value
/// interrupted (SIGINT, SIGTERM, SIGHUP) before a run started, e.g. while loading a large scene;
/// nothing was written (128 + SIGINT, as a shell reports it). A run interrupted in its step
/// loop completes with status `interrupted` and exit 0.
inline constexpr int kExitInterrupted = 130;

/// The built-in guidance plug-ins of this executable.
std::vector<guidance::BuiltinGuidance> builtin_guidance();

/// Runs `ofnsim ARGS...` (argv[0] is the program name). Output goes to stdout/stderr.
int main_with_args(int argc, char** argv);

/// Set non-zero by SIGINT/SIGTERM; polled by running simulations.
std::atomic<int>& interrupt_flag();

}  // namespace ofn::app
