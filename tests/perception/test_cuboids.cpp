// Blob extraction on synthetic grids, cuboid footprints and the database's insert/merge rules,
// the JSON exchange format.
#include <gtest/gtest.h>
#include "tests/test_tmp.h"

#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/config.h"
#include "guidance/intoptoa/perception/cuboid_db.h"
#include "guidance/intoptoa/perception/cuboid_json.h"
#include "guidance/intoptoa/perception/obstacle_grid.h"

namespace ofn::perception {
namespace {

// 40 x 40 grid of 1 m cells, no filter, leg along x, vehicle at the origin: origin cell
// (-8, -20).
ObstacleGrid make_grid(double leg = 0.0) {
  GridParams p;
  p.cells = 40;
  p.cell_size = 1.0;
  p.safety_margin = 0.0;
  p.filter = GridFilter::kNone;
  ObstacleGrid g(p);
  g.follow({0.0, 0.0}, leg);
  return g;
}

void block(ObstacleGrid& g, int i0, int i1, int j0, int j1, double z, std::uint8_t f = 0) {
  for (int i = i0; i <= i1; ++i) {
    for (int j = j0; j <= j1; ++j) {
      const Eigen::Vector2d c = g.cell_center_W(i, j);
      g.map_point({c.x(), c.y(), z}, f);
    }
  }
  ASSERT_TRUE(g.filter().ok);
}

TEST(Blobs, OneBlockGivesOneBlobAndItsCuboid) {
  ObstacleGrid g = make_grid();
  block(g, 10, 14, 20, 27, 8.0);
  BlobScratch sc;
  const auto blobs = detect_blobs(g, CuboidParams{}, sc);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_EQ(blobs[0].i0, 10);
  EXPECT_EQ(blobs[0].i1, 14);
  EXPECT_EQ(blobs[0].j0, 20);
  EXPECT_EQ(blobs[0].j1, 27);
  EXPECT_EQ(blobs[0].cells, 40);
  EXPECT_DOUBLE_EQ(blobs[0].max_height, 8.0);
  const Cuboid c = blob_to_cuboid(g, blobs[0]);
  // Cells 10..14 along x start at world x = (-8 + 10) = 2 and end at 7; y from 0 to 8.
  EXPECT_NEAR(c.center_W.x(), 4.5, 1e-12);
  EXPECT_NEAR(c.center_W.y(), 4.0, 1e-12);
  EXPECT_NEAR(c.half_size.x(), 2.5, 1e-12);
  EXPECT_NEAR(c.half_size.y(), 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.z_min, 0.0);
  EXPECT_DOUBLE_EQ(c.z_max, 8.0);
  EXPECT_FALSE(c.extends_up);
}

TEST(Blobs, CuboidIsOrientedWithTheGridFrame) {
  const double leg = 0.5 * std::numbers::pi;
  ObstacleGrid g = make_grid(leg);
  block(g, 10, 14, 20, 27, 8.0);
  BlobScratch sc;
  const auto blobs = detect_blobs(g, CuboidParams{}, sc);
  ASSERT_EQ(blobs.size(), 1u);
  const Cuboid c = blob_to_cuboid(g, blobs[0]);
  // Grid frame centre (4.5, 4.0) -> world (-4.0, 4.5).
  EXPECT_NEAR(c.center_W.x(), -4.0, 1e-12);
  EXPECT_NEAR(c.center_W.y(), 4.5, 1e-12);
  EXPECT_DOUBLE_EQ(c.yaw, leg);
}

TEST(Blobs, TwoTouchingBlocksAreOneBlobTwoApartAreTwo) {
  {
    ObstacleGrid g = make_grid();
    block(g, 10, 14, 20, 24, 8.0);
    block(g, 15, 19, 22, 26, 12.0);  // shares the edge i = 14|15 over j = 22..24
    BlobScratch sc;
    const auto blobs = detect_blobs(g, CuboidParams{}, sc);
    ASSERT_EQ(blobs.size(), 1u);
    EXPECT_EQ(blobs[0].cells, 50);
    EXPECT_EQ(blobs[0].i0, 10);
    EXPECT_EQ(blobs[0].i1, 19);
    EXPECT_EQ(blobs[0].j0, 20);
    EXPECT_EQ(blobs[0].j1, 26);
    EXPECT_DOUBLE_EQ(blobs[0].max_height, 12.0);
  }
  {
    ObstacleGrid g = make_grid();
    block(g, 10, 14, 20, 24, 8.0);
    block(g, 16, 19, 20, 24, 12.0);  // one empty column between
    BlobScratch sc;
    const auto blobs = detect_blobs(g, CuboidParams{}, sc);
    ASSERT_EQ(blobs.size(), 2u);
    EXPECT_DOUBLE_EQ(blobs[0].max_height, 8.0);
    EXPECT_DOUBLE_EQ(blobs[1].max_height, 12.0);
  }
  {
    // Touching only at a corner: two blobs with 4-connectivity, one with 8.
    ObstacleGrid g = make_grid();
    block(g, 10, 14, 20, 24, 8.0);
    block(g, 15, 19, 25, 29, 8.0);
    BlobScratch sc;
    CuboidParams p;
    EXPECT_EQ(detect_blobs(g, p, sc).size(), 2u);
    p.eight_connected = true;
    EXPECT_EQ(detect_blobs(g, p, sc).size(), 1u);
  }
}

TEST(Blobs, ThresholdAndMinimumSizeDropLowAndTinyRegions) {
  ObstacleGrid g = make_grid();
  block(g, 10, 14, 20, 24, 1.5);  // below the 2 m threshold
  block(g, 30, 30, 5, 5, 9.0);    // a single cell
  block(g, 20, 22, 5, 7, 9.0);
  BlobScratch sc;
  const auto blobs = detect_blobs(g, CuboidParams{}, sc);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_EQ(blobs[0].i0, 20);
}

TEST(Blobs, FlagsOfCellsMarkTheCuboid) {
  ObstacleGrid g = make_grid();
  block(g, 10, 14, 20, 24, 8.0);
  block(g, 12, 12, 22, 22, 9.0, kCellTopUnseen | kCellLateralEdge);
  BlobScratch sc;
  const auto blobs = detect_blobs(g, CuboidParams{}, sc);
  ASSERT_EQ(blobs.size(), 1u);
  const Cuboid c = blob_to_cuboid(g, blobs[0]);
  EXPECT_TRUE(c.extends_up);
  EXPECT_TRUE(c.extends_lateral);
}

Cuboid box(double x, double y, double hx, double hy, double yaw = 0.0, double top = 10.0) {
  Cuboid c;
  c.center_W = {x, y};
  c.half_size = {hx, hy};
  c.yaw = yaw;
  c.z_max = top;
  return c;
}

TEST(CuboidFootprint, OverlapAreasAgainstHandValues) {
  // Two axis-aligned 2 x 2 squares offset by (1, 0.5): overlap 1 x 1.5.
  EXPECT_NEAR(footprint_overlap(box(0, 0, 1, 1), box(1, 0.5, 1, 1)), 1.5, 1e-12);
  // Disjoint.
  EXPECT_NEAR(footprint_overlap(box(0, 0, 1, 1), box(3, 0, 1, 1)), 0.0, 1e-12);
  // A unit square and its copy turned 45 deg about the same centre: a regular octagon of area
  // 2 (sqrt(2) - 1) for side 1.
  EXPECT_NEAR(footprint_overlap(box(0, 0, 0.5, 0.5), box(0, 0, 0.5, 0.5, std::numbers::pi / 4)),
              2.0 * (std::sqrt(2.0) - 1.0), 1e-12);
  // Containment: the small one's area.
  EXPECT_NEAR(footprint_overlap(box(0, 0, 5, 5, 0.3), box(1, 1, 1, 0.5, 1.1)), 2.0, 1e-12);
  EXPECT_NEAR(footprint_area(box(0, 0, 2, 3)), 24.0, 1e-12);
}

TEST(CuboidDatabase, InsertsMergesInsideAndMergesByOverlapRatio) {
  CuboidDatabase db;  // ratio 0.3
  EXPECT_EQ(db.insert_or_merge(box(0, 0, 5, 5)), MergeAction::kInserted);
  // (a) inside: raises the top, keeps the footprint.
  EXPECT_EQ(db.insert_or_merge(box(1, 1, 2, 2, 0.0, 14.0)), MergeAction::kMergedInside);
  ASSERT_EQ(db.size(), 1u);
  EXPECT_DOUBLE_EQ(db.cuboids()[0].z_max, 14.0);
  EXPECT_NEAR(db.cuboids()[0].half_size.x(), 5.0, 1e-12);
  // (b) small overlap: 1 x 10 of 100 -> ratio 0.1 -> new cuboid.
  EXPECT_EQ(db.insert_or_merge(box(9, 0, 5, 5)), MergeAction::kInserted);
  ASSERT_EQ(db.size(), 2u);
  EXPECT_EQ(db.cuboids()[1].id, 1);
  // (c) overlap 5 x 10 of 100 (ratio 0.5): merged into the bounding rectangle of both.
  CuboidDatabase db2;
  db2.insert_or_merge(box(0, 0, 5, 5));
  EXPECT_EQ(db2.insert_or_merge(box(5, 0, 5, 5, 0.0, 7.0)), MergeAction::kMerged);
  ASSERT_EQ(db2.size(), 1u);
  const Cuboid& m = db2.cuboids()[0];
  EXPECT_NEAR(m.center_W.x(), 2.5, 1e-12);
  EXPECT_NEAR(m.half_size.x(), 7.5, 1e-12);
  EXPECT_NEAR(m.half_size.y(), 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.z_max, 10.0);
  EXPECT_EQ(m.observations, 2);
}

TEST(CuboidDatabase, BlockSeenGrowingAcrossUpdatesIsMergedIntoOneCuboid) {
  CuboidDatabase db;
  ObstacleGrid g = make_grid();
  // First update: the front part of a building.
  block(g, 20, 24, 15, 24, 10.0);
  auto s1 = db.update_from_grid(g);
  EXPECT_EQ(s1.inserted, 1);
  ASSERT_EQ(db.size(), 1u);
  // Second update: more of it (cells 20..31), a little taller.
  block(g, 25, 31, 15, 24, 12.0);
  auto s2 = db.update_from_grid(g);
  EXPECT_EQ(s2.blobs, 1);
  EXPECT_EQ(s2.merged, 1);
  ASSERT_EQ(db.size(), 1u);
  const Cuboid c = db.cuboids()[0];
  // World x from -8 + 20 = 12 to -8 + 32 = 24; y from -5 to 5.
  EXPECT_NEAR(c.center_W.x(), 18.0, 1e-12);
  EXPECT_NEAR(c.half_size.x(), 6.0, 1e-12);
  EXPECT_NEAR(c.center_W.y(), 0.0, 1e-12);
  EXPECT_NEAR(c.half_size.y(), 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.z_max, 12.0);
  // The vehicle flies on; the front of the building leaves the grid. The remaining blob lies
  // inside the stored cuboid, which keeps its full extent.
  // Vehicle at x = 26: origin cell 18, so the old cells 20..25 (world x 12..18) leave.
  g.follow({26.0, 0.0}, 0.0);
  ASSERT_TRUE(g.filter().ok);
  auto s3 = db.update_from_grid(g);
  EXPECT_EQ(s3.merged_inside, 1);
  ASSERT_EQ(db.size(), 1u);
  EXPECT_NEAR(db.cuboids()[0].half_size.x(), 6.0, 1e-12);
}

TEST(CuboidDatabase, NewerTallerObservationClearsTopUnseen) {
  CuboidDatabase db;
  Cuboid a = box(0, 0, 5, 5, 0.0, 10.0);
  a.extends_up = true;
  db.insert_or_merge(a);
  EXPECT_TRUE(db.cuboids()[0].extends_up);
  db.insert_or_merge(box(0, 0, 5, 5, 0.0, 18.0));  // top now seen at 18 m
  EXPECT_FALSE(db.cuboids()[0].extends_up);
  EXPECT_DOUBLE_EQ(db.cuboids()[0].z_max, 18.0);
}

TEST(CuboidJson, RoundTripIsExact) {
  std::vector<Cuboid> cs = {box(1.0 / 3.0, -2.5, 4.0, 0.1, 0.7, 22.25), box(100, 50, 3, 3)};
  cs[0].id = 4;
  cs[0].extends_lateral = true;
  cs[0].source = "ground \"station\"";
  cs[1].id = 9;
  const auto back = cuboids_from_json(cuboids_to_json(cs), "test");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].id, 4);
  EXPECT_EQ(back[0].center_W.x(), cs[0].center_W.x());
  EXPECT_EQ(back[0].yaw, cs[0].yaw);
  EXPECT_EQ(back[0].z_max, 22.25);
  EXPECT_TRUE(back[0].extends_lateral);
  EXPECT_FALSE(back[0].extends_up);
  EXPECT_EQ(back[0].source, "ground \"station\"");
  EXPECT_EQ(back[1].id, 9);
  // File round trip.
  const auto path = ofn::test::process_tmp() / "perception_cuboids.json";
  save_cuboids_file(path, cs);
  EXPECT_EQ(load_cuboids_file(path).size(), 2u);
  std::filesystem::remove(path);
}

TEST(CuboidJson, DefaultsAndExternalSource) {
  const auto cs = cuboids_from_json(
      R"({"cuboids": [{"center_m": [1, 2], "half_size_m": [3, 4], "z_max_m": 5}]})", "gcs", "gcs");
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_EQ(cs[0].id, 0);
  EXPECT_EQ(cs[0].source, "gcs");
  EXPECT_DOUBLE_EQ(cs[0].z_min, 0.0);
  CuboidDatabase db;
  db.insert_or_merge(box(1, 2, 3, 4));
  const auto st = db.merge_external(cs);
  EXPECT_EQ(st.merged_inside, 1);
  EXPECT_EQ(db.size(), 1u);
}

TEST(CuboidJson, BadInputThrowsConfigErrorNamingTheKey) {
  auto expect_error = [](const std::string& text, const std::string& key) {
    try {
      cuboids_from_json(text, "db.json");
      ADD_FAILURE() << "no error for " << text;
    } catch (const core::ConfigError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_NE(std::string(e.what()).find("db.json"), std::string::npos) << e.what();
    }
  };
  expect_error(R"({"cuboids": [{"center_m": [1, 2], "z_max_m": 5}]})", "cuboids[0].half_size_m");
  expect_error(R"({"cuboids": [{"center_m": [1], "half_size_m": [1, 1], "z_max_m": 5}]})",
               "cuboids[0].center_m");
  expect_error(R"({"cuboids": [{"center_m": [1, 1], "half_size_m": [-1, 1], "z_max_m": 5}]})",
               "cuboids[0].half_size_m");
  expect_error(R"({"cuboids": [{"center_m": [1, 1], "half_size_m": [1, 1], "z_max_m": 5,
                  "colour": "red"}]})",
               "cuboids[0].colour");
  expect_error(R"({"cuboids": [], "version": 2})", "version");
  expect_error(R"({"cubes": []})", "cubes");
  try {
    cuboids_from_json("{\"cuboids\": [\n  {,}]}", "db.json");
    ADD_FAILURE();
  } catch (const core::ConfigError& e) {
    EXPECT_EQ(e.loc().line, 2) << e.what();
  }
  EXPECT_THROW(load_cuboids_file("/nonexistent/cuboids.json"), core::ConfigError);
}

}  // namespace
}  // namespace ofn::perception
