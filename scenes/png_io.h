// Grayscale PNG reading and writing (libpng) for terrain height fields.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"

namespace ofn::scenes {

/// A grayscale image: width x height samples, row-major with row 0 the image's TOP row (as in the
/// file), values normalised to [0, 1] (v / 255 or v / 65535).
struct GrayImage {
  int width = 0;
  int height = 0;
  int bit_depth = 0;           ///< 8 or 16 as stored in the file
  std::vector<double> values;  ///< width * height
};

/// Reads an 8- or 16-bit grayscale PNG (1, 2, 4-bit gray are expanded to 8) through core/png.h:
/// samples as stored, unless the file carries colour-space chunks (gAMA, sRGB, iCCP), which
/// libpng applies (8-bit values as sRGB, 16-bit as linear). Fails, naming the file, for a missing
/// file, a file that is not a PNG, or a colour image.
core::Result<GrayImage> read_png_gray(const std::filesystem::path& path);

/// Writes a 16-bit grayscale PNG (core/png.h), atomically and never over an existing file;
/// `samples` is row-major, row 0 on top.
core::Status write_png_gray16(const std::filesystem::path& path, int width, int height,
                              const std::vector<std::uint16_t>& samples);

}  // namespace ofn::scenes
