// Sensor saturation detection (thesis §6.3 and §3.3.2, Fig. 34): the obstacle may be larger than
// what the LIDAR can see when its returns cover the whole lateral field of view (a wall wider
// than the sweep, benchmark case 3) or when the beams at the top of the vertical view still hit
// (the top of the obstacle is not seen). The detector keeps the beams of a sliding time window,
// measures the swept field of view from the beam directions themselves, and classifies each new
// hit so that the grid and the cuboids can mark the obstacle as extending beyond what is seen.
//
// Angles: azimuth of a beam is its horizontal direction relative to the leg direction (guidance
// frame x), counter-clockwise, in (-pi, pi]; elevation is its angle above the horizontal.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace ofn::perception {

/// Constant parameters of the saturation detector.
struct SaturationParams {
  bool enabled = true;               ///< switch: false reports no saturation ever (case 3 "off")
  double window = 5.0;               ///< beams older than this are forgotten [s] (one yaw sweep)
  double edge_band = 0.035;          ///< width of the top band of the view [rad] (2 deg)
  int min_edge_hits = 3;             ///< obstacle hits needed in the top band
  int lateral_bins = 12;             ///< azimuth bins that must all hold an obstacle hit
  double min_lateral_span = 0.17;    ///< swept azimuth needed for a lateral verdict [rad] (10 deg)
  double min_obstacle_height = 1.0;  ///< a hit counts as obstacle above ground + this [m]
  double ground_height = 0.0;        ///< ground height [m], world z
  int max_beams = 20000;             ///< capacity of the window (oldest dropped first)
};

/// Verdict over the current window.
struct SaturationReport {
  bool lateral = false;               ///< obstacle hits in every azimuth bin of the swept view
  bool top_unseen = false;            ///< beams at the top of the vertical view hit an obstacle
  double az_min = 0.0, az_max = 0.0;  ///< swept azimuth range [rad]
  double el_min = 0.0, el_max = 0.0;  ///< swept vertical-angle range [rad]
  int beams = 0;                      ///< beams in the window
  int obstacle_hits = 0;              ///< of which obstacle hits
  int top_band_hits = 0;              ///< obstacle hits in the top band
  int covered_bins = 0;               ///< azimuth bins holding an obstacle hit
};

/// Sliding-window saturation detector. Feed every beam (hit or miss) with `add`, call
/// `evaluate` once per update, then `classify` each hit to get its CellFlag bits.
///
/// A beam is described by its azimuth (relative to the leg) and a vertical angle. The vertical
/// angle is either the geometric elevation of the beam (the `origin/end` overloads) or, for a
/// vertically mounted scanner that reports its scan angle (core::LidarReturn::angle, positive
/// up), that scan angle: the "top of the view" is then the top of the scan, whatever the
/// vehicle's pitch, and misses need no end point. A NaN azimuth (a miss without an end point)
/// counts for the vertical view only.
class SaturationDetector {
 public:
  explicit SaturationDetector(const SaturationParams& params);
  const SaturationParams& params() const { return params_; }

  void clear();
  /// Adds one beam with azimuth `az` [rad, relative to the leg; NaN if unknown] and vertical
  /// angle `vert` [rad], at time t_s [s]; `obstacle`: the beam hit an obstacle (is_obstacle).
  void add(double az, double vert, bool obstacle, double t_s);
  /// Adds one beam from its origin and end point (hit point, or beam end at max range) in W [m],
  /// with the leg angle [rad]; the vertical angle is the elevation. Non-finite beams are ignored.
  void add(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& end_W, bool hit, double t_s,
           double leg_angle);
  /// Drops beams older than t_s - window and computes the verdict.
  const SaturationReport& evaluate(double t_s);
  const SaturationReport& report() const { return report_; }
  /// CellFlag bits for a beam with vertical angle `vert` under the last verdict (0 if disabled
  /// or not an obstacle hit).
  std::uint8_t classify(double vert, bool obstacle) const;
  /// The same for a hit from origin_W to point_W (vertical angle = elevation).
  std::uint8_t classify(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& point_W,
                        double leg_angle) const;
  /// True if a return at p_W is an obstacle hit (hit and above ground + min_obstacle_height).
  bool is_obstacle(const Eigen::Vector3d& p_W, bool hit) const;

 private:
  struct Beam {
    double t_s, az, el;
    bool obstacle;
  };
  SaturationParams params_;
  std::vector<Beam> ring_;
  std::size_t head_ = 0, size_ = 0;
  SaturationReport report_;
  std::vector<std::uint8_t> bins_;
};

/// Azimuth (relative to leg_angle) and elevation of the direction from a to b [rad].
Eigen::Vector2d beam_angles(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                            double leg_angle);

}  // namespace ofn::perception
