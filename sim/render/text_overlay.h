// Text drawn into an Image with a built-in 5x7 bitmap font (printable ASCII), scaled by whole
// pixels, on an optional translucent box. Used for the time/speed/altitude/status overlay.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "sim/render/image.h"

namespace ofn::render {

/// Glyph cell of the built-in font: 5x7 pixels drawn in a 6x9 cell (1 column, 2 rows spacing).
inline constexpr int kGlyphW = 5;
inline constexpr int kGlyphH = 7;
inline constexpr int kCellW = 6;
inline constexpr int kCellH = 9;

/// Column bitmaps of a printable ASCII character (32..126; others give the '?' glyph). Bit i of
/// column c is the pixel at row i (from the top).
const unsigned char* glyph_columns(char ch);

/// Size in pixels of `text` (one line) at integer `scale`.
inline int text_width_px(std::string_view text, int scale) {
  return static_cast<int>(text.size()) * kCellW * scale;
}

/// Draws one line of text with its top-left corner at (x, y) pixels; clipped to the image.
void draw_text(Image& img, int x, int y, std::string_view text, int scale, Rgba color);

/// Draws lines of text in a box at the top-left corner (margin `margin_px`) on a translucent
/// background `box`; returns the box height in pixels.
int draw_text_block(Image& img, const std::vector<std::string>& lines, int scale, Rgba color,
                    Rgba box, int margin_px = 8);

}  // namespace ofn::render
