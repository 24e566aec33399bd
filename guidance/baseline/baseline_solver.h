// The offline time-optimal baseline of a scene (reproduction.md §1): obstacles from the scene's
// true objects, several initial guesses (the straight line if it meets no obstacle; global paths
// over the true cuboids, guidance/intoptoa/perception/global_path.h, with every obstacle as it is,
// made tall so the path goes around, or made wide so it goes over, and each tall/wide combination
// for up to `max_combination_obstacles` obstacles), one Ipopt solve of BaselineProblem per guess,
// the fastest feasible kept. A mission with a turn point (case 1) is flown as rest-to-rest legs.
//
// The independent check (check_trajectory) re-samples the returned trajectory on a fine grid
// and tests the limits and the clearance box with SceneWorld::inside_clearance_box: it does not
// use the problem's obstacle model or rows.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/config.h"
#include "guidance/baseline/baseline_problem.h"
#include "guidance/intoptoa/ipopt/ipopt_solver.h"
#include "scenes/scene.h"
#include "scenes/scene_world.h"

namespace ofn::baseline {

/// Tolerances of the independent check.
struct CheckOptions {
  double step = 1e-3;                 ///< sampling step [s]
  double clearance_tolerance = 0.02;  ///< the box may be entered by this much [m] (both axes)
  double limit_tolerance = 1e-3;      ///< relative excess allowed on speeds and acceleration
};

/// Everything the baseline is configured with (one set for all scenes).
struct BaselineSettings {
  Limits limits;            ///< clearances replaced by the scene's benchmark values
  ProblemSettings problem;  ///< transcription
  intoptoa::SolverOptions solver;
  CheckOptions check;
  double corridor = 60.0;             ///< obstacles within this of a leg are modelled [m]
  int max_combination_obstacles = 3;  ///< tall/wide combinations up to this many obstacles
  /// Active set of the clearance rows: a solve carries the rows of the (obstacle, point) pairs
  /// whose clearance measure (1 at the box) was below this at its start or at the end of an
  /// earlier round, and is repeated with the rows added while a left-out pair is below
  /// active_set_resolve_below (then every left-out row holds with a margin: the solution is the
  /// full problem's). 0: every row in one solve.
  double active_set_measure = 2.0;
  /// Legs with fewer clearance rows (obstacles x points) than this are solved with every row:
  /// the active set can steer Ipopt to another local optimum (benchmark case 6: 39.986 s
  /// against 39.826 s with every row; rows far from the path still shape the barrier path), and
  /// small problems do not need it. 1000: legs with 4 or more obstacles (319 points each); the
  /// six benchmark cases have at most 2 (638 rows).
  int active_set_min_rows = 1000;
  int active_set_rounds = 8;  ///< then one solve with every row
  /// A round is repeated only if a left-out pair's measure at its solution is below this (1 =
  /// the box; the left-out pairs between it and active_set_measure are added all the same). At
  /// or above it every left-out row holds with a margin and the solution is the full problem's
  /// as it is. active_set_measure: repeat whenever a pair below the measure was left out.
  double active_set_resolve_below = 1.1;
  /// A repeated round starts from the previous round's solution with Ipopt's mu_init at this
  /// (from the guess if that solve fails); 0: every round from the guess.
  double active_set_warm_mu = 1e-4;
  /// MUMPS's pivot tolerance in the repeated rounds over the active set (the solves from the
  /// guess and the legs solved whole keep Ipopt's default 1e-6). With 1e-6 a warm round on a
  /// forest delayed so many pivots, under Ipopt's Hessian regularisation of up to 1e13, that the
  /// fronts went dense (0.15 s an iteration); Ipopt raises it itself when a factorisation is not
  /// accurate enough. (1e-8 in the solves from the guess too was as fast, but moved some of them
  /// to other local optima: a 16-obstacle scene 40.789 -> 41.536 s.)
  double active_set_mumps_pivtol = 1e-8;
  double output_step = 0.1;  ///< CSV sampling step [s]
  /// Only the guesses with these names (empty: all); for studying one route, not for results.
  std::vector<std::string> guesses;
  BaselineSettings();
};

/// Reads `baseline.*` keys (any subset; units accepted) into settings; calls s.finish().
/// Throws core::ConfigError naming the key.
BaselineSettings parse_baseline_settings(core::Section& s);

/// One rest-to-rest leg of the result.
struct LegTrajectory {
  intoptoa::BSplineSpec spec;
  std::vector<double> cx, cy, cz;
  double duration = 0.0;  ///< T [s]
};

/// State sampled on a trajectory.
struct TrajState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  int leg = 0;
};

/// Legs flown one after the other.
struct BaselineTrajectory {
  std::vector<LegTrajectory> legs;
  double duration() const;
  /// State at t (clamped to [0, duration()]).
  TrajState sample(double t) const;
};

/// One solve from one initial guess.
struct Attempt {
  int leg = 0;
  std::string guess;
  std::string status;  ///< SolveStatus name, or "skipped: ..." for an unusable guess
  int iterations = 0;
  double time_s = 0.0;     ///< T of the final iterate [s]
  double violation = 0.0;  ///< max row/bound violation of the final iterate
  double cpu_s = 0.0;      ///< solver CPU time [s] (statistics only)
  bool feasible = false;   ///< usable status and violation <= solver constr_viol_tol
  int rounds = 1;          ///< solves of the active-set loop
  int clearance_rows = 0;  ///< clearance rows of the last solve (of obstacles x points)
  /// Repeated rounds whose warm start failed (that round was then solved from the guess).
  int warm_failed = 0;
  bool kept = false;
};

/// Result of the independent check.
struct CheckReport {
  bool passed = false;
  int samples = 0;
  double max_speed_horizontal = 0.0;     ///< [m/s]
  double max_speed_vertical = 0.0;       ///< [m/s]
  double max_accel = 0.0;                ///< [m/s^2]
  double time_in_box_s = 0.0;            ///< samples inside the full clearance box x step [s]
  double time_in_tolerance_box_s = 0.0;  ///< inside the box shrunk by the tolerance [s]
  double min_distance = 0.0;             ///< Euclidean distance to the nearest obstacle [m]
  double endpoint_error = 0.0;           ///< |p(0) - start| + |p(T) - goal| [m]
  std::vector<std::string> failures;     ///< what failed, readable
};

/// The baseline of one scene.
struct BaselineResult {
  bool ok = false;      ///< every leg has a feasible solve
  std::string message;  ///< why not, if !ok
  double time_s = 0.0;  ///< sum of the legs' T [s]
  BaselineTrajectory trajectory;
  std::vector<std::string> leg_guess;  ///< the guess of the kept solve of each leg
  std::vector<Attempt> attempts;
  std::vector<Obstacle> obstacles;
  CheckReport check;
  double cpu_s = 0.0;  ///< total solver CPU time [s]
};

/// Obstacles of a scene (non-ground objects): boxes turned about z keep their footprint, vertical
/// cylinders are discs, spheres are discs of their radius over their height, anything else
/// (meshes, tilted shapes) its world bounding box.
std::vector<Obstacle> obstacles_from_scene(const scenes::SceneDesc& scene,
                                           const scenes::SceneWorld& world);

/// Initial guesses of a leg, as named world polylines (deduplicated).
struct Guess {
  std::string name;
  std::vector<Eigen::Vector3d> path_W;
};
std::vector<Guess> make_guesses(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
                                const std::vector<Obstacle>& obstacles,
                                const BaselineSettings& settings, double ground_height);

/// Initial NLP variables from a polyline flown rest to rest (sinusoidal arc-length profile) in
/// T0 = length / speed_h + speed_h / accel.
std::vector<double> guess_variables(const BaselineProblem& prob,
                                    const std::vector<Eigen::Vector3d>& path_W);

/// Solves the scene's benchmark mission. The scene must have a `benchmark` section (else the
/// result is !ok with a message). Deterministic for given settings.
BaselineResult solve_baseline(const scenes::SceneDesc& scene, const BaselineSettings& settings);

/// The independent check: samples `traj` every opt.step from 0 to its end (and at the end).
CheckReport check_trajectory(const scenes::SceneWorld& world, const BaselineTrajectory& traj,
                             const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
                             const Limits& limits, const CheckOptions& opt);

/// CSV of the trajectory sampled every `step` (and at the end); units in the column names.
std::string trajectory_csv(const BaselineTrajectory& traj, double step);

}  // namespace ofn::baseline
