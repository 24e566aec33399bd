// Configuration readers for the perception and global-path parameters. Each `parse_*` reads the
// keys of its struct from a Section (numbers accept units: "2.5 ft", "10 ft/s", "2 deg") and
// leaves `finish()` to the caller; `parse_perception_params` reads the five sub-sections
// `grid`, `saturation`, `cuboids`, `global_path` and finishes each of them.
#pragma once

#include <filesystem>

#include "core/config.h"
#include "guidance/intoptoa/perception/cuboid_db.h"
#include "guidance/intoptoa/perception/global_path.h"
#include "guidance/intoptoa/perception/obstacle_grid.h"
#include "guidance/intoptoa/perception/return_filter.h"
#include "guidance/intoptoa/perception/saturation.h"

namespace ofn::perception {

GridParams parse_grid_params(core::Section& s);
SaturationParams parse_saturation_params(core::Section& s);
CuboidParams parse_cuboid_params(core::Section& s);
GlobalPathParams parse_global_path_params(core::Section& s);

/// Everything the perception layer of INTOPTOA reads.
struct PerceptionParams {
  GridParams grid;
  SaturationParams saturation;
  CuboidParams cuboids;
  GlobalPathParams global_path;
  ReturnFilterParams returns;         ///< false-return rejection before the grid
  std::filesystem::path cuboid_file;  ///< cuboids loaded before flight (empty: none)
};

/// Reads `grid`, `saturation`, `cuboids`, `global_path` sub-sections and `cuboid_file` from `s`
/// (does not finish `s`). The ground height of the grid is passed on to the saturation detector
/// and the global path; a cross-check rejects a safety margin wider than a quarter of the grid.
PerceptionParams parse_perception_params(core::Section& s);

}  // namespace ofn::perception
