#include "sim/render/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ofn::render {

Eigen::Matrix4d Camera::view() const {
  Eigen::Vector3d f = (target - eye);
  if (f.norm() < 1e-9) f = -Eigen::Vector3d::UnitZ();
  f.normalize();
  Eigen::Vector3d u = up.normalized();
  if (std::abs(f.dot(u)) > 0.999)
    u = std::abs(f.z()) > 0.9 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d s = f.cross(u).normalized();
  const Eigen::Vector3d t = s.cross(f);
  Eigen::Matrix4d v = Eigen::Matrix4d::Identity();
  v.block<1, 3>(0, 0) = s.transpose();
  v.block<1, 3>(1, 0) = t.transpose();
  v.block<1, 3>(2, 0) = -f.transpose();
  v(0, 3) = -s.dot(eye);
  v(1, 3) = -t.dot(eye);
  v(2, 3) = f.dot(eye);
  return v;
}

Eigen::Matrix4d Camera::projection(double aspect) const {
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  const double n = near_m, f = far_m;
  if (orthographic) {
    const double h = ortho_half_height, w = h * aspect;
    p(0, 0) = 1.0 / w;
    p(1, 1) = 1.0 / h;
    p(2, 2) = -2.0 / (f - n);
    p(2, 3) = -(f + n) / (f - n);
    p(3, 3) = 1.0;
  } else {
    const double t = 1.0 / std::tan(0.5 * fov_y_deg * std::numbers::pi / 180.0);
    p(0, 0) = t / aspect;
    p(1, 1) = t;
    p(2, 2) = -(f + n) / (f - n);
    p(2, 3) = -2.0 * f * n / (f - n);
    p(3, 2) = -1.0;
  }
  return p;
}

std::optional<Eigen::Vector2d> Camera::project(const Eigen::Vector3d& p_W, int width,
                                               int height) const {
  const Eigen::Vector4d c = projection(double(width) / double(height)) * view() *
                            Eigen::Vector4d(p_W.x(), p_W.y(), p_W.z(), 1.0);
  if (c.w() <= 0.0) return std::nullopt;
  const Eigen::Vector3d ndc = c.head<3>() / c.w();
  if (ndc.z() < -1.0 || ndc.z() > 1.0) return std::nullopt;
  return Eigen::Vector2d((ndc.x() + 1.0) * 0.5 * width, (1.0 - ndc.y()) * 0.5 * height);
}

std::optional<View> parse_view(std::string_view name) {
  if (name == "iso") return View::kIso;
  if (name == "top") return View::kTop;
  if (name == "side") return View::kSide;
  if (name == "chase") return View::kChase;
  if (name == "follow") return View::kFollow;
  return std::nullopt;
}

const char* view_name(View v) {
  switch (v) {
    case View::kIso:
      return "iso";
    case View::kTop:
      return "top";
    case View::kSide:
      return "side";
    case View::kChase:
      return "chase";
    case View::kFollow:
      return "follow";
  }
  return "?";
}

namespace {

// Perspective from the south-west, 30 deg above the horizon. The distance is the smallest at
// which all 8 corners of the bounds lie within 92 % of the image (bisection on the distance; the
// corner projections shrink monotonically as the camera backs off), then the target is shifted
// so that the corners' projection is centred.
Camera iso_camera(const Bounds& b, const Eigen::Vector3d& c, double radius, double aspect) {
  Camera cam;
  const double el = 30.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3d dir(-std::cos(el) * std::sqrt(0.5), -std::cos(el) * std::sqrt(0.5),
                            std::sin(el));
  cam.fov_y_deg = 40.0;
  cam.target = c;
  // The largest NDC coordinate of the corners seen from `dist` (and their box's centre).
  auto extent_at = [&](double dist, Eigen::Vector2d* mid) {
    Camera k = cam;
    k.eye = k.target + dir * dist;
    k.near_m = 1e-3;
    k.far_m = dist + 4.0 * radius;
    const Eigen::Matrix4d m = k.projection(aspect) * k.view();
    Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector4d p((i & 1) ? b.hi.x() : b.lo.x(), (i & 2) ? b.hi.y() : b.lo.y(),
                              (i & 4) ? b.hi.z() : b.lo.z(), 1.0);
      const Eigen::Vector4d q = m * p;
      if (q.w() <= 1e-9) return 1e300;
      const Eigen::Vector2d ndc = q.head<2>() / q.w();
      lo = lo.cwiseMin(ndc);
      hi = hi.cwiseMax(ndc);
    }
    if (mid) *mid = 0.5 * (lo + hi);
    return std::max({-lo.x(), hi.x(), -lo.y(), hi.y()});
  };
  // Alternate: bisect the distance for the current target, then centre the projected box by
  // moving the target in the camera plane by its NDC offset.
  double dist = 0.0;
  for (int round = 0; round < 4; ++round) {
    double near_d = 1e-3 * radius, far_d = 20.0 * radius;
    for (int it = 0; it < 50; ++it) {
      const double mid = 0.5 * (near_d + far_d);
      (extent_at(mid, nullptr) > 0.92 ? near_d : far_d) = mid;
    }
    dist = far_d;
    Eigen::Vector2d off;
    extent_at(dist, &off);
    Camera k = cam;
    k.eye = k.target + dir * dist;
    const Eigen::Matrix4d v = k.view();
    const Eigen::Vector3d right = v.block<1, 3>(0, 0).transpose();
    const Eigen::Vector3d upv = v.block<1, 3>(1, 0).transpose();
    const double half_h = std::tan(0.5 * cam.fov_y_deg * std::numbers::pi / 180.0) * dist;
    cam.target += right * off.x() * half_h * aspect + upv * off.y() * half_h;
  }
  for (int it = 0; it < 40 && extent_at(dist, nullptr) > 0.92; ++it) dist *= 1.02;
  cam.eye = cam.target + dir * dist;
  cam.near_m = std::max(0.1, 0.05 * dist);
  cam.far_m = dist + 4.0 * radius;
  return cam;
}

// Orthographic from `eye` towards the centre with `up` on top, `extent` (the bounds' size on
// the image's vertical, or its horizontal size over the aspect, whichever is larger) filling
// 1/1.08 of the image; `far` is the depth of the bounds seen from `eye`.
Camera ortho_camera(const Eigen::Vector3d& c, const Eigen::Vector3d& eye, const Eigen::Vector3d& up,
                    double extent, double far) {
  Camera cam;
  cam.orthographic = true;
  cam.target = c;
  cam.eye = eye;
  cam.up = up;
  cam.ortho_half_height = 0.54 * extent;
  cam.near_m = 1.0;
  cam.far_m = far + 10.0;
  return cam;
}

// From above (north up) and from the south (z up).
Camera top_camera(const Bounds& b, const Eigen::Vector3d& c, const Eigen::Vector3d& size,
                  double aspect) {
  const Eigen::Vector3d eye(c.x(), c.y(), b.hi.z() + size.z() + 10.0);
  return ortho_camera(c, eye, Eigen::Vector3d::UnitY(), std::max(size.y(), size.x() / aspect),
                      eye.z() - b.lo.z());
}

Camera side_camera(const Bounds& b, const Eigen::Vector3d& c, const Eigen::Vector3d& size,
                   double aspect) {
  const Eigen::Vector3d eye(c.x(), b.lo.y() - size.y() - 10.0, c.z());
  return ortho_camera(c, eye, Eigen::Vector3d::UnitZ(), std::max(size.z(), size.x() / aspect),
                      b.hi.y() - eye.y());
}

// Behind and above the vehicle, looking along its horizontal velocity (its nose when slow).
Camera chase_camera(const VehicleView& vehicle, const Eigen::Vector3d& c, double radius) {
  Camera cam;
  Eigen::Vector3d fwd(vehicle.v_W.x(), vehicle.v_W.y(), 0.0);
  if (fwd.norm() < 0.5) fwd = vehicle.q_WB * Eigen::Vector3d::UnitX();
  fwd.z() = 0.0;
  if (fwd.norm() < 1e-6) fwd = Eigen::Vector3d::UnitX();
  fwd.normalize();
  cam.fov_y_deg = 55.0;
  cam.eye = vehicle.p_W - 22.0 * fwd + Eigen::Vector3d(0.0, 0.0, 7.0);
  cam.target = vehicle.p_W + 15.0 * fwd;
  cam.near_m = 0.5;
  cam.far_m = std::max(500.0, (cam.eye - c).norm() + 2.0 * radius);
  return cam;
}

// From the south-west and above at a fixed distance, looking at the vehicle.
Camera follow_camera(const VehicleView& vehicle, const Eigen::Vector3d& c, double radius) {
  Camera cam;
  const Eigen::Vector3d dir = Eigen::Vector3d(-1.0, -1.0, 0.9).normalized();
  cam.fov_y_deg = 45.0;
  cam.eye = vehicle.p_W + 35.0 * dir;
  cam.target = vehicle.p_W;
  cam.near_m = 0.5;
  cam.far_m = std::max(500.0, (cam.eye - c).norm() + 2.0 * radius);
  return cam;
}

}  // namespace

Camera fit_camera(View view, const Bounds& bounds_in, double aspect, const VehicleView& vehicle) {
  Bounds b = bounds_in;
  if (!b.valid()) {
    b.extend(vehicle.p_W - Eigen::Vector3d::Constant(10.0));
    b.extend(vehicle.p_W + Eigen::Vector3d::Constant(10.0));
  }
  const Eigen::Vector3d c = b.center();
  const Eigen::Vector3d size = b.size().cwiseMax(Eigen::Vector3d::Constant(1.0));
  const double radius = 0.5 * size.norm();
  aspect = std::max(aspect, 1e-3);
  switch (view) {
    case View::kIso:
      return iso_camera(b, c, radius, aspect);
    case View::kTop:
      return top_camera(b, c, size, aspect);
    case View::kSide:
      return side_camera(b, c, size, aspect);
    case View::kChase:
      return chase_camera(vehicle, c, radius);
    case View::kFollow:
      return follow_camera(vehicle, c, radius);
  }
  return Camera{};
}

}  // namespace ofn::render
