// Helpers shared by the kernel tests: temporary folders, file reading, a counting guidance.
#pragma once

#include "tests/test_tmp.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace ofn::test {

/// A per-test folder under the temporary directory (not emptied).
inline std::filesystem::path test_dir(const std::string& name) {
  return process_tmp() / ("sim_" + name);
}

/// The same folder, emptied.
inline std::filesystem::path fresh_dir(const std::string& name) {
  auto d = test_dir(name);
  std::filesystem::remove_all(d);
  return d;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

/// Every entry below `dir` (relative path, and the contents of regular files), sorted.
inline std::map<std::string, std::string> tree_of(const std::filesystem::path& dir) {
  std::map<std::string, std::string> t;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    t[std::filesystem::relative(e.path(), dir).string()] =
        e.is_regular_file() ? read_text(e.path()) : std::string("<dir>");
  return t;
}

inline std::string source_path(const std::string& rel) {
  return std::string(OFN_SOURCE_DIR) + "/" + rel;
}

}  // namespace ofn::test
