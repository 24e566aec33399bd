// The adapter from a scene description (scenes::SceneDesc) to static meshes for the renderer,
// and the scene outline JSON that scripts/plot_run.py draws obstacles from.
//
// Objects of one class (same colour and layer) are merged into one mesh, so a scene of
// thousands of objects costs a few draw calls a frame.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "sim/render/frame.h"
#include "sim/render/mesh.h"
#include "sim/render/renderer.h"

namespace ofn::scenes {
struct SceneDesc;
}

namespace ofn::render {

/// One static mesh in world coordinates with its colour and layer.
struct SceneItem {
  Mesh mesh;
  Rgba color;
  std::uint32_t layer = kLayerScene;
};

/// All static geometry of a scene.
struct SceneGeometry {
  std::vector<SceneItem> items;
  Bounds bounds;                  ///< of all items (invalid for an empty scene)
  std::optional<float> ground_z;  ///< height of the scene's ground plane, if it has one
  bool has_terrain = false;
};

/// True if this build links ofn::scenes (otherwise the functions below give empty results and
/// render_run cannot draw scenes).
bool scenes_supported();

/// Meshes of every object (boxes, spheres, cylinders, meshes; class colours from class_color)
/// and of the terrain height field (layer kLayerTerrain, coloured by height).
SceneGeometry scene_geometry(const scenes::SceneDesc& scene);

/// Uploads the items to `r` and returns their draws (mesh ids valid until r.clear_meshes()).
/// Items that fail to upload (empty meshes) are skipped.
std::vector<MeshDraw> upload_scene(Renderer& r, const SceneGeometry& g);

/// Outline of a scene for 2-D plots (format "ofnsim-scene-outline", version 1; documented in
/// docs/rendering.md): per object its footprint polygon (convex hull in xy, counter-clockwise)
/// and height range, the terrain extent, and the benchmark's start, goal, waypoints and
/// clearance box (half width and half height) when the scene has them.
std::string scene_outline_json(const scenes::SceneDesc& scene);

/// 2-D convex hull (Andrew's monotone chain), counter-clockwise, no repeated first point.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> pts);

}  // namespace ofn::render
