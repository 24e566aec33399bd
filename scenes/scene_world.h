// The collision world of a scene: a Bullet btCollisionWorld (no dynamics) holding one collision
// object per scene object, used as the broadphase (a dynamic AABB tree) and, for meshes and
// terrain, as the triangle BVH. Every answer (hit point, normal, distance) is then computed
// exactly in double precision on the object's own geometry (scenes/geometry.h), so results do not
// depend on Bullet's single-precision arithmetic. Bullet stays behind the pimpl.
//
// Frames: world W, z up; SI units. Queries are const but NOT thread-safe (Bullet's broadphase
// keeps a traversal stack): use one SceneWorld per thread.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <string>

#include "scenes/scene.h"

namespace ofn::scenes {

/// Result of a ray (segment) cast.
struct RayHit {
  bool hit = false;
  double fraction = 1.0;  ///< along from -> to, in [0, 1]
  double distance = 0.0;  ///< |to - from| * fraction [m]
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  ///< unit, facing the ray's origin
  int object = -1;        ///< body index (SceneWorld::body_name), -1 if no hit
  int object_class = -1;  ///< class index, -1 if no hit
};

/// Nearest non-ground obstacle surface to a point.
struct Clearance {
  bool found = false;     ///< false: nothing within max_distance (distance = max_distance)
  double distance = 0.0;  ///< Euclidean distance [m]; 0 if the point is inside a solid
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();  ///< nearest surface point
  double horizontal = 0.0;                            ///< |(point - p)_xy| [m]
  double vertical = 0.0;                              ///< (point - p)_z [m], signed
  int object = -1;
  int object_class = -1;
};

/// Axis-aligned bounds of one body [m].
struct BodyBounds {
  Eigen::Vector3d min_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_W = Eigen::Vector3d::Zero();
};

/// A scene's collision world; owns its Bullet objects; non-copyable, movable.
/// Bodies: one per SceneDesc object (same index), then the terrain, then the ground plane.
class SceneWorld {
 public:
  explicit SceneWorld(const SceneDesc& desc);
  ~SceneWorld();
  SceneWorld(SceneWorld&&) noexcept;
  SceneWorld& operator=(SceneWorld&&) noexcept;
  SceneWorld(const SceneWorld&) = delete;
  SceneWorld& operator=(const SceneWorld&) = delete;

  /// Closest hit along the segment from_W -> to_W (all classes, ground included). A segment that
  /// starts inside a solid hits at fraction 0. Ties go to the lower body index.
  RayHit ray_cast(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) const;

  /// Nearest surface of any non-ground body within max_distance of p_W.
  Clearance clearance(const Eigen::Vector3d& p_W, double max_distance) const;

  /// True if any non-ground body has a point q with |(q - p)_xy| < horizontal and
  /// |q_z - p_z| < vertical (a vertical cylinder around p: the benchmark's clearance box, 25 ft
  /// and 19.8 ft). Exact for boxes, spheres, vertical cylinders and triangles; a tilted cylinder
  /// is taken as its circumscribed 32-sided prism (at most 0.5 % of its radius conservative).
  bool inside_clearance_box(const Eigen::Vector3d& p_W, double horizontal, double vertical) const;

  /// True if a sphere of `radius` at p_W touches or penetrates any body, ground included, or its
  /// centre is below the ground plane or terrain.
  bool collides_sphere(const Eigen::Vector3d& p_W, double radius) const;

  /// True if a box (the vehicle, half extents [m] along its body axes, attitude q_WB) touches or
  /// penetrates any body, ground included, or reaches below the ground plane, or its centre is
  /// below the terrain. Uses Bullet's GJK/EPA contact test in single precision with Bullet's
  /// 4 cm collision margin (rounded box edges): contacts within a few centimetres of touching
  /// may go either way.
  bool collides_box(const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_WB,
                    const Eigen::Vector3d& half_extents) const;

  /// Height of the ground plane or terrain below (x, y): the higher of the two where both exist,
  /// 0 if neither covers (x, y).
  double ground_height(double x, double y) const;

  /// Triangles of all meshes and the terrain.
  std::size_t triangle_count() const;
  /// Number of bodies (objects + terrain + ground plane).
  std::size_t body_count() const;
  const std::string& body_name(int body) const;
  int body_class(int body) const;
  /// Bounds of a body (the ground plane: infinite in x, y).
  BodyBounds body_bounds(int body) const;
  /// The class table (index = class index) and its ground flags.
  const std::vector<std::string>& classes() const;
  bool is_ground_class(int cls) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ofn::scenes
