#include "guidance/waypoint_follower.h"
#include "core/config.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

namespace ofn::guidance {

using core::Dim;
using core::Range;

LegProfile LegProfile::plan(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double t0,
                            double v0, const WaypointParams& p) {
  LegProfile l;
  l.a = a;
  l.b = b;
  l.t0 = t0;
  l.length = (b - a).norm();
  if (l.length < 1e-9) {
    l.t1 = l.t2 = l.t3 = t0;
    return l;
  }
  l.u = (b - a) / l.length;
  // The speed along the leg is limited by each component's limit.
  double vmax = 1e300;
  const double uh = l.u.head<2>().norm();
  if (uh > 1e-12) vmax = std::min(vmax, p.cruise_speed / uh);
  if (l.u.z() > 1e-12) vmax = std::min(vmax, p.max_climb_rate / l.u.z());
  if (l.u.z() < -1e-12) vmax = std::min(vmax, p.max_descent_rate / -l.u.z());
  const double A = p.max_accel;
  v0 = std::clamp(v0, 0.0, vmax);
  l.v0 = v0;
  if (v0 * v0 / (2.0 * A) >= l.length) {
    // Cannot stop within the leg at the limit: brake at the rate that stops exactly at b.
    l.accel = 0.0;
    l.decel = v0 * v0 / (2.0 * l.length);
    l.v_peak = v0;
    l.t1 = l.t2 = t0;
    l.t3 = t0 + v0 / l.decel;
    return l;
  }
  l.accel = l.decel = A;
  const double d_acc = (vmax * vmax - v0 * v0) / (2.0 * A);
  const double d_dec = vmax * vmax / (2.0 * A);
  if (d_acc + d_dec <= l.length) {
    l.v_peak = vmax;
    l.t1 = t0 + (vmax - v0) / A;
    l.t2 = l.t1 + (l.length - d_acc - d_dec) / vmax;
  } else {
    l.v_peak = std::sqrt((2.0 * A * l.length + v0 * v0) / 2.0);
    l.t1 = t0 + (l.v_peak - v0) / A;
    l.t2 = l.t1;
  }
  l.t3 = l.t2 + l.v_peak / A;
  return l;
}

void LegProfile::eval(double t, double& s, double& s_dot, double& s_ddot) const {
  if (t <= t0) {
    s = 0.0;
    s_dot = v0;
    s_ddot = 0.0;
    return;
  }
  const double d1 = v0 * (t1 - t0) + 0.5 * accel * (t1 - t0) * (t1 - t0);
  const double d2 = d1 + v_peak * (t2 - t1);
  if (t < t1) {
    const double dt = t - t0;
    s = v0 * dt + 0.5 * accel * dt * dt;
    s_dot = v0 + accel * dt;
    s_ddot = accel;
  } else if (t < t2) {
    s = d1 + v_peak * (t - t1);
    s_dot = v_peak;
    s_ddot = 0.0;
  } else if (t < t3) {
    const double dt = t - t2;
    s = d2 + v_peak * dt - 0.5 * decel * dt * dt;
    s_dot = v_peak - decel * dt;
    s_ddot = -decel;
  } else {
    s = length;
    s_dot = 0.0;
    s_ddot = 0.0;
  }
  s = std::min(s, length);
}

WaypointFollower::WaypointFollower(const WaypointParams& p, std::vector<Eigen::Vector3d> wps,
                                   double tol, double arrival_speed, const ofn_guidance_host* host)
    : p_(p), wps_(std::move(wps)), tol_(tol), arrival_speed_(arrival_speed), host_(host) {}

void WaypointFollower::event(const nlohmann::json& e) const {
  if (host_ && host_->event) host_->event(host_->ctx, e.dump().c_str());
}

int WaypointFollower::step(const ofn_guidance_inputs& in) {
  if (arrived_) return OFN_GUIDANCE_ARRIVED;
  const Eigen::Vector3d p(in.nav.p_W[0], in.nav.p_W[1], in.nav.p_W[2]);
  const Eigen::Vector3d v(in.nav.v_W[0], in.nav.v_W[1], in.nav.v_W[2]);
  if (!p.allFinite() || !v.allFinite()) return OFN_GUIDANCE_ERROR;
  if (!leg_) {
    const Eigen::Quaterniond q(in.nav.q_WB[0], in.nav.q_WB[1], in.nav.q_WB[2], in.nav.q_WB[3]);
    yaw_ = core::yaw_of(q);
    leg_ = LegProfile::plan(p, wps_[0], in.t_s, 0.0, p_);
  }
  const Eigen::Vector3d& target = wps_[target_];
  const double dist = (p - target).norm();
  const bool last = target_ + 1 == wps_.size();
  const bool profile_done = in.t_s >= leg_->t3;
  if (last) {
    if (profile_done && dist <= tol_ && v.norm() <= arrival_speed_) {
      ++reached_;
      arrived_ = true;
      event({{"type", "waypoint_reached"}, {"index", target_}, {"final", true}});
      return OFN_GUIDANCE_ARRIVED;
    }
  } else if (dist <= tol_ && (profile_done || !p_.stop_at_waypoints)) {
    ++reached_;
    event({{"type", "waypoint_reached"}, {"index", target_}, {"final", false}});
    double s = 0, s_dot = 0, s_ddot = 0;
    leg_->eval(in.t_s, s, s_dot, s_ddot);
    const Eigen::Vector3d& next = wps_[target_ + 1];
    const Eigen::Vector3d dir = (next - target).normalized();
    const double v0 = p_.stop_at_waypoints ? 0.0 : std::max(0.0, (s_dot * leg_->u).dot(dir));
    ++target_;
    leg_ = LegProfile::plan(target, next, in.t_s, v0, p_);
  }
  return OFN_GUIDANCE_OK;
}

ofn_command_sample WaypointFollower::sample(double t) const {
  ofn_command_sample c{};
  if (!leg_) return c;
  double s = 0, s_dot = 0, s_ddot = 0;
  leg_->eval(t, s, s_dot, s_ddot);
  const Eigen::Vector3d pos = leg_->a + s * leg_->u;
  const Eigen::Vector3d vel = s_dot * leg_->u;
  const Eigen::Vector3d acc = s_ddot * leg_->u;
  for (int i = 0; i < 3; ++i) {
    c.p_W[i] = pos[i];
    c.v_W[i] = vel[i];
    c.a_W[i] = acc[i];
  }
  c.yaw = leg_->u.head<2>().norm() > 1e-6 ? std::atan2(leg_->u.y(), leg_->u.x()) : yaw_;
  c.yaw_rate = 0.0;
  c.valid = 1;
  return c;
}

nlohmann::json parse_waypoint_guidance(core::Section& s) {
  WaypointParams p;
  nlohmann::json j;
  j["cruise_speed"] = s.number("cruise_speed", p.cruise_speed, Dim::kSpeed, Range::positive(),
                               "horizontal speed limit along the legs");
  j["max_climb_rate"] = s.number("max_climb_rate", p.max_climb_rate, Dim::kSpeed, Range::positive(),
                                 "climb-rate limit");
  j["max_descent_rate"] = s.number("max_descent_rate", p.max_descent_rate, Dim::kSpeed,
                                   Range::positive(), "descent-rate limit (positive)");
  j["max_accel"] = s.number("max_accel", p.max_accel, Dim::kAccel, Range::positive(),
                            "acceleration limit along the legs");
  j["stop_at_waypoints"] = s.boolean("stop_at_waypoints", p.stop_at_waypoints,
                                     "rest-to-rest legs (true) or fly through (false)");
  return j;
}

namespace {

struct Instance {
  WaypointFollower follower;
  std::string summary;
  std::string error;
};

void copy_err(char* err, std::size_t n, const std::string& msg) {
  if (!err || n == 0) return;
  std::strncpy(err, msg.c_str(), n - 1);
  err[n - 1] = '\0';
}

void* wp_create(const char* config_json, const ofn_guidance_host* host, char* err,
                std::size_t err_len) {
  try {
    const auto cfg = nlohmann::json::parse(config_json);
    const auto& g = cfg.at("guidance");
    WaypointParams p;
    p.cruise_speed = g.value("cruise_speed", p.cruise_speed);
    p.max_climb_rate = g.value("max_climb_rate", p.max_climb_rate);
    p.max_descent_rate = g.value("max_descent_rate", p.max_descent_rate);
    p.max_accel = g.value("max_accel", p.max_accel);
    p.stop_at_waypoints = g.value("stop_at_waypoints", p.stop_at_waypoints);
    const auto& m = cfg.at("mission");
    std::vector<Eigen::Vector3d> wps;
    for (const auto& w : m.at("waypoints"))
      wps.emplace_back(w.at(0).get<double>(), w.at(1).get<double>(), w.at(2).get<double>());
    if (wps.empty())
      throw core::ConfigError({}, "mission.waypoints", "expected at least one waypoint");
    return new Instance{WaypointFollower(p, std::move(wps), m.at("arrival_tolerance").get<double>(),
                                         m.at("arrival_speed").get<double>(), host),
                        {},
                        {}};
  } catch (const std::exception& e) {
    copy_err(err, err_len, e.what());
    return nullptr;
  }
}

int wp_step(void* self, const ofn_guidance_inputs* in) {
  return static_cast<Instance*>(self)->follower.step(*in);
}

int wp_sample(void* self, double t, ofn_command_sample* out) {
  *out = static_cast<Instance*>(self)->follower.sample(t);
  return out->valid ? 0 : 1;
}

int wp_set_runtime(void*, const char*, double) {
  return 1;
}
std::size_t wp_count(void*) {
  return 1;
}
const char* wp_name(void*, std::size_t) {
  return "wp_target_index";
}
void wp_values(void* self, double* out) {
  out[0] = static_cast<double>(static_cast<Instance*>(self)->follower.target_index());
}
const char* wp_summary(void* self) {
  auto* inst = static_cast<Instance*>(self);
  inst->summary =
      nlohmann::json{
          {"guidance", {{"name", "waypoints"}, {"waypoints_reached", inst->follower.reached()}}}}
          .dump();
  return inst->summary.c_str();
}
const char* wp_last_error(void* self) {
  return static_cast<Instance*>(self)->error.c_str();
}
void wp_destroy(void* self) {
  delete static_cast<Instance*>(self);
}

const ofn_guidance_api kWaypointApi = {OFN_GUIDANCE_ABI_VERSION,
                                       "waypoints",
                                       wp_create,
                                       wp_step,
                                       wp_sample,
                                       wp_set_runtime,
                                       wp_count,
                                       wp_name,
                                       wp_values,
                                       wp_summary,
                                       wp_last_error,
                                       wp_destroy};

}  // namespace

BuiltinGuidance waypoint_guidance_builtin() {
  return {"waypoints", &kWaypointApi, parse_waypoint_guidance,
          "straight legs with speed and acceleration limits, no avoidance"};
}

}  // namespace ofn::guidance
