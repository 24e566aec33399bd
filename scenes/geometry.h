// Exact double-precision geometry of the scene primitives: ray intersection, closest point, and
// the horizontal distance used by the benchmark's clearance box. No Bullet here: the Bullet world
// (scene_world.cpp) only culls candidates; every answer is computed by these functions.
//
// Conventions: a ray is p(t) = o + t * d with t in [0, 1] (d is the whole segment, not a unit
// vector). Local frames: a box is centred on its origin with half extents h; a cylinder has its
// axis along local z, centred, radius r and half height hh. Units: metres.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>

namespace ofn::scenes::geom {

/// Result of intersecting one segment with one shape.
struct SegmentHit {
  bool hit = false;
  double t = 1.0;                                     ///< fraction along the segment, in [0, 1]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit surface normal, facing the ray
};

/// Segment against an axis-aligned box centred at the origin with half extents `h`. A segment
/// starting inside the box hits at t = 0 with normal -d/|d|.
SegmentHit segment_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                       const Eigen::Vector3d& h);
/// Segment against a sphere of radius `r` centred at the origin (inside: t = 0).
SegmentHit segment_sphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r);
/// Segment against a solid z-axis cylinder centred at the origin, radius `r`, half height `hh`
/// (caps included; inside: t = 0).
SegmentHit segment_cylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r,
                            double hh);
/// Segment against a triangle (both faces). Edges are inclusive to ~1e-12 in barycentric terms.
SegmentHit segment_triangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                            const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c);

/// Closest point of a solid axis-aligned box (half extents h, centred) to q; q itself if inside.
Eigen::Vector3d closest_on_box(const Eigen::Vector3d& q, const Eigen::Vector3d& h);
/// Closest point of a solid sphere (radius r, centred) to q; q itself if inside.
Eigen::Vector3d closest_on_sphere(const Eigen::Vector3d& q, double r);
/// Closest point of a solid z-axis cylinder (radius r, half height hh, centred) to q.
Eigen::Vector3d closest_on_cylinder(const Eigen::Vector3d& q, double r, double hh);
/// Closest point of triangle abc to q (Ericson, Real-Time Collision Detection §5.1.5).
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// Horizontal (xy) distance from `p` to the part of a convex polytope that lies in the slab
/// z_lo <= z <= z_hi. The polytope is given by its vertices and edges (index pairs); the part in
/// the slab is the convex hull of the vertices inside the slab and the edge crossings of the two
/// slab planes. Returns a negative number if that part is empty, 0 if p's xy lies inside it.
double slab_horizontal_distance(const Eigen::Vector2d& p, double z_lo, double z_hi,
                                const Eigen::Vector3d* vertices, std::size_t n_vertices,
                                const std::array<int, 2>* edges, std::size_t n_edges);

/// Distance from point p to the convex hull of the n 2D points in `pts` (0 if inside); `pts` is
/// reordered and overwritten. Returns a negative number if n == 0.
double distance_to_hull_2d(const Eigen::Vector2d& p, Eigen::Vector2d* pts, std::size_t n);

/// Most vertices plus edge crossings slab_horizontal_distance accepts (n_vertices + 2 n_edges).
inline constexpr std::size_t kMaxSlabPoints = 512;

}  // namespace ofn::scenes::geom
