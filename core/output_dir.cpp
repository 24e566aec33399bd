#include "core/output_dir.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "core/config.h"

namespace ofn::core {

namespace fs = std::filesystem;

bool is_safe_relative(std::string_view rel) {
  if (rel.empty() || rel.front() == '/') return false;
  std::size_t start = 0;
  while (start <= rel.size()) {
    std::size_t end = rel.find('/', start);
    if (end == std::string_view::npos) end = rel.size();
    const std::string_view part = rel.substr(start, end - start);
    // A trailing '/' (a listed folder) leaves an empty last part; any other empty part is not.
    if (part.empty() && end != rel.size()) return false;
    if (part == "." || part == "..") return false;
    for (const char c : part)
      if (static_cast<unsigned char>(c) < 0x20) return false;
    start = end + 1;
  }
  return true;
}

namespace {

bool lstat_of(const fs::path& p, struct stat* st) {
  return ::lstat(p.c_str(), st) == 0;
}

// Whether `dir` has an entry other than the manifest and the manifest's own temporary files. A
// process killed while it wrote a new folder's first manifest leaves only such a file (the
// folder is made, then its manifest is written under a temporary name and renamed): that folder
// is ofnsim's, and a resumed sweep must be able to open it again.
bool has_entries(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name == OutputDir::kManifestName) continue;
    if (is_temp_name_for(name, OutputDir::kManifestName) && e.is_regular_file(ec) &&
        !e.is_symlink(ec))
      continue;
    return true;
  }
  return false;
}

}  // namespace

bool OutputDir::is_ours_or_empty(const fs::path& dir) {
  struct stat st {};
  if (!lstat_of(dir, &st)) return true;
  if (lstat_of(dir / kManifestName, &st)) return true;
  return !has_entries(dir);
}

OutputDir OutputDir::open(const fs::path& dir, std::string tool, Foreign foreign,
                          std::string_view option) {
  if (dir.empty())
    throw ConfigError({std::string(option), 0, 0}, std::string(option),
                      "expected an output folder, got an empty path");
  std::error_code ec;
  const bool existed = fs::exists(dir, ec);
  if (existed && !fs::is_directory(dir, ec))
    throw ConfigError({std::string(option) + " " + dir.string(), 0, 0}, std::string(option),
                      "expected a folder; " + dir.string() + " exists and is not a folder");
  if (existed && foreign == Foreign::kRefuse && !is_ours_or_empty(dir))
    throw ConfigError(
        {std::string(option) + " " + dir.string(), 0, 0}, std::string(option),
        "expected a new or empty folder, or one ofnsim wrote (with " + std::string(kManifestName) +
            "); " + dir.string() +
            " holds other files, and ofnsim never deletes or replaces what it did not write: "
            "choose another folder, or pass --force-out to add this run's files beside them");
  ensure_writable_dir(dir);
  OutputDir d(dir, std::move(tool));
  d.load();
  return d;
}

void OutputDir::load() {
  written_ = read_manifest(dir_);
}

std::map<std::string, std::set<std::string>> OutputDir::read_manifest(const fs::path& dir) {
  std::map<std::string, std::set<std::string>> written;
  const fs::path m = dir / kManifestName;
  struct stat st {};
  if (!lstat_of(m, &st)) return written;
  if (!S_ISREG(st.st_mode)) throw OutputError(m.string() + " is not a regular file; move it away");
  std::ifstream in(m, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const auto j = nlohmann::json::parse(ss.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("written") || !j["written"].is_object())
    throw OutputError(m.string() +
                      " is not an ofnsim manifest (expected a JSON object with \"written\"); "
                      "move it away or choose another output folder");
  for (const auto& [t, list] : j["written"].items()) {
    if (!list.is_array()) continue;
    for (const auto& e : list)
      if (e.is_string() && is_safe_relative(e.get<std::string>()))
        written[t].insert(e.get<std::string>());
  }
  return written;
}

void OutputDir::save() {
  // Another tool may have written its part since this one loaded the manifest (a sweep's run
  // writes the run's part while the sweep holds the folder): this tool's part is replaced, the
  // others are kept as they are on disk.
  std::map<std::string, std::set<std::string>> disk = read_manifest(dir_);
  disk[tool_] = written_[tool_];
  written_ = std::move(disk);
  nlohmann::json w = nlohmann::json::object();
  for (const auto& [t, list] : written_)
    if (!list.empty()) w[t] = std::vector<std::string>(list.begin(), list.end());
  nlohmann::json j;
  j["ofnsim_manifest"] = 1;
  j["note"] =
      "files ofnsim wrote in this folder, by command; only these are ever removed or "
      "replaced by ofnsim";
  j["written"] = w;
  write_file_atomic(dir_ / kManifestName, j.dump(1) + "\n", Replace::kAllowed);
  dirty_ = false;
}

void OutputDir::remove_previous(std::string_view prefix) {
  auto& mine = written_[tool_];
  std::vector<std::string> dirs;
  for (auto it = mine.begin(); it != mine.end();) {
    const std::string& rel = *it;
    if (rel.compare(0, prefix.size(), prefix) != 0) {
      ++it;
      continue;
    }
    if (rel.back() == '/') {
      dirs.push_back(rel);
      ++it;
      continue;
    }
    const fs::path p = dir_ / rel;
    struct stat st {};
    if (lstat_of(p, &st) && (S_ISREG(st.st_mode) || S_ISLNK(st.st_mode))) {
      if (::unlink(p.c_str()) != 0)
        throw OutputError("cannot remove " + p.string() + " (written by an earlier " + tool_ +
                          "): " + std::strerror(errno));
    }
    it = mine.erase(it);
  }
  // Deepest folders first; a folder that still holds other files stays (and stays listed).
  std::sort(dirs.begin(), dirs.end(),
            [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
  for (const auto& rel : dirs) {
    const fs::path p = dir_ / rel;
    struct stat st {};
    if (!lstat_of(p, &st) || (S_ISDIR(st.st_mode) && ::rmdir(p.c_str()) == 0)) mine.erase(rel);
  }
  save();
}

bool OutputDir::listed(const std::string& rel) const {
  for (const auto& [t, list] : written_)
    if (list.count(rel)) return true;
  return false;
}

OutputFile OutputDir::create(const std::string& rel) {
  if (!is_safe_relative(rel) || rel.back() == '/')
    throw OutputError("internal: unsafe output name '" + rel + "'");
  return OutputFile(this, rel,
                    AtomicFile(dir_ / rel, listed(rel) ? Replace::kAllowed : Replace::kNever));
}

void OutputDir::write(const std::string& rel, std::string_view data) {
  OutputFile f = create(rel);
  f.write(data);
  f.commit();
}

fs::path OutputDir::make_subdir(const std::string& rel) {
  if (!is_safe_relative(rel)) throw OutputError("internal: unsafe output folder '" + rel + "'");
  const fs::path p = dir_ / rel;
  std::error_code ec;
  const bool existed = fs::is_directory(p, ec);
  ensure_writable_dir(p);
  const std::string key = rel.back() == '/' ? rel : rel + "/";
  if (!existed || listed(key)) {
    if (written_[tool_].insert(key).second) save();
  }
  return p;
}

void OutputDir::record(const std::string& rel, bool flush_now) {
  if (!is_safe_relative(rel)) return;
  struct stat st {};
  if (!lstat_of(dir_ / rel, &st) || !S_ISREG(st.st_mode)) return;
  if (written_[tool_].insert(rel).second) dirty_ = true;
  if (flush_now) flush();
}

void OutputDir::record_dir(const std::string& rel) {
  if (!is_safe_relative(rel)) return;
  if (written_[tool_].insert(rel.back() == '/' ? rel : rel + "/").second) save();
}

void OutputDir::flush() {
  if (dirty_) save();
}

bool OutputDir::claimable(const std::string& rel) const {
  if (!is_safe_relative(rel) || rel.back() == '/') return false;
  if (listed(rel)) return true;
  struct stat st {};
  return !lstat_of(dir_ / rel, &st);
}

bool OutputDir::claim(const std::string& rel) {
  return claim_all({rel});
}

bool OutputDir::claim_all(const std::vector<std::string>& rels, std::string* refused) {
  for (const auto& r : rels)
    if (!claimable(r)) {
      if (refused) *refused = r;
      return false;
    }
  bool added = false;
  for (const auto& r : rels) added |= written_[tool_].insert(r).second;
  if (added || dirty_) save();
  return true;
}

void OutputDir::unclaim(const std::string& rel) {
  if (written_[tool_].erase(rel) > 0) save();
}

void OutputFile::commit() {
  // Listed before the rename: a kill between the two leaves the file listed (the next run here
  // removes it), never an unlisted file of ofnsim's that no later run may replace.
  const bool was_listed = dir_->listed(rel_);
  const bool claimed = dir_->claim(rel_);
  try {
    file_.commit();
  } catch (...) {
    if (claimed && !was_listed) dir_->unclaim(rel_);
    throw;
  }
  dir_->record(rel_);
}

}  // namespace ofn::core
