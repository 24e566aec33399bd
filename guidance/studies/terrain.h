// Continuous vertical avoidance / terrain following (thesis §3.3, Eq. 79-82) as a receding
// horizon loop in the vertical plane: a scanning range sensor in the x-z plane builds a contour
// map (the highest return per bin, kept between scans; bins not seen yet hold the last seen
// height; each bin is widened by one neighbour), each replan minimises Eq. 79 over the sensor range
// with z >= max(z_o + r_s, z_min) (Eq. 82) and a free final time, and the vehicle follows the
// command exactly until the next replan (the thesis flew GUST's full helicopter; this study has no
// tracking error).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "guidance/intoptoa/ipopt/ipopt_solver.h"
#include "guidance/studies/studies.h"

namespace ofn::studies {

/// A terrain feature: "bump" (cosine-squared hill between x0 and x1) or "block" (vertical walls
/// at x0 and x1, flat top).
struct TerrainFeature {
  std::string type = "block";
  double x0 = 0, x1 = 0, height = 0;
};

struct TerrainProfile {
  std::vector<TerrainFeature> features;
  double ground = 0.0;
  double height(double x) const;
};

struct TfSensor {
  double range = 91.44;      ///< 300 ft
  double fov_up = 0.5236;    ///< highest beam above the horizontal [rad]
  double fov_down = 1.0472;  ///< lowest beam below the horizontal [rad]
  int beams = 241;
  /// Added to a return of the top beam (saturation: the top of the obstacle is not seen) [m].
  double saturation_margin = 0.0;
};

struct TfParams {
  double speed_cmd = 6.096;  ///< u_U = command horizontal speed
  double clearance = 6.096;  ///< r_s (20 ft)
  double z_min = 0.0;        ///< minimum height
  double start_z = 6.096;
  double course_end = 400.0;  ///< stop when x passes this
  double replan_period = 1.0;
  double bin = 1.524;  ///< contour bin (5 ft)
  double t_max = 600.0;
  Limits lim;
  Discretisation disc;
};

struct TfResult {
  nlohmann::json summary;
  /// t, x, z, u, w, a_x, a_z, terrain height, sensed contour at x.
  std::vector<std::array<double, 9>> series;
  /// Some planned trajectories: (plan index, t, x, z).
  std::vector<std::array<double, 4>> plans;
};

TfResult run_terrain_following(const TerrainProfile& terrain, const TfSensor& sensor,
                               const TfParams& p, const intoptoa::SolverOptions& opt);

}  // namespace ofn::studies
