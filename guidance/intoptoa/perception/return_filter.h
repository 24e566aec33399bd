// Rejection of false LIDAR returns before they reach the obstacle grid (issue 19 item 8; thesis
// §3.1 names sun blinding, §6.5 the false hits of the McKenna flights).
//
// Two mechanisms, each off by default, applied only to returns that would map an obstacle (the
// point above the ground threshold of the saturation detector): returns on the ground cannot make
// an obstacle and grazing ground returns are not range-consistent with their neighbours.
//  - Neighbour consistency: a solid surface returns at nearly the same range in adjacent beams of
//    one scan; a false return (sun, pollen) lies at a random range along its beam. A return is
//    kept if one of the `neighbours` beams on either side of it in the same scan (delivery order,
//    beam times within `neighbour_max_dt`) has a return whose range differs by at most
//    `range_tolerance + range_tolerance_fraction * range`. An object narrower than two beams at
//    its range is rejected too: that is the filter's cost (the missed returns are counted).
//  - Sun cone: a beam within `sun_cone_half_angle` of the direction to the sun (known to the
//    guidance computer from the date, place and attitude) is treated as a beam without return.
// Deterministic; no allocation after the first call at a given batch size.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "core/config.h"

namespace ofn::perception {

struct ReturnFilterParams {
  bool consistency = false;                ///< neighbour range consistency on
  int neighbours = 1;                      ///< beams looked at on each side [-]
  double range_tolerance = 0.5;            ///< absolute range agreement [m]
  double range_tolerance_fraction = 0.01;  ///< range agreement per metre of range [-]
  double neighbour_max_dt = 0.01;          ///< largest beam-time gap of a neighbour [s]
  bool sun_rejection = false;              ///< sun-cone rejection on
  Eigen::Vector3d sun_direction_W = Eigen::Vector3d::UnitZ();  ///< unit, toward the sun
  double sun_cone_half_angle = 0.0523599;                      ///< [rad] (3 deg)
};

/// Reads the `returns` section (does not finish it). Throws core::ConfigError.
ReturnFilterParams parse_return_filter_params(core::Section& s);

/// One beam as the filter sees it.
struct FilterBeam {
  double t_s;
  Eigen::Vector3d origin_W, end_W;
  bool hit;
  bool obstacle;     ///< the return would map an obstacle (above the ground threshold)
  int object_class;  ///< scene class, -1 for none or a false return: counted, never used to decide
};

/// Counts over a run. "false" and "true" are by the simulator's ground truth (object_class -1
/// for a false return), kept for the report only.
struct ReturnFilterStats {
  std::uint64_t obstacle_returns = 0;      ///< returns that would map an obstacle
  std::uint64_t rejected_consistency = 0;  ///< of these, rejected as inconsistent
  std::uint64_t rejected_sun = 0;          ///< of these, rejected in the sun cone
  std::uint64_t false_returns = 0;         ///< obstacle returns with no object (truth)
  std::uint64_t false_accepted = 0;        ///< of these, accepted
  std::uint64_t true_returns = 0;          ///< obstacle returns of a scene object (truth)
  std::uint64_t true_rejected = 0;         ///< of these, rejected
};

class ReturnFilter {
 public:
  explicit ReturnFilter(const ReturnFilterParams& p = {});
  bool enabled() const { return p_.consistency || p_.sun_rejection; }
  /// keep[i] = whether beams[i]'s return is used (beams without a return: true). Beams are in
  /// delivery order (scan after scan, beam after beam).
  void apply(std::span<const FilterBeam> beams, std::vector<std::uint8_t>& keep);
  const ReturnFilterStats& stats() const { return stats_; }

 private:
  bool consistent(std::span<const FilterBeam> beams, std::size_t i) const;
  ReturnFilterParams p_;
  double cos_sun_ = 1.0;
  std::vector<double> range_;  ///< |end - origin| of each beam of the batch being filtered [m]
  ReturnFilterStats stats_;
};

}  // namespace ofn::perception
