#include "vehicle/adaptive_controller.h"

#include <algorithm>
#include <cmath>

#include "vehicle/trim.h"

namespace ofn::vehicle {

using core::Dim;
using core::Range;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {

constexpr int kNnInputs = 18;
constexpr int kNnOutputs = 6;

Vector3d wn_vec(core::Section& s, const char* key, const Vector3d& def, const char* doc) {
  Vector3d v = s.vec3(key, def, Dim::kAngRate, doc);
  if (!(v.minCoeff() > 0.0)) s.fail(key, "three positive natural frequencies");
  return v;
}

/// Rotation vector of a unit quaternion (angle * axis), shortest way.
Vector3d rotvec(Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  return (2.0 * std::atan2(s, q.w()) / s) * v;
}

Quaterniond expq(const Vector3d& phi) {
  const double a = phi.norm();
  if (a < 1e-12) return Quaterniond(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z()).normalized();
  const Vector3d ax = phi / a;
  return Quaterniond(Eigen::AngleAxisd(a, ax));
}

double clampd(double x, double lo, double hi) {
  return std::min(std::max(x, lo), hi);
}

struct Eval {
  const RmaxParams& p;
  RmaxInputs in;
  RmaxOutputs out;
  RmaxStateVector xdot;
  bool operator()(const RmaxStateVector& x) {
    return rmax_derivatives(p, in, x.data(), xdot.data(), &out, nullptr);
  }
};

}  // namespace

const char* flight_mode_name(FlightMode m) {
  switch (m) {
    case FlightMode::kGround:
      return "ground";
    case FlightMode::kTakeoff:
      return "takeoff";
    case FlightMode::kHover:
      return "hover";
    case FlightMode::kTrack:
      return "track";
    case FlightMode::kLanding:
      return "landing";
  }
  return "?";
}

namespace {

// The outer loop: reference model, PD error dynamics and the limits of the commanded motion.
void read_outer_loop(core::Section& s, ControllerParams& c) {
  c.rm_wn_outer = wn_vec(s, "rm_wn_outer", c.rm_wn_outer,
                         "outer reference-model natural frequency per world axis x, y, z");
  c.rm_zeta_outer = s.number("rm_zeta_outer", c.rm_zeta_outer, Dim::kNone, Range::positive(),
                             "outer reference-model damping");
  c.pd_wn_outer = wn_vec(s, "pd_wn_outer", c.pd_wn_outer,
                         "outer PD error-dynamics natural frequency per world axis");
  c.pd_zeta_outer =
      s.number("pd_zeta_outer", c.pd_zeta_outer, Dim::kNone, Range::positive(), "outer PD damping");
  c.max_accel_horizontal =
      s.number("max_accel_horizontal", c.max_accel_horizontal, Dim::kAccel, Range::positive(),
               "reference-model horizontal acceleration limit");
  c.max_accel_vertical = s.number("max_accel_vertical", c.max_accel_vertical, Dim::kAccel,
                                  Range::positive(), "reference-model vertical acceleration limit");
  c.max_speed_horizontal = s.number("max_speed_horizontal", c.max_speed_horizontal, Dim::kSpeed,
                                    Range::positive(), "reference-model horizontal speed limit");
  c.max_climb_rate = s.number("max_climb_rate", c.max_climb_rate, Dim::kSpeed, Range::positive(),
                              "reference-model climb-rate limit");
  c.max_descent_rate = s.number("max_descent_rate", c.max_descent_rate, Dim::kSpeed,
                                Range::positive(), "reference-model descent-rate limit (positive)");
  c.max_tilt = s.number("max_tilt", c.max_tilt, Dim::kAngle, Range::closed(0.05, 1.2),
                        "limit on the tilt of the commanded thrust axis");
}

// The inner (attitude) loop and the Lyapunov weights of the adaptation law.
void read_inner_loop(core::Section& s, ControllerParams& c) {
  c.rm_wn_inner = wn_vec(s, "rm_wn_inner", c.rm_wn_inner,
                         "inner reference-model natural frequency roll, pitch, yaw");
  c.rm_zeta_inner = s.number("rm_zeta_inner", c.rm_zeta_inner, Dim::kNone, Range::positive(),
                             "inner reference-model damping");
  c.pd_wn_inner = wn_vec(s, "pd_wn_inner", c.pd_wn_inner,
                         "inner PD error-dynamics natural frequency roll, pitch, yaw");
  c.pd_zeta_inner =
      s.number("pd_zeta_inner", c.pd_zeta_inner, Dim::kNone, Range::positive(), "inner PD damping");
  c.max_yaw_rate = s.number("max_yaw_rate", c.max_yaw_rate, Dim::kAngRate, Range::positive(),
                            "limit on the commanded heading rate");
  c.lyap_q_e = s.number("lyap_q_e", c.lyap_q_e, Dim::kNone, Range::positive(),
                        "Lyapunov weight on the error (Q = diag(q_e, q_edot))");
  c.lyap_q_edot = s.number("lyap_q_edot", c.lyap_q_edot, Dim::kNone, Range::positive(),
                           "Lyapunov weight on the error rate");
}

void read_network(core::Section& s, ControllerParams& c) {
  auto n = s.section("nn", "adaptive neural network");
  c.nn_enabled = n.boolean("enabled", c.nn_enabled, "network on (off: PD + inversion + hedge)");
  c.nn.hidden = static_cast<int>(n.integer("hidden", c.nn.hidden, 1, 64, "hidden neurons"));
  c.nn.activation_gain = n.number("activation_gain", c.nn.activation_gain, Dim::kNone,
                                  Range::positive(), "sigmoid gain a");
  c.nn.gamma_w = n.number("gamma_w", c.nn.gamma_w, Dim::kNone, Range::non_negative(),
                          "output-layer learning rate");
  c.nn.gamma_v = n.number("gamma_v", c.nn.gamma_v, Dim::kNone, Range::non_negative(),
                          "input-layer learning rate");
  c.nn.e_mod =
      n.number("e_mod", c.nn.e_mod, Dim::kNone, Range::non_negative(), "e-modification gain kappa");
  c.nn.robust_gain = n.number("robust_gain", c.nn.robust_gain, Dim::kNone, Range::non_negative(),
                              "robustifying-term gain K_r");
  c.nn.z_bar = n.number("z_bar", c.nn.z_bar, Dim::kNone, Range::non_negative(),
                        "ideal-weight bound in the robustifying term");
  c.nn.weight_limit = n.number("weight_limit", c.nn.weight_limit, Dim::kNone, Range::positive(),
                               "weight norm treated as divergence");
  n.finish();
}

void read_power_estimate(core::Section& s, ControllerParams& c) {
  auto e = s.section("power_estimate", "available-power estimator (power_source estimated)");
  PowerEstimatorParams& q = c.power_estimate;
  q.droop_threshold =
      e.number("droop_threshold", q.droop_threshold, Dim::kNone, Range::closed(0.0, 0.5),
               "relative rotor-speed droop read as power saturation");
  q.filter_tau = e.number("filter_tau", q.filter_tau, Dim::kTime, Range::non_negative(),
                          "time constant of the estimate while saturated");
  q.recover_rate = e.number("recover_rate", q.recover_rate, Dim::kFrequency, Range::non_negative(),
                            "rise of the estimate while not saturated, share of the nominal "
                            "power per second");
  q.margin = e.number("margin", q.margin, Dim::kNone, Range::closed(0.0, 0.5),
                      "the thrust bound uses (1 - margin) of the estimated power");
  q.rotor_accel_tau = e.number("rotor_accel_tau", q.rotor_accel_tau, Dim::kTime,
                               Range::non_negative(), "filter of the rotor-speed derivative");
  e.finish();
}

void read_yaw_oscillation(core::Section& s, ControllerParams& c) {
  auto y = s.section("yaw_oscillation", "oscillatory heading for the LIDAR sweep");
  c.yaw_osc_enabled = y.boolean("enabled", c.yaw_osc_enabled, "oscillation on while tracking");
  c.yaw_sweep = y.number("sweep", c.yaw_sweep, Dim::kAngle, Range::closed(0.0, 3.0),
                         "peak-to-peak sweep angle");
  c.yaw_frequency = y.number("frequency", c.yaw_frequency, Dim::kFrequency, Range::non_negative(),
                             "oscillation frequency");
  y.finish();
}

}  // namespace

ControllerParams parse_controller_params(core::Section& s) {
  ControllerParams c;
  read_outer_loop(s, c);
  read_inner_loop(s, c);
  read_network(s, c);
  c.power_hedge = s.boolean("power_hedge", c.power_hedge,
                            "bound the effective collective by the available power in the hedge");
  c.power_source =
      s.choice("power_source", "estimated", {"estimated", "oracle"},
               "available power of the power bound: estimated (sensed rotor speed, throttle "
               "saturation, Appendix A from measured states) or oracle (the model's true "
               "available power; comparison only)") == "oracle"
          ? ControllerParams::PowerSource::kOracle
          : ControllerParams::PowerSource::kEstimated;
  c.rotor_speed_hedge =
      s.boolean("rotor_speed_hedge", c.rotor_speed_hedge,
                "the hedge's thrust estimate scales with the sensed (rotor speed / governed)^2");
  c.rotor_speed_hedge_deadband =
      s.number("rotor_speed_hedge_deadband", c.rotor_speed_hedge_deadband, Dim::kNone,
               Range::closed(0.0, 0.5),
               "relative rotor-speed droop the rotor-speed hedge ignores (governor transients)");
  read_power_estimate(s, c);
  read_yaw_oscillation(s, c);
  c.auto_takeoff =
      s.boolean("auto_takeoff", c.auto_takeoff, "a start on the ground begins with a take-off");
  c.takeoff_height = s.number("takeoff_height", c.takeoff_height, Dim::kLength, Range::positive(),
                              "height above ground at the end of the take-off");
  c.takeoff_speed = s.number("takeoff_speed", c.takeoff_speed, Dim::kSpeed, Range::positive(),
                             "climb rate of the take-off command");
  c.landing_speed = s.number("landing_speed", c.landing_speed, Dim::kSpeed, Range::positive(),
                             "descent rate of the landing command");
  c.nominal_dt = s.number("nominal_dt", c.nominal_dt, Dim::kTime, Range::positive(),
                          "controller period assumed at the first update");
  return c;
}

Vector3d lyapunov_2x2(double kp, double kd, double q_e, double q_edot) {
  const double p12 = q_e / (2.0 * kp);
  const double p22 = (2.0 * p12 + q_edot) / (2.0 * kd);
  const double p11 = kp * p22 + kd * p12;
  return {p11, p12, p22};
}

InversionModel design_inversion(const RmaxParams& design) {
  const TrimResult t = trim_rmax(design, TrimRequest{});
  if (!t.converged)
    throw core::ConfigError({}, "vehicle.controller", "the design parameters do not trim in hover");
  InversionModel m;
  m.trim = t.controls;
  m.q_trim = rmax_attitude(t.roll, t.pitch, 0.0);
  m.gravity = design.gravity;
  m.actuators = design.actuators;
  m.mass = t.mass;
  m.air_density = design.air_density;
  m.disk_area = design.main_rotor.area();
  m.induced_factor = design.main_rotor.induced_power_factor;
  m.profile_power_W = t.power.profile;
  const double main_power = t.power.total - t.power.tail;
  m.tail_fraction = main_power > 0.0 ? t.power.tail / main_power : 0.0;
  m.download = t.outputs.main.thrust / (t.mass * design.gravity);
  m.hover_power_W = t.power.total;
  m.rotor_speed_ref = design.rotor_speed;
  m.design = design;
  m.skid_depth = 0.0;
  for (const auto& sp : design.skid_points_B) m.skid_depth = std::max(m.skid_depth, -sp.z());

  Eval ev{design, RmaxInputs{}, RmaxOutputs{}, RmaxStateVector::Zero()};
  ev.in.cmd = t.controls;
  ev.in.available_power_W = design.initial_available_power();
  const RmaxStateVector x0 = t.state;
  const Vector3d axis_W = m.q_trim * Vector3d::UnitZ();
  const double tau_f = design.flap_time_constant;
  auto with_steady_flap = [&](RmaxStateVector x, const Vector3d& w) {
    // Quasi-steady flapping: a1 = a1_ss - tau q, b1 = b1_ss + tau p (three fixed-point passes).
    for (int it = 0; it < 3; ++it) {
      ev(x);
      x[rmax_state::kA1] = ev.out.a1_steady - tau_f * w.y();
      x[rmax_state::kB1] = ev.out.b1_steady + tau_f * w.x();
    }
    return x;
  };
  bool ok = true;
  // Control effectiveness.
  const double hd = 1e-4;
  for (int j = 0; j < 4; ++j) {
    RmaxStateVector xp = x0, xm = x0;
    xp[rmax_state::kAct + j] += hd;
    xm[rmax_state::kAct + j] -= hd;
    xp = with_steady_flap(xp, Vector3d::Zero());
    xm = with_steady_flap(xm, Vector3d::Zero());
    ok = ok && ev(xp);
    const Vector3d ap = ev.out.a_W, wp = ev.out.w_dot_B;
    ok = ok && ev(xm);
    const Vector3d am = ev.out.a_W, wm = ev.out.w_dot_B;
    m.b.col(j) = (wp - wm) / (2.0 * hd);
    if (j == 0) m.z_collective = axis_W.dot(ap - am) / (2.0 * hd);
  }
  // Rate damping with quasi-steady flapping.
  const double hw = 1e-3;
  for (int k = 0; k < 3; ++k) {
    Vector3d dw = Vector3d::Zero();
    dw[k] = hw;
    RmaxStateVector xp = x0, xm = x0;
    xp.segment<3>(rmax_state::kW) += dw;
    xm.segment<3>(rmax_state::kW) -= dw;
    xp = with_steady_flap(xp, dw);
    xm = with_steady_flap(xm, -dw);
    ok = ok && ev(xp);
    const Vector3d wp = ev.out.w_dot_B;
    ok = ok && ev(xm);
    const Vector3d wm = ev.out.w_dot_B;
    m.a_w.col(k) = (wp - wm) / (2.0 * hw);
  }
  const Matrix3d b3 = m.b.rightCols<3>();
  if (!ok || !m.b.allFinite() || !m.a_w.allFinite() || !(m.z_collective > 0.0) ||
      std::abs(b3.determinant()) < 1e-9)
    throw core::ConfigError({}, "vehicle.controller",
                            "the hover-linearised control matrix is singular or not finite");
  m.b3_inv = b3.inverse();
  return m;
}

double max_thrust_for_power(const InversionModel& m, double power_W, double v_climb) {
  const double p_main = power_W / (1.0 + m.tail_fraction) - m.profile_power_W;
  if (!(p_main > 0.0)) return 0.0;
  const double vc = std::max(v_climb, 0.0);
  const double k2 = 2.0 * m.air_density * m.disk_area;
  auto power = [&](double T) {
    const double vi = -0.5 * vc + std::sqrt(0.25 * vc * vc + T / k2);
    return m.induced_factor * T * vi + T * vc;
  };
  // Bracket and bisect (power is increasing in T for vc >= 0).
  double lo = 0.0, hi = m.mass * m.gravity;
  while (power(hi) < p_main && hi < 1e6) hi *= 2.0;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (power(mid) < p_main ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

AdaptiveController::AdaptiveController(const ControllerParams& p, const InversionModel& m)
    : p_(p),
      m_(m),
      nn_(kNnInputs, kNnOutputs, p.nn),
      pe_(m.design, m.hover_power_W, p.power_estimate) {
  rt_.nn_enabled = p_.nn_enabled;
  auto gains = [](const Vector3d& wn, double zeta, Vector3d& kp, Vector3d& kd) {
    kp = wn.cwiseProduct(wn);
    kd = 2.0 * zeta * wn;
  };
  gains(p_.rm_wn_outer, p_.rm_zeta_outer, rm_kp_o_, rm_kd_o_);
  gains(p_.pd_wn_outer, p_.pd_zeta_outer, pd_kp_o_, pd_kd_o_);
  gains(p_.rm_wn_inner, p_.rm_zeta_inner, rm_kp_i_, rm_kd_i_);
  gains(p_.pd_wn_inner, p_.pd_zeta_inner, pd_kp_i_, pd_kd_i_);
  for (int i = 0; i < 6; ++i) {
    const double kp = i < 3 ? pd_kp_o_[i] : pd_kp_i_[i - 3];
    const double kd = i < 3 ? pd_kd_o_[i] : pd_kd_i_[i - 3];
    const Vector3d P = lyapunov_2x2(kp, kd, p_.lyap_q_e, p_.lyap_q_edot);
    p12_[i] = P[1];
    p22_[i] = P[2];
  }
  x_nn_ = Eigen::VectorXd::Zero(kNnInputs);
  r_nn_ = Eigen::VectorXd::Zero(kNnOutputs);
  rob_ = Eigen::VectorXd::Zero(kNnOutputs);
  p_rm_.setZero();
  v_rm_.setZero();
  q_rm_.setIdentity();
  w_rm_.setZero();
  hold_p_.setZero();
}

void AdaptiveController::reset(const core::NavState& nav, const RmaxControls& delta, bool on_ground,
                               double ground_height) {
  nn_.reset();
  pe_.reset();
  p_rm_ = nav.p_W;
  v_rm_ = nav.v_W;
  q_rm_ = nav.q_WB.normalized();
  w_rm_ = nav.w_B;
  delta_hat_ = delta.as_array();
  hold_p_ = nav.p_W;
  hold_yaw_ = core::yaw_of(nav.q_WB);
  rt_.ground_height = ground_height;
  started_ = false;
  t_ground_contact_ = -1.0;
  rt_.takeoff_requested = rt_.landing_requested = rt_.hover_requested = false;
  rt_.hold_requested = false;
  a_des_prev_.setZero();
  al_des_prev_.setZero();
  sig_ = ControllerSignals{};
  sig_.mode = on_ground ? (p_.auto_takeoff ? FlightMode::kTakeoff : FlightMode::kGround)
                        : FlightMode::kHover;
  if (!on_ground) sig_.mode = FlightMode::kHover;
}

void AdaptiveController::propagate_actuators(const std::array<double, 4>& cmd, double dt) {
  for (int i = 0; i < 4; ++i) {
    const ActuatorParams& a = m_.actuators[i];
    const double c = clampd(cmd[i], a.min, a.max);
    // Exact first-order step, then the rate limit over the step.
    const double target =
        delta_hat_[i] + (c - delta_hat_[i]) * (1.0 - std::exp(-dt / a.time_constant));
    const double step = clampd(target - delta_hat_[i], -a.rate_max * dt, a.rate_max * dt);
    delta_hat_[i] = clampd(delta_hat_[i] + step, a.min, a.max);
  }
}

// ---- Mode logic and the effective command.
AdaptiveController::EffectiveCommand AdaptiveController::effective_command(
    double t, double dt, const core::CommandSample& cmd_in, const Vector3d& p, const Quaterniond& q,
    bool weight_on_skids) {
  FlightMode mode = sig_.mode;
  if (rt_.landing_requested && mode != FlightMode::kGround) {
    mode = FlightMode::kLanding;
    hold_p_ = p;
  }
  if (rt_.takeoff_requested && mode == FlightMode::kGround) {
    mode = FlightMode::kTakeoff;
    rt_.hold_requested = false;
    hold_p_ = p;
  }
  if (rt_.hover_requested && (mode == FlightMode::kTrack || mode == FlightMode::kLanding)) {
    mode = FlightMode::kHover;
    rt_.hold_requested = true;
    hold_p_ = p;
    hold_yaw_ = core::yaw_of(q);
  }
  rt_.landing_requested = rt_.takeoff_requested = rt_.hover_requested = false;
  if (mode == FlightMode::kTrack && !cmd_in.valid) mode = FlightMode::kHover;
  if (mode == FlightMode::kHover && cmd_in.valid && !rt_.hold_requested) {
    mode = FlightMode::kTrack;
    t_track_ = t;
  }
  EffectiveCommand c{hold_p_, Vector3d::Zero(), Vector3d::Zero(), hold_yaw_, 0.0};
  switch (mode) {
    case FlightMode::kGround:
      break;
    case FlightMode::kTakeoff: {
      const double z_top = rt_.ground_height + p_.takeoff_height + m_.skid_depth;
      hold_p_.z() = std::min(hold_p_.z() + p_.takeoff_speed * dt, z_top);
      c.p = hold_p_;
      c.v.z() = hold_p_.z() < z_top ? p_.takeoff_speed : 0.0;
      if (!weight_on_skids && p.z() > z_top - 0.3) {
        mode = cmd_in.valid ? FlightMode::kTrack : FlightMode::kHover;
        t_track_ = t;
        hold_p_ = Vector3d(p.x(), p.y(), z_top);
      }
      break;
    }
    case FlightMode::kHover:
      break;
    case FlightMode::kTrack:
      c.p = cmd_in.p_W;
      c.v = cmd_in.v_W;
      c.a = cmd_in.a_W;
      c.yaw = cmd_in.yaw;
      c.yaw_rate = cmd_in.yaw_rate;
      hold_p_ = p;
      hold_yaw_ = core::yaw_of(q);
      if (p_.yaw_osc_enabled && p_.yaw_frequency > 0.0) {
        const double om = 2.0 * M_PI * p_.yaw_frequency;
        const double amp = 0.5 * p_.yaw_sweep;
        c.yaw += amp * std::sin(om * (t - t_track_));
        c.yaw_rate += amp * om * std::cos(om * (t - t_track_));
      }
      break;
    case FlightMode::kLanding:
      hold_p_.z() -= p_.landing_speed * dt;
      c.p = hold_p_;
      c.v.z() = -p_.landing_speed;
      if (weight_on_skids) {
        if (t_ground_contact_ < 0.0) t_ground_contact_ = t;
        if (t - t_ground_contact_ > 1.0) mode = FlightMode::kGround;
      } else {
        t_ground_contact_ = -1.0;
      }
      break;
  }
  sig_.mode = mode;
  c.yaw_rate = clampd(c.yaw_rate, -p_.max_yaw_rate, p_.max_yaw_rate);
  return c;
}

// Resting: collective down, cyclics and pedal at trim, reference models at the state.
void AdaptiveController::rest_on_ground(double dt, const core::NavState& nav, const Quaterniond& q,
                                        RmaxControls& out) {
  std::array<double, 4> c = {m_.actuators[0].min, m_.trim.lon_cyclic, m_.trim.lat_cyclic,
                             m_.trim.pedal};
  propagate_actuators(c, dt);
  p_rm_ = nav.p_W;
  v_rm_ = nav.v_W;
  q_rm_ = q;
  w_rm_ = nav.w_B;
  hold_p_ = nav.p_W;
  hold_yaw_ = core::yaw_of(q);
  out = RmaxControls::from_array(c);
  sig_.delta_cmd = c;
  sig_.delta_hat = delta_hat_;
  sig_.p_rm = p_rm_;
  sig_.v_rm = v_rm_;
  sig_.a_rm.setZero();
  sig_.a_pd.setZero();
  sig_.a_ad.setZero();
  sig_.a_h.setZero();
  sig_.al_rm.setZero();
  sig_.al_pd.setZero();
  sig_.al_ad.setZero();
  sig_.al_h.setZero();
}

// ---- Outer reference model (velocity-limited second order, acceleration-limited).
Vector3d AdaptiveController::outer_reference_acceleration(const EffectiveCommand& cmd) const {
  Vector3d v_des = cmd.v + (rm_kp_o_.cwiseQuotient(rm_kd_o_)).cwiseProduct(cmd.p - p_rm_);
  {
    const double vh = v_des.head<2>().norm();
    if (vh > p_.max_speed_horizontal) v_des.head<2>() *= p_.max_speed_horizontal / vh;
    v_des.z() = clampd(v_des.z(), -p_.max_descent_rate, p_.max_climb_rate);
  }
  Vector3d a_rm = cmd.a + rm_kd_o_.cwiseProduct(v_des - v_rm_);
  {
    const double ah = a_rm.head<2>().norm();
    if (ah > p_.max_accel_horizontal) a_rm.head<2>() *= p_.max_accel_horizontal / ah;
    a_rm.z() = clampd(a_rm.z(), -p_.max_accel_vertical, p_.max_accel_vertical);
  }
  return a_rm;
}

// ---- Errors, training signal, network.
AdaptiveController::Tracking AdaptiveController::tracking_and_network(const core::NavState& nav,
                                                                      const Quaterniond& q,
                                                                      const Matrix3d& R_H) {
  const Vector3d p = nav.p_W, v = nav.v_W, w = nav.w_B;
  Tracking k;
  k.e_o = p_rm_ - p;
  k.ed_o = v_rm_ - v;
  k.e_i = rotvec(q.conjugate() * q_rm_);
  k.ed_i = w_rm_ - w;
  const Vector3d e_oH = R_H.transpose() * k.e_o, ed_oH = R_H.transpose() * k.ed_o;
  for (int i = 0; i < 3; ++i) {
    r_nn_[i] = p12_[i] * e_oH[i] + p22_[i] * ed_oH[i];
    r_nn_[i + 3] = p12_[i + 3] * k.e_i[i] + p22_[i + 3] * k.ed_i[i];
  }
  k.e_norm = std::sqrt(k.e_o.squaredNorm() + k.ed_o.squaredNorm() + k.e_i.squaredNorm() +
                       k.ed_i.squaredNorm());
  const Vector3d v_B = q.conjugate() * v;
  const Vector3d eul = rmax_euler(q);
  x_nn_.segment<3>(0) = v_B / 10.0;
  x_nn_.segment<3>(3) = w;
  x_nn_[6] = eul.x();
  x_nn_[7] = eul.y();
  for (int i = 0; i < 4; ++i) {
    const ActuatorParams& a = m_.actuators[i];
    x_nn_[8 + i] = (2.0 * delta_hat_[i] - a.max - a.min) / (a.max - a.min);
  }
  x_nn_.segment<3>(12) = (R_H.transpose() * a_des_prev_) / 5.0;
  x_nn_.segment<3>(15) = al_des_prev_ / 20.0;
  k.a_ad = Vector3d::Zero();
  k.al_ad = Vector3d::Zero();
  if (rt_.nn_enabled) {
    const Eigen::VectorXd& y = nn_.evaluate(x_nn_);
    nn_.robust_term(r_nn_, rob_);
    k.a_ad = R_H * (y.head<3>() + rob_.head<3>());
    k.al_ad = y.tail<3>() + rob_.tail<3>();
  }
  return k;
}

// ---- Power bound on the effective collective: part of the actuator model, so it limits the
// command (over-pitching a power-limited rotor only droops the rotor speed) and feeds the hedge.
double AdaptiveController::power_bounded_collective(double collective, const Vector3d& v,
                                                    const Vector3d& a_ad, const Vector3d& t_axis,
                                                    double thrust_scale, double omega_ratio,
                                                    double oracle_available_power_W) {
  const double g = m_.gravity;
  sig_.power_limited = false;
  sig_.collective_power_bound = m_.actuators[0].max;
  const bool oracle = p_.power_source == ControllerParams::PowerSource::kOracle;
  sig_.power_available_W = oracle ? oracle_available_power_W : pe_.estimate_W();
  sig_.power_required_W = pe_.required_W();
  sig_.power_saturation_sensed = pe_.saturated();
  sig_.rotor_speed_ratio = omega_ratio;
  // Estimated: the bound exists only once a saturation has been sensed (the estimate is below
  // the nominal power): the Appendix A model is biased (it over-predicts this model's power in
  // a climb at speed by up to ~15 %), so it is used only in its own units, learned at a
  // saturation, and the vehicle finds its limit by saturating (thesis §4).
  const bool bound_on = oracle || pe_.estimate_W() < pe_.nominal_W();
  if (p_.power_hedge && bound_on) {
    const double p_bound =
        oracle ? oracle_available_power_W : (1.0 - p_.power_estimate.margin) * pe_.estimate_W();
    const double f_max = pe_.max_specific_thrust(p_bound, v);
    // Actual specific thrust ~ model(delta) + a_ad: the bound in the model's collective (at
    // the sensed rotor speed, thrust ~ Omega^2).
    const double bound =
        m_.trim.collective + (f_max / thrust_scale - a_ad.dot(t_axis) - g) / m_.z_collective;
    sig_.collective_power_bound = bound;
    if (collective > bound) {
      collective = std::max(bound, m_.actuators[0].min);
      sig_.power_limited = true;
    }
  }
  return collective;
}

// ---- The numerical guard: the first non-finite quantity of the update, named.
core::Status AdaptiveController::check_finite(double t, const core::NavState& nav, const Outputs& o,
                                              const std::array<double, 4>& c) const {
  auto bad = [&](const char* what) {
    return core::failure(std::string("controller: non-finite ") + what +
                         " at t=" + std::to_string(t));
  };
  if (!nav.p_W.allFinite() || !nav.v_W.allFinite() || !nav.w_B.allFinite() ||
      !nav.q_WB.coeffs().allFinite())
    return bad("navigation input");
  if (!o.a_rm.allFinite() || !p_rm_.allFinite() || !v_rm_.allFinite())
    return bad("outer reference model");
  if (!o.a_pd.allFinite()) return bad("outer PD output");
  if (!o.a_ad.allFinite() || !o.al_ad.allFinite() || !nn_.finite()) return bad("network output");
  if (!o.a_h.allFinite()) return bad("outer hedge");
  if (!q_rm_.coeffs().allFinite() || !w_rm_.allFinite()) return bad("inner reference model");
  if (!o.al_pd.allFinite()) return bad("inner PD output");
  if (!o.al_h.allFinite()) return bad("inner hedge");
  for (double x : c)
    if (!std::isfinite(x)) return bad("actuator command");
  if (std::sqrt(sig_.w_norm * sig_.w_norm + sig_.v_norm * sig_.v_norm) > p_.nn.weight_limit)
    return core::failure("controller: network weight norm above weight_limit at t=" +
                         std::to_string(t));
  return core::Status::good();
}

void AdaptiveController::publish_signals(const Outputs& o, const Quaterniond& q_des,
                                         const std::array<double, 4>& c, double e_o_norm,
                                         double e_i_norm) {
  sig_.p_rm = p_rm_;
  sig_.v_rm = v_rm_;
  sig_.a_rm = o.a_rm;
  sig_.a_pd = o.a_pd;
  sig_.a_ad = o.a_ad;
  sig_.a_h = o.a_h;
  sig_.a_des = o.a_des;
  sig_.att_rm = rmax_euler(q_rm_);
  sig_.att_des = rmax_euler(q_des);
  sig_.w_rm = w_rm_;
  sig_.al_rm = o.al_rm;
  sig_.al_pd = o.al_pd;
  sig_.al_ad = o.al_ad;
  sig_.al_h = o.al_h;
  sig_.al_des = o.al_des;
  sig_.delta_cmd = c;
  sig_.delta_hat = delta_hat_;
  sig_.w_norm = nn_.w_norm();
  sig_.v_norm = nn_.v_norm();
  sig_.e_outer = e_o_norm;
  sig_.e_inner = e_i_norm;
}

core::Status AdaptiveController::update(double t, const core::CommandSample& cmd_in,
                                        const core::NavState& nav, bool weight_on_skids,
                                        const PowerSensing& sensed, double oracle_available_power_W,
                                        RmaxControls& out) {
  double dt = started_ ? t - t_last_ : p_.nominal_dt;
  if (!(dt > 0.0)) dt = p_.nominal_dt;
  started_ = true;
  t_last_ = t;

  const Vector3d p = nav.p_W, v = nav.v_W, w = nav.w_B;
  const Quaterniond q = nav.q_WB.normalized();
  const double g = m_.gravity;
  const Vector3d ez = Vector3d::UnitZ();
  // Sensed power state (rotor speed, throttle) and the measured states: the estimator.
  pe_.update(dt, sensed, v, nav.a_W);
  const double omega_ratio = sensed.rotor_speed_rad_s / m_.rotor_speed_ref;
  // Droop within the deadband is the governor's to correct; below it, thrust ~ Omega^2 from the
  // edge of the deadband (continuous: no step in the hedge when the droop crosses it).
  const double hedge_ratio = omega_ratio / (1.0 - p_.rotor_speed_hedge_deadband);
  const double thrust_scale =
      p_.rotor_speed_hedge && hedge_ratio > 0.0 ? std::min(hedge_ratio * hedge_ratio, 1.0) : 1.0;

  EffectiveCommand cmd = effective_command(t, dt, cmd_in, p, q, weight_on_skids);
  if (sig_.mode == FlightMode::kGround) {
    rest_on_ground(dt, nav, q, out);
    return core::Status::good();
  }
  const bool grounded = weight_on_skids;  // take-off roll / touch-down: horizontal hold only
  if (grounded) {
    p_rm_.head<2>() = p.head<2>();
    v_rm_.head<2>() = v.head<2>();
    cmd.p.head<2>() = p.head<2>();
    cmd.v.head<2>().setZero();
    cmd.a.head<2>().setZero();
  }

  Outputs o;
  o.a_rm = outer_reference_acceleration(cmd);
  const double yaw_now = core::yaw_of(q);
  const Matrix3d R_H = Eigen::AngleAxisd(yaw_now, ez).toRotationMatrix();
  const Tracking k = tracking_and_network(nav, q, R_H);
  o.a_ad = k.a_ad;
  o.al_ad = k.al_ad;

  // ---- Outer loop: PD, pseudo-control, inversion.
  o.a_pd = pd_kp_o_.cwiseProduct(k.e_o) + pd_kd_o_.cwiseProduct(k.ed_o);
  o.a_des = o.a_rm + o.a_pd - o.a_ad;
  Vector3d f_W = o.a_des + g * ez;  // specific thrust wanted
  if (f_W.z() < 0.2 * g) f_W.z() = 0.2 * g;
  {
    const double fh = f_W.head<2>().norm();
    const double fh_max = f_W.z() * std::tan(p_.max_tilt);
    if (fh > fh_max) f_W.head<2>() *= fh_max / fh;
  }
  const Vector3d zd = f_W.normalized();
  const Vector3d xh(std::cos(cmd.yaw), std::sin(cmd.yaw), 0.0);
  Vector3d yd = zd.cross(xh);
  if (yd.norm() < 1e-6) yd = Vector3d::UnitY();
  yd.normalize();
  const Vector3d xd = yd.cross(zd);
  Matrix3d R_align;
  R_align << xd, yd, zd;
  const Quaterniond q_des = (Quaterniond(R_align) * m_.q_trim).normalized();
  // Thrust axis of the actual attitude (body z rotated back by the hover-trim offset).
  const Vector3d t_axis = q * (m_.q_trim.conjugate() * ez);
  const double f_along = f_W.dot(t_axis);
  std::array<double, 4> c{};
  c[0] = m_.trim.collective + (f_along - g) / m_.z_collective;

  // ---- Inner loop: reference model, PD, inversion.
  const Vector3d w_des = q_rm_.conjugate() * Vector3d(0.0, 0.0, cmd.yaw_rate);
  const Vector3d e_rm = rotvec(q_rm_.conjugate() * q_des);
  o.al_rm = rm_kp_i_.cwiseProduct(e_rm) + rm_kd_i_.cwiseProduct(w_des - w_rm_);
  o.al_pd = pd_kp_i_.cwiseProduct(k.e_i) + pd_kd_i_.cwiseProduct(k.ed_i);
  o.al_des = o.al_rm + o.al_pd - o.al_ad;
  c[0] = clampd(c[0], m_.actuators[0].min, m_.actuators[0].max);
  c[0] = power_bounded_collective(c[0], v, o.a_ad, t_axis, thrust_scale, omega_ratio,
                                  oracle_available_power_W);
  const Vector3d rhs = o.al_des - m_.a_w * w - m_.b.col(0) * (c[0] - m_.trim.collective);
  const Vector3d u3 = m_.b3_inv * rhs;
  c[1] = m_.trim.lon_cyclic + u3[0];
  c[2] = m_.trim.lat_cyclic + u3[1];
  c[3] = m_.trim.pedal + u3[2];
  for (int i = 0; i < 4; ++i) c[i] = clampd(c[i], m_.actuators[i].min, m_.actuators[i].max);

  // ---- Actuator model and hedges.
  propagate_actuators(c, dt);
  std::array<double, 4> d_eff = delta_hat_;
  const Vector3d a_hat =
      t_axis * (thrust_scale * (g + m_.z_collective * (d_eff[0] - m_.trim.collective))) - g * ez;
  o.a_h = o.a_des - a_hat;
  Eigen::Vector4d dd;
  for (int i = 0; i < 4; ++i) {
    const double tr =
        i == 0 ? m_.trim.collective
               : (i == 1 ? m_.trim.lon_cyclic : (i == 2 ? m_.trim.lat_cyclic : m_.trim.pedal));
    dd[i] = d_eff[i] - tr;
  }
  const Vector3d al_hat = m_.a_w * w + m_.b * dd;
  o.al_h = o.al_des - al_hat;
  if (grounded) {
    o.a_h.head<2>().setZero();
    o.al_h.setZero();
  }

  // ---- Network adaptation (frozen with weight on the skids).
  if (rt_.nn_enabled && !grounded) nn_.adapt(r_nn_, k.e_norm, dt);

  // ---- Reference-model propagation with the hedge.
  v_rm_ += (o.a_rm - o.a_h) * dt;
  p_rm_ += v_rm_ * dt;
  w_rm_ += (o.al_rm - o.al_h) * dt;
  q_rm_ = (q_rm_ * expq(w_rm_ * dt)).normalized();

  a_des_prev_ = o.a_des;
  al_des_prev_ = o.al_des;
  out = RmaxControls::from_array(c);

  publish_signals(o, q_des, c, k.e_o.norm(), k.e_i.norm());
  return check_finite(t, nav, o, c);
}

std::vector<std::string> AdaptiveController::log_columns() {
  std::vector<std::string> c;
  const char* xyz[3] = {"x", "y", "z"};
  const char* rpy[3] = {"roll", "pitch", "yaw"};
  for (const char* n :
       {"ctrl_p_rm_", "ctrl_v_rm_", "ctrl_a_rm_", "ctrl_a_pd_", "ctrl_a_ad_", "ctrl_a_h_"}) {
    const std::string unit = std::string(n) == "ctrl_p_rm_"   ? "_m"
                             : std::string(n) == "ctrl_v_rm_" ? "_mps"
                                                              : "_mps2";
    for (const char* a : xyz) c.push_back(std::string(n) + a + unit);
  }
  for (const char* a : rpy) c.push_back(std::string("ctrl_att_rm_") + a + "_rad");
  for (const char* a : rpy) c.push_back(std::string("ctrl_att_des_") + a + "_rad");
  for (const char* n : {"ctrl_al_rm_", "ctrl_al_pd_", "ctrl_al_ad_", "ctrl_al_h_"})
    for (const char* a : rpy) c.push_back(std::string(n) + a + "_radps2");
  for (const char* a : {"collective", "lon_cyclic", "lat_cyclic", "pedal"})
    c.push_back(std::string("ctrl_cmd_") + a + "_rad");
  c.push_back("ctrl_collective_power_bound_rad");
  c.push_back("ctrl_power_limited");
  c.push_back("ctrl_power_available_est_W");
  c.push_back("ctrl_power_required_est_W");
  c.push_back("ctrl_power_saturation_sensed");
  c.push_back("ctrl_rotor_speed_ratio");
  c.push_back("ctrl_nn_w_norm");
  c.push_back("ctrl_nn_v_norm");
  c.push_back("ctrl_err_outer_m");
  c.push_back("ctrl_err_inner_rad");
  c.push_back("ctrl_mode");
  return c;
}

void AdaptiveController::append_log_values(std::vector<double>& out) const {
  const ControllerSignals& s = sig_;
  for (const Vector3d* v : {&s.p_rm, &s.v_rm, &s.a_rm, &s.a_pd, &s.a_ad, &s.a_h, &s.att_rm,
                            &s.att_des, &s.al_rm, &s.al_pd, &s.al_ad, &s.al_h})
    for (int k = 0; k < 3; ++k) out.push_back((*v)[k]);
  for (double d : s.delta_cmd) out.push_back(d);
  out.push_back(s.collective_power_bound);
  out.push_back(s.power_limited ? 1.0 : 0.0);
  out.push_back(s.power_available_W);
  out.push_back(s.power_required_W);
  out.push_back(s.power_saturation_sensed ? 1.0 : 0.0);
  out.push_back(s.rotor_speed_ratio);
  out.push_back(s.w_norm);
  out.push_back(s.v_norm);
  out.push_back(s.e_outer);
  out.push_back(s.e_inner);
  out.push_back(static_cast<double>(static_cast<int>(s.mode)));
}

}  // namespace ofn::vehicle
