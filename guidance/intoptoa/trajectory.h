// The command trajectory of INTOPTOA: a solved horizon (B-spline coefficients + t_f in a guidance
// frame) that the controller samples at any time, in the world frame; an independent
// feasibility check of it; and initial guesses derived from a previous trajectory or a path.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/types.h"
#include "guidance/intoptoa/bspline.h"
#include "guidance/intoptoa/guidance_frame.h"
#include "guidance/intoptoa/horizon_problem.h"

namespace ofn::intoptoa {

/// How the trajectory commands heading.
struct YawPolicy {
  bool along_velocity = true;  ///< yaw = horizontal velocity direction (else hold `hold_yaw`)
  double hold_yaw = 0.0;       ///< [rad], also used below `min_speed`
  double min_speed = 1.0;      ///< horizontal speed below which the yaw is held [m/s]
};

/// One sample of the trajectory, world frame, SI.
struct TrajectorySample {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();      ///< planned acceleration a (Eq. 70)
  Eigen::Vector3d a_cmd_W = Eigen::Vector3d::Zero();  ///< commanded a_c = a + tau da/dt (Eq. 71)
  Eigen::Vector3d jerk_W = Eigen::Vector3d::Zero();
  double yaw = 0.0;         ///< [rad]
  double yaw_rate = 0.0;    ///< [rad/s]
  bool in_horizon = false;  ///< false before the start or after t_end (extrapolated)
  /// As the controller's command (valid = in_horizon).
  core::CommandSample to_command() const;
};

/// An immutable solved trajectory; an empty one (default) is not valid().
class Trajectory {
 public:
  Trajectory() = default;
  /// `x` = [c_x, c_y, c_z, t_f] for `spline`, in `frame`, starting at absolute time t_start_s.
  Trajectory(const BSplineSpec& spline, std::vector<double> x, const GuidanceFrame& frame,
             double t_start_s, const Eigen::Vector3d& lag_tau, const YawPolicy& yaw = {});

  bool valid() const { return !x_.empty(); }
  double t_start() const { return t_start_; }
  double duration() const { return valid() ? x_.back() : 0.0; }
  double t_end() const { return t_start_ + duration(); }
  const GuidanceFrame& frame() const { return frame_; }
  const std::vector<double>& variables() const { return x_; }
  const BSpline& spline() const { return spline_; }

  /// Sample at absolute time t [s]. Before the start: the start state. After t_end: constant
  /// velocity from the end state with zero acceleration (in_horizon = false).
  TrajectorySample sample(double t_s) const;
  /// Guidance-frame position and derivatives 0..3 at time since start t in [0, duration()].
  void sample_guidance(double t, Eigen::Vector3d* p, Eigen::Vector3d* v, Eigen::Vector3d* a,
                       Eigen::Vector3d* j) const;

 private:
  BSpline spline_;
  std::vector<double> x_;
  GuidanceFrame frame_;
  double t_start_ = 0.0;
  Eigen::Vector3d lag_tau_ = Eigen::Vector3d::Zero();
  YawPolicy yaw_;
};

/// The trajectory of a horizon solution `x` of `prob` (its current input), starting at t_start_s.
Trajectory make_trajectory(const HorizonProblem& prob, const std::vector<double>& x,
                           double t_start_s, const YawPolicy& yaw = {});

/// A straight rest-to-rest move from p0_W to p1_W in `frame`: the coefficients of each axis are
/// p0 + (p1 - p0) sigma_i with sigma_i = 0 for the first three, 1 for the last three and a linear
/// ramp between (so velocity and acceleration are zero at both ends and the curve is monotone
/// along the line), and the shortest duration (>= t_min) at which the move holds P's speed
/// bounds (u, v, w and the total speed, guidance frame; a bound that forbids the direction, as
/// u_min = 0 going back, takes the other side's magnitude) and its acceleration ellipsoid, measured
/// on 400 samples of the profile. Invalid (default Trajectory) if the spline has fewer than 6
/// coefficients or the points are equal.
Trajectory rest_to_rest_line(const HorizonParams& P, const GuidanceFrame& frame,
                             const Eigen::Vector3d& p0_W, const Eigen::Vector3d& p1_W,
                             double t_start_s, double t_min, const YawPolicy& yaw);

/// Worst constraint violations of a trajectory, re-evaluated on a fine time grid from the
/// trajectory's own world-frame samples (independent of the solver and the collocation).
/// Every field is >= 0; 0 means satisfied.
struct FeasibilityReport {
  double clearance_m = 0.0;   ///< clearance - (z - h(x, y)) [m]
  double velocity_mps = 0.0;  ///< worst component bound excess (guidance frame) [m/s]
  double speed_mps = 0.0;     ///< worst total speed bound excess [m/s]
  double accel_ratio = 0.0;   ///< sqrt(ellipsoid) - 1 for a (and a_c if limited) [-]
  double initial = 0.0;       ///< max |p - p0| [m], |v - v0| [m/s], |a - a0| [m/s^2] at start
  double terminal = 0.0;      ///< |x_f - x(t_f)| [m], |w(t_f)| [m/s], |a(t_f)| [m/s^2]
  double worst_time_s = 0.0;  ///< time since start of the worst path violation
  std::string worst;          ///< name of the worst path violation ("clearance", ...)
  int samples = 0;
  /// True if all violations are within the given tolerances.
  bool ok(double clearance_tol_m, double rate_tol, double accel_tol, double bc_tol) const;
};

/// Checks `traj` against the constraints of `params` with the per-solve data `in` on
/// `samples` + 1 uniform times over [0, duration()].
FeasibilityReport check_feasibility(const Trajectory& traj, const HorizonParams& params,
                                    const HorizonInput& in, int samples = 600);

/// A warm start from a previous trajectory shifted to `t_now_s`: the previous trajectory sampled
/// over [t_now, t_now + previous duration] (extrapolated at constant velocity past its end),
/// expressed in the guidance frame of `prob`'s current input and fitted.
std::vector<double> shifted_guess(const HorizonProblem& prob, const Trajectory& previous,
                                  double t_now_s);

/// The global path as the initial guess (thesis §5.3, §7.2), time-parametrised: from the current
/// position along the path's points ahead of it, cut where it reaches x_final (guidance frame),
/// flown from the current speed along the path at `speed` [m/s] (<= 0: the horizon's cruise
/// speed min(u_max, speed_max, speed_max_horizontal)), each segment no faster than its climb or
/// descent allows at the rate limits, accelerating and (with terminal_rest) braking to rest at
/// the horizontal acceleration limit. Empty if the path is empty, has no point ahead, or never
/// reaches x_final.
std::vector<double> timed_path_guess(const HorizonProblem& prob,
                                     const std::vector<Eigen::Vector3d>& path_W, double speed);

/// The straight guess lifted over the map: the level line of straight_guess() with every sample
/// raised to the height surface + clearance + `margin` [m] beneath it, the climb started early
/// enough for the climb-rate limit and the descent after it at the descent limit. Equals
/// straight_guess() without a map or where the line is clear.
std::vector<double> lifted_guess(const HorizonProblem& prob, double margin = 0.5);

}  // namespace ofn::intoptoa
