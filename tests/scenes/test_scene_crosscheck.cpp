// Cross-checks of the Bullet-accelerated queries against brute force over every body and
// triangle with the same exact primitives: the broadphase and the triangle BVH may only cull,
// never change an answer.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/rng.h"
#include "scenes/geometry.h"
#include "scenes/scene_world.h"

namespace ofn::scenes {
namespace {

// A bumpy sheet of cells x cells squares (2 triangles each) over [-50, 50]^2 as one mesh.
SceneObject sheet(int cells) {
  SceneObject o;
  o.name = "sheet";
  o.cls = "rock";
  o.class_index = 9;
  o.shape = ShapeKind::kMesh;
  const double step = 100.0 / cells;
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) {
      const double x = -50 + i * step, y = -50 + j * step;
      o.mesh.vertices.emplace_back(x, y, 2.0 * std::sin(0.3 * x) * std::cos(0.2 * y));
    }
  const auto idx = [&](int i, int j) { return static_cast<std::uint32_t>(j * (cells + 1) + i); };
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      o.mesh.triangles.push_back({idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)});
      o.mesh.triangles.push_back({idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)});
    }
  return o;
}

SceneDesc base_desc() {
  SceneDesc d;
  d.classes = builtin_classes();
  d.ground_class.assign(d.classes.size(), false);
  d.ground_class[0] = true;
  return d;
}

Eigen::Vector3d random_point(core::Rng& r, double half, double zlo, double zhi) {
  return Eigen::Vector3d(r.uniform(-half, half), r.uniform(-half, half), r.uniform(zlo, zhi));
}

TEST(SceneCrossCheck, MeshRayCastMatchesBruteForce) {
  SceneDesc d = base_desc();
  d.objects.push_back(sheet(100));  // 20,000 triangles
  const SceneWorld w(d);
  const SceneObject& m = d.objects[0];
  core::Rng rng(1, "test.rays");
  int hits = 0;
  for (int k = 0; k < 1500; ++k) {
    const Eigen::Vector3d a = random_point(rng, 60, -5, 20), b = random_point(rng, 60, -5, 20);
    double best = std::numeric_limits<double>::infinity();
    for (const auto& t : m.mesh.triangles) {
      const auto h = geom::segment_triangle(a, b - a, m.mesh.vertices[t[0]], m.mesh.vertices[t[1]],
                                            m.mesh.vertices[t[2]]);
      if (h.hit) best = std::min(best, h.t);
    }
    const RayHit h = w.ray_cast(a, b);
    ASSERT_EQ(h.hit, std::isfinite(best)) << k;
    if (h.hit) {
      ++hits;
      EXPECT_EQ(h.fraction, best) << k;  // the same arithmetic on the same triangle
    }
  }
  EXPECT_GT(hits, 300);  // the check covers many hits and many misses
  EXPECT_LT(hits, 1400);
}

TEST(SceneCrossCheck, PrimitivesRayCastAndClearanceMatchBruteForce) {
  // 300 random boxes, spheres and cylinders in any orientation.
  SceneDesc d = base_desc();
  core::Rng rng(2, "test.scene");
  for (int i = 0; i < 300; ++i) {
    SceneObject o;
    o.name = "o" + std::to_string(i);
    o.cls = "building";
    o.class_index = 1;
    o.p_W = random_point(rng, 100, 0, 30);
    o.q_W = Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal()).normalized();
    const int kind = i % 3;
    if (kind == 0) {
      o.shape = ShapeKind::kBox;
      o.half_extents =
          Eigen::Vector3d(rng.uniform(0.2, 4), rng.uniform(0.2, 4), rng.uniform(0.2, 4));
    } else if (kind == 1) {
      o.shape = ShapeKind::kSphere;
      o.radius = rng.uniform(0.3, 4);
    } else {
      o.shape = ShapeKind::kCylinder;
      o.radius = rng.uniform(0.05, 2);
      o.half_height = rng.uniform(0.5, 8);
    }
    d.objects.push_back(o);
  }
  const SceneWorld w(d);
  // Brute force in each object's local frame, exactly as the world does it.
  const auto local_hit = [](const SceneObject& o, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b) {
    const Eigen::Matrix3d R = o.q_W.toRotationMatrix();
    const Eigen::Vector3d lo = R.transpose() * (a - o.p_W), ld = R.transpose() * (b - a);
    if (o.shape == ShapeKind::kBox) return geom::segment_box(lo, ld, o.half_extents);
    if (o.shape == ShapeKind::kSphere) return geom::segment_sphere(lo, ld, o.radius);
    return geom::segment_cylinder(lo, ld, o.radius, o.half_height);
  };
  core::Rng rr(3, "test.rays");
  int hits = 0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d a = random_point(rr, 110, -5, 40), b = random_point(rr, 110, -5, 40);
    double best = std::numeric_limits<double>::infinity();
    int best_i = -1;
    for (std::size_t i = 0; i < d.objects.size(); ++i) {
      const auto h = local_hit(d.objects[i], a, b);
      if (h.hit && h.t < best) {
        best = h.t;
        best_i = static_cast<int>(i);
      }
    }
    const RayHit h = w.ray_cast(a, b);
    ASSERT_EQ(h.hit, best_i >= 0) << k;
    if (h.hit) {
      ++hits;
      EXPECT_EQ(h.object, best_i) << k;
      EXPECT_NEAR(h.fraction, best, 1e-12) << k;  // spheres: the world skips the rotation
    }
  }
  EXPECT_GT(hits, 500);
  // Clearance within 15 m against the brute-force nearest point.
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d p = random_point(rr, 110, -5, 40);
    double best = 15.0;
    bool found = false;
    for (const auto& o : d.objects) {
      const Eigen::Matrix3d R = o.q_W.toRotationMatrix();
      const Eigen::Vector3d q = R.transpose() * (p - o.p_W);
      const Eigen::Vector3d c = o.shape == ShapeKind::kBox ? geom::closest_on_box(q, o.half_extents)
                                : o.shape == ShapeKind::kSphere
                                    ? geom::closest_on_sphere(q, o.radius)
                                    : geom::closest_on_cylinder(q, o.radius, o.half_height);
      const double dist = (c - q).norm();
      if (dist <= best) {
        best = dist;
        found = true;
      }
    }
    const Clearance c = w.clearance(p, 15.0);
    ASSERT_EQ(c.found, found) << k;
    if (found) {
      EXPECT_NEAR(c.distance, best, 1e-9) << k;
    }
  }
}

}  // namespace
}  // namespace ofn::scenes
