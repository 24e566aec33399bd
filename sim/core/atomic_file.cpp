#include "sim/core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace ofn::core {

namespace {
std::string errno_text() {
  return std::strerror(errno);
}
}  // namespace

AtomicFile::AtomicFile(std::filesystem::path final_path) : final_(std::move(final_path)) {
  tmp_ = final_.parent_path() / ("." + final_.filename().string() + ".tmp");
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (!f_) throw OutputError("cannot create " + tmp_.string() + ": " + errno_text());
  std::setvbuf(f_, nullptr, _IOFBF, 1 << 16);
}

AtomicFile::~AtomicFile() {
  if (f_) {
    std::fclose(f_);
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicFile::write(std::string_view data) {
  if (!f_) throw OutputError("write after commit: " + final_.string());
  if (data.empty()) return;
  if (std::fwrite(data.data(), 1, data.size(), f_) != data.size())
    throw OutputError("cannot write " + tmp_.string() + ": " + errno_text());
}

void AtomicFile::commit() {
  if (!f_) return;
  if (std::fflush(f_) != 0)
    throw OutputError("cannot write " + tmp_.string() + ": " + errno_text());
  if (::fsync(fileno(f_)) != 0 && errno != EINVAL)
    throw OutputError("cannot sync " + tmp_.string() + ": " + errno_text());
  if (std::fclose(f_) != 0) {
    f_ = nullptr;
    throw OutputError("cannot close " + tmp_.string() + ": " + errno_text());
  }
  f_ = nullptr;
  std::error_code ec;
  std::filesystem::rename(tmp_, final_, ec);
  if (ec) {
    std::filesystem::remove(tmp_, ec);
    throw OutputError("cannot rename " + tmp_.string() + " to " + final_.string() + ": " +
                      ec.message());
  }
}

void write_file_atomic(const std::filesystem::path& path, std::string_view data) {
  AtomicFile f(path);
  f.write(data);
  f.commit();
}

void ensure_writable_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create output folder " + dir.string() + ": " + ec.message());
  if (!std::filesystem::is_directory(dir, ec))
    throw OutputError("output path is not a folder: " + dir.string());
  if (::access(dir.c_str(), W_OK) != 0)
    throw OutputError("output folder is not writable: " + dir.string() + ": " + errno_text());
}

}  // namespace ofn::core
