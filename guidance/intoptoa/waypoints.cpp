#include "guidance/intoptoa/waypoints.h"
#include "core/config.h"

#include <algorithm>
#include <cmath>

namespace ofn::intoptoa {

WaypointManager::WaypointManager(std::vector<Eigen::Vector3d> waypoints_W,
                                 const WaypointParams& params)
    : wp_(std::move(waypoints_W)), params_(params) {
  if (wp_.size() < 2)
    throw core::ConfigError(core::in_code("WaypointManager"), "waypoints",
                            "expected at least 2 waypoints");
  for (std::size_t i = 0; i + 1 < wp_.size(); ++i) {
    if ((wp_[i + 1] - wp_[i]).head<2>().norm() < 1e-6) {
      throw core::ConfigError(core::in_code("WaypointManager"), "waypoints",
                              "expected a horizontal separation between waypoints " +
                                  std::to_string(i) + " and " + std::to_string(i + 1) +
                                  ", got none");
    }
  }
  set_leg(0);
}

void WaypointManager::set_leg(int leg) {
  leg_ = leg;
  const Eigen::Vector3d d = wp_[leg + 1] - wp_[leg];
  frame_.origin_W = {wp_[leg].x(), wp_[leg].y(), 0.0};  // z stays the world height
  frame_.heading = std::atan2(d.y(), d.x());
  leg_length_ = d.head<2>().norm();
  if (final_leg()) {
    stop_leg_ = params_.stop_at_goal;
  } else {
    const Eigen::Vector3d n = wp_[leg + 2] - wp_[leg + 1];
    const double turn = std::abs(
        std::remainder(std::atan2(n.y(), n.x()) - frame_.heading, 2.0 * 3.14159265358979323846));
    stop_leg_ = turn > params_.stop_turn_angle + 1e-9;
  }
}

bool WaypointManager::stop_leg() const {
  return stop_leg_ && !moving_;
}

bool WaypointManager::holding(const Eigen::Vector3d& p_W) const {
  return !finished_ && stop_leg() && (p_W - wp_[leg_ + 1]).norm() < params_.arrival_radius;
}

bool WaypointManager::update(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W) {
  if (finished_) return false;
  bool switched = false;
  // Several legs may be completed in one call (short legs).
  while (!finished_) {
    const Eigen::Vector3d end = wp_[leg_ + 1];
    const bool arrived = (p_W - end).norm() < params_.arrival_radius;
    const bool passed = frame_.to_guidance(p_W).x() >= leg_length_;
    if (!(arrived || passed)) break;
    if (!final_leg() && stop_leg() && !(arrived && v_W.norm() < params_.stop_speed)) break;
    if (final_leg()) {
      finished_ = arrived || passed;
      break;
    }
    set_leg(leg_ + 1);
    switched = true;
  }
  return switched;
}

Eigen::Vector3d WaypointManager::target_W() const {
  return moving_ ? moving_p_ : wp_[leg_ + 1];
}

Eigen::Vector3d WaypointManager::target_velocity_W() const {
  return moving_ ? moving_v_ : Eigen::Vector3d::Zero();
}

void WaypointManager::set_moving_target(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W) {
  moving_ = true;
  moving_p_ = p_W;
  moving_v_ = v_W;
}

double WaypointManager::terminal_x(const Eigen::Vector3d& p_W, double detected_range) const {
  const double x0 = frame_.to_guidance(p_W).x();
  double range =
      detected_range >= 0.0 ? detected_range + params_.obstacle_margin : params_.sensor_range;
  range = std::max(range, params_.min_horizon);
  double xf = x0 + range;
  if (stop_leg()) {
    xf = std::min(xf, leg_length_);
  } else if (final_leg() && !moving_) {
    xf = std::min(xf, std::max(leg_length_, x0 + params_.min_horizon));
  }
  return xf;
}

bool WaypointManager::terminal_at_goal(double x_final) const {
  return stop_leg() && x_final >= leg_length_ - 1e-9;
}

}  // namespace ofn::intoptoa
