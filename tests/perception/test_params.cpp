// Configuration readers: defaults, units, validation, schema.
#include <gtest/gtest.h>

#include "core/config.h"
#include "guidance/intoptoa/perception/perception_params.h"

namespace ofn::perception {
namespace {

PerceptionParams read(const std::string& yaml) {
  const core::ConfigNode root = core::parse_yaml(yaml, "perc.yaml");
  core::Section s(&root, "");
  PerceptionParams p = parse_perception_params(s);
  s.finish();
  return p;
}

TEST(PerceptionParams, DefaultsMatchTheStructs) {
  const PerceptionParams p = read("{}");
  EXPECT_EQ(p.grid.cells, GridParams{}.cells);
  EXPECT_DOUBLE_EQ(p.grid.cell_size, GridParams{}.cell_size);
  EXPECT_EQ(p.grid.filter, GridFilter::kAverage);
  EXPECT_DOUBLE_EQ(p.grid.unseen_lateral_extent, 0.0);  // off unless a scenario asks
  EXPECT_TRUE(p.saturation.enabled);
  EXPECT_DOUBLE_EQ(p.cuboids.merge_overlap_ratio, CuboidParams{}.merge_overlap_ratio);
  EXPECT_DOUBLE_EQ(p.global_path.clearance_horizontal, GlobalPathParams{}.clearance_horizontal);
  EXPECT_EQ(p.global_path.objective, PathObjective::kShortest);
  EXPECT_TRUE(p.cuboid_file.empty());
}

TEST(PerceptionParams, ReadsValuesWithUnits) {
  const PerceptionParams p = read(R"(
grid:
  cells: 80
  cell_size: 2.5 ft
  filter: first_order
  first_order_tau: 15 ft
  ground_height: 3
  unseen_lateral_extent: 30 ft
saturation:
  enabled: false
  edge_band: 3 deg
cuboids:
  merge_overlap_ratio: 50%
global_path:
  clearance_horizontal: 25 ft
  speed: 10 ft/s
  accel_max: 1.64 ft/s^2
  objective: fastest
)");
  EXPECT_EQ(p.grid.cells, 80);
  EXPECT_NEAR(p.grid.cell_size, 0.762, 1e-12);
  EXPECT_EQ(p.grid.filter, GridFilter::kFirstOrder);
  EXPECT_NEAR(p.grid.first_order_tau, 4.572, 1e-12);
  EXPECT_NEAR(p.grid.unseen_lateral_extent, 9.144, 1e-12);
  EXPECT_FALSE(p.saturation.enabled);
  EXPECT_NEAR(p.saturation.edge_band, 3.0 * 3.14159265358979323846 / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.saturation.ground_height, 3.0);  // passed on from the grid
  EXPECT_DOUBLE_EQ(p.global_path.ground_height, 3.0);
  EXPECT_NEAR(p.cuboids.merge_overlap_ratio, 0.5, 1e-12);
  EXPECT_NEAR(p.global_path.clearance_horizontal, 7.62, 1e-12);
  EXPECT_NEAR(p.global_path.speed, 3.048, 1e-12);
  EXPECT_NEAR(p.global_path.accel_max, 1.64 * 0.3048, 1e-12);
  EXPECT_EQ(p.global_path.objective, PathObjective::kFastest);
}

TEST(PerceptionParams, RejectsBadValuesAndUnknownKeys) {
  auto key_of = [](const std::string& yaml) -> std::string {
    try {
      read(yaml);
    } catch (const core::ConfigError& e) {
      return e.key();
    }
    return "(no error)";
  };
  EXPECT_EQ(key_of("grid: {cell_size: -1}"), "grid.cell_size");
  EXPECT_EQ(key_of("grid: {filter: median}"), "grid.filter");
  EXPECT_EQ(key_of("grid: {cells: 10, cell_size: 1, safety_margin: 3}"), "grid.safety_margin");
  EXPECT_EQ(key_of("grid: {cel_size: 1}"), "grid.cel_size");
  EXPECT_EQ(key_of("grid: {unseen_lateral_extent: -1 m}"), "grid.unseen_lateral_extent");
  EXPECT_EQ(key_of("grid: {cells: 10, cell_size: 1, unseen_lateral_extent: 11}"),
            "grid.unseen_lateral_extent");
  EXPECT_EQ(key_of("global_path: {speed: 3 kg}"), "global_path.speed");
  EXPECT_EQ(key_of("global_path: {check_fraction: 0}"), "global_path.check_fraction");
  EXPECT_EQ(key_of("cuboids: {merge_overlap_ratio: 1.5}"), "cuboids.merge_overlap_ratio");
}

TEST(PerceptionParams, SchemaDocumentsEveryKey) {
  core::SchemaRecorder rec;
  core::Section s = core::Section::schema(&rec);
  parse_perception_params(s);
  const std::string md = rec.markdown();
  for (const char* k :
       {"grid.cells", "grid.first_order_tau", "saturation.enabled", "cuboids.blob_threshold",
        "global_path.accel_margin", "global_path.accel_fallback", "returns.consistency",
        "returns.sun_cone_half_angle", "cuboid_file"}) {
    EXPECT_NE(md.find(k), std::string::npos) << k;
  }
}

}  // namespace
}  // namespace ofn::perception
