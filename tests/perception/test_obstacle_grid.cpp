// Obstacle grid: hand-computed cells (margin filling, highest point, shift), filters on a step,
// the C1 interpolation against finite differences, snapshots.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "core/rng.h"
#include "guidance/intoptoa/perception/obstacle_grid.h"
#include "ofnsim/guidance_plugin.h"

namespace ofn::perception {
namespace {

// A 10 x 10 grid of 1 m cells, leg along world x; the vehicle at (0.3, 0.2) puts the grid
// origin at cell (-2, -5) (behind_fraction 0.2 -> 2 cells behind, half the width to the right).
GridParams small_params(double margin = 0.0) {
  GridParams p;
  p.cells = 10;
  p.cell_size = 1.0;
  p.safety_margin = margin;
  p.filter = GridFilter::kNone;
  return p;
}

// Sets cell (i, j) to height z by mapping a point at its centre (margin 0).
void paint(ObstacleGrid& g, int i, int j, double z) {
  const Eigen::Vector2d c = g.cell_center_W(i, j);
  g.map_point({c.x(), c.y(), z});
}

int count_above(const ObstacleGrid& g, double z) {
  int n = 0;
  for (int i = 0; i < g.cells(); ++i)
    for (int j = 0; j < g.cells(); ++j) n += g.raw(i, j) > z;
  return n;
}

TEST(ObstacleGrid, PlacesOriginBehindAndCentredOnVehicle) {
  ObstacleGrid g(small_params());
  g.follow({0.3, 0.2}, 0.0);
  EXPECT_EQ(g.origin_i(), -2);
  EXPECT_EQ(g.origin_j(), -5);
}

TEST(ObstacleGrid, MapsPointIntoItsCellWithoutMargin) {
  ObstacleGrid g(small_params());
  g.follow({0.3, 0.2}, 0.0);
  // x = 3.4 -> u = 3.4 + 2 = 5.4 -> i = 5; y = 1.7 -> v = 6.7 -> j = 6.
  EXPECT_TRUE(g.map_point({3.4, 1.7, 5.0}));
  EXPECT_DOUBLE_EQ(g.raw(5, 6), 5.0);
  EXPECT_EQ(count_above(g, 0.0), 1);
  // Outside the grid: x = 8.5 -> u = 10.5.
  EXPECT_FALSE(g.map_point({8.5, 0.0, 3.0}));
}

TEST(ObstacleGrid, MarginFillsCellsWhoseCentreIsWithinTheMargin) {
  ObstacleGrid g(small_params(1.0));
  g.follow({0.3, 0.2}, 0.0);
  // Point at the centre of cell (5, 6): the four edge neighbours are exactly 1 m away (filled),
  // the diagonals sqrt(2) m (not filled).
  g.map_point({3.5, 1.5, 4.0});
  EXPECT_EQ(count_above(g, 0.0), 5);
  for (auto [i, j] : {std::pair{5, 6}, {4, 6}, {6, 6}, {5, 5}, {5, 7}}) {
    EXPECT_DOUBLE_EQ(g.raw(i, j), 4.0) << i << "," << j;
  }
  EXPECT_DOUBLE_EQ(g.raw(4, 5), 0.0);
  // Point on the corner shared by cells (4..5, 5..6): those four centres are 0.707 m away; the
  // next ring is 1.58 m away.
  g.clear();
  g.map_point({3.0, 1.0, 2.0});
  EXPECT_EQ(count_above(g, 0.0), 4);
  for (auto [i, j] : {std::pair{4, 5}, {5, 5}, {4, 6}, {5, 6}}) {
    EXPECT_DOUBLE_EQ(g.raw(i, j), 2.0) << i << "," << j;
  }
}

TEST(ObstacleGrid, KeepsTheHighestPointPerCell) {
  ObstacleGrid g(small_params());
  g.follow({0.3, 0.2}, 0.0);
  g.map_point({3.4, 1.7, 3.0}, kCellTopUnseen);
  g.map_point({3.1, 1.2, 7.0});
  g.map_point({3.9, 1.9, 5.0}, kCellTopUnseen);
  EXPECT_DOUBLE_EQ(g.raw(5, 6), 7.0);
  // Flags belong to the point that set the height.
  EXPECT_EQ(g.flags(5, 6), 0);
  g.map_point({3.2, 1.3, 9.0}, kCellTopUnseen);
  EXPECT_EQ(g.flags(5, 6), kCellTopUnseen);
}

TEST(ObstacleGrid, HeightMarginIsAddedToHits) {
  GridParams p = small_params();
  p.height_margin = 1.5;
  ObstacleGrid g(p);
  g.follow({0.3, 0.2}, 0.0);
  g.map_point({3.4, 1.7, 3.0});
  EXPECT_DOUBLE_EQ(g.raw(5, 6), 4.5);
}

TEST(ObstacleGrid, ShiftsContentWhenTheVehicleMovesACellAndErasesWhatLeaves) {
  ObstacleGrid g(small_params());
  g.follow({0.3, 0.2}, 0.0);
  g.map_point({3.4, 1.7, 5.0});    // cell (5, 6)
  g.map_point({-1.5, -4.5, 2.0});  // cell (0, 0)
  // Moving inside the same cell changes nothing.
  EXPECT_EQ(g.follow({0.9, 0.8}, 0.0), 0);
  EXPECT_DOUBLE_EQ(g.raw(5, 6), 5.0);
  // One cell forward: origin (-1, -5), content moves one cell back, cell (0, 0) leaves.
  EXPECT_EQ(g.follow({1.2, 0.8}, 0.0), 1);
  EXPECT_EQ(g.origin_i(), -1);
  EXPECT_DOUBLE_EQ(g.raw(4, 6), 5.0);
  EXPECT_EQ(count_above(g, 0.0), 1);
  // Two cells to the left: origin (-1, -3): the point goes to (4, 4).
  EXPECT_EQ(g.follow({1.2, 2.5}, 0.0), 2);
  EXPECT_DOUBLE_EQ(g.raw(4, 4), 5.0);
  EXPECT_EQ(count_above(g, 0.0), 1);
  // Its world position is unchanged by the shifts.
  const Eigen::Vector2d c = g.cell_center_W(4, 4);
  EXPECT_DOUBLE_EQ(c.x(), 3.5);
  EXPECT_DOUBLE_EQ(c.y(), 1.5);
  // Far away: everything is erased.
  g.follow({40.0, 2.5}, 0.0);
  EXPECT_EQ(count_above(g, 0.0), 0);
}

TEST(ObstacleGrid, GridFrameFollowsTheLegDirection) {
  ObstacleGrid g(small_params());
  const double leg = 0.5 * std::numbers::pi;  // leg along world +y; grid y_G along world -x
  g.follow({0.0, 0.0}, leg);
  EXPECT_EQ(g.origin_i(), -2);
  EXPECT_EQ(g.origin_j(), -5);
  // World (-1.5, 3.4): grid frame (3.4, 1.5) -> u = 5.4, v = 6.5 -> cell (5, 6).
  g.map_point({-1.5, 3.4, 6.0});
  EXPECT_DOUBLE_EQ(g.raw(5, 6), 6.0);
  const Eigen::Vector2d c = g.cell_center_W(5, 6);
  EXPECT_NEAR(c.x(), -1.5, 1e-12);
  EXPECT_NEAR(c.y(), 3.5, 1e-12);
}

TEST(ObstacleGrid, LegChangeResamplesContentAtItsWorldPlace) {
  ObstacleGrid g(small_params());
  g.follow({0.0, 0.0}, 0.0);
  g.map_point({3.5, 1.5, 5.0});
  g.follow({0.0, 0.0}, 0.5 * std::numbers::pi);
  // The highest cell's centre is still at world (3.5, 1.5) (cell size 1, 90 deg turn: exact).
  int hi = 0;
  for (int i = 0; i < g.cells(); ++i) {
    for (int j = 0; j < g.cells(); ++j) {
      if (g.raw(i, j) > 0.0) {
        ++hi;
        const Eigen::Vector2d c = g.cell_center_W(i, j);
        EXPECT_NEAR(c.x(), 3.5, 1e-9);
        EXPECT_NEAR(c.y(), 1.5, 1e-9);
      }
    }
  }
  EXPECT_EQ(hi, 1);
}

// Raw step: height 10 for i >= 5, 0 below, on a 10 x 10 grid.
ObstacleGrid step_grid(GridParams p, bool along_y = false) {
  ObstacleGrid g(p);
  g.follow({0.3, 0.2}, 0.0);
  for (int i = 0; i < p.cells; ++i)
    for (int j = 0; j < p.cells; ++j)
      if ((along_y ? j : i) >= 5) paint(g, i, j, 10.0);
  return g;
}

TEST(ObstacleGrid, AveragingWindowOnAStep) {
  GridParams p = small_params();
  p.filter = GridFilter::kAverage;
  p.average_half_x = 1;
  p.average_half_y = 2;
  ObstacleGrid g = step_grid(p);
  ASSERT_TRUE(g.filter().ok);
  // Window along x covers i-1..i+1: means 0, 10/3, 20/3, 10 around the step; the y extent does
  // not matter for a step along x (also at the y border, where the window is cut).
  for (int j : {0, 1, 5, 9}) {
    EXPECT_NEAR(g.filtered(3, j), 0.0, 1e-12);
    EXPECT_NEAR(g.filtered(4, j), 10.0 / 3.0, 1e-12);
    EXPECT_NEAR(g.filtered(5, j), 20.0 / 3.0, 1e-12);
    EXPECT_NEAR(g.filtered(6, j), 10.0, 1e-12);
    // At the x border the window holds only i = 8, 9.
    EXPECT_NEAR(g.filtered(9, j), 10.0, 1e-12);
  }
  // Step along y with b = 2: window j-2..j+2 (5 cells) -> 2/5, 3/5 of 10 at j = 4, 5.
  ObstacleGrid gy = step_grid(p, true);
  ASSERT_TRUE(gy.filter().ok);
  EXPECT_NEAR(gy.filtered(5, 2), 0.0, 1e-12);
  EXPECT_NEAR(gy.filtered(5, 3), 2.0, 1e-12);
  EXPECT_NEAR(gy.filtered(5, 4), 4.0, 1e-12);
  EXPECT_NEAR(gy.filtered(5, 5), 6.0, 1e-12);
  EXPECT_NEAR(gy.filtered(5, 6), 8.0, 1e-12);
  // At the border j = 9 the window is j = 7..9, all 10.
  EXPECT_NEAR(gy.filtered(5, 9), 10.0, 1e-12);
}

TEST(ObstacleGrid, FirstOrderFilterOnAStep) {
  GridParams p = small_params();
  p.filter = GridFilter::kFirstOrder;
  p.first_order_tau = 3.0;  // alpha = 1 / (1 + 3) = 0.25
  const double alpha = 0.25;
  {
    ObstacleGrid g = step_grid(p);
    ASSERT_TRUE(g.filter().ok);
    // Eq. 89 along +x: zf(i) = 10 (1 - (1 - alpha)^(i - 4)) for i >= 5; constant along y.
    for (int i = 0; i < 10; ++i) {
      const double want = i < 5 ? 0.0 : 10.0 * (1.0 - std::pow(1.0 - alpha, i - 4));
      for (int j : {0, 4, 9}) EXPECT_NEAR(g.filtered(i, j), want, 1e-12) << i;
    }
  }
  {
    ObstacleGrid g = step_grid(p, true);
    ASSERT_TRUE(g.filter().ok);
    for (int j = 0; j < 10; ++j) {
      const double want = j < 5 ? 0.0 : 10.0 * (1.0 - std::pow(1.0 - alpha, j - 4));
      for (int i : {0, 5, 9}) EXPECT_NEAR(g.filtered(i, j), want, 1e-12) << j;
    }
  }
  {
    // Bidirectional: the backward pass runs on the forward output, from its last cell.
    p.first_order_bidirectional = true;
    ObstacleGrid g = step_grid(p);
    ASSERT_TRUE(g.filter().ok);
    double fwd[10], bwd[10];
    for (int i = 0; i < 10; ++i) fwd[i] = i < 5 ? 0.0 : 10.0 * (1.0 - std::pow(0.75, i - 4));
    bwd[9] = fwd[9];
    for (int i = 8; i >= 0; --i) bwd[i] = alpha * fwd[i] + (1.0 - alpha) * bwd[i + 1];
    for (int i = 0; i < 10; ++i) EXPECT_NEAR(g.filtered(i, 3), bwd[i], 1e-12) << i;
  }
}

TEST(ObstacleGrid, UnseenTopCellsAreRaisedBeforeFiltering) {
  GridParams p = small_params();
  p.unseen_top_extra = 7.0;
  ObstacleGrid g(p);
  g.follow({0.3, 0.2}, 0.0);
  g.map_point({3.5, 1.5, 5.0}, kCellTopUnseen);
  ASSERT_TRUE(g.filter().ok);
  EXPECT_DOUBLE_EQ(g.raw(5, 6), 5.0);
  EXPECT_DOUBLE_EQ(g.filtered(5, 6), 12.0);
}

// Lateral continuation into never-seen cells (unseen_lateral_extent). Grid of small_params():
// origin (-2, -5), cell (i, j) centred at x = i - 1.5, y = j - 4.5.
TEST(ObstacleGrid, AnObstacleContinuesSidewaysIntoUnseenCellsAtItsRunsHighestHeight) {
  GridParams p = small_params();
  p.unseen_lateral_extent = 3.0;  // three cells
  ObstacleGrid g(p);
  g.follow({0.3, 0.2}, 0.0);
  // A face seen in row i = 5 at j = 4, 5 (heights 8 and 6); the beam traces of row 5 reach the
  // cells j = 1, 2 (seen ground) from the vehicle's side, and nothing has looked at j >= 6.
  paint(g, 5, 4, 8.0);
  paint(g, 5, 5, 6.0);
  g.mark_seen({-1.5, -3.5, 10.0}, {3.5, -3.5, 0.0});  // along row j = 1, i = 0..5
  g.mark_seen({-1.5, -2.5, 10.0}, {3.5, -2.5, 0.0});  // along row j = 2
  EXPECT_TRUE(g.seen(5, 1));
  EXPECT_TRUE(g.seen(0, 2));
  EXPECT_FALSE(g.seen(5, 3));
  ASSERT_TRUE(g.filter().ok);
  // To the left (j = 6, 7, 8) the run's highest height 8, not its last cell's 6; j = 9 is past
  // the three cells.
  EXPECT_DOUBLE_EQ(g.filtered(5, 6), 8.0);
  EXPECT_DOUBLE_EQ(g.filtered(5, 8), 8.0);
  EXPECT_DOUBLE_EQ(g.filtered(5, 9), 0.0);
  // To the right the unseen j = 3 is filled; the seen j = 2 ends the run.
  EXPECT_DOUBLE_EQ(g.filtered(5, 3), 8.0);
  EXPECT_DOUBLE_EQ(g.filtered(5, 2), 0.0);
  EXPECT_DOUBLE_EQ(g.filtered(5, 1), 0.0);
  // Only laterally: the row behind the face is not continued into.
  EXPECT_DOUBLE_EQ(g.filtered(6, 4), 0.0);
  // The raw grid (what the cuboids read) is unchanged; `continued` is what the filter got.
  EXPECT_DOUBLE_EQ(g.raw(5, 6), 0.0);
  EXPECT_DOUBLE_EQ(g.continued(5, 7), 8.0);
  EXPECT_DOUBLE_EQ(g.effective(5, 7), 0.0);
  // Once a beam looks at the cells beside the face, the continuation goes.
  g.mark_seen({3.5, 5.0, 10.0}, {3.5, 1.6, 0.0});  // across j = 9 .. 6 in row 5
  ASSERT_TRUE(g.filter().ok);
  EXPECT_DOUBLE_EQ(g.filtered(5, 6), 0.0);
  EXPECT_DOUBLE_EQ(g.filtered(5, 8), 0.0);
  EXPECT_DOUBLE_EQ(g.filtered(5, 3), 8.0);
}

TEST(ObstacleGrid, LowCellsStartNoContinuationAndOffMeansNoSeenTracking) {
  GridParams p = small_params();
  p.unseen_lateral_extent = 5.0;
  p.unseen_obstacle_height = 1.0;
  ObstacleGrid g(p);
  g.follow({0.3, 0.2}, 0.0);
  paint(g, 4, 4, 0.9);  // below ground + 1 m: not an obstacle
  ASSERT_TRUE(g.filter().ok);
  EXPECT_DOUBLE_EQ(g.filtered(4, 5), 0.0);
  EXPECT_DOUBLE_EQ(g.filtered(4, 3), 0.0);
  // With the continuation off, beams mark nothing and the surface is the effective one.
  ObstacleGrid off(small_params());
  off.follow({0.3, 0.2}, 0.0);
  paint(off, 5, 4, 8.0);
  EXPECT_EQ(off.mark_seen({-1.5, -3.5, 10.0}, {3.5, -3.5, 0.0}), 0);
  EXPECT_FALSE(off.seen(0, 1));
  ASSERT_TRUE(off.filter().ok);
  EXPECT_DOUBLE_EQ(off.filtered(5, 5), 0.0);
  EXPECT_DOUBLE_EQ(off.filtered(5, 4), 8.0);
}

TEST(ObstacleGrid, SeenCellsMoveWithTheGrid) {
  GridParams p = small_params();
  p.unseen_lateral_extent = 2.0;
  ObstacleGrid g(p);
  g.follow({0.3, 0.2}, 0.0);
  g.mark_seen({0.5, 0.5, 5.0}, {0.5, 0.5, 0.0});  // one cell: x 0.5 -> i = 2, y 0.5 -> j = 5
  EXPECT_TRUE(g.seen(2, 5));
  // One cell forward: the same world cell is now i = 1; the row that enters is unseen.
  g.follow({1.3, 0.2}, 0.0);
  EXPECT_TRUE(g.seen(1, 5));
  EXPECT_FALSE(g.seen(2, 5));
  g.clear();
  EXPECT_FALSE(g.seen(1, 5));
}

// A grid with random heights, rotated leg, average filter.
ObstacleGrid random_grid(std::uint64_t seed) {
  GridParams p;
  p.cells = 30;
  p.cell_size = 0.8;
  p.safety_margin = 0.0;
  p.filter = GridFilter::kAverage;
  p.average_half_x = 1;
  p.average_half_y = 1;
  ObstacleGrid g(p);
  g.follow({3.0, -2.0}, 0.7);
  core::Rng rng(seed, "test.grid");
  for (int i = 0; i < p.cells; ++i)
    for (int j = 0; j < p.cells; ++j) paint(g, i, j, rng.uniform(0.0, 15.0));
  EXPECT_TRUE(g.filter().ok);
  return g;
}

TEST(ObstacleGrid, InterpolationPassesThroughCellCentres) {
  const ObstacleGrid g = random_grid(3);
  for (auto [i, j] : {std::pair{0, 0}, {5, 7}, {29, 29}, {14, 2}}) {
    const Eigen::Vector2d c = g.cell_center_W(i, j);
    EXPECT_NEAR(g.sample(c.x(), c.y()).h, g.filtered(i, j), 1e-9);
  }
}

TEST(ObstacleGrid, GradientMatchesFiniteDifferences) {
  const ObstacleGrid g = random_grid(11);
  core::Rng rng(5, "test.points");
  const double step = 1e-5;
  // Points inside and around the grid (its world extent is about 24 m square near (3, -2)).
  double worst = 0.0;
  for (int k = 0; k < 400; ++k) {
    const Eigen::Vector2d gp(rng.uniform(-2.0, 32.0), rng.uniform(-2.0, 32.0));
    const Eigen::Vector2d p = g.to_world(
        {(gp.x() + g.origin_i()) * g.cell_size(), (gp.y() + g.origin_j()) * g.cell_size()});
    const auto s = g.sample(p.x(), p.y());
    const double fx =
        (g.sample(p.x() + step, p.y()).h - g.sample(p.x() - step, p.y()).h) / (2 * step);
    const double fy =
        (g.sample(p.x(), p.y() + step).h - g.sample(p.x(), p.y() - step).h) / (2 * step);
    // Central differences on a cubic: truncation ~ h''' step^2 / 6 < 1e-8 here; round-off
    // ~ 1e-16 * 15 / 1e-5 ~ 1e-10; 1e-6 leaves room for a kink at a clamp (C1, not C2).
    EXPECT_NEAR(s.dh_dx, fx, 1e-6) << gp.transpose();
    EXPECT_NEAR(s.dh_dy, fy, 1e-6) << gp.transpose();
    worst = std::max({worst, std::abs(s.dh_dx - fx), std::abs(s.dh_dy - fy)});
  }
  RecordProperty("worst_fd_error", std::to_string(worst));
}

TEST(ObstacleGrid, SurfaceIsC1AcrossCellBordersAndTheGridEdge) {
  const ObstacleGrid g = random_grid(17);
  const double eps = 1e-9;
  // Across the border between node columns 10 and 11 (grid coordinate u = 11.5 is a node; the
  // border of the interpolation pieces is at node coordinates, u = i + 0.5), and across the
  // grid's own edge u = 0.5 (first node) where the mirror ghost makes the slope vanish.
  for (double u : {11.5, 0.5, 29.5}) {
    for (double v : {3.3, 0.5, 17.9}) {
      auto at = [&](double uu, double vv) {
        const Eigen::Vector2d p =
            g.to_world({(uu + g.origin_i()) * g.cell_size(), (vv + g.origin_j()) * g.cell_size()});
        return g.sample(p.x(), p.y());
      };
      const auto a = at(u - eps, v), b = at(u + eps, v);
      EXPECT_NEAR(a.h, b.h, 1e-6);
      EXPECT_NEAR(a.dh_dx, b.dh_dx, 1e-6) << u << " " << v;
      EXPECT_NEAR(a.dh_dy, b.dh_dy, 1e-6) << u << " " << v;
    }
  }
}

TEST(ObstacleGrid, MapsBatchesSkippingMisses) {
  ObstacleGrid g(small_params());
  g.follow({0.3, 0.2}, 0.0);
  std::vector<core::LidarReturn> rs(3);
  rs[0].hit = true;
  rs[0].point_W = {3.4, 1.7, 5.0};
  rs[1].hit = false;
  rs[1].point_W = {1.4, 1.7, 9.0};
  rs[2].hit = true;
  rs[2].point_W = {30.0, 0.0, 9.0};  // outside
  EXPECT_EQ(g.map_points(rs), 1);
  ofn_lidar_point lp[2] = {};
  lp[0].hit = 1;
  lp[0].point_W[0] = 1.4;
  lp[0].point_W[1] = 1.7;
  lp[0].point_W[2] = 2.0;
  lp[1].hit = 0;
  lp[1].point_W[0] = 2.4;
  lp[1].point_W[2] = 8.0;
  EXPECT_EQ(g.map_points(std::span<const ofn_lidar_point>(lp, 2)), 1);
  EXPECT_EQ(count_above(g, 0.0), 2);
  EXPECT_DOUBLE_EQ(g.raw(3, 6), 2.0);
}

TEST(ObstacleGrid, RejectsNonFinitePoints) {
  ObstacleGrid g(small_params());
  g.follow({0.3, 0.2}, 0.0);
  EXPECT_FALSE(g.map_point({std::nan(""), 1.0, 3.0}));
  EXPECT_EQ(count_above(g, 0.0), 0);
}

TEST(ObstacleGridSnapshot, CsvAndBinaryLayouts) {
  ObstacleGrid g(small_params());
  g.follow({0.3, 0.2}, 0.0);
  g.map_point({3.4, 1.7, 5.0});
  ASSERT_TRUE(g.filter().ok);
  std::ostringstream csv;
  write_grid_snapshot_csv(csv, g, 1.5);
  std::istringstream in(csv.str());
  std::string line;
  int lines = 0;
  bool found = false;
  while (std::getline(in, line)) {
    ++lines;
    if (line.rfind("5,6,", 0) == 0) {
      found = true;
      EXPECT_NE(line.find(",5,5,0"), std::string::npos) << line;
    }
  }
  EXPECT_EQ(lines, 2 + 100);
  EXPECT_TRUE(found);
  EXPECT_EQ(csv.str().rfind("# t_s=1.500000,", 0), 0u);
  std::ostringstream bin;
  write_grid_snapshot_binary(bin, g, 1.5);
  EXPECT_EQ(bin.str().size(), 8u + 12u + 24u + 100u * 9u);
  EXPECT_EQ(bin.str().substr(0, 8), "OFNGRID1");
}

// Eq. 88 blunts thin obstacles (thesis §5.4.1: averaging "may overly blunt the corners"). A
// 3 ft thick, 66 ft tall wall across the leg and a 3 ft pole (benchmark cases 3 and 2) seen on
// their front face only, mapped with the grid's safety boundary and filtered; the height the
// optimiser sees at the obstacle (the surface at the wall's mid-thickness / the pole's axis) and
// the highest filtered cell, as fractions of the true top. Printed for docs/perception.md.
// The boundary keeps the full height under the average iff the filled band is at least the
// window: margin >= (a + 1/2) d along x for a wall (any alignment of the face to the cells);
// a round pole needs more (its filled disc does not cover the square window's corners).
TEST(ObstacleGrid, ThinObstaclesAreBluntedByTheAveragingWindowUnlessTheMarginCoversIt) {
  constexpr double kFt = 0.3048, H = 66 * kFt, T = 3 * kFt, x0 = 20.03;
  struct Case {
    const char* what;
    GridFilter filter;
    int a;
    double margin;
  };
  const Case cases[] = {
      {"average a=b=3, margin 1.5 m (defaults)", GridFilter::kAverage, 3, 1.5},
      {"average a=b=3, margin 0.762 m", GridFilter::kAverage, 3, 0.762},
      {"average a=b=3, margin 2.29 m (a d)", GridFilter::kAverage, 3, 2.286},
      {"average a=b=3, margin 2.67 m ((a+1/2) d)", GridFilter::kAverage, 3, 3.5 * 0.762 + 1e-6},
      {"average a=b=6, margin 1.5 m", GridFilter::kAverage, 6, 1.5},
      {"average a=b=6, margin 4.95 m ((a+1/2) d)", GridFilter::kAverage, 6, 6.5 * 0.762 + 1e-6},
      {"first order tau 15 ft, margin 1.5 m", GridFilter::kFirstOrder, 3, 1.5},
      {"none, margin 1.5 m", GridFilter::kNone, 3, 1.5}};
  std::printf("%-44s %10s %10s %10s %10s\n", "filter / margin", "wall@obst", "wall peak",
              "pole@obst", "pole peak");
  for (const Case& c : cases) {
    GridParams p;
    p.filter = c.filter;
    p.average_half_x = p.average_half_y = c.a;
    p.safety_margin = c.margin;
    double frac[4] = {0, 0, 0, 0};
    for (int shape = 0; shape < 2; ++shape) {
      ObstacleGrid g(p);
      g.follow({0.0, 0.0}, 0.0);
      if (shape == 0) {  // wall face x = x0, |y| <= 15 m, hits every 0.1 m up to the top
        for (double y = -15.0; y <= 15.0; y += 0.1) g.map_point({x0, y, H});
      } else {  // pole of radius T/2 at (x0 + T/2, 0): its front half seen
        for (double th = 0.5 * std::numbers::pi; th <= 1.5 * std::numbers::pi; th += 0.05)
          g.map_point({x0 + 0.5 * T + 0.5 * T * std::cos(th), 0.5 * T * std::sin(th), H});
      }
      ASSERT_TRUE(g.filter().ok);
      double peak = 0.0;
      for (int i = 0; i < g.cells(); ++i)
        for (int j = 0; j < g.cells(); ++j) peak = std::max(peak, g.filtered(i, j));
      frac[2 * shape] = g.sample(x0 + 0.5 * T, 0.0).h / H;
      frac[2 * shape + 1] = peak / H;
    }
    std::printf("%-44s %10.3f %10.3f %10.3f %10.3f\n", c.what, frac[0], frac[1], frac[2], frac[3]);
    if (c.filter == GridFilter::kAverage && c.margin == 1.5 && c.a == 3) {
      // Defaults: 4 of the 7 window cells along x are filled -> 4/7 of the top on the wall.
      EXPECT_NEAR(frac[1], 4.0 / 7.0, 0.01);
      EXPECT_LT(frac[0], 0.6);
      EXPECT_GT(frac[3], 0.35);  // the pole keeps about 0.41 of its height
      EXPECT_LT(frac[3], 0.45);
    }
    if (c.filter == GridFilter::kAverage && c.margin > (c.a + 0.5) * 0.762) {
      // The boundary covers the window: cells on the wall keep the full height; the
      // Catmull-Rom surface at the wall's mid-thickness dips a little towards the roll-off.
      EXPECT_NEAR(frac[1], 1.0, 1e-6);
      EXPECT_GT(frac[0], 0.95);
    }
    if (c.filter == GridFilter::kNone) {
      EXPECT_NEAR(frac[1], 1.0, 1e-9);
    }
  }
}

}  // namespace
}  // namespace ofn::perception
