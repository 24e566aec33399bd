#include "vehicle/point_mass.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ofn::vehicle {

using core::Dim;
using core::Range;

PointMassParams parse_point_mass(core::Section& s) {
  PointMassParams p;
  p.tau = s.vec3("tau", p.tau, Dim::kTime, "acceleration lag time constant per axis (Eq. 71)");
  for (int i = 0; i < 3; ++i)
    if (!(p.tau[i] > 0.0)) s.fail("tau", "expected three positive time constants");
  p.max_speed_horizontal = s.number("max_speed_horizontal", p.max_speed_horizontal, Dim::kSpeed,
                                    Range::positive(), "horizontal speed limit");
  p.max_climb_rate =
      s.number("max_climb_rate", p.max_climb_rate, Dim::kSpeed, Range::positive(), "climb limit");
  p.max_descent_rate = s.number("max_descent_rate", p.max_descent_rate, Dim::kSpeed,
                                Range::positive(), "descent limit (positive)");
  p.max_accel = s.number("max_accel", p.max_accel, Dim::kAccel, Range::positive(),
                         "limit on the norm of the commanded acceleration");
  p.max_yaw_rate = s.number("max_yaw_rate", p.max_yaw_rate, Dim::kAngRate, Range::positive(),
                            "heading rate limit");
  // Gains up to a 100 rad/s (kp 1e4) loop: far beyond a helicopter's, and no overflow of the
  // commanded acceleration for any position error inside the scene limits.
  p.kp = s.number("kp", p.kp, Dim::kNone, Range::closed(0.0, 1e4),
                  "position error gain of the tracking law [1/s^2]");
  p.kd = s.number("kd", p.kd, Dim::kNone, Range::closed(0.0, 1e3),
                  "velocity error gain of the tracking law [1/s]");
  p.radius = s.number("radius", p.radius, Dim::kLength, Range::positive(),
                      "radius of the sphere used for collision checks");
  return p;
}

void point_mass_propagate(const Eigen::Vector3d& tau, const Eigen::Vector3d& a_c, double h,
                          Eigen::Vector3d& p, Eigen::Vector3d& v, Eigen::Vector3d& a) {
  for (int i = 0; i < 3; ++i) {
    const double T = tau[i];
    const double e = std::exp(-h / T);
    const double d = a[i] - a_c[i];  // decaying part of the acceleration
    p[i] += v[i] * h + 0.5 * a_c[i] * h * h + d * T * (h - T * (1.0 - e));
    v[i] += a_c[i] * h + d * T * (1.0 - e);
    a[i] = a_c[i] + d * e;
  }
}

core::Status PointMassVehicle::reset(const InitialCondition& ic) {
  state_ = core::VehicleState{};
  state_.p_W = ic.p_W;
  state_.v_W = ic.v_W;
  state_.on_ground = ic.on_ground;
  yaw_ = yaw_cmd_ = ic.yaw;
  state_.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()));
  a_cmd_.setZero();
  return core::Status::good();
}

core::Status PointMassVehicle::control(double, const core::CommandSample& cmd,
                                       const core::NavState& nav) {
  if (!cmd.valid) {
    // No command yet: hold position.
    a_cmd_ = -params_.kd * nav.v_W;
  } else {
    a_cmd_ = cmd.a_W + params_.kp * (cmd.p_W - nav.p_W) + params_.kd * (cmd.v_W - nav.v_W);
    yaw_cmd_ = cmd.yaw;
  }
  // Speed limits act on the speed the lag will settle to, v + tau a: the command along the
  // velocity is capped at (v_lim - (v + tau a)) / tau, a critically damped approach to the limit.
  const Eigen::Vector3d& tau = params_.tau;
  const Eigen::Vector2d vh = nav.v_W.head<2>();
  const double sh = vh.norm();
  if (sh > 1e-9) {
    const Eigen::Vector2d u = vh / sh;
    const double tau_h = 0.5 * (tau.x() + tau.y());
    const double s_pred = sh + tau_h * u.dot(nav.a_W.head<2>());
    const double cap = std::max((rt_.max_speed_horizontal - s_pred) / tau_h, -rt_.max_accel);
    const double along = u.dot(a_cmd_.head<2>());
    if (along > cap) a_cmd_.head<2>() += (cap - along) * u;
  }
  const double vz_pred = nav.v_W.z() + tau.z() * nav.a_W.z();
  const double up_cap = std::max((rt_.max_climb_rate - vz_pred) / tau.z(), -rt_.max_accel);
  const double down_cap = std::min((-rt_.max_descent_rate - vz_pred) / tau.z(), rt_.max_accel);
  a_cmd_.z() = std::clamp(a_cmd_.z(), std::min(down_cap, up_cap), up_cap);
  // Acceleration limit on the norm.
  const double n = a_cmd_.norm();
  if (n > rt_.max_accel) a_cmd_ *= rt_.max_accel / n;
  if (debug_nan_controller_) a_cmd_.x() = std::nan("");  // injected fault
  if (!a_cmd_.allFinite()) return core::failure("non-finite acceleration command");
  return core::Status::good();
}

core::Status PointMassVehicle::integrate(double h) {
  point_mass_propagate(params_.tau, a_cmd_, h, state_.p_W, state_.v_W, state_.a_W);
  if (debug_nan_dynamics_) state_.a_W.x() = std::nan("");  // injected fault

  // Heading follows its command at a limited rate.
  double dyaw = std::remainder(yaw_cmd_ - yaw_, 2.0 * std::numbers::pi);
  const double max_step = params_.max_yaw_rate * h;
  dyaw = std::clamp(dyaw, -max_step, max_step);
  yaw_ = std::remainder(yaw_ + dyaw, 2.0 * std::numbers::pi);
  state_.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()));
  state_.w_B = Eigen::Vector3d(0.0, 0.0, dyaw / h);
  if (!state_.p_W.allFinite() || !state_.v_W.allFinite() || !state_.a_W.allFinite())
    return core::failure("non-finite point-mass state");
  return core::Status::good();
}

std::vector<std::string> PointMassVehicle::runtime_keys() const {
  return {"max_speed_horizontal", "max_climb_rate",      "max_descent_rate", "max_accel",
          "debug_nan_dynamics",   "debug_nan_controller"};
}

core::Status PointMassVehicle::check_runtime(const std::string& key, double value) const {
  using core::Status;
  const auto keys = runtime_keys();
  if (std::find(keys.begin(), keys.end(), key) == keys.end())
    return core::failure("expected a run-time key");
  if (!std::isfinite(value)) return core::failure("expected a finite number");
  // The limits have the same range as in the scenario's vehicle section: positive.
  if (key.rfind("max_", 0) == 0 && !(value > 0.0))
    return core::failure("expected a limit > 0 (SI: m/s or m/s^2)");
  return Status::good();
}

core::Status PointMassVehicle::set_runtime(const std::string& key, double value) {
  if (core::Status st = check_runtime(key, value); !st.ok) return st;
  if (key == "max_speed_horizontal") {
    rt_.max_speed_horizontal = value;
  } else if (key == "max_climb_rate") {
    rt_.max_climb_rate = value;
  } else if (key == "max_descent_rate") {
    rt_.max_descent_rate = value;
  } else if (key == "max_accel") {
    rt_.max_accel = value;
  } else if (key == "debug_nan_dynamics") {
    debug_nan_dynamics_ = value != 0.0;
  } else if (key == "debug_nan_controller") {
    debug_nan_controller_ = value != 0.0;
  }
  return core::Status::good();
}

std::vector<std::string> PointMassVehicle::log_columns() const {
  return {"acmd_x_mps2", "acmd_y_mps2", "acmd_z_mps2"};
}

void PointMassVehicle::log_values(std::vector<double>& out) const {
  out.push_back(a_cmd_.x());
  out.push_back(a_cmd_.y());
  out.push_back(a_cmd_.z());
}

}  // namespace ofn::vehicle
