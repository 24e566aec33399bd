// What the trajectory optimiser needs of the perceived obstacles: a height surface and its
// gradient, continuous enough for a gradient-based solver. Implemented by the obstacle grid
// (perception/) and, for tests and guidance-only studies, by analytic or scene-derived maps.
#pragma once

namespace ofn::intoptoa {

/// Height of the obstacle surface (including any safety boundary the map applies) at a point.
struct HeightSample {
  double h = 0.0;      ///< surface height [m], world z
  double dh_dx = 0.0;  ///< gradient along world x [m/m]
  double dh_dy = 0.0;  ///< gradient along world y [m/m]
};

/// A height surface z = h(x, y) in the world frame. Implementations must be C1 (continuous value
/// and gradient) wherever the optimiser may evaluate them, and thread-compatible (const queries
/// may run while no writer is active).
class HeightMap {
 public:
  virtual ~HeightMap() = default;
  virtual HeightSample sample(double x_W, double y_W) const = 0;
};

}  // namespace ofn::intoptoa
