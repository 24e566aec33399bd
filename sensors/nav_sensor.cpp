#include "sensors/nav_sensor.h"

#include <Eigen/Geometry>
#include <cmath>

namespace ofn::sensors {

namespace {

using core::Dim;
using core::Range;

Eigen::Vector3d normal3(core::Rng& r) {
  const double a = r.normal(), b = r.normal(), c = r.normal();
  return Eigen::Vector3d(a, b, c);
}

}  // namespace

bool NavParams::perfect() const {
  return position_noise_sigma == 0.0 && velocity_noise_sigma == 0.0 &&
         acceleration_noise_sigma == 0.0 && attitude_noise_sigma == 0.0 &&
         rate_noise_sigma == 0.0 && position_bias.isZero(0.0) && velocity_bias.isZero(0.0) &&
         heading_bias == 0.0 && latency == 0.0;
}

namespace {
// Ranges shared by the file keys and their run-time keys: a delay up to a minute, noise up to
// 100 m (m/s).
const Range kNavLatencyRange = Range::closed(0.0, 60.0);
const Range kNavNoiseRange = Range::closed(0.0, 100.0);
}  // namespace

NavParams parse_nav(core::Section& s) {
  NavParams p;
  p.position_noise_sigma = s.number("position_noise_sigma", 0.0, Dim::kLength, kNavNoiseRange,
                                    "white noise per axis [m]");
  p.velocity_noise_sigma = s.number("velocity_noise_sigma", 0.0, Dim::kSpeed, kNavNoiseRange,
                                    "white noise per axis [m/s]");
  p.acceleration_noise_sigma = s.number("acceleration_noise_sigma", 0.0, Dim::kAccel,
                                        Range::non_negative(), "white noise per axis [m/s^2]");
  p.attitude_noise_sigma = s.number("attitude_noise_sigma", 0.0, Dim::kAngle,
                                    Range::closed(0.0, 0.5), "white noise per body axis [rad]");
  p.rate_noise_sigma = s.number("rate_noise_sigma", 0.0, Dim::kAngRate, Range::non_negative(),
                                "white noise on body rates per axis [rad/s]");
  p.position_bias = s.vec3("position_bias", Eigen::Vector3d::Zero(), Dim::kLength,
                           "constant position error, world frame [m]");
  p.velocity_bias = s.vec3("velocity_bias", Eigen::Vector3d::Zero(), Dim::kSpeed,
                           "constant velocity error, world frame [m/s]");
  p.heading_bias = s.number("heading_bias", 0.0, Dim::kAngle, Range::closed(-3.1416, 3.1416),
                            "constant heading error about world z");
  p.latency = s.number("latency", 0.0, Dim::kTime, kNavLatencyRange,
                       "the output is the truth this long ago [s]");
  s.finish();
  return p;
}

NavSensor::NavSensor(const NavParams& params, std::uint64_t seed)
    : p_(params),
      rt_{params.latency, params.position_noise_sigma, params.velocity_noise_sigma},
      rng_p_(seed, "nav.position"),
      rng_v_(seed, "nav.velocity"),
      rng_a_(seed, "nav.acceleration"),
      rng_q_(seed, "nav.attitude"),
      rng_w_(seed, "nav.rate") {}

bool NavSensor::perfect_now() const {
  NavParams now = p_;
  now.latency = rt_.latency;
  now.position_noise_sigma = rt_.position_noise_sigma;
  now.velocity_noise_sigma = rt_.velocity_noise_sigma;
  return now.perfect();
}

core::NavState NavSensor::measure(double t, const core::VehicleState& truth) {
  core::NavState out;
  if (perfect_now()) {
    history_.clear();
    out.t_s = t;
    out.p_W = truth.p_W;
    out.v_W = truth.v_W;
    out.a_W = truth.a_W;
    out.q_WB = truth.q_WB;
    out.w_B = truth.w_B;
    return out;
  }
  history_.push_back({t, truth});
  // Drop samples older than the newest one at or before t - latency.
  const double t_valid = t - rt_.latency + 1e-12;
  while (history_.size() >= 2 && history_[1].t <= t_valid) history_.pop_front();
  const Sample& s = history_.front();
  out.t_s = s.t;
  out.p_W = s.x.p_W + p_.position_bias;
  out.v_W = s.x.v_W + p_.velocity_bias;
  out.a_W = s.x.a_W;
  out.q_WB = s.x.q_WB;
  out.w_B = s.x.w_B;
  if (rt_.position_noise_sigma > 0.0) out.p_W += rt_.position_noise_sigma * normal3(rng_p_);
  if (rt_.velocity_noise_sigma > 0.0) out.v_W += rt_.velocity_noise_sigma * normal3(rng_v_);
  if (p_.acceleration_noise_sigma > 0.0) out.a_W += p_.acceleration_noise_sigma * normal3(rng_a_);
  if (p_.rate_noise_sigma > 0.0) out.w_B += p_.rate_noise_sigma * normal3(rng_w_);
  if (p_.heading_bias != 0.0)
    out.q_WB =
        Eigen::Quaterniond(Eigen::AngleAxisd(p_.heading_bias, Eigen::Vector3d::UnitZ())) * out.q_WB;
  if (p_.attitude_noise_sigma > 0.0) {
    const Eigen::Vector3d d = p_.attitude_noise_sigma * normal3(rng_q_);
    const double a = d.norm();
    if (a > 0.0) out.q_WB = out.q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(a, d / a));
  }
  out.q_WB.normalize();
  return out;
}

const std::vector<core::RuntimeKey>& nav_runtime_keys() {
  static const std::vector<core::RuntimeKey> k = {
      {"latency_s", kNavLatencyRange, "s", "as sensors.nav.latency"},
      {"position_noise_sigma_m", kNavNoiseRange, "m", "as sensors.nav.position_noise_sigma"},
      {"velocity_noise_sigma_mps", kNavNoiseRange, "m/s", "as sensors.nav.velocity_noise_sigma"},
  };
  return k;
}

core::Status NavSensor::set_runtime(std::string_view key, double value) {
  if (const std::string want = core::check_runtime_value(nav_runtime_keys(), key, value);
      !want.empty())
    return core::failure("nav: run-time key " + std::string(key) + ": expected " + want);
  if (key == "latency_s") {
    rt_.latency = value;
  } else if (key == "position_noise_sigma_m") {
    rt_.position_noise_sigma = value;
  } else if (key == "velocity_noise_sigma_mps") {
    rt_.velocity_noise_sigma = value;
  }
  return core::Status::good();
}

}  // namespace ofn::sensors
