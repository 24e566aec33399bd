#include "sim/render/image.h"

#include <png.h>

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

namespace {

// libpng reports errors through a longjmp; the message is kept here.
struct PngErr {
  std::string msg;
};

void on_png_error(png_structp png, png_const_charp msg) {
  auto* e = static_cast<PngErr*>(png_get_error_ptr(png));
  if (e) e->msg = msg ? msg : "libpng error";
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};

}  // namespace

bool write_png(const std::filesystem::path& path, const Image& img, std::string* error,
               int zlib_level, core::Replace replace) {
  auto fail = [&](const std::string& m) {
    if (error) *error = "write_png " + path.string() + ": " + m;
    return false;
  };
  if (img.empty() || img.rgb.size() != static_cast<std::size_t>(img.width) * img.height * 3)
    return fail("image is empty or its buffer does not match its size");
  try {
    core::AtomicFile out(path, replace);
    std::FILE* f = out.stream();
    PngErr err;
    png_structp png =
        png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, on_png_error, on_png_warning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
      png_destroy_write_struct(&png, &info);
      return fail("out of memory creating libpng structures");
    }
    std::vector<png_bytep> rows(img.height);
    for (int y = 0; y < img.height; ++y)
      rows[y] = const_cast<png_bytep>(img.rgb.data() + static_cast<std::size_t>(y) * img.width * 3);
    if (setjmp(png_jmpbuf(png))) {
      png_destroy_write_struct(&png, &info);
      return fail(err.msg);
    }
    png_init_io(png, f);
    png_set_compression_level(png, std::clamp(zlib_level, 0, 9));
    // Sub and up filters: nearly the size of adaptive filtering at a fraction of the time.
    png_set_filter(png, 0, PNG_FILTER_SUB | PNG_FILTER_UP);
    png_set_IHDR(png, info, img.width, img.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    png_write_image(png, rows.data());
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    if (std::ferror(f) != 0) return fail("I/O error writing the image");
    out.commit();
  } catch (const core::OutputError& e) {
    return fail(e.what());
  }
  return true;
}

Image read_png(const std::filesystem::path& path, std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = "read_png " + path.string() + ": " + m;
    return Image{};
  };
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) return fail("cannot open file");
  unsigned char sig[8];
  if (std::fread(sig, 1, 8, f.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0)
    return fail("not a PNG file");
  PngErr err;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_read_struct(&png, &info, nullptr);
    return fail("out of memory creating libpng structures");
  }
  Image img;
  std::vector<png_bytep> rows;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return fail(err.msg);
  }
  png_init_io(png, f.get());
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info);
  const png_uint_32 h = png_get_image_height(png, info);
  if (w == 0 || h == 0 || w > 16384 || h > 16384) {
    png_destroy_read_struct(&png, &info, nullptr);
    return fail("image size out of range (1..16384)");
  }
  // Normalise every PNG flavour to 8-bit RGB.
  png_set_strip_16(png);
  png_set_packing(png);
  png_set_palette_to_rgb(png);
  png_set_expand_gray_1_2_4_to_8(png);
  png_set_gray_to_rgb(png);
  png_set_strip_alpha(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != w * 3) {
    png_destroy_read_struct(&png, &info, nullptr);
    return fail("unexpected row layout after conversion");
  }
  img = Image(static_cast<int>(w), static_cast<int>(h));
  rows.resize(h);
  for (png_uint_32 y = 0; y < h; ++y)
    rows[y] = img.rgb.data() + static_cast<std::size_t>(y) * w * 3;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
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
