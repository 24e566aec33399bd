// Triangle meshes for rendering and the builders of the primitive shapes (box, cylinder, sphere,
// height field) and of a simple helicopter model. Coordinates in metres, in the mesh's own
// frame; triangles are counter-clockwise seen from outside (the renderer does not cull, so
// meshes from files with mixed winding still draw).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "sim/render/image.h"

namespace ofn::render {

/// An indexed triangle mesh with one unit normal per vertex and optional vertex colours.
struct Mesh {
  std::vector<Eigen::Vector3f> positions;  ///< [m]
  std::vector<Eigen::Vector3f> normals;    ///< unit, one per position
  std::vector<Rgba> colors;            ///< empty, or one per position (overrides the draw colour)
  std::vector<std::uint32_t> indices;  ///< 3 per triangle

  std::size_t triangle_count() const { return indices.size() / 3; }
  /// Appends `other` transformed by `T` (normals by its rotation part).
  void append(const Mesh& other, const Eigen::Affine3f& T = Eigen::Affine3f::Identity());
  /// Axis-aligned bounds of the positions (lo > hi when empty).
  void bounds(Eigen::Vector3f* lo, Eigen::Vector3f* hi) const;
};

/// Box centred at the origin with half extents `half` [m]; 24 vertices (flat normals), 12
/// triangles.
Mesh make_box(const Eigen::Vector3f& half);

/// Closed cylinder along z, centred at the origin: radius [m], height [m], `segments` >= 3 around.
Mesh make_cylinder(float radius, float height, int segments = 32);

/// UV sphere centred at the origin: `stacks` >= 2 latitude bands, `slices` >= 3 longitude segments.
Mesh make_sphere(float radius, int stacks = 16, int slices = 32);

/// Height field z = heights[iy * nx + ix] at x = x0 + ix * dx, y = y0 + iy * dy (nx, ny >= 2),
/// with smooth normals; if `colour_by_height`, vertices are coloured with a terrain ramp between
/// the lowest and highest sample.
Mesh make_height_field(const std::vector<float>& heights, int nx, int ny, float x0, float y0,
                       float dx, float dy, bool colour_by_height = true);

/// Closed outline extruded from z0 to z1 (a wall or building footprint); `outline` counter-
/// clockwise in the xy plane, at least 3 points, convex or star-shaped about its centroid.
Mesh make_prism(const std::vector<Eigen::Vector2f>& outline, float z0, float z1);

/// A helicopter of Yamaha RMAX size in the body frame (x forward, y left, z up; origin at the
/// c.g.): `body` holds fuselage, tail boom, fin, skids; `rotor` the main and tail rotor discs
/// (drawn translucent). Main rotor diameter 3.1 m, length over the fuselage and boom 3.6 m.
struct HelicopterModel {
  Mesh body;
  Mesh rotor;
};
HelicopterModel make_helicopter();

/// Enclosed volume [m^3] by the divergence theorem (exact for closed, consistently wound meshes).
double mesh_volume(const Mesh& m);

}  // namespace ofn::render
