// Helpers shared by the libFuzzer targets: a per-process scratch folder (with links to the
// repository's scenes/ and vehicle/ folders so seeds can include them), file writing, and the
// contract check: an input either loads or throws core::ConfigError; anything else aborts.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "core/config.h"

namespace ofn::fuzz {

/// The scratch folder of this fuzzing process, created on first use:
/// /tmp/ofn_fuzz_<name>_<pid>/ with symlinks scenes -> OFN_SOURCE_DIR/scenes and
/// vehicle -> OFN_SOURCE_DIR/vehicle, meshes -> OFN_SOURCE_DIR/scenes/meshes.
inline const std::filesystem::path& scratch_dir(const char* name) {
  static const std::filesystem::path dir = [name] {
    namespace fs = std::filesystem;
    const fs::path d = fs::temp_directory_path() /
                       ("ofn_fuzz_" + std::string(name) + "_" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::error_code ec;
    fs::create_directory_symlink(fs::path(OFN_SOURCE_DIR) / "scenes", d / "scenes", ec);
    fs::create_directory_symlink(fs::path(OFN_SOURCE_DIR) / "vehicle", d / "vehicle", ec);
    fs::create_directory_symlink(fs::path(OFN_SOURCE_DIR) / "scenes/meshes", d / "meshes", ec);
    return d;
  }();
  return dir;
}

/// Writes `data` to `path` (truncating).
inline void write_bytes(const std::filesystem::path& path, std::string_view data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
}

/// Runs `f`; a core::ConfigError is an accepted rejection, any other exception is a bug and
/// aborts with its message (libFuzzer then saves the input as a crash).
template <typename F>
void expect_load_or_config_error(F&& f) {
  try {
    f();
  } catch (const core::ConfigError&) {
    // Rejected with a clear error: fine.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ofn fuzz: unexpected exception (not core::ConfigError): %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "ofn fuzz: unexpected non-std exception\n");
    std::abort();
  }
}

}  // namespace ofn::fuzz
