// Global path search (thesis §5.5): Eq. 91-93 against the cubic itself, the graph on a single
// cuboid, a corridor and a dead end, saturation flags, the DP against plain Dijkstra.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/rng.h"
#include "guidance/intoptoa/perception/global_path.h"

namespace ofn::perception {
namespace {

Cuboid path_box(double x, double y, double hx, double hy, double top, double yaw = 0.0) {
  Cuboid c;
  c.center_W = {x, y};
  c.half_size = {hx, hy};
  c.yaw = yaw;
  c.z_max = top;
  return c;
}

// True if every segment of the path keeps check_fraction of the clearances from every cuboid.
bool path_is_clear(const GlobalPath& path, const std::vector<Cuboid>& cs,
                   const GlobalPathParams& p) {
  for (std::size_t k = 0; k + 1 < path.waypoints_W.size(); ++k) {
    for (const Cuboid& c : cs) {
      if (segment_hits_cuboid(c, path.waypoints_W[k], path.waypoints_W[k + 1],
                              p.check_fraction * p.clearance_horizontal * 0.999,
                              p.check_fraction * p.clearance_vertical * 0.999, c.extends_up)) {
        return false;
      }
    }
  }
  return true;
}

TEST(GlobalPathAccel, CubicMeetsItsBoundaryConditions) {
  // Eq. 91 (with the sign of a3 that satisfies y(tf) = yN; the thesis prints it flipped).
  const double y0 = 1.0, yN = 4.0, yp0 = 0.5, ypN = -0.25, tf = 3.0;
  const Eigen::Vector4d a = cubic_coefficients(y0, yN, yp0, ypN, tf);
  auto y = [&](double t) { return a[0] + a[1] * t + a[2] * t * t + a[3] * t * t * t; };
  auto yp = [&](double t) { return a[1] + 2 * a[2] * t + 3 * a[3] * t * t; };
  EXPECT_NEAR(y(0.0), y0, 1e-12);
  EXPECT_NEAR(y(tf), yN, 1e-12);
  EXPECT_NEAR(yp(0.0), yp0, 1e-12);
  EXPECT_NEAR(yp(tf), ypN, 1e-12);
}

TEST(GlobalPathAccel, PeakOfSampledCubicMatchesEq93) {
  // Nodes 40 m apart along the leg and 6 m across, V = 3 m/s, both slopes along the leg: the
  // largest second difference of the sampled cubic is 6 dy V^2 / dx^2 (at the ends).
  const double dx = 40.0, dy = 6.0, v = 3.0, tf = dx / v;
  const Eigen::Vector4d a = cubic_coefficients(0.0, dy, 0.0, 0.0, tf);
  auto y = [&](double t) { return a[0] + a[1] * t + a[2] * t * t + a[3] * t * t * t; };
  const int n = 2000;
  const double h = tf / n;
  double peak = 0.0;
  for (int i = 1; i < n; ++i) {
    const double t = i * h;
    peak = std::max(peak, std::abs((y(t + h) - 2 * y(t) + y(t - h)) / (h * h)));
  }
  // The second difference of a cubic is exact at its centre; its peak is one step in from the
  // end, where y'' has moved by 6 a3 h: allow that.
  const double eq93 = cubic_peak_accel(dx, dy, v);
  EXPECT_NEAR(eq93, 6.0 * dy * v * v / (dx * dx), 1e-15);
  EXPECT_NEAR(peak, eq93, std::abs(6.0 * a[3] * h) * 1.01);
  EXPECT_TRUE(std::isinf(cubic_peak_accel(0.0, 1.0, v)));
  EXPECT_TRUE(std::isinf(cubic_peak_accel(-3.0, 1.0, v)));
}

TEST(GlobalPathAccel, EdgesAreRejectedExactlyAtTheEq93Limit) {
  // No obstacles; the goal 20 m ahead and dy across. Limit: 6 dy V^2 / dx^2 <= a_max * margin.
  GlobalPathParams p;
  p.speed = 3.0;
  p.accel_max = 0.5;
  p.accel_margin = 2.0;
  const double dy_limit = 1.0 * 20.0 * 20.0 / (6.0 * 9.0);  // 7.407 m
  const auto ok = plan_global_path({0, 0, 10}, {20, dy_limit * 0.999, 10}, 0.0, {}, p);
  EXPECT_EQ(ok.status, PathStatus::kOk);
  const auto bad = plan_global_path({0, 0, 10}, {20, dy_limit * 1.001, 10}, 0.0, {}, p);
  EXPECT_EQ(bad.status, PathStatus::kAccelLimited);
  EXPECT_EQ(bad.rejected_accel, 1);
  EXPECT_EQ(bad.accel_violations, 1);
  EXPECT_NEAR(bad.cost, std::hypot(20.0, dy_limit * 1.001) + p.accel_penalty, 1e-9);
  p.accel_fallback = false;
  EXPECT_EQ(plan_global_path({0, 0, 10}, {20, dy_limit * 1.001, 10}, 0.0, {}, p).status,
            PathStatus::kNoPath);
  // Vertically the same, unless switched off.
  const auto up = plan_global_path({0, 0, 10}, {20, 0, 10 + dy_limit * 1.001}, 0.0, {}, p);
  EXPECT_EQ(up.status, PathStatus::kNoPath);
  p.check_vertical_accel = false;
  EXPECT_EQ(plan_global_path({0, 0, 10}, {20, 0, 10 + dy_limit * 1.001}, 0.0, {}, p).status,
            PathStatus::kOk);
}

TEST(GlobalPath, FreeSpaceGivesTheStraightLine) {
  GlobalPathParams p;
  const auto path = plan_global_path({0, 0, 10}, {200, 0, 10}, 0.0, {}, p, 5.0);
  ASSERT_EQ(path.status, PathStatus::kOk);
  ASSERT_EQ(path.waypoints_W.size(), 2u);
  EXPECT_NEAR(path.cost, 200.0, 1e-12);
  // Interpolation: 5 m spacing -> 41 samples, times from t0 = 5 s at 3.048 m/s.
  ASSERT_EQ(path.samples.size(), 41u);
  EXPECT_DOUBLE_EQ(path.samples.front().t_s, 5.0);
  EXPECT_NEAR(path.samples.back().t_s, 5.0 + 200.0 / p.speed, 1e-9);
  EXPECT_NEAR(sample_path(path, 5.0 + 100.0 / p.speed).x(), 100.0, 1e-9);
  EXPECT_NEAR(sample_path(path, 1000.0).x(), 200.0, 1e-12);
}

TEST(GlobalPath, SingleCuboidIsPassedAroundItsCorners) {
  GlobalPathParams p;
  const double ch = p.clearance_horizontal;
  const std::vector<Cuboid> cs = {path_box(100, 0, 5, 5, 20)};
  const auto path = plan_global_path({0, 0, 10}, {200, 0, 10}, 0.0, cs, p);
  ASSERT_EQ(path.status, PathStatus::kOk);
  // Around: start -> (95 - ch, +-(5 + ch)) -> (105 + ch, same side) -> goal. Over would climb
  // 16.035 m instead of side-stepping 12.62 m, so it is longer.
  const double a = 95.0 - ch, w = 5.0 + ch;
  EXPECT_NEAR(path.cost, 2.0 * std::hypot(a, w) + 2.0 * (5.0 + ch), 1e-9);
  ASSERT_EQ(path.waypoints_W.size(), 4u);
  EXPECT_NEAR(std::abs(path.waypoints_W[1].y()), w, 1e-9);
  EXPECT_NEAR(path.waypoints_W[1].z(), 10.0, 1e-12);
  EXPECT_TRUE(path_is_clear(path, cs, p));
  // The graph saw intersecting pairs (e.g. start -> goal).
  EXPECT_GT(path.rejected_intersection, 0);
}

TEST(GlobalPath, LaterallySaturatedCuboidIsPassedOver) {
  GlobalPathParams p;
  std::vector<Cuboid> cs = {path_box(100, 0, 5, 5, 20)};
  cs[0].extends_lateral = true;  // a wall wider than seen (benchmark case 3)
  const auto path = plan_global_path({0, 0, 10}, {200, 0, 10}, 0.0, cs, p);
  ASSERT_EQ(path.status, PathStatus::kOk);
  const double a = 95.0 - p.clearance_horizontal, dz = 20.0 + p.clearance_vertical - 10.0;
  EXPECT_NEAR(path.cost, 2.0 * std::hypot(a, dz) + 2.0 * (5.0 + p.clearance_horizontal), 1e-9);
  ASSERT_EQ(path.waypoints_W.size(), 4u);
  EXPECT_NEAR(path.waypoints_W[1].z(), 20.0 + p.clearance_vertical, 1e-12);
  EXPECT_NEAR(path.waypoints_W[1].y(), 0.0, 1e-12);
  EXPECT_TRUE(path_is_clear(path, cs, p));
  // The same wall with the saturation switched off in the database goes around: shorter.
  cs[0].extends_lateral = false;
  EXPECT_LT(plan_global_path({0, 0, 10}, {200, 0, 10}, 0.0, cs, p).cost, path.cost);
}

TEST(GlobalPath, WallFillingTheViewWithUnseenTopIsADeadEnd) {
  GlobalPathParams p;
  std::vector<Cuboid> cs = {path_box(100, 0, 2, 30, 20)};
  cs[0].extends_lateral = true;
  cs[0].extends_up = true;
  const auto path = plan_global_path({0, 0, 10}, {200, 0, 10}, 0.0, cs, p);
  EXPECT_EQ(path.status, PathStatus::kNoPath);
  EXPECT_TRUE(path.waypoints_W.empty());
}

TEST(GlobalPath, CorridorWithABlockInsideIsFollowedWithoutLeavingIt) {
  GlobalPathParams p;
  const double ch = p.clearance_horizontal;
  // Two tall walls along the leg at y = +-20 (inner faces at +-18) from x = 50 to 150, and a
  // block in the middle of the corridor whose top is not seen (so it cannot be overflown).
  std::vector<Cuboid> cs = {path_box(100, 20, 50, 2, 60), path_box(100, -20, 50, 2, 60),
                            path_box(100, 0, 2, 2, 30)};
  cs[2].extends_up = true;
  const auto path = plan_global_path({0, 0, 10}, {200, 0, 10}, 0.0, cs, p);
  ASSERT_EQ(path.status, PathStatus::kOk);
  EXPECT_TRUE(path_is_clear(path, cs, p));
  const double a = 98.0 - ch, w = 2.0 + ch;
  EXPECT_NEAR(path.cost, 2.0 * std::hypot(a, w) + 2.0 * (2.0 + ch), 1e-9);
  for (const auto& q : path.waypoints_W) {
    EXPECT_LT(std::abs(q.y()), 18.0 - p.check_fraction * ch);
    EXPECT_LT(q.z(), 60.0);  // not over the walls
  }
  // Without the block the corridor is flown straight.
  cs.pop_back();
  EXPECT_NEAR(plan_global_path({0, 0, 10}, {200, 0, 10}, 0.0, cs, p).cost, 200.0, 1e-9);
}

TEST(GlobalPath, DeadEndPocketIsAvoided) {
  GlobalPathParams p;
  // A U open towards the start: side walls at y = +-25 from x = 60 to 120, back wall at x = 120;
  // all with unseen tops. The shortest feasible path goes round the outside of the U.
  std::vector<Cuboid> cs = {path_box(90, 25, 30, 2, 40), path_box(90, -25, 30, 2, 40),
                            path_box(122, 0, 2, 27, 40)};
  for (auto& c : cs) c.extends_up = true;
  const auto path = plan_global_path({0, 0, 10}, {250, 0, 10}, 0.0, cs, p);
  ASSERT_EQ(path.status, PathStatus::kOk);
  EXPECT_TRUE(path_is_clear(path, cs, p));
  for (const auto& q : path.waypoints_W) {
    const bool in_pocket = q.x() > 60.0 && q.x() < 120.0 && std::abs(q.y()) < 23.0;
    EXPECT_FALSE(in_pocket) << q.transpose();
  }
  // It passes the side of the U: some waypoint is beyond |y| = 27 + 0.9 ch.
  double ymax = 0.0;
  for (const auto& q : path.waypoints_W) ymax = std::max(ymax, std::abs(q.y()));
  EXPECT_GT(ymax, 27.0 + p.check_fraction * p.clearance_horizontal);
  // The DP agrees with Dijkstra here too.
  const PathGraph g = build_path_graph({0, 0, 10}, {250, 0, 10}, 0.0, cs, p);
  EXPECT_NEAR(solve_dp(g).cost, solve_dijkstra(g).cost, 1e-9);
}

TEST(GlobalPath, NodesInsideOtherCuboidsAreRaisedOverThem) {
  GlobalPathParams p;
  p.merge_distance = 0.0;
  // A low wide slab (top 8 m) with a tall narrow tower standing on it: the tower's side nodes
  // fall inside the slab and are lifted to 8 + cv.
  const std::vector<Cuboid> cs = {path_box(100, 0, 40, 40, 8), path_box(100, 0, 3, 3, 50)};
  const PathGraph g = build_path_graph({0, 0, 5}, {200, 0, 5}, 0.0, cs, p);
  int lifted = 0;
  for (const PathNode& n : g.nodes) {
    if (n.cuboid == 1 && n.kind == NodeKind::kSide) {
      EXPECT_NEAR(n.p_W.z(), 8.0 + p.clearance_vertical, 1e-12);
      ++lifted;
    }
  }
  EXPECT_EQ(lifted, 4);
}

TEST(GlobalPath, CloseNodesAreMerged) {
  GlobalPathParams p;
  p.merge_distance = 3.0;
  // Two boxes whose gap is 2 ch + 1 m: their facing corner nodes lie 1 m apart and are merged.
  const double gap = 2.0 * p.clearance_horizontal + 1.0;
  const std::vector<Cuboid> cs = {path_box(100, 0, 5, 5, 20), path_box(100, 10.0 + gap, 5, 5, 20)};
  const PathGraph g = build_path_graph({0, 0, 10}, {200, 0, 10}, 0.0, cs, p);
  EXPECT_GT(g.nodes_merged, 0);
  for (std::size_t a = 0; a < g.nodes.size(); ++a)
    for (std::size_t b = a + 1; b < g.nodes.size(); ++b)
      EXPECT_GE((g.nodes[a].p_W - g.nodes[b].p_W).norm(), 3.0);
}

TEST(GlobalPath, FastestObjectiveCountsClimbTime) {
  GlobalPathParams p;
  p.objective = PathObjective::kFastest;
  std::vector<Cuboid> cs = {path_box(100, 0, 5, 5, 20)};
  cs[0].extends_lateral = true;  // must climb over
  const auto path = plan_global_path({0, 0, 10}, {200, 0, 10}, 0.0, cs, p);
  ASSERT_EQ(path.status, PathStatus::kOk);
  double t = 0.0;
  for (std::size_t k = 0; k + 1 < path.waypoints_W.size(); ++k) {
    const Eigen::Vector3d d = path.waypoints_W[k + 1] - path.waypoints_W[k];
    t += std::max(d.head<2>().norm() / p.speed, std::abs(d.z()) / p.climb_rate_max);
  }
  EXPECT_NEAR(path.cost, t, 1e-9);
  EXPECT_NEAR(path.samples.back().t_s, t, 1e-9);
}

TEST(GlobalPath, RotatedLegAndCuboidGiveTheRotatedAnswer) {
  GlobalPathParams p;
  const double leg = 0.6;
  const Eigen::Vector2d u(std::cos(leg), std::sin(leg));
  const Eigen::Vector2d c = 100.0 * u;
  const std::vector<Cuboid> cs = {path_box(c.x(), c.y(), 5, 5, 20, leg)};
  const Eigen::Vector2d goal = 200.0 * u;
  const auto path = plan_global_path({0, 0, 10}, {goal.x(), goal.y(), 10}, leg, cs, p);
  ASSERT_EQ(path.status, PathStatus::kOk);
  const double ch = p.clearance_horizontal;
  EXPECT_NEAR(path.cost, 2.0 * std::hypot(95.0 - ch, 5.0 + ch) + 2.0 * (5.0 + ch), 1e-9);
}

TEST(GlobalPath, DynamicProgrammingMatchesDijkstraOnRandomFields) {
  GlobalPathParams p;
  p.accel_margin = 4.0;
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    core::Rng rng(seed, "test.field");
    std::vector<Cuboid> cs;
    for (int k = 0; k < 25; ++k) {
      Cuboid c = path_box(rng.uniform(30, 370), rng.uniform(-80, 80), rng.uniform(2, 12),
                          rng.uniform(2, 12), rng.uniform(5, 40), rng.uniform(-0.5, 0.5));
      c.extends_up = rng.bernoulli(0.2);
      cs.push_back(c);
    }
    p.objective = seed % 2 ? PathObjective::kShortest : PathObjective::kFastest;
    const PathGraph g = build_path_graph({0, 0, 10}, {400, 10, 12}, 0.02, cs, p, seed % 3 == 0);
    const NodeSequence dp = solve_dp(g), dj = solve_dijkstra(g);
    ASSERT_EQ(dp.nodes.empty(), dj.nodes.empty()) << seed;
    if (dp.nodes.empty()) continue;
    ++solved;
    EXPECT_GT(dp.nodes.size(), 2u) << seed;  // the fields block the straight line
    EXPECT_NEAR(dp.cost, dj.cost, 1e-9 * dp.cost) << seed;
    // The DP's sequence is a real path of the graph with that cost.
    double c = 0.0;
    for (std::size_t k = 0; k + 1 < dp.nodes.size(); ++k) {
      const int a = dp.nodes[k], b = dp.nodes[k + 1];
      bool found = false;
      for (int e = g.edge_begin[static_cast<std::size_t>(a)];
           e < g.edge_begin[static_cast<std::size_t>(a) + 1]; ++e) {
        if (g.edge_to[static_cast<std::size_t>(e)] == b) {
          c += g.edge_cost[static_cast<std::size_t>(e)];
          found = true;
        }
      }
      ASSERT_TRUE(found) << seed;
    }
    EXPECT_NEAR(c, dp.cost, 1e-9 * dp.cost);
    EXPECT_EQ(dp.nodes.front(), g.start);
    EXPECT_EQ(dp.nodes.back(), g.goal);
  }
  EXPECT_GE(solved, 8);
}

TEST(GlobalPath, StartInsideTheClearanceMayLeaveItButNotCrossTheObstacle) {
  GlobalPathParams p;
  p.accel_margin = 100.0;  // geometry only
  const std::vector<Cuboid> cs = {path_box(100, 0, 5, 5, 20)};
  // 5 m in front of the face, 3 m off the axis: inside the grown box. The straight line to the
  // goal would cross the cuboid and is refused; the path leaves sideways, past the far corner
  // (the first leg grazes the cuboid's corner by 0.13 m: it only has to miss the bare cuboid).
  const auto path = plan_global_path({90, 3, 10}, {200, 0, 10}, 0.0, cs, p);
  ASSERT_EQ(path.status, PathStatus::kOk);
  ASSERT_GT(path.waypoints_W.size(), 2u);
  for (std::size_t k = 0; k + 1 < path.waypoints_W.size(); ++k) {
    EXPECT_FALSE(segment_hits_cuboid(cs[0], path.waypoints_W[k], path.waypoints_W[k + 1], 0, 0));
  }
}

TEST(GlobalPath, BadInputIsReported) {
  GlobalPathParams p;
  EXPECT_EQ(plan_global_path({std::nan(""), 0, 0}, {1, 0, 0}, 0.0, {}, p).status,
            PathStatus::kBadInput);
  // A goal behind the start (along the leg) cannot be reached by forward edges.
  EXPECT_EQ(plan_global_path({0, 0, 10}, {-50, 0, 10}, 0.0, {}, p).status, PathStatus::kNoPath);
}

}  // namespace
}  // namespace ofn::perception
