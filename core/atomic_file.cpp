#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/random.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace ofn::core {

namespace {

std::string errno_text(int e) {
  return std::strerror(e);
}

// A fresh name `.NAME.XXXXXXXX.tmp` beside `final` (random hex, so no other program can guess it).
std::filesystem::path temp_name(const std::filesystem::path& final) {
  unsigned char r[4] = {};
  if (::getrandom(r, sizeof r, GRND_NONBLOCK) != static_cast<ssize_t>(sizeof r)) {
    // No entropy yet (early boot): the pid and a counter still make a fresh name, and O_EXCL
    // makes a clash an error instead of an overwrite.
    static std::atomic<unsigned> counter{0};
    const unsigned v = static_cast<unsigned>(::getpid()) * 2654435761u + counter++;
    std::memcpy(r, &v, sizeof r);
  }
  char hex[9];
  std::snprintf(hex, sizeof hex, "%02x%02x%02x%02x", r[0], r[1], r[2], r[3]);
  return final.parent_path() / ("." + final.filename().string() + "." + hex + ".tmp");
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path final_path, Replace replace)
    : final_(std::move(final_path)), replace_(replace) {
  int fd = -1;
  int err = 0;
  for (int attempt = 0; attempt < 16 && fd < 0; ++attempt) {
    tmp_ = temp_name(final_);
    fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    err = errno;
    if (fd < 0 && err != EEXIST) break;
  }
  if (fd < 0) throw OutputError("cannot create " + tmp_.string() + ": " + errno_text(err));
  f_ = ::fdopen(fd, "wb");
  if (!f_) {
    err = errno;
    ::close(fd);
    ::unlink(tmp_.c_str());
    throw OutputError("cannot open " + tmp_.string() + ": " + errno_text(err));
  }
  std::setvbuf(f_, nullptr, _IOFBF, 1 << 16);
}

AtomicFile::AtomicFile(AtomicFile&& o) noexcept
    : final_(std::move(o.final_)), tmp_(std::move(o.tmp_)), f_(o.f_), replace_(o.replace_) {
  o.f_ = nullptr;
}

AtomicFile::~AtomicFile() {
  if (f_) {
    std::fclose(f_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFile::write(std::string_view data) {
  if (!f_) throw OutputError("write after commit: " + final_.string());
  if (data.empty()) return;
  if (std::fwrite(data.data(), 1, data.size(), f_) != data.size())
    throw OutputError("cannot write " + tmp_.string() + ": " + errno_text(errno));
}

void AtomicFile::commit() {
  if (!f_) return;
  auto fail = [&](const std::string& what, int e) {
    ::unlink(tmp_.c_str());
    throw OutputError(what + ": " + errno_text(e));
  };
  if (std::fflush(f_) != 0) {
    const int e = errno;
    std::fclose(f_);
    f_ = nullptr;
    fail("cannot write " + tmp_.string(), e);
  }
  if (::fsync(fileno(f_)) != 0 && errno != EINVAL) {
    const int e = errno;
    std::fclose(f_);
    f_ = nullptr;
    fail("cannot sync " + tmp_.string(), e);
  }
  const int rc = std::fclose(f_);
  f_ = nullptr;
  if (rc != 0) fail("cannot close " + tmp_.string(), errno);
  if (replace_ == Replace::kAllowed) {
    if (::rename(tmp_.c_str(), final_.c_str()) != 0)
      fail("cannot rename " + tmp_.string() + " to " + final_.string(), errno);
  } else {
    try {
      rename_no_replace(tmp_, final_);
    } catch (...) {
      ::unlink(tmp_.c_str());
      throw;
    }
  }
}

bool is_temp_name_for(std::string_view name, std::string_view final_name) {
  constexpr std::size_t kHex = 8;
  const std::size_t want = 1 + final_name.size() + 1 + kHex + 4;
  if (name.size() != want || name.front() != '.') return false;
  if (name.substr(1, final_name.size()) != final_name) return false;
  const std::string_view rest = name.substr(1 + final_name.size());
  if (rest.front() != '.' || rest.substr(1 + kHex) != ".tmp") return false;
  for (const char c : rest.substr(1, kHex))
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

void write_file_atomic(const std::filesystem::path& path, std::string_view data, Replace replace) {
  AtomicFile f(path, replace);
  f.write(data);
  f.commit();
}

void rename_no_replace(const std::filesystem::path& from, const std::filesystem::path& to) {
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return;
  int e = errno;
  if (e == EINVAL || e == ENOSYS) {
    // The file system has no RENAME_NOREPLACE: link() fails on an existing name just as well.
    if (::link(from.c_str(), to.c_str()) == 0) {
      ::unlink(from.c_str());
      return;
    }
    e = errno;
  }
  if (e == EEXIST)
    throw OutputError("refusing to replace " + to.string() +
                      ": it exists and ofnsim did not write it there (it is not in the folder's "
                      ".ofnsim-manifest.json); move it away or choose another output folder");
  throw OutputError("cannot rename " + from.string() + " to " + to.string() + ": " + errno_text(e));
}

void ensure_writable_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create output folder " + dir.string() + ": " + ec.message());
  if (!std::filesystem::is_directory(dir, ec))
    throw OutputError("output path is not a folder: " + dir.string());
  if (::access(dir.c_str(), W_OK) != 0)
    throw OutputError("output folder is not writable: " + dir.string() + ": " + errno_text(errno));
}

}  // namespace ofn::core
