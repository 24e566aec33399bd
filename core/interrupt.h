// The process-wide interrupt request (SIGINT, SIGTERM, SIGHUP set it; see sim/app/app.cpp).
// Long loads (a scene of 100,000 objects, a mesh import) poll it and stop with Interrupted, so a
// user's Ctrl-C is honoured before the run starts, not only in the step loop.
#pragma once

#include <atomic>
#include <stdexcept>

namespace ofn::core {

/// The flag the signal handlers set (non-zero: stop). Lock-free, async-signal-safe to store.
std::atomic<int>& interrupt_flag();

/// Thrown by a load that saw the interrupt flag; nothing has been written.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws Interrupted("interrupted while WHAT") if the flag is set.
void throw_if_interrupted(const char* what);

}  // namespace ofn::core
