// What one rendered image shows: a renderer-independent list of drawables (static meshes by id,
// per-frame lines, points and translucent surfaces, the vehicle, overlay text), each tagged with
// a layer that can be switched off. World frame W (z up), metres.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/render/image.h"
#include "sim/render/mesh.h"

namespace ofn::render {

/// Layer bits; a Frame draws an item only if its layer bit is set in `Frame::layers`.
enum Layer : std::uint32_t {
  kLayerScene = 1u << 0,       ///< obstacles: boxes, cylinders, spheres, walls, meshes
  kLayerTerrain = 1u << 1,     ///< terrain height fields
  kLayerGround = 1u << 2,      ///< the z = 0 ground plane with a metric grid (when no terrain)
  kLayerVehicle = 1u << 3,     ///< the helicopter at its pose
  kLayerTrajectory = 1u << 4,  ///< the flown path
  kLayerCommands = 1u << 5,    ///< intermediate command trajectories of the horizon solves
  kLayerLidar = 1u << 6,       ///< LIDAR hit points
  kLayerGrid = 1u << 7,        ///< the obstacle grid surface (translucent)
  kLayerCuboids = 1u << 8,     ///< cuboid edges of the obstacle approximation
  kLayerGlobalPath = 1u << 9,  ///< the global path
  kLayerWaypoints = 1u << 10,  ///< mission waypoints
  kLayerText = 1u << 11,       ///< overlay text
  kLayerAll = 0xFFFFFFFFu,
};

/// Parses a comma-separated layer list: names ("scene,terrain,ground,vehicle,trajectory,commands,
/// lidar,grid,cuboids,path,waypoints,text", or "all"/"none"); a leading '-' removes a layer from
/// the running set, which starts from `base`. Returns nullopt on an unknown name.
std::optional<std::uint32_t> parse_layers(std::string_view list, std::uint32_t base = kLayerAll);
/// Names of all layers, in bit order (for help texts).
std::vector<std::string> layer_names();

/// Handle of a mesh uploaded with Renderer::add_mesh.
using MeshId = int;

/// A static mesh drawn with a model transform (mesh frame to world) and a colour (ignored
/// where the mesh has vertex colours). `color.a` < 255 draws it translucent after opaque items.
struct MeshDraw {
  MeshId mesh = -1;
  Eigen::Matrix4f model = Eigen::Matrix4f::Identity();
  Rgba color{180, 180, 180, 255};
  std::uint32_t layer = kLayerScene;
};

/// A polyline (or, with `segments`, independent segments from consecutive point pairs) of
/// constant screen width; `dash_m` > 0 draws dashes of that period along the line [m].
struct LineStrip {
  std::vector<Eigen::Vector3f> points;  ///< [m], world
  Rgba color{20, 20, 20, 255};
  float width_px = 2.0f;
  float dash_m = 0.0f;
  bool segments = false;
  std::uint32_t layer = kLayerTrajectory;
};

/// Round points of constant screen size.
struct PointCloud {
  std::vector<Eigen::Vector3f> points;  ///< [m], world
  std::vector<Rgba> colors;             ///< empty, or one per point (else `color`)
  Rgba color{230, 30, 30, 255};
  float size_px = 3.0f;
  std::uint32_t layer = kLayerLidar;
};

/// A per-frame mesh in world coordinates (e.g. the obstacle grid), usually translucent.
struct Surface {
  Mesh mesh;
  Rgba color{60, 120, 220, 110};
  std::uint32_t layer = kLayerGrid;
};

/// The vehicle drawn with the built-in helicopter model at a pose; `scale` enlarges it so that
/// it stays visible in views of a whole scene (1 = true size).
struct VehicleDraw {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();             ///< c.g. [m]
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< body to world
  double scale = 1.0;
  Rgba color{230, 170, 40, 255};
};

/// A ground plane at height `z` [m], a square of half size `half_size` about `center`, with grid
/// lines every `grid_m` metres (0: none).
struct GroundPlane {
  Eigen::Vector2f center = Eigen::Vector2f::Zero();
  float half_size = 500.0f;
  float z = 0.0f;
  float grid_m = 10.0f;
  Rgba color{196, 200, 186, 255};
};

/// Everything one image shows.
struct Frame {
  std::uint32_t layers = kLayerAll;
  Rgba background{205, 220, 235, 255};
  std::optional<GroundPlane> ground;
  std::vector<MeshDraw> meshes;
  std::vector<LineStrip> lines;
  std::vector<PointCloud> points;
  std::vector<Surface> surfaces;
  std::optional<VehicleDraw> vehicle;
  std::vector<std::string> text;  ///< overlay lines, top left
  int text_scale = 0;             ///< pixel scale of the 5x7 font; 0: from the image height
};

/// Axis-aligned bounds in the world frame [m].
struct Bounds {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
  bool valid() const { return (lo.array() <= hi.array()).all(); }
  void extend(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void extend(const Bounds& b) {
    if (b.valid()) {
      extend(b.lo);
      extend(b.hi);
    }
  }
  Eigen::Vector3d center() const { return 0.5 * (lo + hi); }
  Eigen::Vector3d size() const { return hi - lo; }
};

/// A fixed colour for an object class name ("building", "tree", "wall", "terrain", "pole", ...);
/// unknown names get a stable colour from a hash of the name.
Rgba class_color(std::string_view class_name);

}  // namespace ofn::render
