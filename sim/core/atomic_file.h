// Files that appear complete or not at all: written under a temporary name in the same folder,
// flushed, then renamed over the final name. A crash or kill leaves at most a `.NAME.tmp` file.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace ofn::core {

/// Error writing an output file (unwritable folder, full disk). what() names the file.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A buffered output file that is renamed into place by commit(). Destroyed without commit(),
/// it removes its temporary file. Throws OutputError on any write failure.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path final_path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view data);
  /// Flushes, fsyncs and renames into place. Throws OutputError on failure.
  void commit();
  const std::filesystem::path& path() const { return final_; }

 private:
  std::filesystem::path final_;
  std::filesystem::path tmp_;
  std::FILE* f_ = nullptr;
};

/// Writes a whole file atomically.
void write_file_atomic(const std::filesystem::path& path, std::string_view data);

/// Creates a folder (and parents); throws OutputError naming it if it cannot be created or
/// written to.
void ensure_writable_dir(const std::filesystem::path& dir);

}  // namespace ofn::core
