// The temporary folder of one test process: $TMPDIR/ofn_test_<pid>, created on first use and
// removed when the process exits. Every test's scratch folders live below it, so tests running
// at once (ctest -j, or two suites in two build folders) never share a folder; ofn_test sets
// TMPDIR to the build folder's tmp/ so suites of different build folders do not meet either.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace ofn::test {

namespace detail {
struct ProcessTmp {
  std::filesystem::path dir;
  ProcessTmp()
      : dir(std::filesystem::temp_directory_path() /
            ("ofn_test_" + std::to_string(static_cast<long long>(::getpid())))) {
    std::filesystem::create_directories(dir);
  }
  ~ProcessTmp() {
    // Only the process that made it removes it (a forked child exits with _exit or exec).
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
};
}  // namespace detail

/// This process's own temporary folder (see the file comment).
inline const std::filesystem::path& process_tmp() {
  static const detail::ProcessTmp t;
  return t.dir;
}

/// A folder `name` below process_tmp(), emptied and created.
inline std::filesystem::path fresh_tmp_dir(const std::string& name) {
  const std::filesystem::path d = process_tmp() / name;
  std::error_code ec;
  std::filesystem::remove_all(d, ec);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace ofn::test
