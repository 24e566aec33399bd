// An output folder and the manifest of what ofnsim wrote there. The program never deletes or
// replaces a file it did not write: every tool that writes into a folder (run, bench, sweep,
// render, baseline, studies) lists its files in `.ofnsim-manifest.json`, removes only what its own
// earlier invocation listed, and replaces only listed files (atomic_file.h refuses the rest).
//
//   OutputDir out = OutputDir::open(dir, "run", OutputDir::Foreign::kRefuse, "--out");
//   out.remove_previous();                 // the earlier run's files, nothing else
//   out.write("summary.json", text);       // atomic, recorded in the manifest
//
// A folder is "foreign" if it exists, is not empty and has no manifest. Tools whose folder is a
// unit (a run, a bench report, a sweep) refuse a foreign folder unless the user asks for it
// (`--force-out`); even then nothing there is deleted or replaced.
#pragma once

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/atomic_file.h"

namespace ofn::core {

class OutputDir;

/// An AtomicFile that records itself in its OutputDir when committed.
class OutputFile {
 public:
  void write(std::string_view data) { file_.write(data); }
  std::FILE* stream() { return file_.stream(); }
  /// Renames the file into place, then lists it in the manifest. Throws OutputError.
  void commit();
  const std::filesystem::path& path() const { return file_.path(); }

 private:
  friend class OutputDir;
  OutputFile(OutputDir* dir, std::string rel, AtomicFile file)
      : dir_(dir), rel_(std::move(rel)), file_(std::move(file)) {}
  OutputDir* dir_;
  std::string rel_;
  AtomicFile file_;
};

/// A folder the program writes into, with its manifest. Not thread-safe: one writer per folder.
class OutputDir {
 public:
  /// What to do with a folder that exists, is not empty and has no manifest.
  enum class Foreign { kRefuse, kAllow };
  static constexpr const char* kManifestName = ".ofnsim-manifest.json";

  /// Opens `dir` for `tool`, creating it (and its parents) if missing. A foreign folder with
  /// kRefuse throws ConfigError naming `option` (the command-line option that gave the folder),
  /// before anything is written. Throws OutputError if the folder cannot be created or written,
  /// or its manifest cannot be read.
  static OutputDir open(const std::filesystem::path& dir, std::string tool, Foreign foreign,
                        std::string_view option = "--out");

  /// Whether `dir` could be opened with kRefuse (it is missing, empty, or has a manifest).
  static bool is_ours_or_empty(const std::filesystem::path& dir);

  /// Removes the files this tool listed before whose relative path starts with `prefix` (all if
  /// empty): regular files and symlinks only, then listed sub-folders that are left empty.
  void remove_previous(std::string_view prefix = {});

  /// A new file at `rel` (relative, '/'-separated); it may replace only a listed file.
  OutputFile create(const std::string& rel);
  /// Writes a whole file atomically and lists it.
  void write(const std::string& rel, std::string_view data);
  /// Creates the sub-folder `rel` (and lists it, so an emptied one is removed later).
  std::filesystem::path make_subdir(const std::string& rel);
  /// Lists a file something else wrote for this tool (a child process, a plug-in), if it is a
  /// regular file under the folder. `flush` false defers the manifest write to flush().
  void record(const std::string& rel, bool flush = true);
  /// Lists `rel` before the file is placed there (by this tool, a child process or a plug-in), so
  /// that a process killed after placing it leaves it listed and the next invocation removes or
  /// replaces it. Lists nothing and returns false if `rel` is unsafe or names a file that exists
  /// and is not listed (not ofnsim's: it must not be replaced). The manifest is written before
  /// this returns. A listed name whose file never appears is harmless.
  bool claim(const std::string& rel);
  /// claim() of each name with one manifest write; false (and nothing listed) if any is refused,
  /// with the first refused name in `*refused` if given.
  bool claim_all(const std::vector<std::string>& rels, std::string* refused = nullptr);
  /// Takes back a claim whose file was not placed (the write failed); only for a name that was
  /// not listed before its claim.
  void unclaim(const std::string& rel);
  /// Lists the sub-folder `rel`, which this tool (or a plug-in for it) created.
  void record_dir(const std::string& rel);
  /// Writes the manifest if record(..., false) left it behind.
  void flush();
  /// Whether `rel` is listed by any tool.
  bool listed(const std::string& rel) const;

  const std::filesystem::path& path() const { return dir_; }
  std::filesystem::path operator/(const std::string& rel) const { return dir_ / rel; }

 private:
  OutputDir(std::filesystem::path dir, std::string tool)
      : dir_(std::move(dir)), tool_(std::move(tool)) {}
  static std::map<std::string, std::set<std::string>> read_manifest(
      const std::filesystem::path& dir);
  void load();
  void save();
  bool claimable(const std::string& rel) const;
  std::filesystem::path dir_;
  std::string tool_;
  std::map<std::string, std::set<std::string>> written_;  ///< tool -> relative paths
  bool dirty_ = false;
};

/// Checks a relative output path: not empty, not absolute, no "." or ".." component.
bool is_safe_relative(std::string_view rel);

}  // namespace ofn::core
