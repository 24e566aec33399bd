// Sensor saturation (thesis §6.3): a wall that fills the view, a pole, a low wall, the switch,
// the window, and the flags carried through the grid into the cuboid.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "guidance/intoptoa/perception/cuboid_db.h"
#include "guidance/intoptoa/perception/obstacle_grid.h"
#include "guidance/intoptoa/perception/saturation.h"

namespace ofn::perception {
namespace {

constexpr double kDegrees = std::numbers::pi / 180.0;

struct Beam {
  Eigen::Vector3d origin, end;
  bool hit;
};

// A vertically scanning LIDAR at (0, 0, 10) swept in azimuth (yawing) over +-20 deg, elevations
// +-15 deg, 1 deg steps, 80 m range, facing a wall x = 30 m, |y| <= half_width, 0 <= z <= top,
// over flat ground z = 0.
std::vector<Beam> scan_wall(double half_width, double top) {
  std::vector<Beam> out;
  const Eigen::Vector3d o(0, 0, 10);
  for (int a = -20; a <= 20; ++a) {
    for (int e = -15; e <= 15; ++e) {
      const double az = a * kDegrees, el = e * kDegrees;
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      double t = 80.0;
      bool hit = false;
      const double tw = 30.0 / d.x();
      const Eigen::Vector3d pw = o + tw * d;
      if (tw < t && std::abs(pw.y()) <= half_width && pw.z() >= 0.0 && pw.z() <= top) {
        t = tw;
        hit = true;
      } else if (d.z() < 0.0 && -o.z() / d.z() < t) {
        t = -o.z() / d.z();
        hit = true;
      }
      out.push_back({o, o + t * d, hit});
    }
  }
  return out;
}

SaturationReport run(const std::vector<Beam>& beams, SaturationParams p = {}) {
  SaturationDetector det(p);
  for (const Beam& b : beams) det.add(b.origin, b.end, b.hit, 1.0, 0.0);
  return det.evaluate(1.0);
}

TEST(Saturation, WallThatFillsTheViewSaturatesLaterallyAndVertically) {
  const SaturationReport r = run(scan_wall(100.0, 40.0));
  EXPECT_EQ(r.beams, 41 * 31);
  EXPECT_NEAR(r.az_min, -20 * kDegrees, 1e-12);
  EXPECT_NEAR(r.az_max, 20 * kDegrees, 1e-12);
  EXPECT_NEAR(r.el_max, 15 * kDegrees, 1e-12);
  EXPECT_TRUE(r.lateral);
  EXPECT_TRUE(r.top_unseen);
  // The top band (2 deg wide, inclusive: el = 13, 14, 15 deg) x 41 azimuths all hit the wall.
  EXPECT_EQ(r.top_band_hits, 3 * 41);
  EXPECT_EQ(r.covered_bins, 12);
}

TEST(Saturation, PoleDoesNotSaturateLaterallyButItsTopIsUnseen) {
  const SaturationReport r = run(scan_wall(2.0, 40.0));
  EXPECT_FALSE(r.lateral);
  EXPECT_TRUE(r.top_unseen);
  // Azimuths with |30 tan(az)| <= 2 m: -3..3 deg -> 7 azimuths x 3 top-band rows.
  EXPECT_EQ(r.top_band_hits, 3 * 7);
}

TEST(Saturation, LowWallIsWideButItsTopIsSeen) {
  const SaturationReport r = run(scan_wall(100.0, 5.0));
  EXPECT_TRUE(r.lateral);
  EXPECT_FALSE(r.top_unseen);
  EXPECT_EQ(r.top_band_hits, 0);
}

TEST(Saturation, GroundReturnsAreNotObstacles) {
  const SaturationReport r = run(scan_wall(0.0, 0.0));  // no wall
  EXPECT_GT(r.beams, 0);
  EXPECT_EQ(r.obstacle_hits, 0);
  EXPECT_FALSE(r.lateral);
  EXPECT_FALSE(r.top_unseen);
}

TEST(Saturation, SwitchedOffReportsNothing) {
  SaturationParams p;
  p.enabled = false;
  const SaturationReport r = run(scan_wall(100.0, 40.0), p);
  EXPECT_FALSE(r.lateral);
  EXPECT_FALSE(r.top_unseen);
  SaturationDetector det(p);
  EXPECT_EQ(det.classify({0, 0, 10}, {30, 0, 18}, 0.0), 0);
}

TEST(Saturation, OldBeamsLeaveTheWindow) {
  SaturationParams p;
  p.window = 5.0;
  SaturationDetector det(p);
  for (const Beam& b : scan_wall(100.0, 40.0)) det.add(b.origin, b.end, b.hit, 0.0, 0.0);
  EXPECT_TRUE(det.evaluate(4.0).lateral);
  EXPECT_EQ(det.evaluate(5.5).beams, 0);
  EXPECT_FALSE(det.report().lateral);
}

TEST(Saturation, NarrowSweepGivesNoLateralVerdict) {
  // Only 5 deg of azimuth swept (below min_lateral_span = 10 deg): a wall fills it, but the view
  // is too narrow to call the obstacle wider than seen.
  std::vector<Beam> beams;
  for (const Beam& b : scan_wall(100.0, 40.0)) {
    const double az = std::atan2(b.end.y() - b.origin.y(), b.end.x() - b.origin.x());
    if (std::abs(az) <= 2.5 * kDegrees) beams.push_back(b);
  }
  EXPECT_FALSE(run(beams).lateral);
}

TEST(Saturation, ScanAnglesAndMissesWithoutEndPoints) {
  // A vertical scanner reporting scan angles (core::LidarReturn::angle): misses have no end
  // point (NaN azimuth) but still define the top of the view. Three scans at azimuths -10, 0,
  // +10 deg, scan angles -30..+30 deg; obstacle hits up to +20 deg, misses above.
  SaturationParams p;
  p.lateral_bins = 3;
  SaturationDetector det(p);
  for (int a : {-10, 0, 10}) {
    for (int e = -30; e <= 30; ++e) {
      const bool hit = e <= 20;
      det.add(hit ? a * kDegrees : std::nan(""), e * kDegrees, hit && e > -5, 0.0);
    }
  }
  const SaturationReport& r = det.evaluate(0.0);
  EXPECT_NEAR(r.el_max, 30 * kDegrees, 1e-12);  // from the misses
  EXPECT_NEAR(r.az_min, -10 * kDegrees, 1e-12);
  EXPECT_NEAR(r.az_max, 10 * kDegrees, 1e-12);
  EXPECT_TRUE(r.lateral);
  EXPECT_FALSE(r.top_unseen);  // the top band (28..30 deg) holds only misses
  EXPECT_EQ(det.classify(20 * kDegrees, true), kCellLateralEdge);
  // Hits reaching the top of the scan: the top is not seen.
  for (int a : {-10, 0, 10}) det.add(a * kDegrees, 29.5 * kDegrees, true, 0.1);
  EXPECT_TRUE(det.evaluate(0.1).top_unseen);
  EXPECT_EQ(det.classify(29.5 * kDegrees, true), kCellTopUnseen | kCellLateralEdge);
  EXPECT_EQ(det.classify(29.5 * kDegrees, false), 0);
}

TEST(Saturation, FlagsReachTheGridAndTheCuboid) {
  SaturationDetector det(SaturationParams{});
  const auto beams = scan_wall(100.0, 40.0);
  for (const Beam& b : beams) det.add(b.origin, b.end, b.hit, 1.0, 0.0);
  det.evaluate(1.0);
  // The top-row hit gets both flags; a mid hit only the lateral one; a ground hit none.
  const Eigen::Vector3d o(0, 0, 10);
  EXPECT_EQ(
      det.classify(
          o, o + 31.06 * Eigen::Vector3d(std::cos(15 * kDegrees), 0, std::sin(15 * kDegrees)), 0.0),
      kCellTopUnseen | kCellLateralEdge);
  EXPECT_EQ(det.classify(o, {30, 0, 10}, 0.0), kCellLateralEdge);
  EXPECT_EQ(det.classify(o, {20, 0, 0}, 0.0), 0);

  GridParams gp;
  gp.cells = 60;
  gp.cell_size = 1.0;
  gp.safety_margin = 1.0;
  ObstacleGrid g(gp);
  g.follow({0, 0}, 0.0);
  for (const Beam& b : beams) {
    if (b.hit) g.map_point(b.end, det.classify(b.origin, b.end, 0.0));
  }
  ASSERT_TRUE(g.filter().ok);
  CuboidDatabase db;
  db.update_from_grid(g);
  ASSERT_EQ(db.size(), 1u);
  EXPECT_TRUE(db.cuboids()[0].extends_up);
  EXPECT_TRUE(db.cuboids()[0].extends_lateral);
  // The top row hits the wall at z = 10 + 30 tan(15 deg) / cos(az): 18.04 m on the leg, 1 mm
  // more at az = 1 deg (within the 1 m margin). That cell is flagged, and the filter sees it
  // raised by unseen_top_extra.
  const Eigen::Vector2d u = g.grid_coords({30.0, 0.0});
  const int i = static_cast<int>(u.x()), j = static_cast<int>(u.y());
  EXPECT_NEAR(g.raw(i, j), 10.0 + 30.0 * std::tan(15 * kDegrees), 0.05);
  EXPECT_EQ(g.flags(i, j), kCellTopUnseen | kCellLateralEdge);
  EXPECT_DOUBLE_EQ(g.effective(i, j), g.raw(i, j) + gp.unseen_top_extra);
}

}  // namespace
}  // namespace ofn::perception
