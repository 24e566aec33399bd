#include "vehicle/rmax.h"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace ofn::vehicle {

using Eigen::Vector3d;
namespace st = rmax_state;

RmaxControls controls_from_normalized(const RmaxParams& p, const std::array<double, 4>& n) {
  std::array<double, 4> out{};
  for (int i = 0; i < 4; ++i) {
    const auto& a = p.actuators[i];
    out[i] = 0.5 * (a.max + a.min) + 0.5 * (a.max - a.min) * n[i];
  }
  return RmaxControls::from_array(out);
}

std::array<double, 4> normalized_from_controls(const RmaxParams& p, const RmaxControls& c) {
  const auto v = c.as_array();
  std::array<double, 4> out{};
  for (int i = 0; i < 4; ++i) {
    const auto& a = p.actuators[i];
    out[i] = (v[i] - 0.5 * (a.max + a.min)) / (0.5 * (a.max - a.min));
  }
  return out;
}

Eigen::Quaterniond rmax_attitude(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(-pitch, Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Vector3d::UnitX()));
}

Eigen::Vector3d rmax_euler(const Eigen::Quaterniond& q_WB) {
  const Eigen::Matrix3d r = q_WB.normalized().toRotationMatrix();
  // r = Rz(y) Ry(t) Rx(f) with t = -pitch: r(2,0) = -sin t, r(2,1) = cos t sin f, r(2,2) = cos t
  // cos f.
  const double t = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double f = std::atan2(r(2, 1), r(2, 2));
  const double y = std::atan2(r(1, 0), r(0, 0));
  return {f, -t, y};
}

RmaxStateVector make_rmax_state(const Vector3d& p_W, const Vector3d& v_W,
                                const Eigen::Quaterniond& q_WB, const Vector3d& w_B,
                                const RmaxControls& c, double omega, double gov) {
  RmaxStateVector x = RmaxStateVector::Zero();
  x.segment<3>(st::kP) = p_W;
  x.segment<3>(st::kV) = v_W;
  const Eigen::Quaterniond q = q_WB.normalized();
  x[st::kQ] = q.w();
  x[st::kQ + 1] = q.x();
  x[st::kQ + 2] = q.y();
  x[st::kQ + 3] = q.z();
  x.segment<3>(st::kW) = w_B;
  x[st::kOmega] = omega;
  x[st::kGov] = gov;
  const auto a = c.as_array();
  for (int i = 0; i < 4; ++i) x[st::kAct + i] = a[i];
  return x;
}

double governor_state_for_power(const RmaxParams& p, double power_W) {
  if (!(p.governor_ki > 0.0)) return 0.0;
  return power_W / (p.rated_power_W * p.governor_ki);
}

namespace {

// Normal force of a flat lifting surface with normal component `wn` of the relative air
// velocity and in-plane magnitude `ua`: -1/2 rho S (a wn ua + C_N90 wn |wn|). Lift slope at small
// angles, flat-plate force at 90 degrees, smooth in between.
double surface_force(double rho, double area, double slope, double cd90, double wn, double ua) {
  return -0.5 * rho * area * (slope * wn * ua + cd90 * wn * std::abs(wn));
}

}  // namespace

bool rmax_derivatives(const RmaxParams& p, const RmaxInputs& in, const double* x, double* xd,
                      RmaxOutputs* out, const char** failure) {
  const Vector3d v_W(x[st::kV], x[st::kV + 1], x[st::kV + 2]);
  const Eigen::Quaterniond q_raw(x[st::kQ], x[st::kQ + 1], x[st::kQ + 2], x[st::kQ + 3]);
  const double qn = q_raw.norm();
  if (!(qn > 1e-9) || !std::isfinite(qn)) {
    if (failure) *failure = "attitude quaternion";
    return false;
  }
  const Eigen::Quaterniond q(q_raw.coeffs() / qn);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Vector3d w(x[st::kW], x[st::kW + 1], x[st::kW + 2]);
  const double a1 = x[st::kA1];
  const double b1 = x[st::kB1];
  const double omega = x[st::kOmega];
  const double gov = x[st::kGov];
  double act[4];
  for (int i = 0; i < 4; ++i) act[i] = x[st::kAct + i];

  // Kinematics.
  for (int i = 0; i < 3; ++i) xd[st::kP + i] = v_W[i];
  // q_dot = 1/2 q (x) (0, w), on the stored (unnormalised) quaternion.
  {
    const double qw = q_raw.w(), qx = q_raw.x(), qy = q_raw.y(), qz = q_raw.z();
    xd[st::kQ] = 0.5 * (-qx * w.x() - qy * w.y() - qz * w.z());
    xd[st::kQ + 1] = 0.5 * (qw * w.x() + qy * w.z() - qz * w.y());
    xd[st::kQ + 2] = 0.5 * (qw * w.y() + qz * w.x() - qx * w.z());
    xd[st::kQ + 3] = 0.5 * (qw * w.z() + qx * w.y() - qy * w.x());
  }

  // Actuators: command clamped to the position limits, first-order lag, rate limit.
  {
    const auto cmd = in.cmd.as_array();
    for (int i = 0; i < 4; ++i) {
      const auto& a = p.actuators[i];
      const double c = std::clamp(cmd[i], a.min, a.max);
      const double rate = (c - act[i]) / a.time_constant;
      xd[st::kAct + i] = std::clamp(rate, -a.rate_max, a.rate_max);
    }
  }

  Vector3d F_B = Vector3d::Zero();   // aerodynamic forces, body
  Vector3d M_B = Vector3d::Zero();   // all moments about the c.g., body
  Vector3d F_gW = Vector3d::Zero();  // ground forces, world
  RotorSolution mr, tr;
  double q_load = 0.0;
  double fus_power = 0.0;
  double a1_ss = 0.0, b1_ss = 0.0;
  int contacts = 0;
  double ground_n = 0.0;
  const double rho = p.air_density;

  if (p.aerodynamics) {
    const Vector3d v_rel_B = R.transpose() * (v_W - in.wind_W);

    // Main rotor: TPP normal, axial and in-plane airspeed at the hub, inflow and thrust.
    const Vector3d v_hub = v_rel_B + w.cross(p.r_hub_B);
    const double sa = std::sin(a1), ca = std::cos(a1), sb = std::sin(b1), cb = std::cos(b1);
    const Vector3d n(sa, sb * ca, ca * cb);
    const double v_ax = v_hub.dot(n);
    const Vector3d v_ip = v_hub - v_ax * n;
    mr = solve_rotor_speeds(p.main_rotor, rho, omega, act[0], v_ip.norm(), v_ax);
    if (!mr.ok) {
      if (failure) *failure = "main rotor inflow/thrust";
      return false;
    }
    const Vector3d F_mr = mr.thrust * n;
    F_B += F_mr;
    M_B += p.r_hub_B.cross(F_mr);
    M_B += Vector3d(-p.hub_stiffness * b1, p.hub_stiffness * a1, 0.0);
    M_B.z() -= mr.torque;  // reaction of a rotor turning about +z

    // First-order TPP flapping: cyclic input, flap-back from in-plane airspeed, rate lag.
    const double tip = omega * p.main_rotor.radius;
    double fb_x = 0.0, fb_y = 0.0;
    if (std::abs(tip) >= 1.0) {
      const double k = p.flapback_factor * 2.0 * (4.0 / 3.0 * act[0] - mr.lambda);
      fb_x = k * v_ip.x() / tip;
      fb_y = k * v_ip.y() / tip;
    }
    a1_ss = p.lon_cyclic_gain * act[1] - fb_x;
    b1_ss = -p.lat_cyclic_gain * act[2] - fb_y;
    xd[st::kA1] = -w.y() - (a1 - a1_ss) / p.flap_time_constant;
    xd[st::kB1] = w.x() - (b1 - b1_ss) / p.flap_time_constant;

    // Tail rotor: thrust along -y_B.
    const Vector3d v_tr = v_rel_B + w.cross(p.r_tail_B);
    const double v_ax_tr = -v_tr.y();
    const double v_ip_tr = std::sqrt(v_tr.x() * v_tr.x() + v_tr.z() * v_tr.z());
    tr = solve_rotor_speeds(p.tail_rotor, rho, omega * p.tail_gear_ratio, act[3], v_ip_tr, v_ax_tr);
    if (!tr.ok) {
      if (failure) *failure = "tail rotor inflow/thrust";
      return false;
    }
    const Vector3d F_tr(0.0, -tr.thrust, 0.0);
    F_B += F_tr;
    M_B += p.r_tail_B.cross(F_tr);
    q_load = mr.torque + p.tail_gear_ratio * tr.torque;

    // Fuselage drag in three axes, including the rotor downwash.
    {
      const Vector3d vf = v_rel_B + p.fuselage_downwash_factor * mr.v_induced * n;
      const double V = vf.norm();
      const Vector3d& S = p.fuselage_drag_area;
      const Vector3d F_f =
          -0.5 * rho * V * Vector3d(S.x() * vf.x(), S.y() * vf.y(), S.z() * vf.z());
      F_B += F_f;
      fus_power = -F_f.dot(v_rel_B);
    }
    // Horizontal stabiliser (normal z_B), in the main-rotor downwash.
    {
      const Vector3d vs = v_rel_B + w.cross(p.r_stab_B) + p.stab_downwash_factor * mr.v_induced * n;
      const double ua = std::sqrt(vs.x() * vs.x() + vs.y() * vs.y());
      const Vector3d F_s(
          0.0, 0.0, surface_force(rho, p.stab_area, p.stab_lift_slope, p.surface_cd90, vs.z(), ua));
      F_B += F_s;
      M_B += p.r_stab_B.cross(F_s);
    }
    // Vertical fin (normal y_B), optionally in the tail-rotor wash.
    {
      const Vector3d vf = v_rel_B + w.cross(p.r_fin_B) +
                          p.fin_wash_factor * tr.v_induced * Vector3d(0.0, -1.0, 0.0);
      const double ua = std::sqrt(vf.x() * vf.x() + vf.z() * vf.z());
      const Vector3d F_v(
          0.0, surface_force(rho, p.fin_area, p.fin_lift_slope, p.surface_cd90, vf.y(), ua), 0.0);
      F_B += F_v;
      M_B += p.r_fin_B.cross(F_v);
    }
    // Skids: spring-damper normal force and regularised Coulomb friction at four points.
    for (const Vector3d& rc : p.skid_points_B) {
      const Vector3d pc = Vector3d(x[st::kP], x[st::kP + 1], x[st::kP + 2]) + R * rc;
      const double depth = in.ground_height - pc.z();
      if (depth <= 0.0) continue;
      const Vector3d vc = v_W + R * w.cross(rc);
      const double fn = p.ground_stiffness * depth - p.ground_damping * vc.z();
      if (fn <= 0.0) continue;
      const double vt =
          std::sqrt(vc.x() * vc.x() + vc.y() * vc.y() + p.friction_speed * p.friction_speed);
      const Vector3d Fc(-p.ground_friction * fn * vc.x() / vt,
                        -p.ground_friction * fn * vc.y() / vt, fn);
      F_gW += Fc;
      M_B += rc.cross(R.transpose() * Fc);
      ++contacts;
      ground_n += fn;
    }
  }

  // Engine and governor: PI power command on the relative speed error, limited by the available
  // power (torque-limited below the governed speed), integrator frozen while saturated.
  double p_cmd = 0.0, p_lim = 0.0, p_eng = 0.0;
  bool saturated = false;
  if (p.aerodynamics) {
    const double e = (p.rotor_speed - omega) / p.rotor_speed;
    p_cmd = p.rated_power_W * (p.governor_kp * e + p.governor_ki * gov);
    p_lim = std::max(in.available_power_W, 0.0) * std::clamp(omega / p.rotor_speed, 0.0, 1.0);
    p_eng = std::clamp(p_cmd, 0.0, p_lim);
    saturated = p_cmd > p_lim || p_cmd < 0.0;
    const bool wind_up = (p_cmd >= p_lim && e > 0.0) || (p_cmd <= 0.0 && e < 0.0);
    xd[st::kGov] = wind_up ? 0.0 : e;
    const double q_eng = p_eng / std::max(omega, 1.0);
    xd[st::kOmega] = (q_eng - q_load) / p.rotor_inertia;
  } else {
    xd[st::kA1] = 0.0;
    xd[st::kB1] = 0.0;
    xd[st::kOmega] = 0.0;
    xd[st::kGov] = 0.0;
  }

  // Rigid body: translational in W, rotational in B.
  const Vector3d a_W = (R * F_B + F_gW) / p.mass - Vector3d(0.0, 0.0, p.gravity);
  Eigen::Matrix3d I;
  I << p.inertia_diag.x(), 0.0, -p.ixz, 0.0, p.inertia_diag.y(), 0.0, -p.ixz, 0.0,
      p.inertia_diag.z();
  const Vector3d w_dot = I.inverse() * (M_B - w.cross(I * w));
  for (int i = 0; i < 3; ++i) {
    xd[st::kV + i] = a_W[i];
    xd[st::kW + i] = w_dot[i];
  }

  bool finite = true;
  for (int i = 0; i < st::kN; ++i) finite = finite && std::isfinite(xd[i]);
  if (!finite) {
    if (failure) {
      if (!a_W.allFinite())
        *failure = "translational acceleration";
      else if (!w_dot.allFinite())
        *failure = "angular acceleration";
      else if (!std::isfinite(xd[st::kOmega]))
        *failure = "rotor speed derivative";
      else
        *failure = "state derivative";
    }
    return false;
  }
  if (out) {
    out->a_W = a_W;
    out->w_dot_B = w_dot;
    out->force_B = F_B;
    out->moment_B = M_B;
    out->main = mr;
    out->tail = tr;
    out->shaft_power_W = q_load * omega;
    out->engine_power_W = p_eng;
    out->power_command_W = p_cmd;
    out->power_limit_W = p_lim;
    out->governor_saturated = saturated;
    out->fuselage_drag_power_W = fus_power;
    out->a1_steady = a1_ss;
    out->b1_steady = b1_ss;
    out->contacts = contacts;
    out->ground_force_N = ground_n;
  }
  return true;
}

// Bridges ARKODE's C callback to the model.
struct RmaxModelAccess {
  static int rhs(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user) {
    auto* m = static_cast<RmaxModel*>(user);
    const char* what = nullptr;
    if (!rmax_derivatives(m->params_, m->inputs_, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot),
                          nullptr, &what)) {
      m->failure_ = what;
      return -1;
    }
    return 0;
  }
};

RmaxModel::RmaxModel(const RmaxParams& params, std::uint64_t seed) : params_(params) {
  inputs_.available_power_W = params_.initial_available_power();
  steady_wind_W_ = params_.wind_W;
  inputs_.wind_W = steady_wind_W_;
  if (params_.turbulence.enabled) {
    turbulence_ = DrydenTurbulence(
        dryden_low_altitude(params_.turbulence.altitude, params_.turbulence.wind_speed_20ft),
        params_.turbulence.airspeed, seed);
  }
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  ctx_ = ctx;
  N_Vector y = N_VNew_Serial(st::kN, ctx);
  y_ = y;
  x_ = make_rmax_state(Vector3d::Zero(), Vector3d::Zero(), Eigen::Quaterniond::Identity(),
                       Vector3d::Zero(), RmaxControls{}, params_.rotor_speed, 0.0);
  std::copy(x_.data(), x_.data() + st::kN, N_VGetArrayPointer(y));
  void* mem = ERKStepCreate(&RmaxModelAccess::rhs, 0.0, y, ctx);
  mem_ = mem;
  ERKStepSetUserData(mem, this);
  ERKStepSetErrFile(mem, nullptr);  // failures are reported through StepStatus
  // Classical 4th-order Runge-Kutta (no embedding: fixed step only).
  sunrealtype c[4] = {0.0, 0.5, 0.5, 1.0};
  sunrealtype A[16] = {0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0,
                       0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0};
  sunrealtype b[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
  ARKodeButcherTable table = ARKodeButcherTable_Create(4, 4, 0, c, A, b, nullptr);
  ERKStepSetTable(mem, table);
  ARKodeButcherTable_Free(table);
  ERKStepSetFixedStep(mem, 0.01);
  h_last_ = 0.01;
  ERKStepSetMaxNumSteps(mem, 10);
}

RmaxModel::~RmaxModel() {
  void* mem = mem_;
  ERKStepFree(&mem);
  N_VDestroy(static_cast<N_Vector>(y_));
  SUNContext ctx = static_cast<SUNContext>(ctx_);
  SUNContext_Free(&ctx);
}

RmaxControls RmaxModel::actuator_positions() const {
  return {x_[st::kAct], x_[st::kAct + 1], x_[st::kAct + 2], x_[st::kAct + 3]};
}

void RmaxModel::set_state_vector(const RmaxStateVector& x) {
  x_ = x;
  t_ = 0.0;
  outputs_valid_ = false;
}

void RmaxModel::reset_on_ground(const Eigen::Vector2d& p_xy_W, double yaw, double ground_height,
                                const RmaxControls& c) {
  inputs_.ground_height = ground_height;
  double lowest = 0.0;
  for (const auto& rc : params_.skid_points_B) lowest = std::min(lowest, rc.z());
  const double deflection = params_.mass * params_.gravity / (4.0 * params_.ground_stiffness);
  const Vector3d p(p_xy_W.x(), p_xy_W.y(), ground_height - lowest - deflection);
  inputs_.cmd = c;
  x_ = make_rmax_state(p, Vector3d::Zero(), rmax_attitude(0.0, 0.0, yaw), Vector3d::Zero(), c,
                       params_.rotor_speed, 0.0);
  t_ = 0.0;
  update_outputs();
  // Start the governor integrator at the power the rotor absorbs at rest.
  x_[st::kGov] = governor_state_for_power(params_, out_.shaft_power_W);
  outputs_valid_ = false;
}

const core::VehicleState& RmaxModel::state() const {
  if (!outputs_valid_) update_outputs();
  return vstate_;
}

const RmaxOutputs& RmaxModel::outputs() const {
  if (!outputs_valid_) update_outputs();
  return out_;
}

void RmaxModel::update_outputs() const {
  RmaxStateVector xd;
  output_failure_ = nullptr;
  if (!rmax_derivatives(params_, inputs_, x_.data(), xd.data(), &out_, &output_failure_)) {
    out_.a_W.setConstant(std::nan(""));
  }
  outputs_valid_ = true;
  vstate_.p_W = x_.segment<3>(st::kP);
  vstate_.v_W = x_.segment<3>(st::kV);
  vstate_.a_W = out_.a_W;
  vstate_.q_WB = Eigen::Quaterniond(x_[st::kQ], x_[st::kQ + 1], x_[st::kQ + 2], x_[st::kQ + 3]);
  vstate_.w_B = x_.segment<3>(st::kW);
  vstate_.rotor_speed_rad_s = x_[st::kOmega];
  vstate_.power_W = out_.shaft_power_W;
  vstate_.on_ground = out_.contacts > 0;
}

core::StepStatus RmaxModel::integrate(double h) {
  if (!(h > 0.0) || !std::isfinite(h)) return core::StepStatus::fail("rmax: step must be > 0");
  if (params_.turbulence.enabled) {
    turbulence_.step(h);
    inputs_.wind_W = steady_wind_W_ + turbulence_.velocity_W();
  } else {
    inputs_.wind_W = steady_wind_W_;
  }
  N_Vector y = static_cast<N_Vector>(y_);
  double* yd = N_VGetArrayPointer(y);
  std::copy(x_.data(), x_.data() + st::kN, yd);
  ERKStepReset(mem_, 0.0, y);
  if (h != h_last_) {
    ERKStepSetFixedStep(mem_, h);
    h_last_ = h;
  }
  failure_ = nullptr;
  sunrealtype tret = 0.0;
  const int flag = ERKStepEvolve(mem_, h, y, &tret, ARK_ONE_STEP);
  if (flag < 0) {
    return core::StepStatus::fail(std::string("rmax: non-finite ") +
                                  (failure_ ? failure_ : "state (ARKODE error)") +
                                  " at t=" + std::to_string(t_));
  }
  // Blocks of the new state, checked before it is accepted.
  static constexpr struct {
    int first, count;
    const char* name;
  } kBlocks[] = {{st::kP, 3, "position"},
                 {st::kV, 3, "velocity"},
                 {st::kQ, 4, "attitude quaternion"},
                 {st::kW, 3, "body rates"},
                 {st::kA1, 2, "rotor flapping"},
                 {st::kOmega, 1, "rotor speed"},
                 {st::kGov, 1, "governor state"},
                 {st::kAct, 4, "actuator positions"}};
  for (const auto& b : kBlocks) {
    for (int i = 0; i < b.count; ++i) {
      if (!std::isfinite(yd[b.first + i]))
        return core::StepStatus::fail(std::string("rmax: non-finite ") + b.name +
                                      " at t=" + std::to_string(t_));
    }
  }
  std::copy(yd, yd + st::kN, x_.data());
  const double qn = x_.segment<4>(st::kQ).norm();
  x_.segment<4>(st::kQ) /= qn;
  t_ += h;
  outputs_valid_ = false;
  return core::StepStatus::good();
}

std::vector<std::string> rmax_log_columns() {
  return {"rotor_speed_rad_s", "shaft_power_W",      "engine_power_W", "power_limit_W",
          "power_available_W", "governor_saturated", "collective_rad", "lon_cyclic_rad",
          "lat_cyclic_rad",    "pedal_rad",          "a1_rad",         "b1_rad",
          "main_thrust_N",     "tail_thrust_N",      "wind_x_mps",     "wind_y_mps",
          "wind_z_mps"};
}

void rmax_log_values(const RmaxModel& m, std::vector<double>& out) {
  constexpr std::size_t kCols = 17;
  if (out.size() != kCols) out.resize(kCols);
  const RmaxOutputs& o = m.outputs();
  const RmaxStateVector& x = m.state_vector();
  const RmaxControls a = m.actuator_positions();
  out[0] = x[st::kOmega];
  out[1] = o.shaft_power_W;
  out[2] = o.engine_power_W;
  out[3] = o.power_limit_W;
  out[4] = m.available_power_W();
  out[5] = o.governor_saturated ? 1.0 : 0.0;
  out[6] = a.collective;
  out[7] = a.lon_cyclic;
  out[8] = a.lat_cyclic;
  out[9] = a.pedal;
  out[10] = x[st::kA1];
  out[11] = x[st::kB1];
  out[12] = o.main.thrust;
  out[13] = o.tail.thrust;
  out[14] = m.wind_W().x();
  out[15] = m.wind_W().y();
  out[16] = m.wind_W().z();
}

}  // namespace ofn::vehicle
