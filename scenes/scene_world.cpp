#include "scenes/scene_world.h"

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "scenes/geometry.h"

namespace ofn::scenes {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

btVector3 bt(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()),
                   static_cast<btScalar>(v.z()));
}

enum class BodyKind { kBox, kSphere, kCylinder, kMesh, kPlane };

// One collision body with its exact geometry (world frame for meshes, local frame + pose for
// primitives) and the Bullet objects that index it.
struct Body {
  BodyKind kind = BodyKind::kBox;
  std::string name;
  int cls = 0;
  bool ground = false;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();      // centre
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // local -> world
  Eigen::Vector3d h = Eigen::Vector3d::Zero();      // box half extents
  double r = 0.0, hh = 0.0;                         // sphere/cylinder radius, half height
  bool vertical_axis = true;                        // cylinder axis along world z
  double plane_z = 0.0;                             // plane height
  std::vector<Eigen::Vector3d> v;                   // mesh vertices (world)
  std::vector<std::array<std::uint32_t, 3>> tri;    // mesh triangles
  std::vector<btScalar> vf;                         // Bullet copies of the mesh
  std::vector<int> idx;
  std::unique_ptr<btTriangleIndexVertexArray> tiva;
  std::unique_ptr<btCollisionShape> shape;
  btBvhTriangleMeshShape* bvh = nullptr;
  std::unique_ptr<btCollisionObject> obj;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // AABB
};

// Ray state shared by the broadphase and triangle callbacks.
struct RayState {
  Eigen::Vector3d o, d;
  double t = kInf;
  int body = -1;
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  void offer(double t_new, int b, const Eigen::Vector3d& normal) {
    if (t_new < t || (t_new == t && b < body)) {
      t = t_new;
      body = b;
      n = normal;
    }
  }
};

struct TriRayCb : btTriangleCallback {
  const Body* b = nullptr;
  int index = 0;
  RayState* st = nullptr;
  void processTriangle(btVector3*, int, int ti) override {
    const auto& t = b->tri[static_cast<std::size_t>(ti)];
    const geom::SegmentHit h =
        geom::segment_triangle(st->o, st->d, b->v[t[0]], b->v[t[1]], b->v[t[2]]);
    if (h.hit) st->offer(h.t, index, h.normal);
  }
};

// Calls f(triangle index) for every triangle whose box overlaps [lo, hi].
template <typename F>
struct TriVisit : btTriangleCallback {
  F* f = nullptr;
  void processTriangle(btVector3*, int, int ti) override { (*f)(static_cast<std::size_t>(ti)); }
};

template <typename F>
void visit_triangles(const Body& b, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, F&& f) {
  TriVisit<std::remove_reference_t<F>> cb;
  cb.f = &f;
  b.bvh->processAllTriangles(&cb, bt(lo), bt(hi));
}

template <typename F>
struct BroadRay : btBroadphaseRayCallback {
  F* f = nullptr;
  bool process(const btBroadphaseProxy* p) override {
    (*f)(static_cast<const btCollisionObject*>(p->m_clientObject)->getUserIndex());
    return true;
  }
};

template <typename F>
struct BroadAabb : btBroadphaseAabbCallback {
  F* f = nullptr;
  bool process(const btBroadphaseProxy* p) override {
    (*f)(static_cast<const btCollisionObject*>(p->m_clientObject)->getUserIndex());
    return true;
  }
};

// Bullet's default pools hold 4096 contact manifolds and 4096 collision algorithms (about 4 MB,
// threaded into free lists when the world is made: 1.2 ms per SceneWorld, 27 ms under ASan,
// where it was 44 % of a fuzz_plugin_json input). The world is only queried (ray casts, AABB
// tests, one contactTest of the vehicle's box at a time), which holds a few of each at once;
// past the pool Bullet allocates on the heap, so the results are the same.
btDefaultCollisionConstructionInfo small_pools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 64;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 64;
  return info;
}

// The geometry of each kind of body, on a Body whose name, class, centre and rotation are set:
// the exact shape, its world bounds (lo, hi) and Bullet's shape (meshes: Impl::build_mesh).
void shape_box(Body& b, const Eigen::Vector3d& half_extents) {
  b.kind = BodyKind::kBox;
  b.h = half_extents;
  const Eigen::Vector3d ext = b.R.cwiseAbs() * b.h;
  b.lo = b.c - ext;
  b.hi = b.c + ext;
  b.shape = std::make_unique<btBoxShape>(bt(b.h));
}

void shape_sphere(Body& b, double radius) {
  b.kind = BodyKind::kSphere;
  b.r = radius;
  b.R.setIdentity();
  b.lo = b.c - Eigen::Vector3d::Constant(b.r);
  b.hi = b.c + Eigen::Vector3d::Constant(b.r);
  b.shape = std::make_unique<btSphereShape>(static_cast<btScalar>(b.r));
}

void shape_cylinder(Body& b, double radius, double half_height) {
  b.kind = BodyKind::kCylinder;
  b.r = radius;
  b.hh = half_height;
  const Eigen::Vector3d axis = b.R.col(2);
  b.vertical_axis = std::abs(axis.z()) > 1.0 - 1e-12;
  // Exact bounds of a cylinder: hh |a_i| + r sqrt(1 - a_i^2) per axis.
  Eigen::Vector3d ext;
  for (int k = 0; k < 3; ++k)
    ext[k] = b.hh * std::abs(axis[k]) + b.r * std::sqrt(std::max(0.0, 1.0 - axis[k] * axis[k]));
  b.lo = b.c - ext;
  b.hi = b.c + ext;
  b.shape = std::make_unique<btCylinderShapeZ>(btVector3(
      static_cast<btScalar>(b.r), static_cast<btScalar>(b.r), static_cast<btScalar>(b.hh)));
}

// The object's mesh in the world frame (vertices posed by c, R).
void mesh_in_world(Body& b, const MeshData& m) {
  b.kind = BodyKind::kMesh;
  b.v.reserve(m.vertices.size());
  for (const auto& v : m.vertices) b.v.push_back(b.c + b.R * v);
  b.tri = m.triangles;
}

// The height field as a mesh: a vertex per sample (row-major, x fastest), two triangles per cell.
void mesh_of_height_field(Body& b, const HeightField& hf) {
  b.kind = BodyKind::kMesh;
  const double dx = hf.size.x() / (hf.nx - 1), dy = hf.size.y() / (hf.ny - 1);
  for (int iy = 0; iy < hf.ny; ++iy)
    for (int ix = 0; ix < hf.nx; ++ix)
      b.v.emplace_back(hf.origin.x() + ix * dx, hf.origin.y() + iy * dy,
                       hf.heights[static_cast<std::size_t>(iy) * hf.nx + ix]);
  for (int iy = 0; iy + 1 < hf.ny; ++iy)
    for (int ix = 0; ix + 1 < hf.nx; ++ix) {
      const auto v00 = static_cast<std::uint32_t>(iy * hf.nx + ix);
      const std::uint32_t v10 = v00 + 1, v01 = v00 + static_cast<std::uint32_t>(hf.nx),
                          v11 = v01 + 1;
      b.tri.push_back({v00, v10, v11});
      b.tri.push_back({v00, v11, v01});
    }
}

}  // namespace

struct SceneWorld::Impl {
  btDefaultCollisionConfiguration config{small_pools()};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  std::vector<std::unique_ptr<Body>> bodies;
  std::vector<std::string> classes;
  std::vector<bool> ground_class;
  std::optional<HeightField> terrain;
  int plane_body = -1;
  std::size_t triangles = 0;

  ~Impl() {
    for (auto& b : bodies)
      if (b->obj) world.removeCollisionObject(b->obj.get());
  }

  // ---- Construction, in the constructor's order.
  void set_classes(const std::vector<std::string>& names, const std::vector<bool>& ground) {
    classes = names;
    ground_class = ground;
    ground_class.resize(classes.size(), false);
  }

  bool is_ground(int cls) const {
    return cls >= 0 && static_cast<std::size_t>(cls) < ground_class.size() &&
           ground_class[static_cast<std::size_t>(cls)];
  }

  // A body with a name and a class (its ground flag from the class table), nothing else set.
  std::unique_ptr<Body> named_body(const std::string& name, int cls) const {
    auto b = std::make_unique<Body>();
    b->name = name;
    b->cls = cls;
    b->ground = is_ground(cls);
    return b;
  }

  std::unique_ptr<Body> object_body(const SceneObject& o) {
    auto b = named_body(o.name, o.class_index);
    b->c = o.p_W;
    b->R = o.q_W.normalized().toRotationMatrix();
    switch (o.shape) {
      case ShapeKind::kBox:
        shape_box(*b, o.half_extents);
        break;
      case ShapeKind::kSphere:
        shape_sphere(*b, o.radius);
        break;
      case ShapeKind::kCylinder:
        shape_cylinder(*b, o.radius, o.half_height);
        break;
      case ShapeKind::kMesh:
        mesh_in_world(*b, o.mesh);
        build_mesh(*b);
        break;
    }
    return b;
  }

  std::unique_ptr<Body> terrain_body(const HeightField& hf) {
    auto b = named_body("terrain", hf.class_index);
    mesh_of_height_field(*b, hf);
    build_mesh(*b);
    return b;
  }

  // The infinite plane: the last body, outside Bullet's index.
  void add_ground_plane(const GroundPlane& g) {
    auto b = named_body("ground_plane", g.class_index);
    b->kind = BodyKind::kPlane;
    b->plane_z = g.height;
    b->lo = Eigen::Vector3d(-kInf, -kInf, -kInf);
    b->hi = Eigen::Vector3d(kInf, kInf, b->plane_z);
    plane_body = static_cast<int>(bodies.size());
    bodies.push_back(std::move(b));
  }

  void add_to_broadphase(Body& b, int index) {
    b.obj = std::make_unique<btCollisionObject>();
    b.obj->setCollisionShape(b.shape.get());
    btTransform tr;
    tr.setIdentity();
    if (b.kind != BodyKind::kMesh) {
      const Eigen::Quaterniond q(b.R);
      tr.setOrigin(bt(b.c));
      tr.setRotation(btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()),
                                  static_cast<btScalar>(q.z()), static_cast<btScalar>(q.w())));
    }
    b.obj->setWorldTransform(tr);
    b.obj->setUserIndex(index);
    b.obj->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT);
    world.addCollisionObject(b.obj.get());
    // Replace Bullet's single-precision box by the exact one, widened for float rounding.
    const double m = 1e-4 + 1e-5 * std::max(b.lo.cwiseAbs().maxCoeff(), b.hi.cwiseAbs().maxCoeff());
    broadphase.setAabb(b.obj->getBroadphaseHandle(), bt(b.lo - Eigen::Vector3d::Constant(m)),
                       bt(b.hi + Eigen::Vector3d::Constant(m)), &dispatcher);
  }

  void build_mesh(Body& b) {
    b.lo = Eigen::Vector3d::Constant(kInf);
    b.hi = Eigen::Vector3d::Constant(-kInf);
    b.vf.resize(3 * b.v.size());
    for (std::size_t i = 0; i < b.v.size(); ++i) {
      for (int k = 0; k < 3; ++k) b.vf[3 * i + k] = static_cast<btScalar>(b.v[i][k]);
      b.lo = b.lo.cwiseMin(b.v[i]);
      b.hi = b.hi.cwiseMax(b.v[i]);
    }
    b.idx.resize(3 * b.tri.size());
    for (std::size_t i = 0; i < b.tri.size(); ++i)
      for (int k = 0; k < 3; ++k) b.idx[3 * i + k] = static_cast<int>(b.tri[i][k]);
    b.tiva = std::make_unique<btTriangleIndexVertexArray>(
        static_cast<int>(b.tri.size()), b.idx.data(), static_cast<int>(3 * sizeof(int)),
        static_cast<int>(b.v.size()), b.vf.data(), static_cast<int>(3 * sizeof(btScalar)));
    auto shape = std::make_unique<btBvhTriangleMeshShape>(b.tiva.get(), true, true);
    b.bvh = shape.get();
    b.shape = std::move(shape);
    triangles += b.tri.size();
  }

  // Exact ray against one body, offered to st.
  void ray_body(int i, RayState& st) {
    const Body& b = *bodies[static_cast<std::size_t>(i)];
    if (b.kind == BodyKind::kMesh) {
      TriRayCb cb;
      cb.b = &b;
      cb.index = i;
      cb.st = &st;
      b.bvh->performRaycast(&cb, bt(st.o), bt(st.o + st.d));
      return;
    }
    const Eigen::Vector3d o = b.R.transpose() * (st.o - b.c);
    const Eigen::Vector3d d = b.R.transpose() * st.d;
    geom::SegmentHit h;
    if (b.kind == BodyKind::kBox) h = geom::segment_box(o, d, b.h);
    if (b.kind == BodyKind::kSphere) h = geom::segment_sphere(o, d, b.r);
    if (b.kind == BodyKind::kCylinder) h = geom::segment_cylinder(o, d, b.r, b.hh);
    if (h.hit) st.offer(h.t, i, b.R * h.normal);
  }

  void ray_plane(RayState& st) const {
    if (plane_body < 0) return;
    const double z = bodies[static_cast<std::size_t>(plane_body)]->plane_z;
    if (st.o.z() <= z) {
      st.offer(0.0, plane_body,
               st.d.norm() > 0 ? Eigen::Vector3d(-st.d.normalized()) : Eigen::Vector3d::UnitZ());
      return;
    }
    if (st.d.z() >= 0.0) return;
    const double t = (z - st.o.z()) / st.d.z();
    if (t <= 1.0) st.offer(t, plane_body, Eigen::Vector3d::UnitZ());
  }

  // Closest point of a primitive body to p (p itself if inside).
  Eigen::Vector3d closest_primitive(const Body& b, const Eigen::Vector3d& p) const {
    const Eigen::Vector3d q = b.R.transpose() * (p - b.c);
    Eigen::Vector3d c = q;
    if (b.kind == BodyKind::kBox) c = geom::closest_on_box(q, b.h);
    if (b.kind == BodyKind::kSphere) c = geom::closest_on_sphere(q, b.r);
    if (b.kind == BodyKind::kCylinder) c = geom::closest_on_cylinder(q, b.r, b.hh);
    return b.c + b.R * c;
  }

  template <typename F>
  void query_aabb(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, F&& f) {
    BroadAabb<std::remove_reference_t<F>> cb;
    cb.f = &f;
    broadphase.aabbTest(bt(lo), bt(hi), cb);
  }

  // Horizontal distance to the part of body b in the slab (negative: none there).
  double slab_distance(const Body& b, const Eigen::Vector3d& p, double V, double H) {
    const Eigen::Vector2d pxy = p.head<2>();
    const double zl = p.z() - V, zh = p.z() + V;
    if (b.kind == BodyKind::kSphere) {
      const double dz = std::max({0.0, zl - b.c.z(), b.c.z() - zh});
      if (dz >= b.r) return -1.0;
      const double re = std::sqrt(b.r * b.r - dz * dz);
      return std::max(0.0, (b.c.head<2>() - pxy).norm() - re);
    }
    if (b.kind == BodyKind::kCylinder && b.vertical_axis) {
      if (b.c.z() + b.hh < zl || b.c.z() - b.hh > zh) return -1.0;
      return std::max(0.0, (b.c.head<2>() - pxy).norm() - b.r);
    }
    if (b.kind == BodyKind::kBox) {
      static constexpr std::array<std::array<int, 2>, 12> kEdges{{{0, 1},
                                                                  {2, 3},
                                                                  {4, 5},
                                                                  {6, 7},
                                                                  {0, 2},
                                                                  {1, 3},
                                                                  {4, 6},
                                                                  {5, 7},
                                                                  {0, 4},
                                                                  {1, 5},
                                                                  {2, 6},
                                                                  {3, 7}}};
      std::array<Eigen::Vector3d, 8> v;
      for (int k = 0; k < 8; ++k)
        v[k] =
            b.c + b.R * Eigen::Vector3d((k & 1) ? b.h.x() : -b.h.x(), (k & 2) ? b.h.y() : -b.h.y(),
                                        (k & 4) ? b.h.z() : -b.h.z());
      return geom::slab_horizontal_distance(pxy, zl, zh, v.data(), v.size(), kEdges.data(),
                                            kEdges.size());
    }
    if (b.kind == BodyKind::kCylinder) {
      // Tilted cylinder: circumscribed 32-gon prism.
      constexpr int kN = 32;
      std::array<Eigen::Vector3d, 2 * kN> v;
      std::array<std::array<int, 2>, 3 * kN> e;
      const double rc = b.r / std::cos(std::numbers::pi / kN);
      for (int k = 0; k < kN; ++k) {
        const double a = 2.0 * std::numbers::pi * k / kN;
        const Eigen::Vector3d rim(rc * std::cos(a), rc * std::sin(a), 0.0);
        v[k] = b.c + b.R * (rim - Eigen::Vector3d(0, 0, b.hh));
        v[kN + k] = b.c + b.R * (rim + Eigen::Vector3d(0, 0, b.hh));
        e[k] = {k, (k + 1) % kN};
        e[kN + k] = {kN + k, kN + (k + 1) % kN};
        e[2 * kN + k] = {k, kN + k};
      }
      return geom::slab_horizontal_distance(pxy, zl, zh, v.data(), v.size(), e.data(), e.size());
    }
    if (b.kind == BodyKind::kMesh) {
      static constexpr std::array<std::array<int, 2>, 3> kTriEdges{{{0, 1}, {1, 2}, {2, 0}}};
      double best = -1.0;
      const Eigen::Vector3d ext(H, H, V);
      visit_triangles(b, p - ext, p + ext, [&](std::size_t ti) {
        if (best == 0.0) return;
        const auto& t = b.tri[ti];
        const std::array<Eigen::Vector3d, 3> v{b.v[t[0]], b.v[t[1]], b.v[t[2]]};
        const double dd =
            geom::slab_horizontal_distance(pxy, zl, zh, v.data(), 3, kTriEdges.data(), 3);
        if (dd >= 0.0 && (best < 0.0 || dd < best)) best = dd;
      });
      return best;
    }
    return -1.0;
  }
};

SceneWorld::SceneWorld(const SceneDesc& desc) : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  w.set_classes(desc.classes, desc.ground_class);
  // Body indices: the objects in their order, the terrain, then the ground plane.
  for (const SceneObject& o : desc.objects) w.bodies.push_back(w.object_body(o));
  if (desc.terrain) {
    w.bodies.push_back(w.terrain_body(*desc.terrain));
    w.terrain = *desc.terrain;
  }
  // Bullet indexes every body so far; the plane, added last, is tested exactly (ray_plane).
  for (std::size_t i = 0; i < w.bodies.size(); ++i)
    w.add_to_broadphase(*w.bodies[i], static_cast<int>(i));
  if (desc.ground) w.add_ground_plane(*desc.ground);
}

SceneWorld::~SceneWorld() = default;
SceneWorld::SceneWorld(SceneWorld&&) noexcept = default;
SceneWorld& SceneWorld::operator=(SceneWorld&&) noexcept = default;

RayHit SceneWorld::ray_cast(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) const {
  Impl& w = *impl_;
  RayHit out;
  RayState st;
  st.o = from_W;
  st.d = to_W - from_W;
  const double len = st.d.norm();
  if (!(len > 0.0) || !std::isfinite(len)) return out;
  auto f = [&](int i) { w.ray_body(i, st); };
  BroadRay<decltype(f)> cb;
  cb.f = &f;
  const Eigen::Vector3d dir = st.d / len;
  for (int k = 0; k < 3; ++k) {
    cb.m_rayDirectionInverse[k] =
        dir[k] == 0.0 ? btScalar(BT_LARGE_FLOAT) : static_cast<btScalar>(1.0 / dir[k]);
  }
  cb.m_signs[0] = cb.m_rayDirectionInverse[0] < 0.0;
  cb.m_signs[1] = cb.m_rayDirectionInverse[1] < 0.0;
  cb.m_signs[2] = cb.m_rayDirectionInverse[2] < 0.0;
  cb.m_lambda_max = static_cast<btScalar>(len);
  w.broadphase.rayTest(bt(from_W), bt(to_W), cb);
  w.ray_plane(st);
  if (st.body < 0 || st.t > 1.0) return out;
  out.hit = true;
  out.fraction = st.t;
  out.distance = st.t * len;
  out.point_W = from_W + st.t * st.d;
  out.normal_W = st.n;
  out.object = st.body;
  out.object_class = w.bodies[static_cast<std::size_t>(st.body)]->cls;
  return out;
}

Clearance SceneWorld::clearance(const Eigen::Vector3d& p_W, double max_distance) const {
  Impl& w = *impl_;
  Clearance c;
  c.distance = max_distance;
  const auto offer = [&](const Eigen::Vector3d& q, int i) {
    const double d = (q - p_W).norm();
    if (d > max_distance) return;
    if (!c.found || d < c.distance || (d == c.distance && i < c.object)) {
      c.found = true;
      c.distance = d;
      c.point_W = q;
      c.object = i;
    }
  };
  const Eigen::Vector3d ext = Eigen::Vector3d::Constant(max_distance);
  w.query_aabb(p_W - ext, p_W + ext, [&](int i) {
    const Body& b = *w.bodies[static_cast<std::size_t>(i)];
    if (b.ground) return;
    if (b.kind == BodyKind::kMesh) {
      visit_triangles(b, p_W - ext, p_W + ext, [&](std::size_t ti) {
        const auto& t = b.tri[ti];
        offer(geom::closest_on_triangle(p_W, b.v[t[0]], b.v[t[1]], b.v[t[2]]), i);
      });
      return;
    }
    offer(w.closest_primitive(b, p_W), i);
  });
  if (w.plane_body >= 0) {
    const Body& b = *w.bodies[static_cast<std::size_t>(w.plane_body)];
    if (!b.ground)
      offer(Eigen::Vector3d(p_W.x(), p_W.y(), std::min(p_W.z(), b.plane_z)), w.plane_body);
  }
  if (c.found) {
    c.horizontal = (c.point_W - p_W).head<2>().norm();
    c.vertical = c.point_W.z() - p_W.z();
    c.object_class = w.bodies[static_cast<std::size_t>(c.object)]->cls;
  }
  return c;
}

bool SceneWorld::inside_clearance_box(const Eigen::Vector3d& p_W, double horizontal,
                                      double vertical) const {
  Impl& w = *impl_;
  bool inside = false;
  const Eigen::Vector3d ext(horizontal, horizontal, vertical);
  w.query_aabb(p_W - ext, p_W + ext, [&](int i) {
    if (inside) return;
    const Body& b = *w.bodies[static_cast<std::size_t>(i)];
    if (b.ground) return;
    const double d = w.slab_distance(b, p_W, vertical, horizontal);
    if (d >= 0.0 && d < horizontal) inside = true;
  });
  if (!inside && w.plane_body >= 0) {
    const Body& b = *w.bodies[static_cast<std::size_t>(w.plane_body)];
    if (!b.ground && p_W.z() - vertical < b.plane_z) inside = true;
  }
  return inside;
}

bool SceneWorld::collides_sphere(const Eigen::Vector3d& p_W, double radius) const {
  Impl& w = *impl_;
  bool hit = false;
  const Eigen::Vector3d ext = Eigen::Vector3d::Constant(radius);
  w.query_aabb(p_W - ext, p_W + ext, [&](int i) {
    if (hit) return;
    const Body& b = *w.bodies[static_cast<std::size_t>(i)];
    if (b.kind == BodyKind::kMesh) {
      visit_triangles(b, p_W - ext, p_W + ext, [&](std::size_t ti) {
        if (hit) return;
        const auto& t = b.tri[ti];
        if ((geom::closest_on_triangle(p_W, b.v[t[0]], b.v[t[1]], b.v[t[2]]) - p_W).norm() <=
            radius)
          hit = true;
      });
      return;
    }
    if ((w.closest_primitive(b, p_W) - p_W).norm() <= radius) hit = true;
  });
  if (hit) return true;
  if (w.plane_body >= 0 &&
      p_W.z() - radius <= w.bodies[static_cast<std::size_t>(w.plane_body)]->plane_z)
    return true;
  if (w.terrain) {
    const auto h = w.terrain->height_at(p_W.x(), p_W.y());
    if (h && p_W.z() < *h) return true;
  }
  return false;
}

namespace {
// Records whether any contact point has zero or negative distance.
struct PenetrationCb : btCollisionWorld::ContactResultCallback {
  bool hit = false;
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    if (cp.getDistance() <= 0) hit = true;
    return 0;
  }
};
}  // namespace

bool SceneWorld::collides_box(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_WB,
                              const Eigen::Vector3d& half_extents) const {
  Impl& w = *impl_;
  const Eigen::Matrix3d R = q_WB.normalized().toRotationMatrix();
  if (w.plane_body >= 0) {
    const double reach = (R.row(2).cwiseAbs() * half_extents)(0);
    if (p_W.z() - reach <= w.bodies[static_cast<std::size_t>(w.plane_body)]->plane_z) return true;
  }
  if (w.terrain) {
    const auto h = w.terrain->height_at(p_W.x(), p_W.y());
    if (h && p_W.z() < *h) return true;
  }
  btBoxShape box(bt(half_extents));
  btCollisionObject obj;
  obj.setCollisionShape(&box);
  const Eigen::Quaterniond q(R);
  btTransform tr;
  tr.setOrigin(bt(p_W));
  tr.setRotation(btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()),
                              static_cast<btScalar>(q.z()), static_cast<btScalar>(q.w())));
  obj.setWorldTransform(tr);
  PenetrationCb cb;
  w.world.contactTest(&obj, cb);
  return cb.hit;
}

double SceneWorld::ground_height(double x, double y) const {
  const Impl& w = *impl_;
  std::optional<double> h;
  if (w.plane_body >= 0) h = w.bodies[static_cast<std::size_t>(w.plane_body)]->plane_z;
  if (w.terrain) {
    const auto t = w.terrain->height_at(x, y);
    if (t) h = h ? std::max(*h, *t) : *t;
  }
  return h.value_or(0.0);
}

std::size_t SceneWorld::triangle_count() const {
  return impl_->triangles;
}
std::size_t SceneWorld::body_count() const {
  return impl_->bodies.size();
}
const std::string& SceneWorld::body_name(int body) const {
  return impl_->bodies.at(static_cast<std::size_t>(body))->name;
}
int SceneWorld::body_class(int body) const {
  return impl_->bodies.at(static_cast<std::size_t>(body))->cls;
}
BodyBounds SceneWorld::body_bounds(int body) const {
  const Body& b = *impl_->bodies.at(static_cast<std::size_t>(body));
  return {b.lo, b.hi};
}
const std::vector<std::string>& SceneWorld::classes() const {
  return impl_->classes;
}
bool SceneWorld::is_ground_class(int cls) const {
  return cls >= 0 && static_cast<std::size_t>(cls) < impl_->ground_class.size() &&
         impl_->ground_class[static_cast<std::size_t>(cls)];
}

}  // namespace ofn::scenes
