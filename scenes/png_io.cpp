#include "scenes/png_io.h"
#include "core/read_file.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <memory>

namespace ofn::scenes {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};

// libpng reports errors by longjmp to the setjmp in the functions below. Only libpng's own C
// frames are jumped over; all C++ objects live in the frames that call setjmp.
void png_error_fn(png_structp png, png_const_charp msg) {
  auto* err = static_cast<std::string*>(png_get_error_ptr(png));
  if (err) *err = msg;
  png_longjmp(png, 1);
}
void png_warning_fn(png_structp, png_const_charp) {}

// Reads the raw rows; false on a libpng error (message in err).
bool read_rows(std::FILE* fp, std::vector<unsigned char>& data, png_uint_32& w, png_uint_32& h,
               int& depth, int& color, std::string& err) {
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, png_error_fn, png_warning_fn);
  if (!png) {
    err = "cannot create a PNG reader";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    return false;
  }
  png_init_io(png, fp);
  png_read_info(png, info);
  w = png_get_image_width(png, info);
  h = png_get_image_height(png, info);
  depth = png_get_bit_depth(png, info);
  color = png_get_color_type(png, info);
  if (color != PNG_COLOR_TYPE_GRAY) {
    err = "expected a grayscale PNG without alpha";
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  if (w == 0 || h == 0 || w > 8192 || h > 8192) {
    err = "image size out of range (1..8192 pixels a side)";
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  if (depth < 8) {
    png_set_expand_gray_1_2_4_to_8(png);
    depth = 8;
  }
  png_read_update_info(png, info);
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  data.assign(row_bytes * h, 0);
  for (png_uint_32 y = 0; y < h; ++y) png_read_row(png, data.data() + y * row_bytes, nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

bool write_rows(std::FILE* fp, int width, int height, const std::vector<unsigned char>& bytes,
                std::string& err) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, png_error_fn, png_warning_fn);
  if (!png) {
    err = "cannot create a PNG writer";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return false;
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 16,
               PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t row_bytes = static_cast<std::size_t>(width) * 2;
  for (int y = 0; y < height; ++y)
    png_write_row(png, bytes.data() + static_cast<std::size_t>(y) * row_bytes);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

bool read_png_gray(const std::filesystem::path& path, GrayImage& out, std::string& error) {
  if (std::string why; !core::is_readable_regular_file(path, &why)) {
    error = "cannot open PNG file " + path.string() + ": " + why;
    return false;
  }
  std::unique_ptr<std::FILE, FileCloser> fp(std::fopen(path.c_str(), "rb"));
  if (!fp) {
    error = "cannot open PNG file " + path.string();
    return false;
  }
  unsigned char sig[8] = {};
  if (std::fread(sig, 1, 8, fp.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
    error = "not a PNG file: " + path.string();
    return false;
  }
  std::rewind(fp.get());
  std::vector<unsigned char> data;
  png_uint_32 w = 0, h = 0;
  int depth = 0, color = 0;
  std::string err;
  if (!read_rows(fp.get(), data, w, h, depth, color, err)) {
    error = "cannot read PNG file " + path.string() + ": " + err;
    return false;
  }
  out.width = static_cast<int>(w);
  out.height = static_cast<int>(h);
  out.bit_depth = depth;
  out.values.resize(static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < out.values.size(); ++i) {
    if (depth == 16)
      out.values[i] = static_cast<double>((data[2 * i] << 8) | data[2 * i + 1]) / 65535.0;
    else
      out.values[i] = static_cast<double>(data[i]) / 255.0;
  }
  return true;
}

bool write_png_gray16(const std::filesystem::path& path, int width, int height,
                      const std::vector<std::uint16_t>& samples, std::string& error) {
  if (width <= 0 || height <= 0 ||
      samples.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    error = "sample count does not match the image size";
    return false;
  }
  std::vector<unsigned char> bytes(samples.size() * 2);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    bytes[2 * i] = static_cast<unsigned char>(samples[i] >> 8);
    bytes[2 * i + 1] = static_cast<unsigned char>(samples[i] & 0xff);
  }
  std::unique_ptr<std::FILE, FileCloser> fp(std::fopen(path.c_str(), "wb"));
  if (!fp) {
    error = "cannot create " + path.string();
    return false;
  }
  std::string err;
  if (!write_rows(fp.get(), width, height, bytes, err)) {
    error = "cannot write PNG " + path.string() + ": " + err;
    return false;
  }
  return true;
}

}  // namespace ofn::scenes
