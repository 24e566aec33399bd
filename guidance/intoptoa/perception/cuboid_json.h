// JSON exchange format of the cuboid database (thesis §7.3.6: a database loaded before flight,
// written after, or shared by a ground station or another vehicle). Documented in
// docs/perception.md:
//
//   {"format": "ofnsim-cuboids", "version": 1,
//    "cuboids": [{"id": 0, "center_m": [x, y], "half_size_m": [hx, hy], "yaw_rad": 0.0,
//                 "z_min_m": 0.0, "z_max_m": 20.0, "extends_up": false,
//                 "extends_lateral": false, "observations": 1, "source": "grid"}]}
//
// World frame W (z up). Required per cuboid: center_m, half_size_m, z_max_m; the rest default
// (id: position in the list, yaw 0, z_min 0, flags false, observations 1, source = the reader's
// source name). Unknown keys are errors.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "guidance/intoptoa/perception/cuboid_db.h"

namespace ofn::perception {

/// The JSON text of a list of cuboids (numbers with 17 significant digits: round trip exact;
/// a cuboid with id < 0, i.e. not from a database, is written without "id").
std::string cuboids_to_json(const std::vector<Cuboid>& cuboids);

/// Parses the JSON text. `origin` names the text in messages (a file name, "ground station");
/// cuboids without a "source" get `source_name`. Throws core::ConfigError naming the origin,
/// the line and column (syntax errors) or the key ("cuboids[2].half_size_m") and what was
/// expected.
std::vector<Cuboid> cuboids_from_json(std::string_view text, const std::string& origin,
                                      const std::string& source_name = "file");

/// Reads a file (at most 64 MiB) with cuboids_from_json; throws core::ConfigError.
std::vector<Cuboid> load_cuboids_file(const std::filesystem::path& path);
/// Writes the file atomically; throws core::OutputError. An existing file is replaced only if
/// `replace` (the caller wrote it).
void save_cuboids_file(const std::filesystem::path& path, const std::vector<Cuboid>& cuboids,
                       bool replace = false);

}  // namespace ofn::perception
