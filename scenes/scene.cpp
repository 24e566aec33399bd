#include "scenes/scene.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "core/interrupt.h"
#include "scenes/png_io.h"

namespace ofn::scenes {

namespace {

using core::Dim;
using core::Range;

constexpr double kDeg = std::numbers::pi / 180.0;

// Classes that clearance queries ignore by default.
bool builtin_is_ground(const std::string& c) {
  return c == "ground" || c == "road";
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// Orientation from yaw_deg/pitch_deg/roll_deg or quaternion [w, x, y, z] (not both).
Eigen::Quaterniond read_orientation(core::Section& s) {
  const bool has_ypr =
      !s.schema_mode() && (s.has("yaw_deg") || s.has("pitch_deg") || s.has("roll_deg"));
  const double yaw = s.number("yaw_deg", 0.0, Dim::kNone, Range::closed(-360, 360),
                              "rotation about world z [deg] (applied first)");
  const double pitch = s.number("pitch_deg", 0.0, Dim::kNone, Range::closed(-360, 360),
                                "then about the new y [deg]; + turns local x downward");
  const double roll =
      s.number("roll_deg", 0.0, Dim::kNone, Range::closed(-360, 360), "then about the new x [deg]");
  const std::vector<double> q = s.numbers("quaternion", {}, Dim::kNone, Range::any(), 4, 4,
                                          "orientation [w, x, y, z] instead of yaw/pitch/roll");
  if (!q.empty()) {
    if (has_ypr) s.fail("quaternion", "either quaternion or yaw_deg/pitch_deg/roll_deg, not both");
    const Eigen::Quaterniond qq(q[0], q[1], q[2], q[3]);
    if (!(qq.norm() > 1e-9)) s.fail("quaternion", "expected a non-zero quaternion");
    return qq.normalized();
  }
  return rotation_from_ypr(yaw * kDeg, pitch * kDeg, roll * kDeg);
}

// `center` or `base` (centre of the bottom face in the local frame); exactly one.
Eigen::Vector3d read_center(core::Section& s, const Eigen::Quaterniond& q, double half_z) {
  const bool hc = !s.schema_mode() && s.has("center");
  const bool hb = !s.schema_mode() && s.has("base");
  // Only the key that is given is read (the other's default would be a second position in the
  // resolved scenario).
  const bool schema = s.schema_mode();
  const Eigen::Vector3d c = schema || hc ? s.vec3("center", Eigen::Vector3d::Zero(), Dim::kLength,
                                                  "centre of the shape [m]")
                                         : Eigen::Vector3d::Zero();
  const Eigen::Vector3d b = schema || hb
                                ? s.vec3("base", Eigen::Vector3d::Zero(), Dim::kLength,
                                         "centre of the bottom face, instead of center [m]")
                                : Eigen::Vector3d::Zero();
  if (schema) return c;
  if (hc == hb) s.fail(hc ? "base" : "center", "exactly one of 'center' and 'base'");
  if (hc) return c;
  return b + q * Eigen::Vector3d(0, 0, half_z);
}

// Class name checked against the table.
int class_of(core::Section& s, const std::string& key, const std::string& cls, const SceneDesc& d) {
  if (s.schema_mode()) return 0;
  const int i = d.class_index(cls);
  if (i < 0)
    s.fail(key, "expected a known class (" + join(d.classes) + "), got " + core::quote_value(cls));
  return i;
}

void check_name(core::Section& s, const std::string& name, std::set<std::string>& names) {
  if (s.schema_mode()) return;
  if (name.empty()) s.fail("name", "expected a non-empty name");
  if (!names.insert(name).second)
    s.fail("name", "expected a unique object name, '" + name + "' is used twice");
}

struct MeshCache {
  std::map<std::string, MeshData> by_path;
};

void parse_box(core::Section& o, SceneObject& obj) {
  const std::vector<double> size = o.numbers("size", {1, 1, 1}, Dim::kLength, Range::positive(), 3,
                                             3, "edge lengths along local x, y, z [m]");
  obj.shape = ShapeKind::kBox;
  obj.half_extents = Eigen::Vector3d(size[0], size[1], size[2]) * 0.5;
  obj.q_W = read_orientation(o);
  obj.p_W = read_center(o, obj.q_W, obj.half_extents.z());
}

void parse_sphere(core::Section& o, SceneObject& obj) {
  obj.shape = ShapeKind::kSphere;
  obj.radius = o.number("radius", 1.0, Dim::kLength, Range::positive(), "radius [m]");
  obj.p_W =
      o.schema_mode() ? Eigen::Vector3d::Zero() : o.vec3_req("center", Dim::kLength, "centre [m]");
}

void parse_cylinder(core::Section& o, SceneObject& obj) {
  obj.shape = ShapeKind::kCylinder;
  obj.radius = o.number("radius", 0.5, Dim::kLength, Range::positive(), "radius [m]");
  obj.half_height =
      0.5 * o.number("height", 1.0, Dim::kLength, Range::positive(), "length along local z [m]");
  obj.q_W = read_orientation(o);
  obj.p_W = read_center(o, obj.q_W, obj.half_height);
}

void parse_wall(core::Section& o, SceneObject& obj) {
  obj.shape = ShapeKind::kBox;
  const Eigen::Vector3d a =
      o.vec3("from", Eigen::Vector3d::Zero(), Dim::kLength, "one end of the base line [m]");
  const Eigen::Vector3d b =
      o.vec3("to", Eigen::Vector3d(1, 0, 0), Dim::kLength, "other end, same z [m]");
  const double h = o.number("height", 1.0, Dim::kLength, Range::positive(), "height [m]");
  const double t = o.number("thickness", 0.1, Dim::kLength, Range::positive(), "thickness [m]");
  if (o.schema_mode()) return;
  if (!o.has("from") || !o.has("to")) o.fail(o.has("from") ? "to" : "from", "required key");
  if (std::abs(a.z() - b.z()) > 1e-9) o.fail("to", "expected the same z as 'from'");
  const Eigen::Vector2d ab = (b - a).head<2>();
  if (!(ab.norm() > 0.0)) o.fail("to", "expected a point different from 'from'");
  obj.half_extents = Eigen::Vector3d(0.5 * ab.norm(), 0.5 * t, 0.5 * h);
  obj.q_W = rotation_from_ypr(std::atan2(ab.y(), ab.x()), 0.0, 0.0);
  obj.p_W = 0.5 * (a + b) + Eigen::Vector3d(0, 0, 0.5 * h);
}

void parse_mesh(core::Section& o, SceneObject& obj, MeshCache& cache) {
  obj.shape = ShapeKind::kMesh;
  obj.file = o.file_path("file", true, "mesh file (OBJ, STL, PLY, glTF/GLB, ...)");
  obj.p_W = o.vec3("position", Eigen::Vector3d::Zero(), Dim::kLength,
                   "where the mesh's local origin goes [m]");
  obj.q_W = read_orientation(o);
  const std::string up =
      o.choice("up", "z", {"z", "y"}, "the file's up axis; 'y' (glTF convention) is turned to z");
  const core::ConfigNode* sc =
      o.raw("scale", "what one file unit becomes: a factor or a length (2, 1 ft), or [sx, sy, sz]");
  if (o.schema_mode()) return;
  if (sc && !sc->is_null()) {
    if (sc->is_scalar()) {
      obj.scale.setConstant(o.number("scale", 1.0, Dim::kLength, Range::positive(), ""));
    } else {
      obj.scale = o.vec3("scale", Eigen::Vector3d::Ones(), Dim::kLength, "");
      if (!(obj.scale.minCoeff() > 0.0)) o.fail("scale", "expected positive scale factors");
    }
  }
  const std::string key = o.path().empty() ? "file" : o.path() + ".file";
  auto it = cache.by_path.find(obj.file.string());
  if (it == cache.by_path.end())
    it = cache.by_path.emplace(obj.file.string(), load_mesh_file(obj.file, o.loc_of("file"), key))
             .first;
  obj.mesh = it->second;
  for (auto& v : obj.mesh.vertices) {
    if (up == "y") v = Eigen::Vector3d(v.x(), -v.z(), v.y());
    v = v.cwiseProduct(obj.scale);
  }
}

// A tree: trunk cylinder from the base to the crown centre, crown sphere touching `height`.
void parse_tree(core::Section& o, const std::string& name, SceneDesc& d) {
  const Eigen::Vector3d base = o.schema_mode()
                                   ? Eigen::Vector3d::Zero()
                                   : o.vec3_req("base", Dim::kLength, "foot of the trunk [m]");
  const double h = o.number("height", 10.0, Dim::kLength, Range::positive(),
                            "total height, base to crown top [m]");
  const double rc = o.number("crown_radius", 3.0, Dim::kLength, Range::positive(),
                             "radius of the spherical crown [m]");
  const double rt =
      o.number("trunk_radius", 0.2, Dim::kLength, Range::positive(), "radius of the trunk [m]");
  const std::string tc = o.string("trunk_class", "tree_trunk", "class of the trunk");
  const std::string cc = o.string("crown_class", "tree_crown", "class of the crown");
  const int ti = class_of(o, "trunk_class", tc, d);
  const int ci = class_of(o, "crown_class", cc, d);
  if (o.schema_mode()) return;
  if (!(rc < h)) o.fail("crown_radius", "expected crown_radius < height");
  if (!(rt < rc)) o.fail("trunk_radius", "expected trunk_radius < crown_radius");
  const double zc = h - rc;  // crown centre above the base
  SceneObject trunk;
  trunk.name = name + ".trunk";
  trunk.cls = tc;
  trunk.class_index = ti;
  trunk.shape = ShapeKind::kCylinder;
  trunk.radius = rt;
  trunk.half_height = 0.5 * zc;
  trunk.p_W = base + Eigen::Vector3d(0, 0, 0.5 * zc);
  SceneObject crown;
  crown.name = name + ".crown";
  crown.cls = cc;
  crown.class_index = ci;
  crown.shape = ShapeKind::kSphere;
  crown.radius = rc;
  crown.p_W = base + Eigen::Vector3d(0, 0, zc);
  d.objects.push_back(std::move(trunk));
  d.objects.push_back(std::move(crown));
}

void parse_object(core::Section& o, SceneDesc& d, MeshCache& cache, std::set<std::string>& names) {
  const std::string name =
      o.schema_mode() ? std::string() : o.string_req("name", "unique object name");
  if (o.schema_mode()) o.string("name", "", "unique object name (required)");
  check_name(o, name, names);
  const std::string shape =
      o.choice("shape", "box", {"box", "sphere", "cylinder", "wall", "tree", "mesh"},
               "shape kind; the other keys depend on it");
  if (o.schema_mode()) {
    SceneObject tmp;
    o.string("class", "", "object class (required except for trees)");
    parse_box(o, tmp);
    parse_sphere(o, tmp);
    parse_cylinder(o, tmp);
    parse_wall(o, tmp);
    parse_mesh(o, tmp, cache);
    parse_tree(o, name, d);
    return;
  }
  if (shape == "tree") {
    parse_tree(o, name, d);
    for (auto it = d.objects.end() - 2; it != d.objects.end(); ++it)
      if (!names.insert(it->name).second)
        o.fail("name", "expected a unique object name, '" + it->name + "' is used twice");
    o.finish();
    return;
  }
  SceneObject obj;
  obj.name = name;
  obj.cls = o.string_req("class", "object class");
  obj.class_index = class_of(o, "class", obj.cls, d);
  if (shape == "box") parse_box(o, obj);
  if (shape == "sphere") parse_sphere(o, obj);
  if (shape == "cylinder") parse_cylinder(o, obj);
  if (shape == "wall") parse_wall(o, obj);
  if (shape == "mesh") parse_mesh(o, obj, cache);
  o.finish();
  d.objects.push_back(std::move(obj));
}

void parse_terrain(core::Section& t, SceneDesc& d) {
  HeightField hf;
  const std::vector<double> origin =
      t.numbers("origin", {0, 0}, Dim::kLength, Range::any(), 2, 2, "(x0, y0) of the grid [m]");
  const std::vector<double> size =
      t.numbers("size", {1, 1}, Dim::kLength, Range::positive(), 2, 2, "extent along x and y [m]");
  hf.origin = Eigen::Vector2d(origin[0], origin[1]);
  hf.size = Eigen::Vector2d(size[0], size[1]);
  hf.cls = t.string("class", "ground", "class of the terrain");
  hf.class_index = class_of(t, "class", hf.cls, d);
  const bool has_png = !t.schema_mode() && t.has("png");
  const bool has_values = !t.schema_mode() && t.has("heights");
  const std::filesystem::path png =
      t.file_path("png", false, "16-bit (or 8-bit) grayscale PNG; row 0 is the +y edge");
  const double scale = t.number("height_scale", 1.0, Dim::kLength, Range::non_negative(),
                                "PNG: height of the brightest value [m]");
  const double offset =
      t.number("height_offset", 0.0, Dim::kLength, Range::any(), "PNG: height of value 0 [m]");
  const std::vector<double> samples =
      t.numbers("samples", {}, Dim::kNone, Range::closed(2, kMaxHeightFieldSide), 2, 2,
                "values: samples along x and y [nx, ny]");
  if (t.schema_mode()) {
    t.numbers("heights", {}, Dim::kLength, Range::any(), 0, kMaxHeightFieldSamples,
              "values: nx * ny heights, row by row from y0 (each row from x0) [m]");
    return;
  }
  if (has_png == has_values)
    t.fail("heights", "exactly one of 'heights' (with 'samples') and 'png'");
  if (has_values) {
    if (samples.empty()) t.fail("samples", "required with 'heights': [nx, ny]");
    for (double s : samples)
      if (s != std::floor(s)) t.fail("samples", "expected whole numbers");
    hf.nx = static_cast<int>(samples[0]);
    hf.ny = static_cast<int>(samples[1]);
    const std::size_t n = static_cast<std::size_t>(hf.nx) * static_cast<std::size_t>(hf.ny);
    if (n > kMaxHeightFieldSamples)
      t.fail("samples", "at most " + std::to_string(kMaxHeightFieldSamples) + " samples");
    hf.heights = t.numbers("heights", {}, Dim::kLength, Range::any(), n, n,
                           "nx * ny heights, row by row from y0 [m]");
  } else {
    if (!samples.empty()) t.fail("samples", "not used with 'png' (the image size is the grid)");
    core::Result<GrayImage> read = read_png_gray(png);
    if (!read) t.fail("png", read.error());
    const GrayImage img = std::move(*read);
    if (img.width < 2 || img.height < 2 || img.width > kMaxHeightFieldSide ||
        img.height > kMaxHeightFieldSide ||
        static_cast<std::size_t>(img.width) * img.height > kMaxHeightFieldSamples)
      t.fail("png", "expected an image of 2.." + std::to_string(kMaxHeightFieldSide) +
                        " pixels a side and at most " + std::to_string(kMaxHeightFieldSamples) +
                        " pixels");
    hf.nx = img.width;
    hf.ny = img.height;
    hf.heights.resize(img.values.size());
    // Image row 0 is the +y edge; grid row 0 is y0.
    for (int iy = 0; iy < hf.ny; ++iy)
      for (int ix = 0; ix < hf.nx; ++ix)
        hf.heights[static_cast<std::size_t>(iy) * hf.nx + ix] =
            offset + scale * img.values[static_cast<std::size_t>(hf.ny - 1 - iy) * hf.nx + ix];
  }
  t.finish();
  d.terrain = std::move(hf);
}

}  // namespace

Eigen::Quaterniond rotation_from_ypr(double yaw, double pitch, double roll) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

const std::vector<std::string>& builtin_classes() {
  static const std::vector<std::string> k{"ground",  "building",   "wall",       "pole",
                                          "wire",    "tree_trunk", "tree_crown", "road",
                                          "vehicle", "rock",       "generic"};
  return k;
}

std::optional<double> HeightField::height_at(double x, double y) const {
  const double dx = size.x() / (nx - 1), dy = size.y() / (ny - 1);
  const double fx = (x - origin.x()) / dx, fy = (y - origin.y()) / dy;
  if (!(fx >= 0.0 && fy >= 0.0 && fx <= nx - 1 && fy <= ny - 1)) return std::nullopt;
  const int ix = std::min(static_cast<int>(fx), nx - 2);
  const int iy = std::min(static_cast<int>(fy), ny - 2);
  const double u = fx - ix, v = fy - iy;
  const auto h = [&](int i, int j) { return heights[static_cast<std::size_t>(j) * nx + i]; };
  const double h00 = h(ix, iy), h10 = h(ix + 1, iy), h01 = h(ix, iy + 1), h11 = h(ix + 1, iy + 1);
  // Triangles (00, 10, 11) for u >= v and (00, 11, 01) for u < v.
  if (u >= v) return h00 + u * (h10 - h00) + v * (h11 - h10);
  return h00 + v * (h01 - h00) + u * (h11 - h01);
}

std::vector<Eigen::Vector3d> BenchmarkMission::waypoints() const {
  if (turn_W) return {*turn_W, goal_W};
  return {goal_W};
}

int SceneDesc::class_index(const std::string& cls) const {
  for (std::size_t i = 0; i < classes.size(); ++i)
    if (classes[i] == cls) return static_cast<int>(i);
  return -1;
}

std::size_t SceneDesc::triangle_count() const {
  std::size_t n = 0;
  for (const auto& o : objects) n += o.mesh.triangles.size();
  if (terrain)
    n += 2 * static_cast<std::size_t>(terrain->nx - 1) * static_cast<std::size_t>(terrain->ny - 1);
  return n;
}

SceneDesc parse_scene(core::Section& s) {
  SceneDesc d;
  d.name = s.string("name", "", "scene name");
  d.description = s.string("description", "", "free text: what the scene is and why");
  d.classes = builtin_classes();
  for (const auto& c : d.classes) d.ground_class.push_back(builtin_is_ground(c));
  for (core::Section& c : s.sections("classes", "extra classes beyond the built-in table")) {
    const std::string name =
        c.schema_mode() ? c.string("name", "", "class name") : c.string_req("name", "class name");
    const bool ground =
        c.boolean("ground", false, "clearance queries ignore this class (like ground, road)");
    c.finish();
    if (s.schema_mode()) continue;
    if (name.empty()) c.fail("name", "expected a non-empty class name");
    if (d.class_index(name) >= 0) c.fail("name", "class '" + name + "' already exists");
    d.classes.push_back(name);
    d.ground_class.push_back(ground);
  }

  if (s.has("ground")) {
    core::Section g = s.section("ground", "infinite horizontal ground plane");
    GroundPlane gp;
    gp.height = g.number("height", 0.0, Dim::kLength, Range::any(), "height of the plane [m]");
    gp.cls = g.string("class", "ground", "class of the plane");
    gp.class_index = class_of(g, "class", gp.cls, d);
    g.finish();
    d.ground = gp;
  }
  if (s.has("terrain")) {
    core::Section t = s.section("terrain", "terrain height field (values or a PNG)");
    parse_terrain(t, d);
  }

  MeshCache cache;
  std::set<std::string> names;
  std::size_t parsed = 0;
  for (core::Section& o : s.sections("objects", "the solid objects of the scene")) {
    if (++parsed % 256 == 0) core::throw_if_interrupted("loading the scene");
    parse_object(o, d, cache, names);
    if (d.objects.size() > kMaxObjects)
      o.fail("name", "too many objects (limit " + std::to_string(kMaxObjects) + ")");
  }

  if (s.has("benchmark")) {
    core::Section b = s.section("benchmark", "benchmark mission (reproduction.md §1)");
    BenchmarkMission m;
    m.start_W = b.vec3("start", Eigen::Vector3d::Zero(), Dim::kLength, "start, at rest [m]");
    m.goal_W = b.vec3("goal", Eigen::Vector3d::Zero(), Dim::kLength, "goal, at rest [m]");
    if (!b.schema_mode() && (!b.has("start") || !b.has("goal")))
      b.fail(b.has("start") ? "goal" : "start", "required key is missing: expected [x, y, z]");
    if (b.has("turn"))
      m.turn_W = b.vec3("turn", Eigen::Vector3d::Zero(), Dim::kLength,
                        "out-and-back turn point, flown before the goal [m]");
    m.clearance_horizontal =
        b.number("clearance_horizontal", m.clearance_horizontal, Dim::kLength, Range::positive(),
                 "clearance box horizontal half-width [m] (25 ft)");
    m.clearance_vertical =
        b.number("clearance_vertical", m.clearance_vertical, Dim::kLength, Range::positive(),
                 "clearance box vertical half-height [m] (19.8 ft)");
    m.published_baseline_s = b.number_opt("published_baseline", Dim::kTime, Range::positive(),
                                          "thesis time-optimal baseline [s], for comparison");
    m.offline_baseline_s =
        b.number_opt("offline_baseline", Dim::kTime, Range::positive(),
                     "time-optimal baseline ofnsim's offline solver found on this scene [s]");
    b.finish();
    d.benchmark = m;
  }
  if (s.has("course")) {
    core::Section c = s.section("course", "a course of waypoints over the scene");
    Course k;
    k.waypoints_W = c.vec3_list("waypoints", Dim::kLength, 2, "waypoints in order [m]");
    k.closed = c.boolean("closed", true, "the last waypoint leads back to the first");
    k.min_altitude = c.number("min_altitude", 0.0, Dim::kLength, Range::non_negative(),
                              "minimum height above ground [m]");
    k.min_distance = c.number("min_distance", 0.0, Dim::kLength, Range::non_negative(),
                              "minimum distance to obstacles [m]");
    k.speeds = c.numbers("speeds", {}, Dim::kSpeed, Range::positive(), 0, 16,
                         "speeds the course is flown at [m/s]");
    c.finish();
    d.course = k;
  }
  s.finish();
  if (!s.schema_mode() && d.triangle_count() > kMaxSceneTriangles)
    s.fail("objects", "the scene has " + std::to_string(d.triangle_count()) +
                          " triangles, more than the limit of " +
                          std::to_string(kMaxSceneTriangles));
  return d;
}

SceneDesc read_scene(core::Section& parent, std::string_view key) {
  const core::ConfigNode* n =
      parent.raw(key, "the scene: a scene file path or an inline scene map (docs/scenes.md)");
  if (parent.schema_mode()) {
    core::Section s = parent.section(key, "inline scene");
    return parse_scene(s);
  }
  if (!n || n->is_null())
    parent.fail(key, "required key is missing: expected a scene file path or map");
  if (n->is_scalar()) return load_scene_file(parent.file_path(key, true, "scene file"));
  if (!n->is_map()) parent.fail(key, "expected a scene file path or an inline scene map");
  core::Section s = parent.section(key, "inline scene");
  return parse_scene(s);
}

SceneDesc load_scene_file(const std::filesystem::path& path) {
  const core::ConfigNode root = core::load_yaml_file(path);
  if (!root.is_map())
    throw core::ConfigError(
        root.loc().file.empty() ? core::SourceLoc{path.string(), 0, 0} : root.loc(), "",
        "expected a scene file: a map of keys");
  core::Section s(&root, "");
  SceneDesc d = parse_scene(s);
  d.source = path;
  return d;
}

}  // namespace ofn::scenes
