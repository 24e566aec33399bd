#include "sim/render/image.h"

#include "core/png.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <system_error>

namespace ofn::render {

Image::Image(int w, int h, Rgba fill) : width(w), height(h) {
  rgb.resize(static_cast<std::size_t>(std::max(w, 0)) * std::max(h, 0) * 3);
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = fill.r;
    rgb[i + 1] = fill.g;
    rgb[i + 2] = fill.b;
  }
}

void Image::blend(int x, int y, Rgba c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  const int a = c.a;
  rgb[i] = static_cast<std::uint8_t>((c.r * a + rgb[i] * (255 - a) + 127) / 255);
  rgb[i + 1] = static_cast<std::uint8_t>((c.g * a + rgb[i + 1] * (255 - a) + 127) / 255);
  rgb[i + 2] = static_cast<std::uint8_t>((c.b * a + rgb[i + 2] * (255 - a) + 127) / 255);
}

core::Status write_png(const std::filesystem::path& path, const Image& img, PngSpeed speed,
                       core::Replace replace) {
  auto fail = [&](const std::string& m) {
    return core::failure("write_png " + path.string() + ": " + m);
  };
  if (img.empty() || img.rgb.size() != static_cast<std::size_t>(img.width) * img.height * 3)
    return fail("image is empty or its buffer does not match its size");
  try {
    core::AtomicFile out(path, replace);
    if (const core::Status st =
            core::write_png_stream(out.stream(), img.width, img.height, core::PngFormat::kRgb8,
                                   img.rgb.data(), speed == PngSpeed::kFast);
        !st)
      return fail(st.what);
    out.commit();
  } catch (const core::OutputError& e) {
    return fail(e.what());
  }
  return {};
}

core::Result<Image> read_png(const std::filesystem::path& path) {
  // Every PNG flavour (grey, palette, 16-bit, alpha) is decoded to 8-bit RGB.
  core::Result<core::PngPixels> px = core::read_png_file(
      path, 16384,
      [](const core::PngInfo&) -> core::Result<core::PngFormat> { return core::PngFormat::kRgb8; });
  if (!px) return core::failure("read_png " + path.string() + ": " + px.error());
  Image img(px->width, px->height);
  img.rgb = std::move(px->bytes);
  return img;
}

ImageDiff compare_images(const Image& a, const Image& b, int pixel_tolerance) {
  ImageDiff d;
  if (a.width != b.width || a.height != b.height || a.empty()) return d;
  d.same_size = true;
  long long sum = 0;
  long long over = 0;
  const std::size_t n = a.rgb.size() / 3;
  for (std::size_t p = 0; p < n; ++p) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int diff = std::abs(int(a.rgb[p * 3 + c]) - int(b.rgb[p * 3 + c]));
      sum += diff;
      worst = std::max(worst, diff);
    }
    d.max_abs = std::max(d.max_abs, worst);
    if (worst > pixel_tolerance) ++over;
  }
  d.mean_abs = double(sum) / double(a.rgb.size());
  d.fraction_over = double(over) / double(n);
  return d;
}

}  // namespace ofn::render
