// Reading input files safely: only regular files (a FIFO, a device or a socket named as an input
// would block or never end), opened without blocking and read with a size bound.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace ofn::core {

/// What kind of thing `path` is, for messages: "a regular file", "a directory", "a FIFO (named
/// pipe)", "a character device", "a block device", "a socket", "missing", ...
std::string file_kind(const std::filesystem::path& path);

/// Reads the whole of `path` if it is a regular file of at most `max_bytes`. On failure returns
/// nullopt and sets `error` to the reason ("not found", "expected a regular file, got a FIFO
/// (named pipe)", "larger than N bytes", ...), without the path. Never blocks on a FIFO.
std::optional<std::string> read_regular_file(const std::filesystem::path& path,
                                             std::size_t max_bytes, std::string* error);

/// Whether `path` can be opened as a regular file without blocking (checked on the opened file,
/// so a FIFO is never waited on). Sets `error` as read_regular_file does.
bool is_readable_regular_file(const std::filesystem::path& path, std::string* error);

}  // namespace ofn::core
