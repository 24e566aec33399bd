// High-resolution references for the time-optimal climb of Fig. 12, built independently of the
// B-spline transcriptions (guidance/studies/ocp.h) so they can check them:
//   lag_climb_shooting      the optimum of the lagged model (Eq. 71, Eq. 75 on the command
//                           a_c) by shooting on its switching times: the command is bang-bang
//                           (+A, -A, coast at the climb limit, -A, +A), each arc integrated in
//                           closed form; the switching times solve the arcs' end conditions
//   climb_collocation       a fine trapezoidal direct collocation of the same 1-D problem (or of
//                           the zero-lag one) on a uniform grid with a free step, solved by Ipopt:
//                           no assumption on the switching structure
// The climb is vertical and rest to rest (w = a = 0 at both ends): with the initial x free
// (Eq. 72) and the horizontal speed at its bound, the 3-D problem of Fig. 12 reduces to it.
// SI units.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "guidance/intoptoa/ipopt/ipopt_solver.h"

namespace ofn::studies {

/// A rest-to-rest vertical climb: dz > 0 with |a_c| <= accel (and |a| <= accel), w in
/// [-w_max, w_max], lag time constant tau >= 0 (0: no lag, a is the control).
struct ClimbProblem {
  double dz = 0.0;     ///< [m]
  double accel = 0.0;  ///< A [m/s^2]
  double w_max = 0.0;  ///< climb-rate limit [m/s]
  double tau = 0.0;    ///< Eq. 71 time constant [s]
};

/// Result of the shooting reference.
struct ShootingResult {
  bool ok = false;
  std::string detail;            ///< why not ok
  double t_f = 0.0;              ///< [s]
  std::array<double, 5> arcs{};  ///< durations of +A, -A, coast, -A, +A [s]
  double end_residual = 0.0;     ///< max |w|, |a| (scaled by w_max, A) and |z - dz| / dz at t_f
};

/// The lagged optimum by shooting on the switching times. Requires tau > 0 and a climb long
/// enough to reach w_max (a coast arc); otherwise ok = false with the reason.
ShootingResult lag_climb_shooting(const ClimbProblem& c);

/// Result of the fine collocation.
struct CollocationResult {
  bool ok = false;
  std::string status;
  int intervals = 0;
  double t_f = 0.0;  ///< [s]
  double cpu_s = 0.0;
  int iterations = 0;
};

/// Trapezoidal direct collocation with `intervals` equal steps h (free), states z, w, a and the
/// command a_c at the nodes (tau > 0), or z, w and the control a (tau = 0).
CollocationResult climb_collocation(const ClimbProblem& c, int intervals,
                                    const intoptoa::SolverOptions& opt);

/// The NLP climb_collocation solves (for the derivative checks of tests/nlp_check.h), and the
/// start point it solves from.
std::unique_ptr<intoptoa::SparseNlp> climb_collocation_nlp(const ClimbProblem& c, int intervals);
std::vector<double> climb_collocation_start(const ClimbProblem& c, int intervals);

}  // namespace ofn::studies
