#include "scenes/png_io.h"
#include "core/atomic_file.h"
#include "core/png.h"

namespace ofn::scenes {

core::Result<GrayImage> read_png_gray(const std::filesystem::path& path) {
  // A height field is one grey channel: 8-bit (1, 2 and 4-bit grey are widened to 8) or 16-bit,
  // read at the file's own depth.
  const core::Result<core::PngPixels> read = core::read_png_file(
      path, 8192, [](const core::PngInfo& info) -> core::Result<core::PngFormat> {
        if (info.color || info.alpha || info.colormap)
          return core::failure("expected a grayscale PNG without alpha");
        return info.sixteen_bit ? core::PngFormat::kGray16 : core::PngFormat::kGray8;
      });
  if (!read) {
    static const std::string kOpen = "cannot open file: ";
    const std::string& err = read.error();
    if (err.rfind(kOpen, 0) == 0)
      return core::failure("cannot open PNG file " + path.string() + ": " +
                           err.substr(kOpen.size()));
    if (err == "not a PNG file") return core::failure("not a PNG file: " + path.string());
    return core::failure("cannot read PNG file " + path.string() + ": " + err);
  }
  const core::PngPixels& px = *read;
  GrayImage out;
  out.width = px.width;
  out.height = px.height;
  out.bit_depth = px.format == core::PngFormat::kGray16 ? 16 : 8;
  out.values.resize(static_cast<std::size_t>(px.width) * px.height);
  for (std::size_t i = 0; i < out.values.size(); ++i)
    out.values[i] = px.format == core::PngFormat::kGray16
                        ? static_cast<double>(px.samples[i]) / 65535.0
                        : static_cast<double>(px.bytes[i]) / 255.0;
  return out;
}

core::Status write_png_gray16(const std::filesystem::path& path, int width, int height,
                              const std::vector<std::uint16_t>& samples) {
  if (width <= 0 || height <= 0 ||
      samples.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    return core::failure("sample count does not match the image size");
  try {
    core::AtomicFile out(path, core::Replace::kNever);
    if (const core::Status st = core::write_png_stream(
            out.stream(), width, height, core::PngFormat::kGray16, samples.data(), false);
        !st)
      return core::failure("cannot write PNG " + path.string() + ": " + st.what);
    out.commit();
  } catch (const core::OutputError& e) {
    return core::failure("cannot write PNG " + path.string() + ": " + e.what());
  }
  return {};
}

}  // namespace ofn::scenes
