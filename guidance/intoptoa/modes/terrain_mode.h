// Mode terrain_following (thesis §3.3, Eq. 79-82, flown as in Fig. 35-40): along each mission
// leg, the LIDAR returns near the leg's vertical plane (within corridor_half_width, widened by
// corridor_angle per metre of distance from the vehicle) build a contour
// map (highest return per bin along the leg, kept between scans); every replan_period the
// Eq. 79-82 problem (ofn::chapter3's solve_terrain_horizon) is solved in the leg's guidance frame
// from the command's state, with x_f free <= x + R (Eq. 81), and becomes the command. The base
// waypoint planner flies until the first contour is seen, when no plan covers the time (a failed
// solve past the end of the last plan), and the final approach once less than the horizon's lower
// bound is left of the leg (§3.1: it hands back to the base planner).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "guidance/intoptoa/modes/base_legs.h"
#include "guidance/intoptoa/modes/flight_mode.h"
#include "guidance/studies/terrain.h"

namespace ofn::intoptoa::modes {

/// States of the mode (log column `mode_state`).
enum class TfState : int { kBase = 0, kFollow = 1, kApproach = 2 };

class TerrainMode final : public FlightMode {
 public:
  TerrainMode(const TerrainParams& p, const Mission& m, const ofn_guidance_host* host);
  int step(const ofn_guidance_inputs& in, const core::NavState& nav,
           const perception::Perception& perception) override;
  core::CommandSample sample(double t) const override;
  const std::vector<std::string>& columns() const override { return columns_; }
  void values(double* out) const override;
  nlohmann::json summary() override;
  const std::string& error() const override { return error_; }

 private:
  struct Plan {
    double t0 = 0.0;  ///< plan time origin [s]
    studies::TfHorizon h;
    std::shared_ptr<studies::MonotoneCubic> contour;  ///< kept alive with the plan
    GuidanceFrame frame;
  };
  void event(const nlohmann::json& j) const;
  void set_state(TfState s, double t);
  void reset_map();
  void add_points(const ofn_guidance_inputs& in, const core::NavState& nav);
  std::shared_ptr<studies::MonotoneCubic> contour(double x) const;
  bool covered(double t) const;
  void replan(double t);

  TerrainParams p_;
  Mission m_;
  const ofn_guidance_host* host_;
  BaseLegs base_;
  TfState state_ = TfState::kBase;
  std::unique_ptr<intoptoa::IpoptSolver> solver_;
  GuidanceFrame frame_;  ///< the leg the map is built in
  std::size_t map_leg_ = static_cast<std::size_t>(-1);
  double map_x0_ = 0.0;
  std::vector<double> map_;  ///< highest return per bin (NaN: not seen)
  bool seen_ = false;        ///< a return in the corridor ahead on this leg
  std::vector<Plan> plans_;  ///< the active plan is the last one
  double next_replan_ = -1e9;
  int solves_ = 0, failures_ = 0, fallbacks_ = 0;
  std::vector<double> solve_s_, x_f_rel_;
  std::vector<nlohmann::json> switches_;
  std::vector<std::array<double, 5>> plan_log_;  ///< plan index, t, x, y, z (world), decimated
  bool arrived_ = false;
  double last_x_f_rel_ = 0.0;
  std::vector<std::string> columns_;
  std::string error_;
};

}  // namespace ofn::intoptoa::modes
