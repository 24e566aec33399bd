#include "core/png.h"

#include "core/read_file.h"

#include <png.h>

#include <cstring>
#include <memory>

namespace ofn::core {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};

png_uint_32 format_code(PngFormat f) {
  switch (f) {
    case PngFormat::kGray8:
      return PNG_FORMAT_GRAY;
    case PngFormat::kGray16:
      return PNG_FORMAT_LINEAR_Y;
    case PngFormat::kRgb8:
      return PNG_FORMAT_RGB;
  }
  return PNG_FORMAT_RGB;
}

std::string libpng_message(const png_image& image) {
  return image.message[0] != '\0' ? std::string(image.message) : std::string("libpng error");
}

}  // namespace

Result<PngPixels> read_png_file(const std::filesystem::path& path, int max_side,
                                const PngChooser& choose) {
  auto fail = [](std::string m) { return failure(std::move(m)); };
  // A FIFO or a device would block or never end: only a readable regular file is opened.
  if (const Status st = is_readable_regular_file(path); !st)
    return fail("cannot open file: " + st.what);
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) return fail("cannot open file");
  // The signature is checked here so that any other file is named as such, not by libpng's
  // message.
  unsigned char sig[8] = {};
  if (std::fread(sig, 1, 8, f.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0)
    return fail("not a PNG file");
  std::rewind(f.get());
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_stdio(&image, f.get()) == 0) return fail(libpng_message(image));
  // From here on the image holds libpng's state: freed on every path (png_image_free may be
  // called again after png_image_finish_read has freed it).
  struct Freer {
    png_image* p;
    ~Freer() { png_image_free(p); }
  } freer{&image};
  if (image.width == 0 || image.height == 0 || image.width > static_cast<png_uint_32>(max_side) ||
      image.height > static_cast<png_uint_32>(max_side))
    return fail("image size out of range (1.." + std::to_string(max_side) + " pixels a side)");
  PngInfo info;
  info.width = static_cast<int>(image.width);
  info.height = static_cast<int>(image.height);
  info.color = (image.format & PNG_FORMAT_FLAG_COLOR) != 0;
  info.alpha = (image.format & PNG_FORMAT_FLAG_ALPHA) != 0;
  info.colormap = (image.format & PNG_FORMAT_FLAG_COLORMAP) != 0;
  info.sixteen_bit = (image.format & PNG_FORMAT_FLAG_LINEAR) != 0;
  const Result<PngFormat> chosen = choose(info);
  if (!chosen) return fail(chosen.error());
  const PngFormat want = *chosen;
  image.format = format_code(want);
  PngPixels px;
  px.width = info.width;
  px.height = info.height;
  px.format = want;
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  void* buffer = nullptr;
  if (want == PngFormat::kGray16) {
    px.samples.assign(n, 0);
    buffer = px.samples.data();
  } else {
    px.bytes.assign(want == PngFormat::kRgb8 ? 3 * n : n, 0);
    buffer = px.bytes.data();
  }
  if (png_image_finish_read(&image, nullptr, buffer, 0, nullptr) == 0)
    return fail(libpng_message(image));
  return px;
}

Status write_png_stream(std::FILE* f, int width, int height, PngFormat format, const void* pixels,
                        bool fast) {
  if (width <= 0 || height <= 0 || pixels == nullptr) return failure("empty image");
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = format_code(format);
  image.flags = fast ? PNG_IMAGE_FLAG_FAST : 0;
  // convert_to_8_bit 0: 16-bit samples are written as 16-bit.
  if (png_image_write_to_stdio(&image, f, 0, pixels, 0, nullptr) == 0) {
    std::string why = libpng_message(image);
    png_image_free(&image);
    return failure(std::move(why));
  }
  if (std::ferror(f) != 0) return failure("I/O error writing the image");
  return {};
}

}  // namespace ofn::core
