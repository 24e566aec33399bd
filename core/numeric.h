// Numerical guards: every module checks its outputs with these and returns a status naming the
// offending quantity, so the kernel can stop the run with status `error` instead of flying a NaN.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>

namespace ofn::core {

/// Result of a module update on the hot path (no exceptions there).
struct StepStatus {
  bool ok = true;
  std::string what;  ///< e.g. "non-finite rotor thrust"; empty when ok
  static StepStatus good() { return {}; }
  static StepStatus fail(std::string w) { return {false, std::move(w)}; }
};

inline bool all_finite(double x) {
  return std::isfinite(x);
}
template <typename Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  return m.allFinite();
}

}  // namespace ofn::core
