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

// Opens `path` read-only without blocking and checks that it is a regular file; -1 on failure.
int open_regular(const std::filesystem::path& path, struct stat* st, std::string* error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    if (error) *error = e == ENOENT ? "not found" : std::string("cannot open: ") + std::strerror(e);
    return -1;
  }
  if (::fstat(fd, st) != 0 || !S_ISREG(st->st_mode)) {
    if (error) *error = "expected a regular file, got " + kind_of(st->st_mode);
    ::close(fd);
    return -1;
  }
  return fd;
}

}  // namespace

std::string file_kind(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "missing";
  return kind_of(st.st_mode);
}

bool is_readable_regular_file(const std::filesystem::path& path, std::string* error) {
  struct stat st {};
  const int fd = open_regular(path, &st, error);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

std::optional<std::string> read_regular_file(const std::filesystem::path& path,
                                             std::size_t max_bytes, std::string* error) {
  struct stat st {};
  const int fd = open_regular(path, &st, error);
  if (fd < 0) return std::nullopt;
  auto too_large = [&] {
    if (error) *error = "larger than " + std::to_string(max_bytes) + " bytes";
    ::close(fd);
    return std::nullopt;
  };
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) return too_large();
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (error) *error = std::string("cannot read: ") + std::strerror(errno);
      ::close(fd);
      return std::nullopt;
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > max_bytes) return too_large();
  }
  ::close(fd);
  return text;
}

}  // namespace ofn::core
