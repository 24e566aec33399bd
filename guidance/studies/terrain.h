// Continuous vertical avoidance / terrain following (thesis §3.3, Eq. 79-82) as a receding
// horizon loop in the vertical plane: a scanning range sensor in the x-z plane builds a contour
// map (the highest return per bin, kept between scans; bins not seen yet hold the last seen
// height; each bin is widened by one neighbour), each replan minimises Eq. 79 over the sensor range
// with z >= max(z_o + r_s, z_min) (Eq. 82) and a free final time, and the vehicle follows the
// command exactly until the next replan (the thesis flew GUST's full helicopter; this study has no
// tracking error).
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <memory>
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

/// One receding-horizon problem of Eq. 79-82 in the vertical plane of the guidance frame.
struct TfHorizonParams {
  double clearance = 6.096;  ///< r_s (20 ft) [m]
  double z_min = 0.0;        ///< minimum height of Eq. 82 [m]
  double range = 91.44;      ///< R_sensor: x_f <= x_0 + range (Eq. 81) [m]
  /// Eq. 81: "free" (x_f free in [x_0 + horizon_min, x_0 + range]) or "range" (x_f = x_0 +
  /// range, the simplification ofnsim had before; kept for comparison).
  bool x_f_free = true;
  double horizon_min = 0.0;    ///< lower bound of x_f - x_0 when free [m]
  double speed_guess = 6.096;  ///< speed of the start point [m/s]
  double t_max = 600.0;        ///< bound on the horizon's duration [s]
  Limits lim;
  Discretisation disc;  ///< thesis basis (spline, nodes)
};

/// A solved horizon (the NLP owns the B-spline coefficients `x`).
struct TfHorizon {
  intoptoa::SolveResult result;
  std::shared_ptr<MultiPhaseOcp> ocp;  ///< the problem (quantities() reads the solution)
  double t_f = 0.0;                    ///< [s]
  double x_f = 0.0;                    ///< final x [m]
  /// The 13 quantities at time t in [0, t_f] (clamped) of the solution.
  std::array<double, kQ> at(double t) const;
};

/// Solves Eq. 79-82 from `state` (x, y, z, u, v, w, a_x, a_y, a_z in the guidance frame; y, v,
/// a_y are held at 0) over the contour z_o(x) (kept alive by the caller while the result is
/// used). Eq. 79's integral is trapezoidal over the nodes.
TfHorizon solve_terrain_horizon(const std::array<double, 9>& state, const MonotoneCubic& contour,
                                const TfHorizonParams& p, intoptoa::IpoptSolver& solver);

struct TfParams {
  double speed_cmd = 6.096;  ///< u_U = command horizontal speed
  double clearance = 6.096;  ///< r_s (20 ft)
  double z_min = 0.0;        ///< minimum height
  double start_z = 6.096;
  double course_end = 400.0;  ///< stop when x passes this
  double replan_period = 1.0;
  double bin = 1.524;  ///< contour bin (5 ft)
  double t_max = 600.0;
  bool x_f_free = true;      ///< Eq. 81: x_f free <= x + R (false: x_f = x + R)
  double horizon_min = 0.0;  ///< x_f - x >= horizon_min when free [m]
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
