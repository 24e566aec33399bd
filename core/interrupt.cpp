#include "core/interrupt.h"

#include <string>

namespace ofn::core {

std::atomic<int>& interrupt_flag() {
  static std::atomic<int> flag{0};
  return flag;
}

void throw_if_interrupted(const char* what) {
  if (interrupt_flag().load(std::memory_order_relaxed) != 0)
    throw Interrupted(std::string("interrupted while ") + what + "; nothing was written");
}

}  // namespace ofn::core
