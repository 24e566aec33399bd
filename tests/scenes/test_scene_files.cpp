// Scene files: validation errors (one test per class of error), mesh file errors, and every
// shipped scene file (benchmark cases 1-6, the village).
#include <gtest/gtest.h>

#include <cmath>

#include "scene_test_util.h"
#include "scenes/scene_world.h"

namespace ofn::scenes {
namespace {

using testing_util::scene_from_yaml;
using testing_util::source_path;
using testing_util::temp_file;

constexpr double kFt = 0.3048;

// Expects a ConfigError whose message contains every fragment.
void expect_error(const std::string& yaml, const std::vector<std::string>& fragments) {
  try {
    scene_from_yaml(yaml, "bad.yaml");
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const core::ConfigError& e) {
    const std::string msg = e.what();
    for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << msg;
  }
}

TEST(SceneFile, UnknownKeyIsRejectedWithLocation) {
  expect_error(
      "objects:\n  - {name: p, shape: sphere, class: pole, center: [0, 0, 0], raduis: 1}\n",
      {"bad.yaml:2", "objects.0.raduis", "unknown key", "radius"});
  expect_error("name: x\nobjetcs: []\n", {"bad.yaml:2", "objetcs", "unknown key"});
}

TEST(SceneFile, WrongTypeIsRejected) {
  expect_error("objects:\n  - {name: b, shape: box, class: wall, center: [0, 0, 0], size: big}\n",
               {"bad.yaml:2", "objects.0.size"});
  expect_error("objects:\n  - {name: b, shape: box, class: wall, center: [0, zero, 0]}\n",
               {"objects.0.center.1"});
  expect_error("objects: {a: 1}\n", {"objects", "list"});
}

TEST(SceneFile, OutOfRangeIsRejected) {
  expect_error(
      "objects:\n  - {name: s, shape: sphere, class: pole, center: [0, 0, 0], radius: -1}\n",
      {"objects.0.radius"});
  expect_error(
      "objects:\n  - {name: b, shape: box, class: wall, center: [0, 0, 0], yaw_deg: 400}\n",
      {"objects.0.yaw_deg"});
  expect_error("terrain: {size: [10, 10], samples: [1, 3], heights: [0, 0, 0]}\n",
               {"terrain.samples"});
}

TEST(SceneFile, WrongUnitIsRejected) {
  expect_error(
      "objects:\n  - {name: s, shape: sphere, class: pole, center: [0, 0, 0], radius: 3 kg}\n",
      {"objects.0.radius"});
}

TEST(SceneFile, UnitsAreConverted) {
  const SceneDesc d = scene_from_yaml(
      "objects:\n  - {name: p, shape: cylinder, class: pole, base: [330 ft, 0, 0], radius: 1.5 ft, "
      "height: 66 ft}\n");
  ASSERT_EQ(d.objects.size(), 1u);
  EXPECT_NEAR(d.objects[0].p_W.x(), 330 * kFt, 1e-12);
  EXPECT_NEAR(d.objects[0].p_W.z(), 33 * kFt, 1e-12);
  EXPECT_NEAR(d.objects[0].radius, 1.5 * kFt, 1e-12);
}

TEST(SceneFile, CrossFieldErrors) {
  // Unknown class, duplicate names, center and base together, both orientation forms, a wall
  // with ends at different heights, a tree whose crown is taller than the tree.
  expect_error("objects:\n  - {name: b, shape: box, class: castle, center: [0, 0, 0]}\n",
               {"objects.0.class", "castle", "building"});
  expect_error(
      "objects:\n  - {name: b, shape: box, class: wall, center: [0, 0, 0]}\n"
      "  - {name: b, shape: sphere, class: wall, center: [0, 0, 0]}\n",
      {"bad.yaml:3", "objects.1.name", "unique"});
  expect_error(
      "objects:\n  - {name: b, shape: box, class: wall, center: [0, 0, 0], base: [0, 0, 0]}\n",
      {"exactly one of 'center' and 'base'"});
  expect_error("objects:\n  - {name: b, shape: box, class: wall}\n", {"exactly one of"});
  expect_error(
      "objects:\n  - {name: b, shape: box, class: wall, center: [0, 0, 0], yaw_deg: 3, "
      "quaternion: [1, 0, 0, 0]}\n",
      {"objects.0.quaternion", "not both"});
  expect_error(
      "objects:\n  - {name: w, shape: wall, class: wall, from: [0, 0, 0], to: [5, 0, 1], "
      "height: 3, thickness: 0.2}\n",
      {"objects.0.to", "same z"});
  expect_error(
      "objects:\n  - {name: t, shape: tree, base: [0, 0, 0], height: 5, crown_radius: 6}\n",
      {"objects.0.crown_radius"});
  expect_error("objects:\n  - {name: t, shape: pyramid, class: wall}\n", {"objects.0.shape"});
  expect_error("classes: [{name: building}]\n", {"classes.0.name", "already exists"});
  expect_error("terrain: {size: [10, 10], samples: [2, 2], heights: [0, 0, 0]}\n",
               {"terrain.heights"});
}

TEST(SceneFile, ExtraClassesAndGroundFlags) {
  const SceneDesc d = scene_from_yaml(R"(
classes: [{name: hedge}, {name: water, ground: true}]
objects:
  - {name: h, shape: box, class: hedge, center: [0, 0, 1], size: [10, 1, 2]}
  - {name: pond, shape: box, class: water, center: [0, 20, 0], size: [10, 10, 0.1]}
)");
  const int hedge = d.class_index("hedge");
  ASSERT_GE(hedge, 0);
  EXPECT_EQ(d.objects[0].class_index, hedge);
  const SceneWorld w(d);
  EXPECT_FALSE(w.is_ground_class(hedge));
  EXPECT_TRUE(w.is_ground_class(d.class_index("water")));
  EXPECT_TRUE(w.is_ground_class(d.class_index("road")));
  // The pond is ground-like: clearance from above it finds the hedge, 20 m away minus 0.5.
  const Clearance c = w.clearance(Eigen::Vector3d(0, 20, 1), 100.0);
  ASSERT_TRUE(c.found);
  EXPECT_EQ(w.body_name(c.object), "h");
  EXPECT_NEAR(c.distance, 19.5, 1e-9);
}

TEST(SceneFile, MissingMeshFileNamesIt) {
  expect_error(
      "objects:\n  - {name: m, shape: mesh, class: building, file: /nonexistent/house.obj}\n",
      {"objects.0.file", "/nonexistent/house.obj"});
  expect_error("terrain: {size: [10, 10], png: /nonexistent/hf.png}\n",
               {"terrain.png", "/nonexistent/hf.png"});
}

TEST(SceneFile, CorruptMeshIsRejected) {
  const auto junk =
      temp_file("junk.stl", std::string("solid x\n") + std::string(3, '\x01') + " not really\n");
  expect_error(
      "objects:\n  - {name: m, shape: mesh, class: building, file: " + junk.string() + "}\n",
      {"objects.0.file", junk.string()});
  const auto empty = temp_file("points_only.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  expect_error(
      "objects:\n  - {name: m, shape: mesh, class: building, file: " + empty.string() + "}\n",
      {"objects.0.file", empty.string()});  // assimp refuses it, or no triangles
  const auto flat = temp_file("degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  expect_error(
      "objects:\n  - {name: m, shape: mesh, class: building, file: " + flat.string() + "}\n",
      {"no triangles"});
  const auto notpng = temp_file("hf.png", "not a png at all");
  expect_error("terrain: {size: [10, 10], png: " + notpng.string() + "}\n",
               {"terrain.png", "not a PNG"});
}

TEST(SceneFile, MeshFormatsStlAndGltfLoad) {
  // The same tetrahedron as ASCII STL and as glTF (embedded buffer): 4 triangles each.
  const auto stl = temp_file("tet.stl", R"(solid tet
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 1
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 1
  vertex 0 1 0
 endloop
endfacet
facet normal 1 1 1
 outer loop
  vertex 1 0 0
  vertex 0 1 0
  vertex 0 0 1
 endloop
endfacet
endsolid tet
)");
  const SceneDesc d =
      scene_from_yaml("objects:\n  - {name: m, shape: mesh, class: rock, file: " + stl.string() +
                      ", scale: [2, 2, 2]}\n");
  ASSERT_EQ(d.objects.size(), 1u);
  EXPECT_EQ(d.objects[0].mesh.triangles.size(), 4u);
  const SceneWorld w(d);
  // Down onto the slanted face x + y + z = 2 (scaled) at (0.5, 0.5): z = 1.
  const RayHit h = w.ray_cast(Eigen::Vector3d(0.5, 0.5, 10), Eigen::Vector3d(0.5, 0.5, -1));
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.point_W.z(), 1.0, 1e-9);

  // glTF 2.0, one triangle (0,0,0) (1,0,0) (0,1,0) in Y-up; with up: y the triangle's +y
  // becomes +z.
  const auto gltf = temp_file("tri.gltf", R"({
 "asset": {"version": "2.0"},
 "scenes": [{"nodes": [0]}], "scene": 0,
 "nodes": [{"mesh": 0}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
 "buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA="}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                 {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                "min": [0, 0, 0], "max": [1, 1, 0]},
               {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]
})");
  const SceneDesc g = scene_from_yaml(
      "objects:\n  - {name: t, shape: mesh, class: rock, file: " + gltf.string() + ", up: y}\n");
  ASSERT_EQ(g.objects[0].mesh.triangles.size(), 1u);
  const SceneWorld gw(g);
  // The triangle now lies in the x-z plane (y = 0): a ray along +y at (0.2, ., 0.2) hits it.
  const RayHit gh = gw.ray_cast(Eigen::Vector3d(0.2, -5, 0.2), Eigen::Vector3d(0.2, 5, 0.2));
  ASSERT_TRUE(gh.hit);
  EXPECT_NEAR(gh.point_W.y(), 0.0, 1e-9);
}

// Samples the segment a-b every 0.25 m and reports whether any sample is inside the box.
bool line_violates(const SceneWorld& w, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   double H, double V) {
  const int n = static_cast<int>(std::ceil((b - a).norm() / 0.25));
  for (int i = 0; i <= n; ++i)
    if (w.inside_clearance_box(a + (b - a) * (static_cast<double>(i) / n), H, V)) return true;
  return false;
}

TEST(SceneFile, ShippedBenchmarkCasesLoadAndFollowTheRule) {
  for (int k = 1; k <= 6; ++k) {
    const std::string path = source_path("scenes/benchmark/case" + std::to_string(k) + ".yaml");
    SCOPED_TRACE(path);
    const SceneDesc d = load_scene_file(path);
    ASSERT_TRUE(d.benchmark.has_value());
    const BenchmarkMission& m = *d.benchmark;
    EXPECT_NEAR(m.start_W.z(), 33 * kFt, 1e-12);
    EXPECT_NEAR(m.clearance_horizontal, 25 * kFt, 1e-12);
    EXPECT_NEAR(m.clearance_vertical, 19.8 * kFt, 1e-12);
    ASSERT_TRUE(m.published_baseline_s.has_value());
    const SceneWorld w(d);
    // Every obstacle at most 66 ft tall.
    for (std::size_t i = 0; i < d.objects.size(); ++i)
      EXPECT_LE(w.body_bounds(static_cast<int>(i)).max_W.z(), 66 * kFt + 1e-9);
    Eigen::Vector3d a = m.start_W;
    bool violates = false;
    for (const Eigen::Vector3d& b : m.waypoints()) {
      violates |= line_violates(w, a, b, m.clearance_horizontal, m.clearance_vertical);
      a = b;
    }
    if (k == 1) {
      EXPECT_FALSE(violates);
      ASSERT_TRUE(m.turn_W.has_value());
      EXPECT_NEAR(m.turn_W->x(), 330 * kFt, 1e-12);
      EXPECT_NEAR((m.goal_W - m.start_W).norm(), 0.0, 1e-12);
    } else {
      EXPECT_TRUE(violates);
      EXPECT_NEAR((m.goal_W - m.start_W).norm(), 330 * kFt, 1e-12);
    }
  }
}

TEST(SceneFile, BenchmarkCaseGeometryFollowsTheNames) {
  // Case 2: a pole of <= 3 ft diameter; case 3: a wall <= 3 ft thick and >= 200 ft wide; case 4:
  // a cube with sides 40-66 ft; case 5: each wall crosses the line; case 6: neither cube does.
  const auto load = [](int k) {
    return load_scene_file(source_path("scenes/benchmark/case" + std::to_string(k) + ".yaml"));
  };
  const SceneDesc c2 = load(2);
  ASSERT_EQ(c2.objects.size(), 1u);
  EXPECT_LE(2 * c2.objects[0].radius, 3 * kFt + 1e-12);
  const SceneDesc c3 = load(3);
  ASSERT_EQ(c3.objects.size(), 1u);
  EXPECT_LE(2 * c3.objects[0].half_extents.y(), 3 * kFt + 1e-12);
  EXPECT_GE(2 * c3.objects[0].half_extents.x(), 200 * kFt - 1e-12);
  const SceneDesc c4 = load(4);
  const Eigen::Vector3d s = 2 * c4.objects[0].half_extents;
  EXPECT_NEAR(s.x(), s.y(), 1e-12);
  EXPECT_NEAR(s.x(), s.z(), 1e-12);
  EXPECT_GE(s.x(), 40 * kFt - 1e-12);
  EXPECT_LE(s.x(), 66 * kFt + 1e-12);
  for (int k : {5, 6}) {
    const SceneDesc d = load(k);
    ASSERT_EQ(d.objects.size(), 2u);
    const SceneWorld w(d);
    const Eigen::Vector3d a = d.benchmark->start_W, b = d.benchmark->goal_W;
    const RayHit h = w.ray_cast(a, b);
    if (k == 5) {
      ASSERT_TRUE(h.hit);  // both walls cross the line; the first is hit first
      EXPECT_EQ(w.body_name(h.object), "wall_a");
      EXPECT_TRUE(w.ray_cast(h.point_W + Eigen::Vector3d(2, 0, 0), b).hit);
    } else {
      EXPECT_FALSE(h.hit);  // the cubes intrude into the corridor but leave the line free
      // Opposite sides of the line.
      EXPECT_LT(d.objects[0].p_W.y() * d.objects[1].p_W.y(), 0.0);
    }
  }
}

TEST(SceneFile, VillageLoadsWithCourseTreesAndMesh) {
  const SceneDesc d = load_scene_file(source_path("scenes/village.yaml"));
  ASSERT_TRUE(d.course.has_value());
  ASSERT_TRUE(d.terrain.has_value());
  const Course& c = *d.course;
  EXPECT_TRUE(c.closed);
  EXPECT_NEAR(c.min_altitude, 60 * kFt, 1e-12);
  EXPECT_NEAR(c.min_distance, 50 * kFt, 1e-12);
  ASSERT_EQ(c.speeds.size(), 2u);
  const SceneWorld w(d);
  EXPECT_GT(w.triangle_count(), 16u);
  // The waypoints are at least min_altitude above the ground.
  for (const auto& p : c.waypoints_W)
    EXPECT_GE(p.z() - w.ground_height(p.x(), p.y()), c.min_altitude);
  // A ~50 ft tree and a group of trees under 30 ft, made of trunk and crown.
  int crowns = 0, small = 0;
  double tallest = 0;
  for (std::size_t i = 0; i < d.objects.size(); ++i) {
    if (d.objects[i].cls != "tree_crown") continue;
    ++crowns;
    const double top = w.body_bounds(static_cast<int>(i)).max_W.z();
    tallest = std::max(tallest, top);
    if (d.objects[i].name.rfind("group_tree", 0) == 0) {
      EXPECT_LT(top, 30 * kFt + 5 * kFt);  // under 30 ft above its 5 ft base
      ++small;
    }
  }
  EXPECT_GE(crowns, 6);
  EXPECT_EQ(small, 4);
  EXPECT_NEAR(tallest, 50 * kFt, 1e-9);
  // Both targets sit on the course: flying the legs straight violates the 50 ft distance
  // near the primary tree (south leg) and the group (east leg), and nowhere else.
  const auto leg_min = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    double m = 1e9;
    for (int i = 0; i <= 400; ++i) {
      const Clearance cl = w.clearance(a + (b - a) * (i / 400.0), 100.0);
      if (cl.found) m = std::min(m, cl.distance);
    }
    return m;
  };
  const auto& wp = c.waypoints_W;
  EXPECT_LT(leg_min(wp[0], wp[1]), c.min_distance);  // south leg: primary tree
  EXPECT_LT(leg_min(wp[1], wp[2]), c.min_distance);  // east leg: the group
  EXPECT_GT(leg_min(wp[2], wp[3]), c.min_distance);  // north leg: free
  EXPECT_GT(leg_min(wp[3], wp[0]), c.min_distance);  // west leg: free
}

}  // namespace
}  // namespace ofn::scenes

namespace ofn::scenes {
namespace {

TEST(SceneFile, ReadSceneTakesAPathOrAnInlineMap) {
  const std::string dir = testing_util::source_path("scenes");
  // A scenario-like file next to the scenes: the path is relative to it.
  const auto scen = std::filesystem::path(dir) / "benchmark" / "case2.yaml";
  core::ConfigNode root = core::parse_yaml("scene: case2.yaml\nother: 1\n", scen.string());
  // parse_yaml locates nodes in the named file, so the relative path resolves beside it.
  core::Section s(&root, "");
  const SceneDesc a = read_scene(s, "scene");
  EXPECT_EQ(a.name, "benchmark_case2_point");
  const core::ConfigNode inl = core::parse_yaml(
      "scene: {name: inline, objects: [{name: p, shape: sphere, class: pole, center: [0, 0, 1], "
      "radius: 1}]}\n",
      "scenario.yaml");
  core::Section si(&inl, "");
  const SceneDesc b = read_scene(si, "scene");
  EXPECT_EQ(b.name, "inline");
  ASSERT_EQ(b.objects.size(), 1u);
  const core::ConfigNode bad = core::parse_yaml("scene: [1, 2]\n", "scenario.yaml");
  core::Section sb(&bad, "");
  EXPECT_THROW(read_scene(sb, "scene"), core::ConfigError);
  const core::ConfigNode missing = core::parse_yaml("scene: nowhere.yaml\n", "scenario.yaml");
  core::Section sm(&missing, "");
  EXPECT_THROW(read_scene(sm, "scene"), core::ConfigError);
  const core::ConfigNode inner_bad =
      core::parse_yaml("scene: {objects: [{name: p, shape: sphere}]}\n", "scenario.yaml");
  core::Section sib(&inner_bad, "");
  try {
    read_scene(sib, "scene");
    ADD_FAILURE();
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.objects.0"), std::string::npos) << e.what();
  }
}

TEST(SceneFile, SchemaModeDocumentsEveryShapeKey) {
  core::SchemaRecorder rec;
  core::Section s = core::Section::schema(&rec, "scene");
  parse_scene(s);
  std::string keys;
  for (const auto& e : rec.entries()) keys += e.key + "\n";
  for (const char* k : {"scene.objects.N.radius", "scene.objects.N.size", "scene.objects.N.file",
                        "scene.objects.N.crown_radius", "scene.objects.N.thickness",
                        "scene.terrain.png", "scene.terrain.heights", "scene.benchmark.turn",
                        "scene.course.waypoints", "scene.ground.height", "scene.classes.N.ground"})
    EXPECT_NE(keys.find(std::string(k) + "\n"), std::string::npos) << k << "\n" << keys;
}

}  // namespace
}  // namespace ofn::scenes
