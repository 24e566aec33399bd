#include "scenes/png_io.h"
#include "core/atomic_file.h"
#include "core/png.h"

namespace ofn::scenes {

bool read_png_gray(const std::filesystem::path& path, GrayImage& out, std::string& error) {
  core::PngPixels px;
  std::string err;
  // A height field is one grey channel: 8-bit (1, 2 and 4-bit grey are widened to 8) or 16-bit,
  // read at the file's own depth.
  const bool ok = core::read_png_file(
      path, 8192,
      [](const core::PngInfo& info, std::string& refused) {
        if (info.color || info.alpha || info.colormap)
          refused = "expected a grayscale PNG without alpha";
        return info.sixteen_bit ? core::PngFormat::kGray16 : core::PngFormat::kGray8;
      },
      &px, &err);
  if (!ok) {
    static const std::string kOpen = "cannot open file: ";
    if (err.rfind(kOpen, 0) == 0)
      error = "cannot open PNG file " + path.string() + ": " + err.substr(kOpen.size());
    else if (err == "not a PNG file")
      error = "not a PNG file: " + path.string();
    else
      error = "cannot read PNG file " + path.string() + ": " + err;
    return false;
  }
  out.width = px.width;
  out.height = px.height;
  out.bit_depth = px.format == core::PngFormat::kGray16 ? 16 : 8;
  out.values.resize(static_cast<std::size_t>(px.width) * px.height);
  for (std::size_t i = 0; i < out.values.size(); ++i)
    out.values[i] = px.format == core::PngFormat::kGray16
                        ? static_cast<double>(px.samples[i]) / 65535.0
                        : static_cast<double>(px.bytes[i]) / 255.0;
  return true;
}

bool write_png_gray16(const std::filesystem::path& path, int width, int height,
                      const std::vector<std::uint16_t>& samples, std::string& error) {
  if (width <= 0 || height <= 0 ||
      samples.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    error = "sample count does not match the image size";
    return false;
  }
  try {
    core::AtomicFile out(path, core::Replace::kNever);
    std::string err;
    if (!core::write_png_stream(out.stream(), width, height, core::PngFormat::kGray16,
                                samples.data(), false, &err)) {
      error = "cannot write PNG " + path.string() + ": " + err;
      return false;
    }
    out.commit();
  } catch (const core::OutputError& e) {
    error = "cannot write PNG " + path.string() + ": " + e.what();
    return false;
  }
  return true;
}

}  // namespace ofn::scenes
