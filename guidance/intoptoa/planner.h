// One INTOPTOA receding-horizon planner (thesis §5.2–5.6): at every guidance step it solves the
// horizon problem from the current state and the height map, with the leg's guidance frame and
// target from the waypoint manager and the climb-rate limit from the detector. A solve started
// at step k becomes the active trajectory at step k + latency_steps (modelled latency, so runs
// are deterministic); while a solve is pending no new one starts. A failed solve keeps the
// previous trajectory; when the vehicle runs out of a valid trajectory a fallback takes over
// (decelerate to hover, climb if the map says the clearance is violated) and an event is logged.
//
// Execution (§5.6): async (default: the previous trajectory is flown while a solve is pending)
// or blocking (the command is frozen while a solve is pending, Fig. 63); both deterministic.
// With `threaded` (real time) each solve runs in its own thread instead (not deterministic).
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/types.h"
#include "guidance/intoptoa/climb_limit.h"
#include "guidance/intoptoa/height_map.h"
#include "guidance/intoptoa/horizon_problem.h"
#include "guidance/intoptoa/ipopt/ipopt_solver.h"
#include "guidance/intoptoa/trajectory.h"
#include "guidance/intoptoa/waypoints.h"
#include "guidance/sqp/sqp_solver.h"

namespace ofn::core {
class Section;
}

namespace ofn::intoptoa {

/// Which initial guess a solve starts from (`initial_guess`). Each selection is an order of
/// guess sources; a source that cannot make a guess (no global path covering the horizon, no
/// previous trajectory) is skipped, and a failed solve is retried once (retry_cold) from the
/// next source in the order.
enum class GuessKind {
  kPath,      ///< global path, shifted previous solution, lifted (default; thesis §5.3, §7.2)
  kShifted,   ///< shifted previous solution, global path, lifted
  kStraight,  ///< a straight level line only (a cold start, no retry)
  kLifted,    ///< the straight line lifted over the map, then the global path
};

/// The source an initial guess came from (GuessSource names: path, shifted, lifted, straight).
enum class GuessSource { kPath = 0, kShifted = 1, kLifted = 2, kStraight = 3 };
inline constexpr int kGuessSources = 4;
const char* to_string(GuessSource g);

/// Which solver runs the horizon solves (`solver.backend`).
enum class SolverBackend {
  kIpopt,  ///< Ipopt 3.11 + MUMPS (ipopt/ipopt_solver.h); its calls take a process-wide lock
  kSqp,    ///< the dense SQP (guidance/sqp/sqp_solver.h); no lock
};

/// Name of a backend ("ipopt", "sqp").
const char* to_string(SolverBackend b);

/// The SQP's result as the planner's SolveResult (solved -> kSolved, max_iterations ->
/// kMaxIterations, infeasible, invalid_number; line-search and QP failures -> kFailed).
SolveResult to_solve_result(sqp::SqpResult r);

/// Constant parameters of the planner.
struct PlannerParams {
  HorizonParams horizon;
  SolverOptions solver;  ///< Ipopt's options (used with backend ipopt)
  SolverBackend backend = SolverBackend::kIpopt;
  sqp::SqpOptions sqp;  ///< the SQP's options (used with backend sqp)
  /// SQP: start each solve from the multipliers and active set of the last converged solve
  /// (the rows keep their meaning from one horizon step to the next).
  bool sqp_warm_start = true;
  /// Folder to write every solve's problem into (problem_record.h); empty: none. Read by the
  /// plug-in, which names the files after the run folder (Planner::record_problems_to).
  std::string record_problems;
  WaypointParams waypoints;
  ClimbLimitParams climb;
  int latency_steps = 1;  ///< a solve started at step k is active from step k + latency
  /// Latency that follows the solve's cost (deterministic): a solve of n iterations (both
  /// attempts) is active max(latency_steps, ceil(n * latency_per_iteration / period)) steps
  /// after its start; 0: latency_steps only. [s per iteration]
  double latency_per_iteration = 0.0;
  /// The guidance period [s] (the host's, not a key); used by latency_per_iteration.
  double period_s = 0.1;
  /// V_tL of Eq. 86 [m/s] ("to prevent an unnecessary decrease of flight speed"): the total
  /// speed lower bound of each solve, from the first node the vehicle can reach it at
  /// (|v0| + a t) on; released when the horizon ends at rest (a stop or the goal) and on the
  /// retry after a failed solve. 0: off.
  double travel_speed_min = 0.0;
  /// Start each solve from the active command trajectory's state at the solve's time instead of
  /// the navigation state, while the vehicle is within `command_reset_distance` of it (the
  /// vehicle's tracking lag then does not restart with every solve; at 5-10 Hz replanning from
  /// the nav state keeps resetting the controller's position error and the vehicle never
  /// reaches its speed). false: always the navigation state.
  bool start_from_command = false;
  double command_reset_distance = 3.0;  ///< [m]
  /// Blocking execution (thesis §5.6, Fig. 63): while a solve is pending the command is frozen
  /// at its value when the solve started (the single-threaded onboard software, whose guidance
  /// loop stops while it solves); false: the previous trajectory keeps being flown (async).
  bool blocking = false;
  /// Real time (thesis §5.6, with `--realtime`): each solve runs in its own thread while the
  /// loop keeps flying the previous trajectory; its result is active at the first step after
  /// it finished (wall-clock dependent, so not deterministic). latency_steps is then unused.
  bool threaded = false;
  GuessKind guess = GuessKind::kPath;  ///< the global path first (docs/intoptoa.md)
  bool retry_cold = true;  ///< after a failed solve, retry once from the next guess source
  /// Screen the guesses on the current map before a solve: a guess that passes below the
  /// obstacle surface (a clearance point more than the clearance under its bound) goes after
  /// those that do not, so a global path planned before an obstacle was seen, or a previous
  /// solution into what has since been seen, is not the start of the solve when another source
  /// is clear. The order among clear guesses (or, if none is clear, by the depth they go in)
  /// is the selection's. false: the selection's order as it is.
  bool screen_guesses = true;
  /// Use the final iterate of a solve stopped by max_iter / max_cpu_time if its worst bound
  /// violation is at most this (units of the rows: m, m/s, (m/s)^2, -); < 0: never.
  double accept_feasible_violation = 1e-3;
  /// Speed along the global path for its guess [m/s]; 0: the horizon's cruise speed
  /// min(u_max, speed_max, speed_max_horizontal) (the mission speed).
  double path_speed = 0.0;
  double fallback_decel = 1.0;       ///< horizontal deceleration of the fallback [m/s^2]
  double fallback_climb_rate = 1.0;  ///< climb rate of the fallback when too low [m/s]
  double min_remaining = 0.5;        ///< the trajectory is "run out" this long before its end [s]
  /// Fall back when the active trajectory was planned more than this long ago (every solve
  /// since has failed) and the current map puts an obstacle on the rest of it: it was planned on
  /// an older map [s]; 0: never.
  double max_plan_age = 2.0;
  /// The mission is finished within waypoints.arrival_radius, and the held last trajectory ends
  /// at rest where the horizon put it: its z is tracked, not fixed, so it may end above or below
  /// the goal (measured: 7.5 ft above on a generated box scene, which then hovered until the
  /// timeout). When it has ended farther than goal_tolerance from the goal, one straight
  /// rest-to-rest move to the goal (rest_to_rest_line) is flown if the map is clear on it.
  bool final_approach = true;
  double goal_tolerance = 1.0;  ///< [m]; the plugin sets the mission's arrival tolerance
};

/// Reads PlannerParams with its sub-sections `horizon`, `solver`, `waypoints`, `climb_limit`;
/// the caller calls finish() on `s`. Throws core::ConfigError.
PlannerParams parse_planner_params(core::Section& s);
/// Reads SolverOptions from a section (keys as the field names; hessian: exact|limited-memory).
SolverOptions parse_solver_options(core::Section& s);
/// Reads the SQP's options (guidance.intoptoa.solver.sqp). Throws core::ConfigError.
sqp::SqpOptions parse_sqp_options(core::Section& s);

/// Something the planner did that belongs in the event log.
struct PlannerEvent {
  core::Tick tick = 0;
  std::string kind;  ///< "solve_failed", "fallback", "fallback_end", "leg_switch", "climb_limit",
                     ///< "final_approach", "final_approach_failed"
  std::string detail;
};

/// Solver statistics over a run (times are thread CPU time, for statistics only).
struct SolverStats {
  int solves = 0;
  int failures = 0;
  int accepted_unconverged = 0;  ///< solves stopped early whose feasible iterate was used
  double median_ms = 0.0, p95_ms = 0.0, max_ms = 0.0;
  double mean_iterations = 0.0;
  double ms_per_iteration = 0.0;
  /// Accepted solves (those that became the command or were to) by the guess source of the
  /// attempt that was accepted (index: GuessSource).
  int accepted_by_guess[kGuessSources] = {0, 0, 0, 0};
  int retries = 0;  ///< second attempts after a failed first one
  /// Solves whose first guess was not the selection's first source because that one went
  /// under the obstacle surface (screen_guesses).
  int guesses_screened = 0;
};

/// The fallback manoeuvre: horizontal deceleration to hover along the current velocity, and a
/// climb at a fixed rate to `z_target` (or holding height), from state (p0, v0) at t0.
struct FallbackPlan {
  double t0 = 0.0;
  Eigen::Vector3d p0_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v0_W = Eigen::Vector3d::Zero();
  double decel = 1.0;       ///< [m/s^2]
  double z_target = 0.0;    ///< [m]
  double climb_rate = 1.0;  ///< [m/s]
  double yaw = 0.0;         ///< held heading [rad]
  /// Closed-form command at time t [s].
  core::CommandSample sample(double t_s) const;
};

/// The planner's mutable state. Not thread-safe.
class Planner {
 public:
  /// Throws core::ConfigError on inconsistent params or waypoints.
  Planner(const PlannerParams& params, std::vector<Eigen::Vector3d> waypoints_W);
  /// Waits for a solve still running in its thread (threaded mode).
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// Threaded mode: a solve is running (its result is taken by the next step() once this is
  /// false); the HeightMap given to the step that started it must stay valid and unchanged
  /// until then.
  bool solving() const {
    return in_flight_ && future_.wait_for(std::chrono::seconds(0)) != std::future_status::ready;
  }
  bool params_threaded() const { return params_.threaded; }
  SolverBackend params_backend() const { return params_.backend; }
  /// Threaded mode: blocks until a running solve has finished (its result is still taken by
  /// the next step()). Call before destroying the map the solve reads.
  void wait_idle() const {
    if (in_flight_) future_.wait();
  }

  /// One guidance step at `tick` (time t_s): promotes a pending solution whose latency has
  /// elapsed, updates the leg, and starts a new solve (if none is pending) from `nav` over `map`.
  /// `global_path_W` (may be empty) is used as a guess; `detected_obstacle_range` (< 0: none)
  /// sets the terminal x (Eq. 87).
  void step(core::Tick tick, double t_s, const core::NavState& nav, const HeightMap* map,
            const std::vector<Eigen::Vector3d>& global_path_W, double detected_obstacle_range);

  /// Updates the climb-rate limit detector (call every control step with the command in force).
  void update_climb_limit(double dt, const core::CommandSample& cmd, const core::NavState& nav);

  /// The command at time t_s: from the active trajectory, else from the fallback.
  core::CommandSample command(double t_s) const;

  bool in_fallback() const { return fallback_.has_value(); }
  const Trajectory& active() const { return active_; }
  const WaypointManager& waypoints() const { return waypoints_; }
  double climb_limit() const { return climb_.limit(); }
  /// An external cap on the climb-rate limit (e.g. the host's estimate) [m/s]; <= 0: none.
  void set_climb_limit_cap(double cap) { climb_cap_ = cap; }
  /// The run's control period [s]: the climb-limit detector's reference-model step when its
  /// `step` is 0 (0: one step per guidance period).
  void set_control_period(double h) { control_period_ = h; }
  const std::vector<PlannerEvent>& events() const { return events_; }
  SolverStats stats() const;
  /// The last solve's result (status, iterations, ...).
  const SolveResult& last_result() const { return last_; }
  /// Accepted solves: how many trajectories have become active (the command) so far, and of the
  /// active one its solve number (0-based, counting every solve run, failed ones too; -1 before
  /// the first) and solver status (an unconverged iterate accepted by
  /// accept_feasible_violation keeps its max_iterations / max_cpu_time status).
  long long activations() const { return activations_; }
  int active_solve_index() const { return active_index_; }
  SolveStatus active_status() const { return active_status_; }
  /// The input of the last solve (for feasibility checks and logs).
  const HorizonInput& last_input() const { return problem_.input(); }
  /// Records every following solve's problem into `dir` as TAG_sNNNNN.json (problem_record.h).
  /// Files that exist are never overwritten (counted in problems_skipped()).
  void record_problems_to(const std::string& dir, const std::string& tag);
  int problems_recorded() const;
  int problems_skipped() const;

 private:
  void start_fallback(core::Tick tick, double t_s, const core::NavState& nav, const HeightMap* map,
                      const std::string& why);
  struct SolveJob {  // what a solve needs when its result is taken
    core::Tick tick = 0;
    double t_s = 0.0;
    bool rest = false;
    core::CommandSample at_start;
  };
  struct SolveOutcome {
    SolveResult res;
    double cpu_s = 0.0;
    int iterations = 0;
    GuessSource source = GuessSource::kStraight;  ///< of the attempt whose result is kept
    bool retried = false;
  };
  /// How far a guess goes under its clearance bounds on the current map: the largest (bound -
  /// clearance) over the clearance points [m]; -inf without a map or clearance rows.
  double clearance_deficit(const std::vector<double>& x) const;
  /// A guess for the current input from `src` (empty if that source has none).
  std::vector<double> make_guess(GuessSource src, double t_s,
                                 const std::vector<Eigen::Vector3d>& path) const;
  /// Finished, or near a stop, with the active trajectory ending at rest there: it is held (no
  /// new solve, no fallback when it runs out).
  /// Whether the active trajectory from t_s on passes below the map's height.
  bool runs_into_map(double t_s, const HeightMap* map) const;
  static bool runs_into_map(const Trajectory& traj, double t_s, const HeightMap* map);
  /// The final approach (PlannerParams::final_approach), once, after the held trajectory ends.
  void maybe_final_approach(core::Tick tick, double t_s, const HeightMap* map);
  bool holding_at_rest(const Eigen::Vector3d& p_W) const;
  /// The solve (and a retry from `retry` after a failed first attempt, if given); touches only
  /// problem_, solver_.
  SolveOutcome run_solve(std::vector<double> x0, GuessSource first, std::vector<double> retry,
                         GuessSource second);
  /// One solve by the selected backend; `warm_duals`: the SQP may use sqp_warm_.
  SolveResult solve_once(const std::vector<double>& x0, bool warm_duals);
  void finish_solve(const SolveJob& job, SolveOutcome o, core::Tick now);
  /// The pending trajectory becomes the active one (ends a fallback).
  void promote(core::Tick now);

  PlannerParams params_;
  HorizonProblem problem_;
  std::unique_ptr<IpoptSolver> ipopt_;   ///< backend ipopt
  std::unique_ptr<sqp::SqpSolver> sqp_;  ///< backend sqp
  sqp::SqpWarmStart sqp_warm_;           ///< multipliers / active set of the last SQP success
  bool has_sqp_warm_ = false;
  std::unique_ptr<class ProblemRecorder> recorder_;
  WaypointManager waypoints_;
  ClimbLimitDetector climb_;
  Trajectory active_;
  Trajectory pending_;
  core::Tick pending_tick_ = 0;
  int pending_latency_ = 1;  ///< steps after pending_tick_ at which the pending one is active
  bool has_pending_ = false;
  bool pending_rest_ = false;  ///< the pending trajectory ends at rest on the last waypoint
  bool active_rest_ = false;   ///< the active one does
  int pending_index_ = -1, active_index_ = -1;  ///< solve numbers (active_solve_index())
  SolveStatus pending_status_ = SolveStatus::kFailed, active_status_ = SolveStatus::kFailed;
  long long activations_ = 0;
  double pending_planned_t_ = 0.0, active_planned_t_ = 0.0;  ///< when their solves started [s]
  std::optional<FallbackPlan> fallback_;
  core::CommandSample frozen_;  ///< blocking: the command while a solve is pending
  bool in_flight_ = false;      ///< threaded: a solve is running
  SolveJob job_;
  std::future<SolveOutcome> future_;
  SolveResult last_;
  std::vector<double> solve_ms_;
  std::vector<int> solve_iterations_;
  int failures_ = 0;
  int accepted_unconverged_ = 0;
  int accepted_by_guess_[kGuessSources] = {0, 0, 0, 0};
  int retries_ = 0;
  int guesses_screened_ = 0;
  double climb_cap_ = 0.0;
  double control_period_ = 0.0;
  bool climb_started_ = false;
  bool approach_tried_ = false;
  std::vector<PlannerEvent> events_;
  bool climb_lowered_logged_ = false;
};

}  // namespace ofn::intoptoa
