// The preliminary studies of the thesis's chapter 3 as guidance modes on the B-spline/Ipopt
// machinery (guidance/studies/ocp.h, guidance/intoptoa/ipopt):
//   time_optimal      one cuboid through a safe waypoint, free initial x (Eq. 68-76), and the
//                     choice of the avoidance direction by the shorter t_f (Fig. 11)
//   multi_obstacle    further obstacles as p-norm path constraints (Eq. 77)
//   manifold          terminal manifold(s) from discrete points, cubic-spline interpolated
//                     (Eq. 78); several layers detected one after another or at once
//   terrain_following receding-horizon vertical avoidance over a sensed contour (Eq. 79-82)
// Each is described by a scenario file (scenes/studies/study_*.yaml, docs/studies.md) and
// run by run_study_file(), which writes result.json and trajectory CSVs. SI throughout.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "guidance/intoptoa/bspline.h"
#include "guidance/intoptoa/ipopt/ipopt_solver.h"
#include "guidance/studies/ocp.h"
#include "guidance/studies/spline1d.h"

namespace ofn::studies {

/// Path limits, Eq. 75-76 (and the command acceleration of Eq. 71 if limit_command_accel).
struct Limits {
  std::array<double, 3> accel_max{2.942, 2.942, 4.903};  ///< Table 1: 0.3 g, 0.3 g, 0.5 g
  double u_max = 12.192;                                 ///< u in [0, u_max]
  double v_min = 0.0, v_max = 0.0;                       ///< pure vertical: v = 0
  double w_min = -9.144, w_max = 9.144;                  ///< climb limit w_U (30 ft/s)
  double speed_max = 0.0;                                ///< total speed bound (0: none)
  double lag_tau = 0.0;                                  ///< Eq. 71 time constant [s]
  bool limit_command_accel = false;  ///< also bound a_c = a + tau da/dt by Eq. 75
};

/// How a time-optimal problem is transcribed into an NLP.
enum class Transcription {
  /// Default: each segment (one end condition) is split into `phases` sub-phases with free
  /// durations, joined in position and velocity only (and in acceleration when the lag of
  /// Eq. 71 makes it a state, i.e. limit_command_accel with lag_tau > 0). The acceleration may
  /// then jump at the phase boundaries, so a bang-coast-bang optimum is represented exactly.
  kPhases,
  /// The thesis's basis (§3.2.1): one B-spline per segment (`spline`, `nodes`), C^(s-1)
  /// everywhere, all nine kinematic quantities continuous between segments.
  kThesisBasis,
};

/// Name of a transcription as in the scenario files ("phases", "thesis_basis").
const char* to_string(Transcription t);

struct Discretisation {
  Transcription transcription = Transcription::kPhases;
  intoptoa::BSplineSpec spline{};  ///< thesis basis: k 6, s 4, l 5
  int nodes = 30;                  ///< thesis basis: collocation nodes per segment
  /// Phases per segment (kPhases); 0 = auto: 3 (accelerate, coast, decelerate) without lag,
  /// 9 when Eq. 75 bounds the command of the lagged model (+A in three phases, -A, coast, -A in
  /// three, +A: the long arcs' fast exponential start gets short phases).
  int phases = 0;
  /// B-spline of each phase (kPhases); intervals 0 = auto: 1 (a quintic, which holds the
  /// constant-acceleration arcs exactly), 2 with a lagged command (exponential arcs).
  intoptoa::BSplineSpec phase_spline{6, 4, 0};
  /// Collocation nodes per phase; 0 = auto: 2 (the ends) when every row is on the control
  /// points, else floor(40 / phases).
  int phase_nodes = 0;
  double phase_t_min = 0.01;  ///< lower bound of a phase's duration [s]
};

/// The number of phases per segment `d` gives for limits `lim` (resolves auto).
int phases_per_segment(const Discretisation& d, const Limits& lim);
/// The number of collocation nodes per phase `d` gives for limits `lim`, with or without
/// obstacle rows (resolves auto).
int nodes_per_phase(const Discretisation& d, const Limits& lim, bool obstacles);
/// The B-spline of a phase `d` gives for limits `lim` (resolves auto).
intoptoa::BSplineSpec phase_spline(const Discretisation& d, const Limits& lim);

/// Level, non-accelerating start (Eq. 72) with the initial x free in [x_min, x_max].
struct FreeStart {
  double x_min = -1e4, x_max = 1e4;
  double y = 0.0, z = 0.0, speed = 0.0;
  bool x_free = true;  ///< false: x fixed at x_min
};

/// A p-norm obstacle (Eq. 77): centre (x_c, y_c), semi-axes a, b, c including clearance.
struct PNormObstacle {
  double x = 0, y = 0, a = 1, b = 1, c = 1;
};

/// Terminal manifold layer (Eq. 78): at x, height M(y) through the discrete points.
struct ManifoldLayer {
  double x = 0;
  CubicSpline shape;
};

/// One solved trajectory (all phases), sampled.
struct Solution {
  bool ok = false;
  std::string status;
  int iterations = 0;           ///< Ipopt iterations (all attempts)
  double cpu_s = 0.0;           ///< solve CPU time (all attempts) [s]
  int attempts = 1;             ///< 2: the first solve failed and was retried (solve_time_optimal)
  double t_f = 0.0;             ///< total duration (sum of the phases)
  std::vector<double> phase_t;  ///< duration of each phase
  int nodes = 0;                ///< collocation nodes in all phases
  int hull_points = 0;         ///< control points carrying rows (velocity and acceleration, phases)
  int variables = 0;           ///< NLP variables
  double max_violation = 0.0;  ///< worst row violation at the nodes
  std::vector<std::array<double, 14>> samples;  ///< t, then the 13 quantities (q[12] = phase T)
  std::vector<double> x;                        ///< the NLP's final iterate (empty if none)
};

/// Minimum rest-to-rest time to climb dz with |a| <= a_up (accelerating) / a_down
/// (decelerating) and w <= w_max: the zero-lag, vertical-limits-only optimum (bang-coast-bang).
double bang_coast_bang_time(double dz, double a_up, double a_down, double w_max);

/// Builds and solves a time-optimal problem with K phases: phase k ends at `ends[k]`. An end is
/// either a safe waypoint (x, y, z fixed; the last end is level and non-accelerating) or a
/// manifold layer (x fixed, z >= M(y)). Obstacles are path rows in every phase.
struct EndCondition {
  double x = 0, y = 0, z = 0;
  const ManifoldLayer* layer = nullptr;  ///< non-null: manifold end instead of (y, z)
  bool level = true;                     ///< v = w = 0, a = 0, u in [0, u_cmd] at the end
};
/// A built time-optimal NLP (phases of segment k are k * phases_per_segment + j) and its start
/// point.
struct TimeOptimalNlp {
  std::unique_ptr<MultiPhaseOcp> ocp;
  std::vector<double> x0;
  int segments = 0;
  int phases_per_segment = 1;
  int nodes_per_phase = 0;
  bool thesis = false;
};
/// Builds the NLP of solve_time_optimal without solving it.
TimeOptimalNlp build_time_optimal(const FreeStart& start, const std::vector<EndCondition>& ends,
                                  const std::vector<PNormObstacle>& obstacles, const Limits& lim,
                                  const Discretisation& disc, double p_norm = 8.0,
                                  double t_guess = 0.0,
                                  const std::array<double, 9>* start_state = nullptr);
/// Solves a built NLP from its start point, or from `x0` if given (one attempt).
Solution solve_built(const TimeOptimalNlp& nlp, const intoptoa::SolverOptions& opt,
                     const std::vector<double>* x0 = nullptr);
/// solve_built with retries on failure, as solve_time_optimal does: bound_push 1e-5, then
/// mu_strategy monotone (`attempts` counts them).
Solution solve_with_retry(const TimeOptimalNlp& nlp, const intoptoa::SolverOptions& opt);
/// The Ipopt options of the chapter-3 problems (the studies' and the flight modes' defaults):
/// tol 1e-8, constraint violation 1e-6, at most 3000 iterations, adaptive mu, and Ipopt's
/// acceptable termination after 15 iterations within acceptable_tol 1e-4 whose constraint
/// violation is within constr_viol_tol (`acceptable_constr_viol_tol`). The lagged problems'
/// dual infeasibility stalls at 1e-5..1e-4 next to their optimum (short phases, large jerk
/// scales), where the restoration phase then fails (measured, docs/studies.md).
intoptoa::SolverOptions chapter3_solver_options();
/// Sets acceptable_constr_viol_tol to o.constr_viol_tol (call after changing it).
void tie_acceptable_violation(intoptoa::SolverOptions& o);
/// The 13 quantities of a solution `x` of `nlp` at time t in [0, t_f] (clamped).
std::array<double, kQ> trajectory_at(const TimeOptimalNlp& nlp, const std::vector<double>& x,
                                     double t);
Solution solve_time_optimal(const FreeStart& start, const std::vector<EndCondition>& ends,
                            const std::vector<PNormObstacle>& obstacles, const Limits& lim,
                            const Discretisation& disc, const intoptoa::SolverOptions& opt,
                            double p_norm = 8.0, double t_guess = 0.0,
                            const std::array<double, 9>* start_state = nullptr);

/// Value of the p-norm function of Eq. 77 at (x, y, z) (>= 0 outside).
double pnorm_value(const PNormObstacle& o, double p, double x, double y, double z);

}  // namespace ofn::studies
