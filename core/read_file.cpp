#include "core/read_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace ofn::core {

namespace {

std::string kind_of(mode_t m) {
  if (S_ISREG(m)) return "a regular file";
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO (named pipe)";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

// Opens `path` read-only without blocking and checks that it is a regular file.
Result<int> open_regular(const std::filesystem::path& path, struct stat* st) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    return failure(e == ENOENT ? "not found" : std::string("cannot open: ") + std::strerror(e));
  }
  if (::fstat(fd, st) != 0 || !S_ISREG(st->st_mode)) {
    ::close(fd);
    return failure("expected a regular file, got " + kind_of(st->st_mode));
  }
  return fd;
}

}  // namespace

std::string file_kind(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "missing";
  return kind_of(st.st_mode);
}

Status is_readable_regular_file(const std::filesystem::path& path) {
  struct stat st {};
  const Result<int> fd = open_regular(path, &st);
  if (!fd) return fd.status();
  ::close(*fd);
  return {};
}

Result<std::string> read_regular_file(const std::filesystem::path& path, std::size_t max_bytes) {
  struct stat st {};
  const Result<int> opened = open_regular(path, &st);
  if (!opened) return failure(opened.error());
  const int fd = *opened;
  auto too_large = [&] {
    ::close(fd);
    return failure("larger than " + std::to_string(max_bytes) + " bytes");
  };
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) return too_large();
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      return failure(std::string("cannot read: ") + std::strerror(e));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > max_bytes) return too_large();
  }
  ::close(fd);
  return text;
}

}  // namespace ofn::core
