// Numerical guards: every module checks its outputs with these and returns a status naming the
// offending quantity, so the kernel can stop the run with status `error` instead of flying a NaN.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "core/error.h"

namespace ofn::core {

inline bool all_finite(double x) {
  return std::isfinite(x);
}
template <typename Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  return m.allFinite();
}

}  // namespace ofn::core
