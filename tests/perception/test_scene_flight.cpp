// Perception on the project's own scenes with the project's LIDAR (sensors::Lidar over
// scenes::SceneWorld): the vehicle flies a straight line, yawing +-20 deg at 0.2 Hz (the thesis's
// 40 deg sweep) with the vertically scanning LD-MRS-like sensor, and the grid, the cuboids and
// the global path built online are checked against the scene's true geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "guidance/intoptoa/perception/perception.h"
#include "scenes/scene.h"
#include "scenes/scene_world.h"
#include "sensors/lidar.h"

namespace ofn::perception {
namespace {

constexpr double kFt = 0.3048;

struct Flight {
  Eigen::Vector3d p_end;
  bool saw_lateral = false, saw_top_unseen = false;
  std::size_t returns = 0;
};

// Flies from `start` along +x at `speed` for `seconds` (LIDAR advanced at 50 Hz, perception
// stepped at 10 Hz), goal `goal`.
Flight fly(Perception& perc, const scenes::SceneWorld& world, const Eigen::Vector3d& start,
           const Eigen::Vector3d& goal, double speed, double seconds) {
  sensors::Lidar lidar(sensors::LidarParams{}, world.classes(), 1);
  Flight f;
  auto pose = [&](double t) {
    sensors::Pose p;
    p.p_W = start + Eigen::Vector3d(speed * t, 0, 0);
    const double yaw = 20.0 * std::numbers::pi / 180.0 * std::sin(2 * std::numbers::pi * 0.2 * t);
    p.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    return p;
  };
  const int ticks = static_cast<int>(std::lround(seconds * 50.0));
  core::LidarScan scan;
  for (int k = 0; k < ticks; ++k) {
    const double t0 = k * 0.02, t1 = (k + 1) * 0.02;
    EXPECT_TRUE(lidar.advance(t0, pose(t0), t1, pose(t1), world).ok);
    while (lidar.poll(t1, scan)) {
      f.returns += scan.returns.size();
      perc.add_points(std::span<const core::LidarReturn>(scan.returns));
    }
    if ((k + 1) % 5 == 0) {
      EXPECT_TRUE(perc.step(t1, pose(t1).p_W, 0.0, goal).ok);
      f.saw_lateral = f.saw_lateral || perc.saturation().lateral;
      f.saw_top_unseen = f.saw_top_unseen || perc.saturation().top_unseen;
    }
    f.p_end = pose(t1).p_W;
  }
  return f;
}

TEST(SceneFlight, BenchmarkCase3WallIsSaturatedMappedAndOverflown) {
  const scenes::SceneDesc desc =
      scenes::load_scene_file(std::string(OFN_SOURCE_DIR) + "/scenes/benchmark/case3.yaml");
  const scenes::SceneWorld world(desc);
  Perception perc{PerceptionParams{}};
  // 10 s at 10 ft/s from the start: the wall (x = 165 ft = 50.3 m, 66 ft = 20.1 m tall,
  // 200 ft wide) stays 20-50 m ahead.
  const Eigen::Vector3d start(0, 0, 33 * kFt), goal(330 * kFt, 0, 33 * kFt);
  const Flight f = fly(perc, world, start, goal, 10 * kFt, 10.0);
  EXPECT_GT(f.returns, 1000u);
  EXPECT_TRUE(f.saw_lateral);
  EXPECT_FALSE(f.saw_top_unseen);  // the 110 deg view sees over the 66 ft top
  // One cuboid over the wall: its x extent holds the wall (3 ft thick, grown by the 1.5 m margin
  // and the filter), its top at 66 ft, marked as wider than seen.
  ASSERT_EQ(perc.cuboids().size(), 1u);
  const Cuboid& c = perc.cuboids().cuboids()[0];
  EXPECT_LT(c.center_W.x() - c.half_size.x(), 165 * kFt - 1.5 * kFt);
  EXPECT_GT(c.center_W.x() + c.half_size.x(), 165 * kFt + 1.5 * kFt);
  EXPECT_LT(c.half_size.x(), 5.0);
  EXPECT_NEAR(c.z_max, 66 * kFt, 0.3);
  EXPECT_TRUE(c.extends_lateral);
  EXPECT_FALSE(c.extends_up);
  // The grid's raw height on the wall, on the line.
  const Eigen::Vector2d u = perc.grid().grid_coords({165 * kFt, 0.0});
  EXPECT_NEAR(perc.grid().raw(static_cast<int>(u.x()), static_cast<int>(u.y())), 66 * kFt, 0.3);
  // The global path goes over (66 + 19.8 ft), on the line, and clears the true wall.
  const GlobalPath& g = perc.global_path();
  ASSERT_NE(g.status, PathStatus::kNoPath);
  double zmax = 0.0;
  for (const auto& q : g.waypoints_W) zmax = std::max(zmax, q.z());
  EXPECT_NEAR(zmax, (66 + 19.8) * kFt, 0.5);
  for (const auto& s : g.samples) EXPECT_FALSE(world.collides_sphere(s.p_W, 1.0)) << s.p_W;
}

TEST(SceneFlight, VillagePrimaryTreeIsMappedUnderTheSouthLeg) {
  const scenes::SceneDesc desc =
      scenes::load_scene_file(std::string(OFN_SOURCE_DIR) + "/scenes/village.yaml");
  const scenes::SceneWorld world(desc);
  // The course's 50 ft minimum distance to obstacles as the global path's clearances.
  PerceptionParams pp;
  pp.global_path.clearance_horizontal = 50 * kFt;
  pp.global_path.clearance_vertical = 50 * kFt;
  Perception perc(pp);
  // South leg at 70 ft from its west end, 2 s at 15 ft/s; the 50 ft tree (crown radius 30 ft)
  // stands under the leg at x = -250 ft, 150 ft ahead at the start, 120 ft at the end. (Later,
  // once the vehicle is within 50 ft of the cuboid's near face, the near-side nodes are behind
  // it and only forward edges exist: no path round remains, by construction.)
  const Eigen::Vector3d start(-400 * kFt, -300 * kFt, 70 * kFt),
      goal(400 * kFt, -300 * kFt, 70 * kFt);
  const Flight f = fly(perc, world, start, goal, 15 * kFt, 2.0);
  EXPECT_GT(f.returns, 1000u);
  // A cuboid over the tree: centre within its crown, top near 50 ft (the crown's top).
  const Eigen::Vector2d tree(-250 * kFt, -300 * kFt);
  const Cuboid* best = nullptr;
  for (const Cuboid& c : perc.cuboids().cuboids()) {
    if ((c.center_W - tree).norm() < 30 * kFt && (!best || c.z_max > best->z_max)) best = &c;
  }
  ASSERT_NE(best, nullptr);
  EXPECT_NEAR(best->z_max, 50 * kFt, 1.0);
  // The height surface over the tree is well above the ground, below the flight height.
  const double h = perc.height_map().sample(tree.x(), tree.y()).h;
  EXPECT_GT(h, 5.0);
  EXPECT_LT(h, 70 * kFt);
  // With 50 ft clearances the straight line at 70 ft (20 ft over the tree) is not allowed: the
  // path leaves it (over or round), and every sample keeps 1 m from every solid.
  const GlobalPath& g = perc.global_path();
  ASSERT_NE(g.status, PathStatus::kNoPath);
  EXPECT_GT(g.waypoints_W.size(), 2u);
  for (const auto& s : g.samples) EXPECT_FALSE(world.collides_sphere(s.p_W, 1.0)) << s.p_W;
}

}  // namespace
}  // namespace ofn::perception
