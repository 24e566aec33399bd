// Scene queries against analytic answers: ray casts (box, sphere, cylinder, plane, mesh,
// terrain), clearance, the clearance box, sphere collision and ground height.
#include <gtest/gtest.h>
#include "tests/test_tmp.h"

#include <cmath>
#include <numbers>

#include "scene_test_util.h"
#include "scenes/png_io.h"
#include "scenes/scene_world.h"

namespace ofn::scenes {
namespace {

using testing_util::scene_from_yaml;
using testing_util::source_path;
using testing_util::temp_file;

// Ranges are computed exactly in double precision; 1e-9 m leaves room for rounding only.
constexpr double kExact = 1e-9;
const double kSqrt3 = std::sqrt(3.0);

TEST(SceneRay, RotatedBoxAtKnownRange) {
  // Box 2 x 4 x 6 m centred at (10, 0, 0) turned 30 deg about z. A ray along +x from the
  // origin enters through the local -x face: range = 10 - 1 / cos(30 deg).
  for (const char* orient :
       {"yaw_deg: 30", "quaternion: [0.9659258262890683, 0, 0, 0.25881904510252074]"}) {
    const SceneDesc d = scene_from_yaml(std::string(R"(
objects:
  - {name: b, shape: box, class: building, center: [10, 0, 0], size: [2, 4, 6], )") +
                                        orient + "}\n");
    const SceneWorld w(d);
    const RayHit h = w.ray_cast(Eigen::Vector3d::Zero(), Eigen::Vector3d(50, 0, 0));
    ASSERT_TRUE(h.hit) << orient;
    const double c = std::cos(std::numbers::pi / 6), s = std::sin(std::numbers::pi / 6);
    EXPECT_NEAR(h.distance, 10.0 - 1.0 / c, 1e-9) << orient;
    EXPECT_NEAR(h.fraction, (10.0 - 1.0 / c) / 50.0, 1e-12);
    EXPECT_NEAR(h.normal_W.x(), -c, 1e-9);
    EXPECT_NEAR(h.normal_W.y(), -s, 1e-9);
    EXPECT_EQ(h.object, 0);
    EXPECT_EQ(d.classes[static_cast<std::size_t>(h.object_class)], "building");
  }
}

TEST(SceneRay, BoxPitchedAndRolledHitFromAbove) {
  // A 4 m cube rolled 90 deg is the same cube; pitched 45 deg its top is an edge at
  // z = c + 2 sqrt(2).
  const SceneDesc d = scene_from_yaml(R"(
objects:
  - {name: b, shape: box, class: building, center: [0, 0, 5], size: [4, 4, 4], pitch_deg: 45, roll_deg: 90}
)");
  const SceneWorld w(d);
  // Roll 90 then pitch 45: the edge along local x ends up along world y at the top.
  const RayHit h = w.ray_cast(Eigen::Vector3d(0, 0.3, 30), Eigen::Vector3d(0, 0.3, 0));
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.point_W.z(), 5.0 + 2.0 * std::sqrt(2.0), 1e-9);
}

TEST(SceneRay, SphereAtIncidence) {
  const SceneDesc d = scene_from_yaml(R"(
objects:
  - {name: s, shape: sphere, class: tree_crown, center: [0, 0, 0], radius: 2}
)");
  const SceneWorld w(d);
  // Offset 1 m from the centre line: hits at x = -sqrt(3), incidence 30 deg.
  const RayHit h = w.ray_cast(Eigen::Vector3d(-10, 1, 0), Eigen::Vector3d(10, 1, 0));
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance, 10.0 - kSqrt3, kExact);
  EXPECT_NEAR(h.normal_W.x(), -kSqrt3 / 2.0, kExact);
  EXPECT_NEAR(h.normal_W.y(), 0.5, kExact);
  // Grazing just outside misses; just inside hits.
  EXPECT_FALSE(w.ray_cast(Eigen::Vector3d(-10, 2.001, 0), Eigen::Vector3d(10, 2.001, 0)).hit);
  EXPECT_TRUE(w.ray_cast(Eigen::Vector3d(-10, 1.999, 0), Eigen::Vector3d(10, 1.999, 0)).hit);
}

TEST(SceneRay, CylinderSideAndCapAtIncidence) {
  const SceneDesc d = scene_from_yaml(R"(
objects:
  - {name: pole, shape: cylinder, class: pole, base: [5, 0, 0], radius: 1.5, height: 10}
)");
  const SceneWorld w(d);
  // Side at an offset of 0.9 m: x = 5 - sqrt(1.5^2 - 0.9^2) = 3.8.
  RayHit h = w.ray_cast(Eigen::Vector3d(0, 0.9, 2), Eigen::Vector3d(20, 0.9, 2));
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance, 3.8, kExact);
  EXPECT_NEAR(h.normal_W.x(), -1.2 / 1.5, kExact);
  EXPECT_NEAR(h.normal_W.y(), 0.9 / 1.5, kExact);
  // 45 deg climbing ray meets the side at x = 3.5, z = 8.5.
  h = w.ray_cast(Eigen::Vector3d(0, 0, 5), Eigen::Vector3d(10, 0, 15));
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance, 3.5 * std::sqrt(2.0), kExact);
  // Down onto the cap at z = 10.
  h = w.ray_cast(Eigen::Vector3d(5.5, 0.2, 20), Eigen::Vector3d(5.5, 0.2, 0));
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance, 10.0, kExact);
  EXPECT_NEAR(h.normal_W.z(), 1.0, kExact);
  // Over the top misses.
  EXPECT_FALSE(w.ray_cast(Eigen::Vector3d(0, 0, 10.01), Eigen::Vector3d(20, 0, 10.01)).hit);
}

TEST(SceneRay, HorizontalWireCylinder) {
  // A wire along x (pitch 90 deg turns the cylinder axis from z to x), radius 1 cm.
  const SceneDesc d = scene_from_yaml(R"(
objects:
  - {name: wire, shape: cylinder, class: wire, center: [0, 0, 10], radius: 0.01, height: 100, pitch_deg: 90}
)");
  const SceneWorld w(d);
  const RayHit h = w.ray_cast(Eigen::Vector3d(20, -30, 10), Eigen::Vector3d(20, 30, 10));
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance, 30.0 - 0.01, kExact);
  EXPECT_FALSE(w.ray_cast(Eigen::Vector3d(60, -30, 10), Eigen::Vector3d(60, 30, 10)).hit);
}

TEST(SceneRay, GroundPlaneAtIncidence) {
  const SceneDesc d = scene_from_yaml("ground: {height: 2}\n");
  const SceneWorld w(d);
  // From 12 m at 45 deg down: meets z = 2 after 10 m horizontally.
  const RayHit h = w.ray_cast(Eigen::Vector3d(0, 0, 12), Eigen::Vector3d(30, 0, -18));
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance, 10.0 * std::sqrt(2.0), kExact);
  EXPECT_NEAR(h.point_W.x(), 10.0, kExact);
  EXPECT_EQ(w.body_name(h.object), "ground_plane");
  EXPECT_EQ(d.classes[static_cast<std::size_t>(h.object_class)], "ground");
  // Parallel and upward rays miss; a short ray that ends above the plane misses.
  EXPECT_FALSE(w.ray_cast(Eigen::Vector3d(0, 0, 12), Eigen::Vector3d(30, 0, 12)).hit);
  EXPECT_FALSE(w.ray_cast(Eigen::Vector3d(0, 0, 12), Eigen::Vector3d(0, 0, 2.5)).hit);
}

TEST(SceneRay, ClosestOfSeveralAndMissedSegment) {
  const SceneDesc d = scene_from_yaml(R"(
objects:
  - {name: far, shape: box, class: wall, center: [20, 0, 0], size: [1, 10, 10]}
  - {name: near, shape: box, class: building, center: [10, 0, 0], size: [1, 10, 10]}
)");
  const SceneWorld w(d);
  const RayHit h = w.ray_cast(Eigen::Vector3d::Zero(), Eigen::Vector3d(100, 0, 0));
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(w.body_name(h.object), "near");
  EXPECT_NEAR(h.distance, 9.5, kExact);
  // The segment ends before the first box.
  EXPECT_FALSE(w.ray_cast(Eigen::Vector3d::Zero(), Eigen::Vector3d(9.4, 0, 0)).hit);
  // Starting inside a box: hit at fraction 0.
  const RayHit in = w.ray_cast(Eigen::Vector3d(10, 0, 0), Eigen::Vector3d(10, 0, 50));
  ASSERT_TRUE(in.hit);
  EXPECT_EQ(in.fraction, 0.0);
}

TEST(SceneMesh, LoadedFromFileHitsRoofExactly) {
  // gable_house.obj: unit footprint, walls to z = 1, ridge along local x at z = 1.5. Scaled by
  // 10 and turned 90 deg: local (0.2, -0.25) is world (102.5, 2); the roof there is at 12.5 m.
  const SceneDesc d =
      scene_from_yaml("objects:\n  - {name: house, shape: mesh, class: building, file: " +
                      source_path("scenes/meshes/gable_house.obj") +
                      ", position: [100, 0, 0], yaw_deg: 90, scale: 10}\n");
  ASSERT_EQ(d.objects.size(), 1u);
  EXPECT_EQ(d.objects[0].mesh.triangles.size(), 16u);
  const SceneWorld w(d);
  EXPECT_EQ(w.triangle_count(), 16u);
  const RayHit h = w.ray_cast(Eigen::Vector3d(102.5, 2, 50), Eigen::Vector3d(102.5, 2, 0));
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance, 50.0 - 12.5, kExact);
  EXPECT_NEAR(h.normal_W.x(), 1.0 / std::sqrt(2.0), kExact);
  EXPECT_NEAR(h.normal_W.z(), 1.0 / std::sqrt(2.0), kExact);
  // Horizontally into the local south wall (world +x face at x = 105).
  const RayHit s = w.ray_cast(Eigen::Vector3d(120, 1, 5), Eigen::Vector3d(90, 1, 5));
  ASSERT_TRUE(s.hit);
  EXPECT_NEAR(s.point_W.x(), 105.0, kExact);
  // Clearance to the mesh from above the ridge: the ridge line at z = 15.
  const Clearance c = w.clearance(Eigen::Vector3d(100, 1, 20), 30.0);
  ASSERT_TRUE(c.found);
  EXPECT_NEAR(c.distance, 5.0, kExact);
}

TEST(SceneTerrain, HeightFieldFromValues) {
  // 3 x 3 samples on 4 m x 2 m; cells split along the (ix, iy)-(ix+1, iy+1) diagonal.
  const SceneDesc d = scene_from_yaml(R"(
terrain:
  origin: [10, 20]
  size: [4, 2]
  samples: [3, 3]
  heights: [0, 1, 2,
            1, 2, 3,
            4, 4, 4]
)");
  const SceneWorld w(d);
  EXPECT_EQ(w.triangle_count(), 8u);
  EXPECT_DOUBLE_EQ(w.ground_height(10, 20), 0.0);
  EXPECT_DOUBLE_EQ(w.ground_height(14, 22), 4.0);
  // Cell (0,0), u = 0.5, v = 0.25 (u >= v): h00 + u (h10 - h00) + v (h11 - h10) = 0.5 + 0.25.
  EXPECT_NEAR(w.ground_height(11, 20.25), 0.75, 1e-12);
  // Cell (0,1), u = 0.25, v = 0.5 (u < v): h00 + v (h01 - h00) + u (h11 - h01) = 1 + 1.5 + 0.
  EXPECT_NEAR(w.ground_height(10.5, 21.5), 2.5, 1e-12);
  // Outside the grid and no plane: 0.
  EXPECT_DOUBLE_EQ(w.ground_height(0, 0), 0.0);
  // A vertical ray lands exactly on the surface.
  for (const auto& xy :
       {Eigen::Vector2d(11, 20.25), Eigen::Vector2d(10.5, 21.5), Eigen::Vector2d(13.3, 21.7)}) {
    const RayHit h =
        w.ray_cast(Eigen::Vector3d(xy.x(), xy.y(), 50), Eigen::Vector3d(xy.x(), xy.y(), -5));
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.point_W.z(), w.ground_height(xy.x(), xy.y()), kExact);
  }
  EXPECT_TRUE(w.collides_sphere(Eigen::Vector3d(11, 20.25, 0.5), 0.1));  // below the surface
  EXPECT_FALSE(w.collides_sphere(Eigen::Vector3d(11, 20.25, 2.0), 0.5));
}

TEST(SceneTerrain, HeightFieldFromPng16) {
  // 3 x 2 image; row 0 (top) is the +y edge. height = offset + scale * v / 65535.
  const std::vector<std::uint16_t> px{1000, 2000, 3000,  // top row: y = y0 + size_y
                                      0,    500,  65535};
  const std::filesystem::path png = ofn::test::process_tmp() / "hf16.png";
  const ofn::core::Status st = write_png_gray16(png, 3, 2, px);
  ASSERT_TRUE(st.ok) << st.what;
  const SceneDesc d =
      scene_from_yaml("terrain: {origin: [0, 0], size: [2, 1], png: " + png.string() +
                      ", height_scale: 65.535, height_offset: -1}\n");
  ASSERT_TRUE(d.terrain.has_value());
  EXPECT_EQ(d.terrain->nx, 3);
  EXPECT_EQ(d.terrain->ny, 2);
  const SceneWorld w(d);
  EXPECT_NEAR(w.ground_height(0, 0), -1.0, 1e-12);
  EXPECT_NEAR(w.ground_height(1, 0), -0.5, 1e-12);
  EXPECT_NEAR(w.ground_height(2, 0), 64.535, 1e-9);
  EXPECT_NEAR(w.ground_height(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(w.ground_height(2, 1), 2.0, 1e-12);
}

TEST(SceneClearance, CylinderAnalytic) {
  const SceneDesc d = scene_from_yaml(R"(
ground: {height: 0}
objects:
  - {name: pole, shape: cylinder, class: pole, base: [0, 0, 0], radius: 0.5, height: 20}
)");
  const SceneWorld w(d);
  // Beside the pole: 5 - 0.5 horizontally.
  Clearance c = w.clearance(Eigen::Vector3d(3, 4, 10), 100.0);
  ASSERT_TRUE(c.found);
  EXPECT_NEAR(c.distance, 4.5, kExact);
  EXPECT_NEAR(c.horizontal, 4.5, kExact);
  EXPECT_NEAR(c.vertical, 0.0, kExact);
  EXPECT_NEAR(c.point_W.x(), 0.3, kExact);
  EXPECT_NEAR(c.point_W.y(), 0.4, kExact);
  // Above and beside the top rim.
  c = w.clearance(Eigen::Vector3d(3, 4, 25), 100.0);
  ASSERT_TRUE(c.found);
  EXPECT_NEAR(c.distance, std::hypot(4.5, 5.0), kExact);
  EXPECT_NEAR(c.vertical, -5.0, kExact);
  EXPECT_NEAR(c.horizontal, 4.5, kExact);
  // Directly above: distance to the cap.
  c = w.clearance(Eigen::Vector3d(0.1, 0, 23), 100.0);
  EXPECT_NEAR(c.distance, 3.0, kExact);
  // The ground plane (class ground) is ignored even when it is nearer.
  c = w.clearance(Eigen::Vector3d(30, 40, 1), 100.0);
  ASSERT_TRUE(c.found);
  EXPECT_NEAR(c.distance, 49.5, kExact);
  EXPECT_EQ(w.body_name(c.object), "pole");
  // Beyond max_distance: not found.
  EXPECT_FALSE(w.clearance(Eigen::Vector3d(30, 40, 1), 40.0).found);
}

TEST(SceneClearance, ClearanceBoxIsAVerticalCylinder) {
  // Benchmark clearance: 25 ft = 7.62 m horizontally, 19.8 ft = 6.0350 m vertically.
  const double H = 25 * 0.3048, V = 19.8 * 0.3048;
  const SceneDesc d = scene_from_yaml(R"(
ground: {height: 0}
objects:
  - {name: cube, shape: box, class: building, base: [0, 0, 0], size: [10, 10, 10]}
)");
  const SceneWorld w(d);
  EXPECT_TRUE(w.inside_clearance_box(Eigen::Vector3d(5 + 7.5, 0, 5), H, V));
  EXPECT_FALSE(w.inside_clearance_box(Eigen::Vector3d(5 + 7.7, 0, 5), H, V));
  EXPECT_TRUE(w.inside_clearance_box(Eigen::Vector3d(0, 0, 10 + 6.0), H, V));
  EXPECT_FALSE(w.inside_clearance_box(Eigen::Vector3d(0, 0, 10 + 6.1), H, V));
  // Diagonal from the corner: 5 sqrt(2) = 7.07 m is inside, 5.5 sqrt(2) = 7.78 m is not
  // (a square box of half-width 7.62 m would contain both).
  EXPECT_TRUE(w.inside_clearance_box(Eigen::Vector3d(10, 10, 5), H, V));
  EXPECT_FALSE(w.inside_clearance_box(Eigen::Vector3d(10.5, 10.5, 5), H, V));
  // Combined: beside and above the top edge.
  EXPECT_TRUE(w.inside_clearance_box(Eigen::Vector3d(12, 0, 15), H, V));
  // Low over open ground: the ground class does not count.
  EXPECT_FALSE(w.inside_clearance_box(Eigen::Vector3d(50, 0, 1), H, V));
}

TEST(SceneClearance, ClearanceBoxSphereRotatedBoxAndWire) {
  const double H = 7.62, V = 6.035;
  const SceneDesc d = scene_from_yaml(R"(
objects:
  - {name: crown, shape: sphere, class: tree_crown, center: [0, 0, 10], radius: 5}
  - {name: slab, shape: box, class: building, center: [100, 0, 0], size: [20, 2, 2], yaw_deg: 45}
  - {name: wire, shape: cylinder, class: wire, center: [0, 100, 10], radius: 0.05, height: 100, pitch_deg: 90}
)");
  const SceneWorld w(d);
  // Sphere: at 3 m above the slab top z = 16.035 the slice has radius sqrt(25 - 9) = 4.
  EXPECT_TRUE(w.inside_clearance_box(Eigen::Vector3d(11.5, 0, 19.035), H, V));
  EXPECT_FALSE(w.inside_clearance_box(Eigen::Vector3d(11.7, 0, 19.035), H, V));
  // Rotated box: its end corner region along the 45 deg diagonal.
  const Eigen::Vector3d tip =
      Eigen::Vector3d(100, 0, 0) + Eigen::Vector3d(10 / std::sqrt(2.0), 10 / std::sqrt(2.0), 0);
  const Eigen::Vector3d along(1 / std::sqrt(2.0), 1 / std::sqrt(2.0), 0);
  EXPECT_TRUE(w.inside_clearance_box(tip + 7.5 * along, H, V));
  EXPECT_FALSE(w.inside_clearance_box(tip + 7.7 * along, H, V));
  // Wire (tilted cylinder): 7.45 m beside it is inside, 6.2 m above is not.
  EXPECT_TRUE(w.inside_clearance_box(Eigen::Vector3d(0, 107.5, 10), H, V));
  EXPECT_FALSE(w.inside_clearance_box(Eigen::Vector3d(0, 107.8, 10), H, V));
  EXPECT_TRUE(w.inside_clearance_box(Eigen::Vector3d(0, 100, 16.0), H, V));
  EXPECT_FALSE(w.inside_clearance_box(Eigen::Vector3d(0, 100, 16.2), H, V));
}

TEST(SceneCollision, SphereAgainstBoxAndGround) {
  const SceneDesc d = scene_from_yaml(R"(
ground: {height: 0}
objects:
  - {name: cube, shape: box, class: building, base: [0, 0, 0], size: [10, 10, 10]}
)");
  const SceneWorld w(d);
  EXPECT_TRUE(w.collides_sphere(Eigen::Vector3d(6.9, 0, 5), 2.0));
  EXPECT_FALSE(w.collides_sphere(Eigen::Vector3d(7.1, 0, 5), 2.0));
  EXPECT_TRUE(w.collides_sphere(Eigen::Vector3d(0, 0, 5), 0.1));     // inside
  EXPECT_TRUE(w.collides_sphere(Eigen::Vector3d(50, 0, 0.9), 1.0));  // ground
  EXPECT_FALSE(w.collides_sphere(Eigen::Vector3d(50, 0, 1.1), 1.0));
}

TEST(SceneCollision, BoxVehicleAgainstBoxSphereMeshAndGround) {
  // Bullet contact test with its 4 cm margin: gaps and overlaps of 10 cm are unambiguous.
  const SceneDesc d = scene_from_yaml(
      "ground: {height: 0}\nobjects:\n"
      "  - {name: cube, shape: box, class: building, base: [0, 0, 0], size: [10, 10, 10]}\n"
      "  - {name: ball, shape: sphere, class: tree_crown, center: [0, 30, 10], radius: 3}\n"
      "  - {name: house, shape: mesh, class: building, file: " +
      source_path("scenes/meshes/gable_house.obj") + ", position: [40, 0, 0], scale: 10}\n");
  const SceneWorld w(d);
  const Eigen::Vector3d half(1.0, 0.5, 0.5);  // a 2 x 1 x 1 m vehicle
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  EXPECT_TRUE(w.collides_box(Eigen::Vector3d(5.9, 0, 5), level, half));
  EXPECT_FALSE(w.collides_box(Eigen::Vector3d(6.1, 0, 5), level, half));
  // Yawed 90 deg the vehicle reaches only 0.5 m along x.
  const Eigen::Quaterniond yawed(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_FALSE(w.collides_box(Eigen::Vector3d(5.6, 0, 5), yawed, half));
  EXPECT_TRUE(w.collides_box(Eigen::Vector3d(5.4, 0, 5), yawed, half));
  // Sphere: the box face 0.5 m below the centre.
  EXPECT_TRUE(w.collides_box(Eigen::Vector3d(0, 30, 13.4), level, half));
  EXPECT_FALSE(w.collides_box(Eigen::Vector3d(0, 30, 13.6), level, half));
  // Mesh roof: ridge at z = 15 along x over y = 0.
  EXPECT_TRUE(w.collides_box(Eigen::Vector3d(40, 0, 15.4), level, half));
  EXPECT_FALSE(w.collides_box(Eigen::Vector3d(40, 0, 15.6), level, half));
  // Ground plane: level, the box reaches 0.5 m down; pitched 90 deg, 1 m.
  EXPECT_FALSE(w.collides_box(Eigen::Vector3d(100, 0, 0.6), level, half));
  const Eigen::Quaterniond pitched(
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(w.collides_box(Eigen::Vector3d(100, 0, 0.9), pitched, half));
}

}  // namespace
}  // namespace ofn::scenes
