// An 8-bit RGB image in memory (rows top to bottom) and its PNG file input/output.
#pragma once

#include "core/atomic_file.h"
#include "core/error.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ofn::render {

/// 8-bit sRGB colour with alpha (alpha is used for blending only; images are stored as RGB).
struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
};

/// An RGB image, row-major, first row at the top, 3 bytes a pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< size width * height * 3

  Image() = default;
  Image(int w, int h, Rgba fill = {0, 0, 0, 255});
  bool empty() const { return width <= 0 || height <= 0; }
  /// Pixel at column x (from the left), row y (from the top); no bounds check.
  Rgba at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2], 255};
  }
  void set(int x, int y, Rgba c) {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    rgb[i] = c.r;
    rgb[i + 1] = c.g;
    rgb[i + 2] = c.b;
  }
  /// Alpha-blends `c` (using c.a) over the pixel; ignores pixels outside the image.
  void blend(int x, int y, Rgba c);
};

/// How hard the PNG encoder works: kFast is libpng's fast mode (no filtering, lighter
/// compression: replay frames), kSmall its default compression (stills).
enum class PngSpeed { kFast, kSmall };

/// Writes `img` as an 8-bit RGB PNG (core/png.h), atomically (core::AtomicFile: a fresh
/// temporary name, then rename). An existing `path` is replaced only with Replace::kAllowed.
/// On failure (the temporary file is removed) the Status says what failed
/// ("write_png PATH: ...").
core::Status write_png(const std::filesystem::path& path, const Image& img,
                       PngSpeed speed = PngSpeed::kFast,
                       core::Replace replace = core::Replace::kNever);

/// Reads any PNG (grey, palette, 16-bit, alpha composited onto black) as 8-bit sRGB RGB
/// (core/png.h). The image, or what failed ("read_png PATH: ...").
core::Result<Image> read_png(const std::filesystem::path& path);

/// Differences between two images of equal size: mean absolute channel difference [0..255] and
/// the fraction of pixels whose largest channel difference exceeds `pixel_tolerance`.
struct ImageDiff {
  bool same_size = false;
  double mean_abs = 0.0;
  double fraction_over = 0.0;
  int max_abs = 0;
};
ImageDiff compare_images(const Image& a, const Image& b, int pixel_tolerance);

}  // namespace ofn::render
