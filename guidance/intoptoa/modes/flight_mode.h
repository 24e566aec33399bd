// The thesis's chapter-3 planners as flight modes of the INTOPTOA plug-in
// (`guidance.intoptoa.mode`, docs/intoptoa.md "Chapter-3 flight modes"):
//   receding_horizon   the chapter-5 planner (planner.h); not handled here
//   time_optimal       §3.2 / §3.2.5: the base waypoint planner flies the legs; on the first
//                      detection of an obstacle within range the one-shot Eq. 68-76 problem to
//                      its safe waypoint is solved (ofn::chapter3), flown, the obstacle passed
//                      at the safe height (or side), and control handed back (§3.1)
//   terrain_following  §3.3: the receding-horizon Eq. 79-82 problem in the leg's vertical plane
//                      over the contour sensed by the LIDAR, with x_f free <= x + R (Eq. 81)
// The modes sit beside the chapter-5 planner: the plug-in (plugin.cpp) calls them through this
// interface only, so the planner and its solver can change independently. SI units; frames: the
// world W (z up) and the leg's guidance frame G (guidance_frame.h).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/types.h"
#include "guidance/intoptoa/climb_limit.h"
#include "guidance/studies/studies.h"
#include "guidance/waypoint_follower.h"
#include "ofnsim/guidance_plugin.h"

namespace ofn::perception {
class Perception;
}

namespace ofn::intoptoa::modes {

/// Which planner flies the mission.
enum class ModeKind { kRecedingHorizon, kTimeOptimal, kTerrainFollowing };

/// A cuboid given to the time-optimal mode from outside (the thesis's flight test: "virtual
/// obstacles" transmitted to the vehicle with a detection trigger, Fig. 20).
struct VirtualObstacle {
  Eigen::Vector3d base_W = Eigen::Vector3d::Zero();  ///< centre of the bottom face [m]
  Eigen::Vector3d size = Eigen::Vector3d::Ones();    ///< length x, width y, height z [m]
  double detect_range = 182.88;  ///< known once the vehicle is this close to its face [m]
};

/// `guidance.intoptoa.time_optimal`.
struct TimeOptimalParams {
  guidance::WaypointParams base;  ///< the base waypoint planner (its cruise speed is u_cmd)
  studies::Limits lim;            ///< Eq. 75-76 (u_max = base cruise speed)
  studies::Discretisation disc;   ///< transcription (default: the phases)
  intoptoa::SolverOptions solver;
  double clearance = 3.048;          ///< Delta r_s above the top (Eq. 74) [m] (10 ft)
  double x_back = 30.48;             ///< x_safe = nearest face - x_back [m] (100 ft, §3.2.5)
  double lateral_clearance = 3.048;  ///< Delta r_s beside the side faces (Eq. 74) [m]
  std::string directions = "auto";   ///< auto (Fig. 11), vertical, horizontal
  std::string source = "virtual";    ///< virtual (`obstacles`) or perception (cuboids)
  std::vector<VirtualObstacle> obstacles;
  double detection_range = 182.88;    ///< perception: a cuboid whose face is this near [m]
  double corridor_half_width = 15.0;  ///< perception: cuboids reaching |y_G| <= this [m]
  double pass_margin = 3.048;         ///< after the far face, hold the avoidance for this [m]
  /// Climb-rate limit detector (thesis §4.3, Fig. 44; `time_optimal.climb_limit`, off by
  /// default): when on, its limit is the w_U of every solve, and a vertical avoidance is solved
  /// again from the command's state when the limit has fallen by `climb_replan_drop` below the
  /// w_U of the flown plan (at most every `climb_replan_period`).
  intoptoa::ClimbLimitParams climb{};
  double climb_replan_drop = 0.3048;  ///< [m/s] (1 ft/s)
  double climb_replan_period = 0.5;   ///< [s]
};

/// `guidance.intoptoa.terrain_following`.
struct TerrainParams {
  guidance::WaypointParams base;  ///< the base planner (before engaging, final approach)
  studies::Limits lim;            ///< u_max = base cruise speed; w_min / w_max; accel_max
  studies::Discretisation disc;   ///< thesis basis (spline, nodes) of each horizon
  intoptoa::SolverOptions solver;
  double clearance = 6.096;            ///< r_s of Eq. 81-82 [m]
  double z_min = 0.0;                  ///< z_min of Eq. 82 [m]
  double range = 60.96;                ///< R_sensor of Eq. 81 [m]
  bool x_f_free = true;                ///< Eq. 81: x_f free in [x + horizon_min, x + R]
  double horizon_min = -1.0;           ///< < 0: R / 2 [m]
  double replan_period = 1.0;          ///< [s]
  double bin = 1.524;                  ///< contour bin along the leg [m]
  double corridor_half_width = 3.048;  ///< LIDAR hits with |y_G| <= this build the contour [m]
  double corridor_angle = 0.0873;      ///< ... plus tan(this) x the distance ahead (5 deg) [rad]
  double ground = 0.0;                 ///< contour height where nothing has been seen [m]
  /// Fig. 34: returns of beams at or above this elevation (world frame) are raised by
  /// saturation_margin: the top may be higher than seen (margin 0: off) [rad], [m].
  double saturation_elevation = 0.0;
  double saturation_margin = 0.0;
};

/// The mode keys of `guidance.intoptoa`.
struct ModeConfig {
  ModeKind kind = ModeKind::kRecedingHorizon;
  TimeOptimalParams time_optimal;
  TerrainParams terrain;
};

/// Reads `mode`, `time_optimal` and `terrain_following` from the intoptoa section (before its
/// finish()); ConfigError with file, line and key for bad values.
ModeConfig parse_mode_config(core::Section& intoptoa);

/// Mission geometry the modes fly (world frame).
struct Mission {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> waypoints;
  double arrival_tolerance = 1.0;  ///< [m]
  double arrival_speed = 0.3;      ///< [m/s]
  bool record_timing = true;       ///< false: measured solve times are null in the summary
  double control_period = 0.0;     ///< the run's control period [s] (0: unknown)
};

/// A flight mode: the plug-in forwards step / sample / log / summary to it.
class FlightMode {
 public:
  virtual ~FlightMode() = default;
  /// One guidance update (after perception has taken the step's points). Returns an
  /// ofn_guidance_status; on OFN_GUIDANCE_ERROR error() says why.
  virtual int step(const ofn_guidance_inputs& in, const core::NavState& nav,
                   const perception::Perception& perception) = 0;
  /// The command at t (>= the last step's time).
  virtual core::CommandSample sample(double t) const = 0;
  /// Extra log columns (names with units) and their values now.
  virtual const std::vector<std::string>& columns() const = 0;
  virtual void values(double* out) const = 0;
  /// The mode's part of summary.json (`"mode": {...}`); also finishes its files.
  virtual nlohmann::json summary() = 0;
  virtual const std::string& error() const = 0;
};

/// The mode of `c` (not kRecedingHorizon) for a mission; `host` takes its events, and its
/// output_dir (when set) the mode's files.
std::unique_ptr<FlightMode> make_flight_mode(const ModeConfig& c, const Mission& m,
                                             const ofn_guidance_host* host);

}  // namespace ofn::intoptoa::modes
