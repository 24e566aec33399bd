// Helpers shared by the render tests: a tiny test scene and pixel predicates.
#pragma once

#include <cstdlib>
#include <string>

#include "sim/render/renderer.h"

namespace ofn::render::testing {

/// True if the pixel is within `tol` of `c` on every channel.
inline bool near_color(Rgba a, Rgba c, int tol) {
  return std::abs(a.r - c.r) <= tol && std::abs(a.g - c.g) <= tol && std::abs(a.b - c.b) <= tol;
}

/// True if red clearly dominates (lit or shaded red surfaces).
inline bool reddish(Rgba a) {
  return a.r > 60 && a.r > 2 * a.g && a.r > 2 * a.b;
}

/// Writes `img` to $OFN_RENDER_DUMP/<name>.png when that variable is set (for looking at test
/// images by eye); does nothing otherwise.
inline void maybe_dump(const Image& img, const std::string& name) {
  if (const char* dir = std::getenv("OFN_RENDER_DUMP")) {
    // A dump is for looking at; one that cannot be written does not fail the test.
    static_cast<void>(write_png(std::string(dir) + "/" + name + ".png", img));
  }
}

}  // namespace ofn::render::testing
