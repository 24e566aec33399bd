#include "vehicle/trim.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "vehicle/power_estimate.h"

namespace ofn::vehicle {

namespace st = rmax_state;
using Eigen::Vector3d;

namespace {

using Unknowns = Eigen::Matrix<double, 8, 1>;

struct TrimProblem {
  RmaxParams p;
  TrimRequest req;
  RmaxInputs in;

  RmaxStateVector state(const Unknowns& u) const {
    const RmaxControls c{u[0], u[1], u[2], u[3]};
    RmaxStateVector x =
        make_rmax_state(Vector3d(0.0, 0.0, req.altitude), Vector3d(req.speed, 0.0, req.climb),
                        rmax_attitude(u[4], u[5], 0.0), Vector3d::Zero(), c, p.rotor_speed, 0.0);
    x[st::kA1] = u[6];
    x[st::kB1] = u[7];
    return x;
  }

  // Residual: translational acceleration, angular acceleration, flapping rates.
  bool residual(const Unknowns& u, Unknowns& r, RmaxOutputs* out) const {
    RmaxStateVector x = state(u);
    RmaxStateVector xd = RmaxStateVector::Zero();
    RmaxInputs inu = in;
    inu.cmd = RmaxControls{u[0], u[1], u[2], u[3]};
    if (!rmax_derivatives(p, inu, x.data(), xd.data(), out)) return false;
    r.segment<3>(0) = xd.segment<3>(st::kV);
    r.segment<3>(3) = xd.segment<3>(st::kW);
    r[6] = xd[st::kA1];
    r[7] = xd[st::kB1];
    return r.allFinite();
  }
};

}  // namespace

TrimResult trim_rmax(const RmaxParams& params, const TrimRequest& req, const TrimResult* warm) {
  TrimProblem prob{params, req, {}};
  if (req.mass) prob.p.mass = *req.mass;
  prob.in.available_power_W =
      req.available_power_W ? *req.available_power_W : prob.p.initial_available_power();
  prob.in.ground_height = -1e9;
  TrimResult res;
  res.mass = prob.p.mass;
  res.available_power_W = prob.in.available_power_W;
  res.rotor_speed = prob.p.rotor_speed;

  Unknowns u;
  if (warm && warm->converged) {
    u << warm->controls.collective, warm->controls.lon_cyclic, warm->controls.lat_cyclic,
        warm->controls.pedal, warm->roll, warm->pitch, warm->a1, warm->b1;
  } else {
    u << 0.17, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0;
  }
  Unknowns r = Unknowns::Zero();
  if (!prob.residual(u, r, nullptr)) return res;
  double norm = r.norm();
  constexpr double kTol = 1e-11;
  int it = 0;
  for (; it < 60 && norm > kTol; ++it) {
    // Central-difference Jacobian.
    Eigen::Matrix<double, 8, 8> J;
    bool ok = true;
    for (int j = 0; j < 8 && ok; ++j) {
      const double d = 1e-6;
      Unknowns up = u, um = u, rp = Unknowns::Zero(), rm = Unknowns::Zero();
      up[j] += d;
      um[j] -= d;
      ok = prob.residual(up, rp, nullptr) && prob.residual(um, rm, nullptr);
      J.col(j) = (rp - rm) / (2.0 * d);
    }
    if (!ok) break;
    Unknowns du = J.fullPivLu().solve(-r);
    if (!du.allFinite()) break;
    // Limit the step (angles) and backtrack until the residual decreases.
    const double big = du.cwiseAbs().maxCoeff();
    if (big > 0.2) du *= 0.2 / big;
    double alpha = 1.0;
    bool improved = false;
    for (int k = 0; k < 12; ++k) {
      Unknowns un = u + alpha * du, rn = Unknowns::Zero();
      if (prob.residual(un, rn, nullptr) && rn.norm() < norm) {
        u = un;
        r = rn;
        norm = rn.norm();
        improved = true;
        break;
      }
      alpha *= 0.5;
    }
    if (!improved) break;
  }
  res.iterations = it;
  RmaxOutputs out;
  if (!prob.residual(u, r, &out)) return res;
  res.residual_accel = r.segment<3>(0).norm();
  res.residual_ang_accel = r.segment<3>(3).norm();
  res.residual_flap = r.segment<2>(6).norm();
  res.converged =
      res.residual_accel < 1e-8 && res.residual_ang_accel < 1e-8 && res.residual_flap < 1e-8;
  res.controls = RmaxControls{u[0], u[1], u[2], u[3]};
  res.roll = u[4];
  res.pitch = u[5];
  res.a1 = u[6];
  res.b1 = u[7];
  res.outputs = out;
  const auto c = res.controls.as_array();
  for (int i = 0; i < 4; ++i) {
    if (c[i] < params.actuators[i].min || c[i] > params.actuators[i].max)
      res.controls_within_limits = false;
  }
  // Power breakdown; the components sum to the shaft power.
  PowerBreakdown& pw = res.power;
  pw.induced = out.main.power_induced;
  pw.profile = out.main.power_profile;
  pw.tail = out.tail.power;
  pw.climb = prob.p.mass * prob.p.gravity * req.climb;
  pw.total = out.main.power + out.tail.power;
  pw.parasite = pw.total - pw.induced - pw.profile - pw.tail - pw.climb;
  res.power_limited = pw.total > res.available_power_W;
  res.state = prob.state(u);
  res.state[st::kGov] = governor_state_for_power(prob.p, pw.total);
  return res;
}

RmaxStateVector place_trim(const TrimResult& t, const Vector3d& p_W, double yaw) {
  RmaxStateVector x = t.state;
  const Eigen::AngleAxisd rz(yaw, Vector3d::UnitZ());
  x.segment<3>(st::kP) = p_W;
  x.segment<3>(st::kV) = rz * Vector3d(t.state.segment<3>(st::kV));
  const Eigen::Quaterniond q0(t.state[st::kQ], t.state[st::kQ + 1], t.state[st::kQ + 2],
                              t.state[st::kQ + 3]);
  const Eigen::Quaterniond q = (Eigen::Quaterniond(rz) * q0).normalized();
  x[st::kQ] = q.w();
  x[st::kQ + 1] = q.x();
  x[st::kQ + 2] = q.y();
  x[st::kQ + 3] = q.z();
  return x;
}

namespace {

nlohmann::json power_json(const PowerBreakdown& p) {
  return {{"induced", p.induced}, {"profile", p.profile}, {"parasite", p.parasite},
          {"tail", p.tail},       {"climb", p.climb},     {"total", p.total}};
}

nlohmann::json appendix_json(const AppendixAPower& a) {
  return {{"induced", a.induced}, {"profile", a.profile}, {"parasite", a.parasite},
          {"tail", a.tail},       {"climb", a.climb},     {"total", a.total}};
}

nlohmann::json result_json(const RmaxParams& params, const TrimRequest& req, const TrimResult& t) {
  const auto n = normalized_from_controls(params, t.controls);
  const AppendixAPower a = appendix_a_power(params, req.speed, req.climb, t.mass);
  return {
      {"converged", t.converged},
      {"iterations", t.iterations},
      {"speed_mps", req.speed},
      {"climb_mps", req.climb},
      {"mass_kg", t.mass},
      {"controls",
       {{"collective_rad", t.controls.collective},
        {"lon_cyclic_rad", t.controls.lon_cyclic},
        {"lat_cyclic_rad", t.controls.lat_cyclic},
        {"pedal_rad", t.controls.pedal},
        {"normalized",
         {{"collective", n[0]}, {"lon_cyclic", n[1]}, {"lat_cyclic", n[2]}, {"pedal", n[3]}}}}},
      {"attitude_rad", {{"roll", t.roll}, {"pitch", t.pitch}, {"yaw", 0.0}}},
      {"flapping_rad", {{"a1_forward", t.a1}, {"b1_left", t.b1}}},
      {"rotor_speed_rad_s", t.rotor_speed},
      {"power_required_W", power_json(t.power)},
      {"power_available_W", t.available_power_W},
      {"power_limited", t.power_limited},
      {"controls_within_limits", t.controls_within_limits},
      {"residual_accel_mps2", t.residual_accel},
      {"residual_ang_accel_radps2", t.residual_ang_accel},
      {"main_rotor_thrust_N", t.outputs.main.thrust},
      {"tail_rotor_thrust_N", t.outputs.tail.thrust},
      {"fuselage_drag_power_W", t.outputs.fuselage_drag_power_W},
      {"appendix_a_power_W", appendix_json(a)},
  };
}

// Required power minus available power at vertical speed `climb` and forward speed `speed`.
double excess_required(const RmaxParams& p, double speed, double climb, double mass, double avail,
                       TrimResult* warm) {
  TrimRequest req;
  req.speed = speed;
  req.climb = climb;
  req.mass = mass;
  req.available_power_W = avail;
  TrimResult t = trim_rmax(p, req, warm && warm->converged ? warm : nullptr);
  if (!t.converged) t = trim_rmax(p, req, nullptr);
  if (!t.converged) return std::numeric_limits<double>::quiet_NaN();
  if (warm) *warm = t;
  return t.power.total - avail;
}

// Largest climb rate at forward speed `speed` for which required <= available (bisection).
double max_climb_at_speed(const RmaxParams& p, double speed, double mass, double avail) {
  TrimResult warm;
  const double f0 = excess_required(p, speed, 0.0, mass, avail, &warm);
  if (!std::isfinite(f0)) return std::numeric_limits<double>::quiet_NaN();
  if (f0 >= 0.0) return 0.0;
  double lo = 0.0, hi = 2.0;
  double fhi = excess_required(p, speed, hi, mass, avail, &warm);
  while (std::isfinite(fhi) && fhi < 0.0 && hi < 60.0) {
    lo = hi;
    hi *= 1.6;
    fhi = excess_required(p, speed, hi, mass, avail, &warm);
  }
  if (!std::isfinite(fhi)) return std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 40 && hi - lo > 1e-6; ++k) {
    const double mid = 0.5 * (lo + hi);
    const double f = excess_required(p, speed, mid, mass, avail, &warm);
    if (!std::isfinite(f)) return std::numeric_limits<double>::quiet_NaN();
    if (f < 0.0)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

nlohmann::json trim_json(const RmaxParams& params, const TrimRequest& req) {
  const TrimResult t = trim_rmax(params, req);
  return result_json(params, req, t);
}

double max_vertical_climb_rate(const RmaxParams& params, double mass, double available_power_W) {
  return max_climb_at_speed(params, 0.0, mass, available_power_W);
}

ForwardClimb max_forward_climb_rate(const RmaxParams& params, double mass, double available_power_W,
                                    double max_speed) {
  ForwardClimb best;
  best.climb_rate = -1.0;
  const int n = std::max(2, static_cast<int>(std::ceil(max_speed / 1.0)));
  for (int i = 0; i <= n; ++i) {
    const double v = max_speed * i / n;
    const double c = max_climb_at_speed(params, v, mass, available_power_W);
    if (std::isfinite(c) && c > best.climb_rate) best = {c, v};
  }
  // Golden-section refinement around the best grid point.
  double a = std::max(0.0, best.speed - max_speed / n),
         b = std::min(max_speed, best.speed + max_speed / n);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = max_climb_at_speed(params, x1, mass, available_power_W);
  double f2 = max_climb_at_speed(params, x2, mass, available_power_W);
  for (int k = 0; k < 30 && b - a > 1e-3; ++k) {
    if (f1 > f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = max_climb_at_speed(params, x1, mass, available_power_W);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = max_climb_at_speed(params, x2, mass, available_power_W);
    }
  }
  const double xm = 0.5 * (a + b);
  const double fm = max_climb_at_speed(params, xm, mass, available_power_W);
  if (std::isfinite(fm) && fm > best.climb_rate) best = {fm, xm};
  return best;
}

double power_required(const RmaxParams& params, double speed, double climb, double mass) {
  TrimRequest req;
  req.speed = speed;
  req.climb = climb;
  req.mass = mass;
  const TrimResult t = trim_rmax(params, req);
  return t.converged ? t.power.total : std::numeric_limits<double>::quiet_NaN();
}

nlohmann::json performance_json(const RmaxParams& params, const CurveRequest& req) {
  const double mass = req.mass ? *req.mass : params.mass;
  const double avail =
      req.available_power_W ? *req.available_power_W : params.initial_available_power();
  nlohmann::json points = nlohmann::json::array();
  TrimResult warm;
  double min_power = std::numeric_limits<double>::infinity(), min_speed = 0.0;
  const int n = static_cast<int>(std::floor(req.max_speed / req.speed_step + 1e-9));
  for (int i = 0; i <= n; ++i) {
    TrimRequest tr;
    tr.speed = req.speed_step * i;
    tr.mass = mass;
    tr.available_power_W = avail;
    TrimResult t = trim_rmax(params, tr, warm.converged ? &warm : nullptr);
    if (!t.converged) t = trim_rmax(params, tr, nullptr);
    warm = t;
    const AppendixAPower a = appendix_a_power(params, tr.speed, 0.0, mass);
    if (t.converged && t.power.total < min_power) {
      min_power = t.power.total;
      min_speed = tr.speed;
    }
    points.push_back({{"speed_mps", tr.speed},
                      {"speed_ftps", tr.speed / 0.3048},
                      {"converged", t.converged},
                      {"power_required_W", power_json(t.power)},
                      {"appendix_a_power_W", appendix_json(a)},
                      {"model_over_appendix_a", t.power.total / a.total},
                      {"pitch_rad", t.pitch},
                      {"roll_rad", t.roll},
                      {"collective_rad", t.controls.collective},
                      {"lon_cyclic_rad", t.controls.lon_cyclic},
                      {"lat_cyclic_rad", t.controls.lat_cyclic},
                      {"pedal_rad", t.controls.pedal},
                      {"residual_accel_mps2", t.residual_accel}});
  }
  const double vmax = max_vertical_climb_rate(params, mass, avail);
  const ForwardClimb fwd = max_forward_climb_rate(params, mass, avail, req.climb_search_max_speed);
  // Power fraction at which the steady vertical climb saturates at 18 ft/s.
  TrimRequest c18;
  c18.climb = 18.0 * 0.3048;
  c18.mass = mass;
  const TrimResult t18 = trim_rmax(params, c18);
  return {{"mass_kg", mass},
          {"power_available_W", avail},
          {"rated_power_W", params.rated_power_W},
          {"rotor_speed_rad_s", params.rotor_speed},
          {"points", points},
          {"min_power_speed_mps", min_speed},
          {"min_power_W", min_power},
          {"max_climb_rate_mps", vmax},
          {"max_climb_rate_ftps", vmax / 0.3048},
          {"max_climb_rate_forward_mps", fwd.climb_rate},
          {"max_climb_forward_speed_mps", fwd.speed},
          {"power_for_18ftps_climb_W", t18.power.total},
          {"power_fraction_for_18ftps_climb", t18.power.total / params.rated_power_W}};
}

}  // namespace ofn::vehicle
