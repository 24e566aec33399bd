// The one PNG wrapper: reading and writing through libpng's simplified API (png_image_*), for
// the terrain height fields (scenes) and the rendered images (render).
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/error.h"

namespace ofn::core {

/// Pixel layouts: 8-bit grey, 16-bit grey (native-endian samples), 8-bit RGB.
enum class PngFormat { kGray8, kGray16, kRgb8 };

/// What a PNG file holds, before any conversion.
struct PngInfo {
  int width = 0;
  int height = 0;
  bool color = false;        ///< colour channels (an RGB or palette image of colours)
  bool alpha = false;        ///< an alpha channel or transparency
  bool colormap = false;     ///< a palette image
  bool sixteen_bit = false;  ///< 16 bits per channel
};

/// Decoded pixels, row-major, row 0 the image's top row.
struct PngPixels {
  int width = 0;
  int height = 0;
  PngFormat format = PngFormat::kRgb8;
  std::vector<std::uint8_t> bytes;     ///< kGray8 (w*h) and kRgb8 (3*w*h)
  std::vector<std::uint16_t> samples;  ///< kGray16 (w*h)
};

/// Chooses the layout to decode a file to from its own layout, or refuses the file (a failure
/// naming the reason).
using PngChooser = std::function<Result<PngFormat>(const PngInfo&)>;

/// Reads the PNG file at `path` and decodes it to the layout `choose` returns. libpng converts
/// between layouts and applies the file's colour-space information (gAMA, sRGB, iCCP): 8-bit
/// output is sRGB-encoded, 16-bit output linear, as the simplified API defines; a file without
/// such information is taken as sRGB when 8-bit and linear when 16-bit, so its samples come back
/// as stored. Alpha is composited onto black. Only a readable regular file is opened. Fails with
/// "cannot open file: WHY", "not a PNG file", libpng's message, the refusal, or a side outside
/// 1..max_side.
Result<PngPixels> read_png_file(const std::filesystem::path& path, int max_side,
                                const PngChooser& choose);

/// Writes `pixels` (width*height samples of `format`, row 0 on top) as a PNG to an open stream.
/// `fast`: libpng's fast mode (PNG_IMAGE_FLAG_FAST: no filtering, lighter compression; for
/// replay frames), otherwise its defaults.
Status write_png_stream(std::FILE* f, int width, int height, PngFormat format, const void* pixels,
                        bool fast);

}  // namespace ofn::core
