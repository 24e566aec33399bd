#include "sim/render/scene_drawables.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <tuple>

#include "scenes/scene.h"

namespace ofn::render {

std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

std::vector<MeshDraw> upload_scene(Renderer& r, const SceneGeometry& g) {
  std::vector<MeshDraw> out;
  for (const auto& it : g.items) {
    MeshDraw d;
    d.mesh = r.add_mesh(it.mesh);
    if (d.mesh < 0) continue;
    d.color = it.color;
    d.layer = it.layer;
    out.push_back(d);
  }
  return out;
}

bool scenes_supported() {
  return true;
}

namespace {

Eigen::Affine3f pose_of(const scenes::SceneObject& o) {
  Eigen::Affine3f T = Eigen::Affine3f::Identity();
  T.translate(o.p_W.cast<float>()).rotate(o.q_W.normalized().cast<float>());
  return T;
}

// Flat-shaded mesh from scene triangles (vertices unshared so that edges stay crisp).
Mesh mesh_from_data(const scenes::MeshData& md) {
  Mesh m;
  m.positions.reserve(md.triangles.size() * 3);
  m.normals.reserve(md.triangles.size() * 3);
  m.indices.reserve(md.triangles.size() * 3);
  for (const auto& t : md.triangles) {
    if (t[0] >= md.vertices.size() || t[1] >= md.vertices.size() || t[2] >= md.vertices.size())
      continue;
    const Eigen::Vector3f a = md.vertices[t[0]].cast<float>();
    const Eigen::Vector3f b = md.vertices[t[1]].cast<float>();
    const Eigen::Vector3f c = md.vertices[t[2]].cast<float>();
    Eigen::Vector3f n = (b - a).cross(c - a);
    n = n.norm() > 0.0f ? n.normalized() : Eigen::Vector3f::UnitZ();
    const auto i = static_cast<std::uint32_t>(m.positions.size());
    for (const auto* p : {&a, &b, &c}) {
      m.positions.push_back(*p);
      m.normals.push_back(n);
    }
    m.indices.insert(m.indices.end(), {i, i + 1, i + 2});
  }
  return m;
}

Mesh object_mesh(const scenes::SceneObject& o) {
  switch (o.shape) {
    case scenes::ShapeKind::kBox:
      return make_box(o.half_extents.cast<float>());
    case scenes::ShapeKind::kSphere:
      return make_sphere(static_cast<float>(o.radius), 10, 20);
    case scenes::ShapeKind::kCylinder:
      return make_cylinder(static_cast<float>(o.radius), static_cast<float>(2.0 * o.half_height),
                           20);
    case scenes::ShapeKind::kMesh:
      return mesh_from_data(o.mesh);
  }
  return {};
}

// Points whose convex hull covers the object's footprint, in the world frame.
std::vector<Eigen::Vector3d> outline_points(const scenes::SceneObject& o) {
  std::vector<Eigen::Vector3d> local;
  const double pi = std::numbers::pi;
  switch (o.shape) {
    case scenes::ShapeKind::kBox:
      for (int i = 0; i < 8; ++i)
        local.emplace_back((i & 1 ? 1 : -1) * o.half_extents.x(),
                           (i & 2 ? 1 : -1) * o.half_extents.y(),
                           (i & 4 ? 1 : -1) * o.half_extents.z());
      break;
    case scenes::ShapeKind::kCylinder:
      for (int i = 0; i < 24; ++i) {
        const double a = 2.0 * pi * i / 24.0;
        for (double z : {-o.half_height, o.half_height})
          local.emplace_back(o.radius * std::cos(a), o.radius * std::sin(a), z);
      }
      break;
    case scenes::ShapeKind::kSphere:
      for (int i = 0; i < 24; ++i) {
        const double a = 2.0 * pi * i / 24.0;
        local.emplace_back(o.radius * std::cos(a), o.radius * std::sin(a), 0.0);
      }
      local.emplace_back(0.0, 0.0, o.radius);
      local.emplace_back(0.0, 0.0, -o.radius);
      break;
    case scenes::ShapeKind::kMesh: {
      const std::size_t n = o.mesh.vertices.size();
      const std::size_t step = std::max<std::size_t>(1, n / 20000);
      for (std::size_t i = 0; i < n; i += step) local.push_back(o.mesh.vertices[i]);
      break;
    }
  }
  const Eigen::Quaterniond q = o.q_W.normalized();
  std::vector<Eigen::Vector3d> out;
  out.reserve(local.size());
  for (const auto& p : local) out.push_back(o.p_W + q * p);
  // A sphere's footprint and height range do not depend on its rotation.
  if (o.shape == scenes::ShapeKind::kSphere)
    for (std::size_t i = 0; i < local.size(); ++i) out[i] = o.p_W + local[i];
  return out;
}

}  // namespace

SceneGeometry scene_geometry(const scenes::SceneDesc& scene) {
  SceneGeometry g;
  // Merge objects by class: one mesh per class colour.
  std::map<std::string, std::size_t> by_class;
  for (const auto& o : scene.objects) {
    const Mesh m = object_mesh(o);
    if (m.positions.empty()) continue;
    auto it = by_class.find(o.cls);
    if (it == by_class.end()) {
      it = by_class.emplace(o.cls, g.items.size()).first;
      g.items.push_back(SceneItem{Mesh{}, class_color(o.cls), kLayerScene});
    }
    g.items[it->second].mesh.append(m, pose_of(o));
  }
  if (scene.terrain && scene.terrain->nx >= 2 && scene.terrain->ny >= 2) {
    const auto& t = *scene.terrain;
    std::vector<float> h(t.heights.begin(), t.heights.end());
    SceneItem item;
    item.mesh = make_height_field(h, t.nx, t.ny, static_cast<float>(t.origin.x()),
                                  static_cast<float>(t.origin.y()),
                                  static_cast<float>(t.size.x() / (t.nx - 1)),
                                  static_cast<float>(t.size.y() / (t.ny - 1)), true);
    item.color = class_color(t.cls);
    item.layer = kLayerTerrain;
    g.items.push_back(std::move(item));
    g.has_terrain = true;
  }
  for (const auto& it : g.items) {
    Eigen::Vector3f lo, hi;
    it.mesh.bounds(&lo, &hi);
    if ((lo.array() <= hi.array()).all()) {
      g.bounds.extend(lo.cast<double>());
      g.bounds.extend(hi.cast<double>());
    }
  }
  if (scene.ground) g.ground_z = static_cast<float>(scene.ground->height);
  return g;
}

std::string scene_outline_json(const scenes::SceneDesc& scene) {
  using nlohmann::json;
  auto vec = [](const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); };
  json j;
  j["format"] = "ofnsim-scene-outline";
  j["version"] = 1;
  j["name"] = scene.name;
  json objs = json::array();
  for (const auto& o : scene.objects) {
    const auto pts = outline_points(o);
    if (pts.empty()) continue;
    std::vector<Eigen::Vector2d> xy;
    double zmin = 1e300, zmax = -1e300;
    for (const auto& p : pts) {
      xy.emplace_back(p.x(), p.y());
      zmin = std::min(zmin, p.z());
      zmax = std::max(zmax, p.z());
    }
    json fp = json::array();
    for (const auto& p : convex_hull(xy)) fp.push_back(json::array({p.x(), p.y()}));
    objs.push_back({{"name", o.name},
                    {"class", o.cls},
                    {"footprint_m", fp},
                    {"z_min_m", zmin},
                    {"z_max_m", zmax}});
  }
  j["objects"] = objs;
  if (scene.ground) j["ground_z_m"] = scene.ground->height;
  if (scene.terrain) {
    const auto& t = *scene.terrain;
    const auto [mn, mx] = std::minmax_element(t.heights.begin(), t.heights.end());
    j["terrain"] = {{"x0_m", t.origin.x()},
                    {"y0_m", t.origin.y()},
                    {"size_x_m", t.size.x()},
                    {"size_y_m", t.size.y()},
                    {"z_min_m", mn == t.heights.end() ? 0.0 : *mn},
                    {"z_max_m", mx == t.heights.end() ? 0.0 : *mx}};
  }
  if (scene.benchmark) {
    const auto& b = *scene.benchmark;
    j["start_m"] = vec(b.start_W);
    j["goal_m"] = vec(b.goal_W);
    json wps = json::array();
    for (const auto& w : b.waypoints()) wps.push_back(vec(w));
    j["waypoints_m"] = wps;
    j["clearance_horizontal_m"] = b.clearance_horizontal;
    j["clearance_vertical_m"] = b.clearance_vertical;
  }
  if (scene.course) {
    json wps = json::array();
    for (const auto& w : scene.course->waypoints_W) wps.push_back(vec(w));
    j["course_waypoints_m"] = wps;
    j["course_closed"] = scene.course->closed;
  }
  return j.dump(1);
}

}  // namespace ofn::render
