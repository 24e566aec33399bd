// False-return rejection (see return_filter.h).
#include "guidance/intoptoa/perception/return_filter.h"

#include <cmath>

#include "core/types.h"

namespace ofn::perception {

using core::Dim;
using core::Range;

ReturnFilterParams parse_return_filter_params(core::Section& s) {
  ReturnFilterParams p;
  p.consistency = s.boolean("consistency", p.consistency,
                            "reject obstacle returns with no range-consistent neighbour beam");
  p.neighbours = static_cast<int>(
      s.integer("neighbours", p.neighbours, 1, 20, "beams looked at on each side of a return"));
  p.range_tolerance = s.number("range_tolerance", p.range_tolerance, Dim::kLength,
                               Range::non_negative(), "absolute range agreement of a neighbour");
  p.range_tolerance_fraction =
      s.number("range_tolerance_fraction", p.range_tolerance_fraction, Dim::kFraction,
               Range::closed(0.0, 1.0), "range agreement of a neighbour per metre of range");
  p.neighbour_max_dt = s.number("neighbour_max_dt", p.neighbour_max_dt, Dim::kTime,
                                Range::positive(), "largest beam-time gap of a neighbour");
  p.sun_rejection = s.boolean("sun_rejection", p.sun_rejection,
                              "treat beams inside the sun cone as beams without a return");
  const double az = s.number("sun_azimuth", 0.0, Dim::kAngle, Range::any(),
                             "direction to the sun: azimuth from world x toward y");
  const double el = s.number("sun_elevation", 0.5236, Dim::kAngle, Range::closed(-1.5708, 1.5708),
                             "direction to the sun: elevation");
  p.sun_direction_W = core::direction_from_azimuth_elevation(az, el);
  p.sun_cone_half_angle =
      s.number("sun_cone_half_angle", p.sun_cone_half_angle, Dim::kAngle,
               Range::closed(0.0, 1.5708), "beams this close to the sun direction are rejected");
  return p;
}

ReturnFilter::ReturnFilter(const ReturnFilterParams& p)
    : p_(p), cos_sun_(std::cos(p.sun_cone_half_angle)) {}

bool ReturnFilter::consistent(std::span<const FilterBeam> beams, std::size_t i) const {
  const double r = range_[i];
  const double tol = p_.range_tolerance + p_.range_tolerance_fraction * r;
  const auto n = static_cast<std::ptrdiff_t>(beams.size());
  const auto c = static_cast<std::ptrdiff_t>(i);
  for (int side = -1; side <= 1; side += 2) {
    for (int k = 1; k <= p_.neighbours; ++k) {
      const std::ptrdiff_t j = c + side * k;
      if (j < 0 || j >= n) break;
      // Beam times run monotonically within a scan; a gap means another scan.
      if (std::abs(beams[j].t_s - beams[j - side].t_s) > p_.neighbour_max_dt) break;
      const FilterBeam& q = beams[j];
      if (q.hit && std::abs(range_[j] - r) <= tol) return true;
    }
  }
  return false;
}

void ReturnFilter::apply(std::span<const FilterBeam> beams, std::vector<std::uint8_t>& keep) {
  keep.assign(beams.size(), 1);
  range_.resize(beams.size());
  for (std::size_t i = 0; i < beams.size(); ++i)
    range_[i] = (beams[i].end_W - beams[i].origin_W).norm();
  for (std::size_t i = 0; i < beams.size(); ++i) {
    const FilterBeam& b = beams[i];
    if (!b.hit || !b.obstacle) continue;
    ++stats_.obstacle_returns;
    bool ok = true;
    if (p_.sun_rejection) {
      const double len = range_[i];
      if (len > 0.0 && (b.end_W - b.origin_W).dot(p_.sun_direction_W) >= cos_sun_ * len) {
        ok = false;
        ++stats_.rejected_sun;
      }
    }
    if (ok && p_.consistency && !consistent(beams, i)) {
      ok = false;
      ++stats_.rejected_consistency;
    }
    keep[i] = ok ? 1 : 0;
    if (b.object_class < 0) {
      ++stats_.false_returns;
      if (ok) ++stats_.false_accepted;
    } else {
      ++stats_.true_returns;
      if (!ok) ++stats_.true_rejected;
    }
  }
}

}  // namespace ofn::perception
