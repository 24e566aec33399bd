// Mode time_optimal (thesis §3.2, §3.2.5, §3.1): the base waypoint planner flies the legs; the
// first time an obstacle is known within range ahead (a virtual one inside its detection range,
// Fig. 20, or a LIDAR cuboid), the one-shot problem of Eq. 68-76 to its safe waypoint (Eq. 74) is
// solved from the base command (Eq. 72: level, x free in front when the command is level at
// cruise, else the command's state), in the direction of the shorter t_f (Fig. 11). The command
// then is: the level cruise up to the optimal start x, the optimal trajectory, a level pass at the
// safe height (or side) until the obstacle's far face + pass_margin, and the base planner again
// from there (a new leg from the command's position at its speed).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "guidance/intoptoa/climb_limit.h"
#include "guidance/intoptoa/modes/base_legs.h"
#include "guidance/intoptoa/modes/flight_mode.h"

namespace ofn::intoptoa::modes {

/// States of the mode (log column `mode_state`).
enum class ToState : int { kBase = 0, kCruise = 1, kManeuver = 2, kPass = 3 };

class TimeOptimalMode final : public FlightMode {
 public:
  TimeOptimalMode(const TimeOptimalParams& p, const Mission& m, const ofn_guidance_host* host);
  int step(const ofn_guidance_inputs& in, const core::NavState& nav,
           const perception::Perception& perception) override;
  core::CommandSample sample(double t) const override;
  const std::vector<std::string>& columns() const override { return columns_; }
  void values(double* out) const override;
  nlohmann::json summary() override;
  const std::string& error() const override { return error_; }

 private:
  /// An obstacle in the leg's guidance frame.
  struct BoxG {
    double x0 = 0, x1 = 0, y0 = 0, y1 = 0, top = 0;
    int index = -1;  ///< virtual obstacle index or cuboid id
  };
  struct Avoidance {
    double t_detect = 0.0, t_start = 0.0;  ///< [s]
    double x_cmd = 0.0;                    ///< command's x at detection (G) [m]
    double u0 = 0.0;                       ///< cruise speed before the maneuver [m/s]
    bool free_start = true;
    std::string direction;
    studies::TimeOptimalNlp nlp;
    studies::Solution sol;
    studies::Solution other;  ///< the other direction (auto), for the report
    BoxG box;
    GuidanceFrame frame;
    std::array<double, 3> safe_G{};
    double x_pass = 0.0;  ///< pass ends at this x (G)
    double w_max = 0.0;   ///< w_U of the solve [m/s]
    bool replan = false;  ///< solved again from the command's state (detector)
  };
  void event(const nlohmann::json& j) const;
  void set_state(ToState s, double t);
  std::optional<BoxG> detect(const core::NavState& nav, const perception::Perception& per);
  /// `w_max`: the climb-rate limit w_U of the solve [m/s]; `replan`: solved again from the
  /// command's state during an avoidance (detector), vertical only.
  bool plan(const BoxG& b, double t, const core::CommandSample& cmd, double w_max,
            bool replan = false);
  /// The climb-rate limit detector over the last guidance period (thesis Fig. 44).
  void update_climb_limit(double t, const core::NavState& nav);
  /// The avoidance command (cruise, maneuver, pass) at t in G: the 9 kinematic quantities.
  std::array<double, 9> avoid_G(double t) const;

  TimeOptimalParams p_;
  Mission m_;
  const ofn_guidance_host* host_;
  BaseLegs base_;
  ToState state_ = ToState::kBase;
  std::vector<bool> handled_;  ///< virtual obstacles already avoided (or failed)
  std::vector<int> handled_cuboids_;
  std::vector<Avoidance> avoidances_;
  std::vector<nlohmann::json> switches_, failures_;
  double last_attempt_t_ = -1e9;
  int solves_ = 0;
  ClimbLimitDetector climb_;
  bool climb_started_ = false;
  double t_prev_ = 0.0;
  double last_replan_t_ = -1e9;
  int replans_ = 0;
  double climb_min_ = 0.0;
  bool arrived_ = false;
  std::vector<std::string> columns_;
  std::string error_;
};

}  // namespace ofn::intoptoa::modes
