// core/png.h, the one PNG wrapper: files written by it are checked by reading their chunks
// directly, and files assembled here by hand (zlib and CRC, no libpng) are decoded by it.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <zlib.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/png.h"
#include "tests/test_tmp.h"

namespace {

namespace fs = std::filesystem;
using ofn::core::PngFormat;
using ofn::core::PngInfo;
using ofn::core::PngPixels;
using ofn::core::Result;
using ofn::core::Status;

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put_u32(std::string& s, std::uint32_t v) {
  for (int k = 3; k >= 0; --k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}

std::uint32_t get_u32(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(s[at + k]);
  return v;
}

void put_chunk(std::string& png, const char* type, const std::string& data) {
  put_u32(png, static_cast<std::uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  png += body;
  put_u32(png, static_cast<std::uint32_t>(
                   crc32(0, reinterpret_cast<const Bytef*>(body.data()), body.size())));
}

// A PNG assembled by hand: one IDAT of the rows, each with filter byte 0 (none).
fs::path hand_png(const std::string& name, int w, int h, int depth, int color_type,
                  const std::vector<std::uint8_t>& rows, const std::string& extra_chunk = "",
                  const std::string& extra_data = "") {
  std::string png = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  put_u32(ihdr, static_cast<std::uint32_t>(w));
  put_u32(ihdr, static_cast<std::uint32_t>(h));
  ihdr += static_cast<char>(depth);
  ihdr += static_cast<char>(color_type);
  ihdr += std::string(3, '\0');
  put_chunk(png, "IHDR", ihdr);
  if (!extra_chunk.empty()) put_chunk(png, extra_chunk.c_str(), extra_data);
  const std::size_t row_bytes = rows.size() / static_cast<std::size_t>(h);
  std::string raw;
  for (int y = 0; y < h; ++y) {
    raw.push_back('\0');
    raw.append(reinterpret_cast<const char*>(rows.data()) + y * row_bytes, row_bytes);
  }
  uLongf n = compressBound(raw.size());
  std::string z(n, '\0');
  EXPECT_EQ(compress2(reinterpret_cast<Bytef*>(z.data()), &n,
                      reinterpret_cast<const Bytef*>(raw.data()), raw.size(), 6),
            Z_OK);
  z.resize(n);
  put_chunk(png, "IDAT", z);
  put_chunk(png, "IEND", "");
  const fs::path p = ofn::test::process_tmp() / name;
  std::ofstream(p, std::ios::binary) << png;
  return p;
}

Result<PngFormat> as_stored(const PngInfo& info) {
  return info.sixteen_bit ? PngFormat::kGray16 : PngFormat::kGray8;
}

Status write_file(const fs::path& p, int w, int h, PngFormat f, const void* px, bool fast) {
  std::FILE* file = std::fopen(p.c_str(), "wb");
  if (!file) return ofn::core::failure("cannot open " + p.string());
  const Status st = ofn::core::write_png_stream(file, w, h, f, px, fast);
  std::fclose(file);
  return st;
}

TEST(Png, HandMadeGreyFilesDecodeToTheirStoredSamples) {
  // 8-bit grey, 3 x 2.
  const std::vector<std::uint8_t> g8 = {0, 7, 255, 128, 1, 254};
  Result<PngPixels> px =
      ofn::core::read_png_file(hand_png("g8.png", 3, 2, 8, 0, g8), 64, as_stored);
  ASSERT_TRUE(px.ok()) << px.error();
  EXPECT_EQ(px->format, PngFormat::kGray8);
  EXPECT_EQ(px->width, 3);
  EXPECT_EQ(px->height, 2);
  EXPECT_EQ(px->bytes, g8);
  // 16-bit grey (big-endian in the file), 2 x 2: native samples as stored.
  const std::vector<std::uint16_t> want = {0, 1, 65535, 40000};
  std::vector<std::uint8_t> be;
  for (std::uint16_t v : want) {
    be.push_back(static_cast<std::uint8_t>(v >> 8));
    be.push_back(static_cast<std::uint8_t>(v & 0xff));
  }
  px = ofn::core::read_png_file(hand_png("g16.png", 2, 2, 16, 0, be), 64, as_stored);
  ASSERT_TRUE(px.ok()) << px.error();
  EXPECT_EQ(px->format, PngFormat::kGray16);
  EXPECT_EQ(px->samples, want);
  // 1-bit grey is widened to 8 bits: 0 -> 0, 1 -> 255.
  px = ofn::core::read_png_file(hand_png("g1.png", 8, 1, 1, 0, {0xA5}), 64, as_stored);
  ASSERT_TRUE(px.ok()) << px.error();
  EXPECT_EQ(px->bytes, (std::vector<std::uint8_t>{255, 0, 255, 0, 0, 255, 0, 255}));
}

TEST(Png, TheFileLayoutIsReportedAndARefusalIsTheError) {
  // 8-bit RGB, 2 x 1.
  const fs::path rgb = hand_png("rgb.png", 2, 1, 8, 2, {10, 20, 30, 40, 50, 60});
  PngInfo seen;
  Result<PngPixels> px =
      ofn::core::read_png_file(rgb, 64, [&](const PngInfo& info) -> Result<PngFormat> {
        seen = info;
        return ofn::core::failure("expected grey");
      });
  EXPECT_FALSE(px.ok());
  EXPECT_EQ(px.error(), "expected grey");
  EXPECT_TRUE(seen.color);
  EXPECT_FALSE(seen.alpha);
  EXPECT_FALSE(seen.sixteen_bit);
  EXPECT_EQ(seen.width, 2);
  // Decoded to RGB as it is.
  px = ofn::core::read_png_file(
      rgb, 64, [](const PngInfo&) -> Result<PngFormat> { return PngFormat::kRgb8; });
  ASSERT_TRUE(px.ok()) << px.error();
  EXPECT_EQ(px->bytes, (std::vector<std::uint8_t>{10, 20, 30, 40, 50, 60}));
  // Grey + alpha (colour type 4) is reported as alpha.
  px = ofn::core::read_png_file(hand_png("ga.png", 1, 1, 8, 4, {100, 255}), 64,
                                [&](const PngInfo& info) -> Result<PngFormat> {
                                  if (info.alpha) return ofn::core::failure("alpha");
                                  return PngFormat::kGray8;
                                });
  EXPECT_FALSE(px.ok());
  EXPECT_EQ(px.error(), "alpha");
}

TEST(Png, BadFilesAreErrorsNotCrashes) {
  const fs::path dir = ofn::test::fresh_tmp_dir("png_bad");
  auto error_of = [](const fs::path& p, int max_side = 64) {
    const Result<PngPixels> px = ofn::core::read_png_file(p, max_side, as_stored);
    EXPECT_FALSE(px.ok()) << p;
    return px.error();
  };
  EXPECT_EQ(error_of(dir / "missing.png"), "cannot open file: not found");
  // A FIFO is refused, not opened (opening it would block).
  ASSERT_EQ(::mkfifo((dir / "fifo.png").c_str(), 0600), 0);
  const std::string fifo = error_of(dir / "fifo.png");
  EXPECT_EQ(fifo.rfind("cannot open file: ", 0), 0u) << fifo;
  std::ofstream(dir / "text.png") << "not an image at all";
  EXPECT_EQ(error_of(dir / "text.png"), "not a PNG file");
  // A valid file cut short inside its IDAT: libpng's message, no pixels.
  const std::string whole =
      file_bytes(hand_png("whole.png", 16, 16, 8, 0, std::vector<std::uint8_t>(256, 3)));
  std::ofstream(dir / "cut.png", std::ios::binary) << whole.substr(0, whole.size() - 20);
  EXPECT_FALSE(error_of(dir / "cut.png").empty());
  // Larger than the caller's limit.
  EXPECT_EQ(error_of(hand_png("big.png", 65, 1, 8, 0, std::vector<std::uint8_t>(65, 0))),
            "image size out of range (1..64 pixels a side)");
}

TEST(Png, WrittenFilesHoldTheLayoutAndPixelsTheyWereGiven) {
  const fs::path dir = ofn::test::fresh_tmp_dir("png_write");
  // 16-bit grey: IHDR says 16-bit grey (colour type 0); samples come back unchanged.
  const std::vector<std::uint16_t> g16 = {0, 1, 2, 65535, 32768, 12345};
  const Status w16 = write_file(dir / "g16.png", 3, 2, PngFormat::kGray16, g16.data(), false);
  ASSERT_TRUE(w16.ok) << w16.what;
  const std::string b = file_bytes(dir / "g16.png");
  ASSERT_GT(b.size(), 33u);
  EXPECT_EQ(b.substr(12, 4), "IHDR");
  EXPECT_EQ(get_u32(b, 16), 3u);
  EXPECT_EQ(get_u32(b, 20), 2u);
  EXPECT_EQ(static_cast<int>(b[24]), 16);
  EXPECT_EQ(static_cast<int>(b[25]), 0);
  Result<PngPixels> px = ofn::core::read_png_file(dir / "g16.png", 64, as_stored);
  ASSERT_TRUE(px.ok()) << px.error();
  EXPECT_EQ(px->samples, g16);
  // 8-bit RGB, in fast mode and not: colour type 2, the same pixels either way.
  std::vector<std::uint8_t> rgb(4 * 3 * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(i * 37);
  for (bool fast : {true, false}) {
    SCOPED_TRACE(fast);
    const fs::path p = dir / (fast ? "fast.png" : "default.png");
    const Status w = write_file(p, 4, 3, PngFormat::kRgb8, rgb.data(), fast);
    ASSERT_TRUE(w.ok) << w.what;
    const std::string f = file_bytes(p);
    EXPECT_EQ(static_cast<int>(f[24]), 8);
    EXPECT_EQ(static_cast<int>(f[25]), 2);
    px = ofn::core::read_png_file(
        p, 64, [](const PngInfo&) -> Result<PngFormat> { return PngFormat::kRgb8; });
    ASSERT_TRUE(px.ok()) << px.error();
    EXPECT_EQ(px->bytes, rgb);
  }
  const Status empty =
      ofn::core::write_png_stream(nullptr, 0, 3, PngFormat::kRgb8, rgb.data(), false);
  EXPECT_FALSE(empty.ok);
  EXPECT_EQ(empty.what, "empty image");
}

}  // namespace
