// Cameras and the views that fit them to a scene: iso, top, side (whole-scene views) and chase,
// follow (vehicle-centred). World frame W, z up, metres.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>

#include "sim/render/frame.h"

namespace ofn::render {

/// A pinhole or orthographic camera looking from `eye` at `target` with `up` roughly up.
struct Camera {
  Eigen::Vector3d eye{-100.0, -100.0, 100.0};
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  bool orthographic = false;
  double fov_y_deg = 40.0;           ///< vertical field of view (perspective)
  double ortho_half_height = 100.0;  ///< half of the visible height [m] (orthographic)
  double near_m = 0.5;
  double far_m = 5000.0;

  /// World to camera (OpenGL convention: camera looks down its -z).
  Eigen::Matrix4d view() const;
  /// Camera to clip space for an image of width/height `aspect`.
  Eigen::Matrix4d projection(double aspect) const;
  /// Projects a world point to pixel coordinates (x right, y down, origin at the top-left corner
  /// of the image); nullopt if the point is behind the camera or outside the near/far range.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_W, int width, int height) const;
};

enum class View { kIso, kTop, kSide, kChase, kFollow };

/// "iso", "top", "side", "chase", "follow".
std::optional<View> parse_view(std::string_view name);
const char* view_name(View v);

/// Where the vehicle is, for the vehicle-centred views.
struct VehicleView {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
};

/// A camera for `view` that shows all of `bounds` (iso: perspective from the south-west above;
/// top: orthographic looking down, x to the right; side: orthographic looking north along +y,
/// x to the right, z up) or follows the vehicle (chase: behind it along its velocity, or its
/// heading when slow, 22 m back and 7 m up; follow: from the south-west above at 35 m).
/// `aspect` is width/height of the image.
Camera fit_camera(View view, const Bounds& bounds, double aspect, const VehicleView& vehicle = {});

}  // namespace ofn::render
