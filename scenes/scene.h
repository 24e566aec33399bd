// Scene description: the objects of a scene (boxes, spheres, cylinders, walls, trees, triangle
// meshes), an optional ground plane and terrain height field, the class table, and the mission
// hints a scene file may carry (benchmark start/goal, a closed course). Parsed from a scene file
// or an inline map with core::Section; the file format is documented in docs/scenes.md.
//
// Frames and units: world frame W (x, y horizontal, z up = height above the scene datum), SI.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/config.h"

namespace ofn::scenes {

/// Limits on what a scene may hold (checked at load, documented in docs/scenes.md).
inline constexpr std::size_t kMaxSceneTriangles = 5'000'000;  ///< meshes + terrain, whole scene
inline constexpr std::size_t kMaxObjects = 100'000;
inline constexpr int kMaxHeightFieldSide = 2049;  ///< samples along x or y
inline constexpr std::size_t kMaxHeightFieldSamples = 1025u * 1025u;

/// Shape of one scene object. Walls and trees in a file become boxes and cylinder + sphere.
enum class ShapeKind { kBox, kSphere, kCylinder, kMesh };

/// Triangles of a mesh in the object's local frame (already scaled), metres.
struct MeshData {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// One solid object. Box and cylinder are centred on p_W (cylinder axis = local z); a mesh's
/// local origin is at p_W. q_W rotates the object's local frame into W.
struct SceneObject {
  std::string name;
  std::string cls;      ///< class name (e.g. "building", "tree_crown")
  int class_index = 0;  ///< index into SceneDesc::classes
  ShapeKind shape = ShapeKind::kBox;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_W = Eigen::Quaterniond::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  ///< box [m]
  double radius = 0.0;                                     ///< sphere, cylinder [m]
  double half_height = 0.0;                                ///< cylinder [m]
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();         ///< mesh (already applied to mesh)
  std::filesystem::path file;                              ///< mesh source file
  MeshData mesh;                                           ///< mesh triangles (local, scaled)
};

/// Infinite horizontal ground plane z = height.
struct GroundPlane {
  double height = 0.0;
  std::string cls = "ground";
  int class_index = 0;
};

/// Terrain height field: samples on a regular grid over [x0, x0 + size_x] x [y0, y0 + size_y].
/// heights[iy * nx + ix] is the height at (x0 + ix * size_x / (nx - 1), y0 + iy * ...). Each cell
/// is two triangles split along the diagonal from (ix, iy) to (ix + 1, iy + 1).
struct HeightField {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< (x0, y0) [m]
  Eigen::Vector2d size = Eigen::Vector2d::Ones();    ///< extent along x and y [m]
  int nx = 2;
  int ny = 2;
  std::vector<double> heights;  ///< [m], nx * ny values
  std::string cls = "ground";
  int class_index = 0;
  /// Height of the triangulated surface at (x, y); nullopt outside the grid.
  std::optional<double> height_at(double x, double y) const;
};

/// The mission of a benchmark scene (reproduction.md §1): start, goal, and the waypoints to fly
/// in order (for case 1 the turn point then the start again).
struct BenchmarkMission {
  Eigen::Vector3d start_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> turn_W;       ///< out-and-back turn point (case 1)
  double clearance_horizontal = 25 * 0.3048;   ///< clearance box half-width [m]
  double clearance_vertical = 19.8 * 0.3048;   ///< clearance box half-height [m]
  std::optional<double> published_baseline_s;  ///< thesis time-optimal baseline [s]
  std::optional<double> offline_baseline_s;    ///< ofnsim's offline baseline on this scene [s]
  /// Waypoints after the start: {turn, goal} or {goal}.
  std::vector<Eigen::Vector3d> waypoints() const;
};

/// A closed (or open) course of waypoints over a scene, with its altitude and clearance rules.
struct Course {
  std::vector<Eigen::Vector3d> waypoints_W;
  bool closed = true;
  double min_altitude = 0.0;   ///< above ground [m]
  double min_distance = 0.0;   ///< to obstacles [m]
  std::vector<double> speeds;  ///< speeds it was flown at [m/s]
};

/// A whole scene. classes[i] is the class with index i (LidarReturn::object_class);
/// ground_class[i] marks classes that clearance queries ignore (ground, road, ...).
struct SceneDesc {
  std::string name;
  std::string description;
  std::vector<std::string> classes;
  std::vector<bool> ground_class;
  std::vector<SceneObject> objects;
  std::optional<GroundPlane> ground;
  std::optional<HeightField> terrain;
  std::optional<BenchmarkMission> benchmark;
  std::optional<Course> course;
  std::filesystem::path source;  ///< file it came from (empty for inline scenes)

  /// Index of a class name, -1 if unknown.
  int class_index(const std::string& cls) const;
  /// Total triangles of meshes and terrain.
  std::size_t triangle_count() const;
};

/// The built-in class table (index order is stable; scenes may append classes).
const std::vector<std::string>& builtin_classes();

/// Parses a scene from an inline map (the root of a scene file, or a scenario's `scene:` map)
/// and calls s.finish(). Mesh and PNG paths are relative to the file holding the key.
/// Throws core::ConfigError on any bad key, value, or file.
SceneDesc parse_scene(core::Section& s);

/// Loads a scene file (YAML, with extends/include) and parses it.
SceneDesc load_scene_file(const std::filesystem::path& path);

/// Reads `key` of `parent` as a scene: either a path to a scene file (relative to the file that
/// holds the key) or an inline scene map. Missing key, another type, or a bad scene throw
/// core::ConfigError. In schema mode documents the inline form.
SceneDesc read_scene(core::Section& parent, std::string_view key);

/// Limits of the helper process (ofnsim-mesh-import) that runs assimp for load_mesh_file.
struct MeshImportLimits {
  int cpu_seconds = 120;                         ///< CPU time of one import
  unsigned long long memory_bytes = 8ULL << 30;  ///< address space beyond the current
};
/// Sets the limits for later load_mesh_file calls (process-wide; not thread-safe against
/// concurrent loads). The fuzz target lowers them.
void set_mesh_import_limits(const MeshImportLimits& limits);
MeshImportLimits mesh_import_limits();
/// Test only (the fuzz campaign's fuzz_mesh_inproc): later load_mesh_file calls run assimp in
/// this process, without the helper's isolation, limits or timeout. Off by default.
void set_mesh_import_in_process(bool on);

/// Loads the triangles of a mesh file with assimp (OBJ, STL, PLY, glTF/GLB, ...), all meshes of
/// the file with their node transforms applied, no axis conversion. Throws core::ConfigError
/// (located at `where`, key `key`) if the file is missing, unreadable, or has no triangles.
/// assimp runs in the helper program ofnsim-mesh-import (scenes/mesh_import.h; found through
/// $OFN_MESH_IMPORTER, else next to this executable, else in the build tree), started by exec
/// under the MeshImportLimits, so a crash, a hang or a memory blow-up inside assimp on a
/// malformed file, a missing helper or a garbled reply is reported as such an error too.
/// Throws core::Interrupted if the interrupt flag is set while it waits.
MeshData load_mesh_file(const std::filesystem::path& path, const core::SourceLoc& where,
                        const std::string& key);

/// Rotation from yaw, pitch, roll [rad]: Rz(yaw) * Ry(pitch) * Rx(roll) (intrinsic z-y'-x'').
/// With z up and y left, a positive pitch turns local +x downward (right-hand rule about +y).
Eigen::Quaterniond rotation_from_ypr(double yaw, double pitch, double roll);

}  // namespace ofn::scenes
