// Sensor saturation detection (thesis §6.3).
#include "guidance/intoptoa/perception/saturation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "guidance/intoptoa/perception/obstacle_grid.h"

namespace ofn::perception {

Eigen::Vector2d beam_angles(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                            double leg_angle) {
  const Eigen::Vector3d d = b_W - a_W;
  double az = std::atan2(d.y(), d.x()) - leg_angle;
  az = std::remainder(az, 2.0 * std::numbers::pi);
  const double el = std::atan2(d.z(), std::hypot(d.x(), d.y()));
  return {az, el};
}

SaturationDetector::SaturationDetector(const SaturationParams& params)
    : params_(params),
      ring_(static_cast<std::size_t>(std::max(1, params.max_beams))),
      bins_(static_cast<std::size_t>(std::max(1, params.lateral_bins)), 0) {}

void SaturationDetector::clear() {
  head_ = 0;
  size_ = 0;
  report_ = {};
}

bool SaturationDetector::is_obstacle(const Eigen::Vector3d& p_W, bool hit) const {
  return hit && p_W.z() > params_.ground_height + params_.min_obstacle_height;
}

void SaturationDetector::add(double az, double vert, bool obstacle, double t_s) {
  if (!std::isfinite(vert) || !std::isfinite(t_s)) return;
  const std::size_t cap = ring_.size();
  ring_[(head_ + size_) % cap] = {t_s, az, vert, obstacle};
  if (size_ < cap) {
    ++size_;
  } else {
    head_ = (head_ + 1) % cap;
  }
}

void SaturationDetector::add(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& end_W,
                             bool hit, double t_s, double leg_angle) {
  if (!origin_W.allFinite() || !end_W.allFinite()) return;
  const Eigen::Vector2d ang = beam_angles(origin_W, end_W, leg_angle);
  add(ang.x(), ang.y(), is_obstacle(end_W, hit), t_s);
}

const SaturationReport& SaturationDetector::evaluate(double t_s) {
  const std::size_t cap = ring_.size();
  while (size_ > 0 && ring_[head_].t_s < t_s - params_.window) {
    head_ = (head_ + 1) % cap;
    --size_;
  }
  SaturationReport r;
  r.beams = static_cast<int>(size_);
  if (size_ == 0) {
    report_ = r;
    return report_;
  }
  r.az_min = r.el_min = 1e300;
  r.az_max = r.el_max = -1e300;
  for (std::size_t k = 0; k < size_; ++k) {
    const Beam& b = ring_[(head_ + k) % cap];
    if (std::isfinite(b.az)) {
      r.az_min = std::min(r.az_min, b.az);
      r.az_max = std::max(r.az_max, b.az);
    }
    r.el_min = std::min(r.el_min, b.el);
    r.el_max = std::max(r.el_max, b.el);
  }
  if (r.az_min > r.az_max) r.az_min = r.az_max = 0.0;  // no azimuth known
  // Obstacle hits in the top band of the vertical view, and azimuth bins covered by them.
  std::fill(bins_.begin(), bins_.end(), 0);
  const double span = r.az_max - r.az_min;
  const int nb = static_cast<int>(bins_.size());
  for (std::size_t k = 0; k < size_; ++k) {
    const Beam& b = ring_[(head_ + k) % cap];
    if (!b.obstacle) continue;
    ++r.obstacle_hits;
    if (b.el >= r.el_max - params_.edge_band) ++r.top_band_hits;
    if (span > 0.0 && std::isfinite(b.az)) {
      const int bin = std::clamp(static_cast<int>((b.az - r.az_min) / span * nb), 0, nb - 1);
      bins_[static_cast<std::size_t>(bin)] = 1;
    }
  }
  for (auto v : bins_) r.covered_bins += v;
  if (params_.enabled) {
    r.top_unseen = r.top_band_hits >= params_.min_edge_hits;
    r.lateral = span >= params_.min_lateral_span && r.covered_bins == nb;
  }
  report_ = r;
  return report_;
}

std::uint8_t SaturationDetector::classify(double vert, bool obstacle) const {
  if (!params_.enabled || !obstacle) return 0;
  std::uint8_t f = 0;
  if (report_.lateral) f |= kCellLateralEdge;
  if (report_.top_unseen && vert >= report_.el_max - params_.edge_band) f |= kCellTopUnseen;
  return f;
}

std::uint8_t SaturationDetector::classify(const Eigen::Vector3d& origin_W,
                                          const Eigen::Vector3d& point_W, double leg_angle) const {
  return classify(beam_angles(origin_W, point_W, leg_angle).y(), is_obstacle(point_W, true));
}

}  // namespace ofn::perception
