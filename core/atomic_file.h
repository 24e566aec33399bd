// Files that appear complete or not at all: written under a fresh temporary name in the same
// folder (created with O_CREAT|O_EXCL|O_NOFOLLOW, so a planted file or symlink is never opened),
// flushed, then renamed onto the final name. A crash or kill leaves at most a `.NAME.XXXXXXXX.tmp`
// file and never a partial final file.
//
// By default the final name must not exist yet (the rename is RENAME_NOREPLACE): the program
// never replaces a file it did not write. Replacing is allowed only when the caller knows it wrote
// the old file, i.e. through core::OutputDir (output_dir.h), which keeps the list.
#pragma once

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace ofn::core {

/// Error writing an output file (unwritable folder, full disk, a name taken by a file the program
/// did not write). what() names the file.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Whether commit() may replace an existing file at the final name.
enum class Replace {
  kNever,    ///< an existing final name is an error (the default)
  kAllowed,  ///< the caller wrote the old file (checked through a manifest)
};

/// A buffered output file that is renamed into place by commit(). Destroyed without commit(),
/// it removes its temporary file. Throws OutputError on any write failure.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path final_path, Replace replace = Replace::kNever);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  AtomicFile(AtomicFile&& o) noexcept;
  AtomicFile& operator=(AtomicFile&&) = delete;

  void write(std::string_view data);
  /// The open temporary file, for libraries that write to a FILE* (libpng). Null after commit().
  std::FILE* stream() { return f_; }
  /// Flushes, fsyncs and renames into place. Throws OutputError on failure (the temporary file is
  /// removed and the final name is untouched).
  void commit();
  const std::filesystem::path& path() const { return final_; }

 private:
  std::filesystem::path final_;
  std::filesystem::path tmp_;
  std::FILE* f_ = nullptr;
  Replace replace_ = Replace::kNever;
};

/// Writes a whole file atomically; the final name must not exist (Replace::kNever) unless
/// `replace` says so.
void write_file_atomic(const std::filesystem::path& path, std::string_view data,
                       Replace replace = Replace::kNever);

/// Renames `from` onto `to` without replacing an existing `to` (renameat2 RENAME_NOREPLACE, or
/// link + unlink where the file system lacks it). Throws OutputError naming both on failure.
void rename_no_replace(const std::filesystem::path& from, const std::filesystem::path& to);

/// Whether `name` (a file name, no folder) is the form of an AtomicFile's temporary name for a
/// file named `final_name`: `.FINAL.XXXXXXXX.tmp`, eight lower-case hex digits.
bool is_temp_name_for(std::string_view name, std::string_view final_name);

/// Creates a folder (and parents); throws OutputError naming it if it cannot be created or
/// written to.
void ensure_writable_dir(const std::filesystem::path& dir);

}  // namespace ofn::core
