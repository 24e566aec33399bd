// Reading input files safely: only regular files (a FIFO, a device or a socket named as an input
// would block or never end), opened without blocking and read with a size bound.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include "core/error.h"

namespace ofn::core {

/// What kind of thing `path` is, for messages: "a regular file", "a directory", "a FIFO (named
/// pipe)", "a character device", "a block device", "a socket", "missing", ...
std::string file_kind(const std::filesystem::path& path);

/// Reads the whole of `path` if it is a regular file of at most `max_bytes`. A failure names the
/// reason ("not found", "expected a regular file, got a FIFO (named pipe)", "larger than N
/// bytes", ...), without the path. Never blocks on a FIFO.
Result<std::string> read_regular_file(const std::filesystem::path& path, std::size_t max_bytes);

/// Whether `path` can be opened as a regular file without blocking (checked on the opened file,
/// so a FIFO is never waited on); fails as read_regular_file does.
Status is_readable_regular_file(const std::filesystem::path& path);

}  // namespace ofn::core
