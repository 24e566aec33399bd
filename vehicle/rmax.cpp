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

// The state vector's pieces, as the right-hand side reads them.
struct StateView {
  Vector3d p_W, v_W;
  Eigen::Quaterniond q_raw;  // as stored (unnormalised)
  Eigen::Matrix3d R;         // rotation of the normalised quaternion
  Vector3d w;
  double a1 = 0.0, b1 = 0.0, omega = 0.0, gov = 0.0;
  double act[4] = {};
};

// Forces and moments summed over the model's parts, and what the outputs report of them.
struct Loads {
  Vector3d F_B = Vector3d::Zero();   // aerodynamic forces, body
  Vector3d M_B = Vector3d::Zero();   // all moments about the c.g., body
  Vector3d F_gW = Vector3d::Zero();  // ground forces, world
  RotorSolution mr, tr;
  double q_load = 0.0;
  double fus_power = 0.0;
  double a1_ss = 0.0, b1_ss = 0.0;
  int contacts = 0;
  double ground_n = 0.0;
};

// The engine and governor's power terms.
struct Governor {
  double p_cmd = 0.0, p_lim = 0.0, p_eng = 0.0;
  bool saturated = false;
};

// Reads the state; false if the attitude quaternion cannot be normalised.
bool read_state(const double* x, StateView* s) {
  s->p_W = Vector3d(x[st::kP], x[st::kP + 1], x[st::kP + 2]);
  s->v_W = Vector3d(x[st::kV], x[st::kV + 1], x[st::kV + 2]);
  s->q_raw = Eigen::Quaterniond(x[st::kQ], x[st::kQ + 1], x[st::kQ + 2], x[st::kQ + 3]);
  const double qn = s->q_raw.norm();
  if (!(qn > 1e-9) || !std::isfinite(qn)) return false;
  const Eigen::Quaterniond q(s->q_raw.coeffs() / qn);
  s->R = q.toRotationMatrix();
  s->w = Vector3d(x[st::kW], x[st::kW + 1], x[st::kW + 2]);
  s->a1 = x[st::kA1];
  s->b1 = x[st::kB1];
  s->omega = x[st::kOmega];
  s->gov = x[st::kGov];
  for (int i = 0; i < 4; ++i) s->act[i] = x[st::kAct + i];
  return true;
}

// Kinematics: position and attitude derivatives.
void kinematics(const StateView& s, double* xd) {
  for (int i = 0; i < 3; ++i) xd[st::kP + i] = s.v_W[i];
  // q_dot = 1/2 q (x) (0, w), on the stored (unnormalised) quaternion.
  const Vector3d& w = s.w;
  const double qw = s.q_raw.w(), qx = s.q_raw.x(), qy = s.q_raw.y(), qz = s.q_raw.z();
  xd[st::kQ] = 0.5 * (-qx * w.x() - qy * w.y() - qz * w.z());
  xd[st::kQ + 1] = 0.5 * (qw * w.x() + qy * w.z() - qz * w.y());
  xd[st::kQ + 2] = 0.5 * (qw * w.y() + qz * w.x() - qx * w.z());
  xd[st::kQ + 3] = 0.5 * (qw * w.z() + qx * w.y() - qy * w.x());
}

// Actuators: command clamped to the position limits, first-order lag, rate limit.
void actuator_rates(const RmaxParams& p, const RmaxInputs& in, const StateView& s, double* xd) {
  const auto cmd = in.cmd.as_array();
  for (int i = 0; i < 4; ++i) {
    const auto& a = p.actuators[i];
    const double c = std::clamp(cmd[i], a.min, a.max);
    const double rate = (c - s.act[i]) / a.time_constant;
    xd[st::kAct + i] = std::clamp(rate, -a.rate_max, a.rate_max);
  }
}

// Main rotor: TPP normal `n`, axial and in-plane airspeed at the hub, inflow and thrust; then
// first-order TPP flapping (cyclic input, flap-back from in-plane airspeed, rate lag).
bool main_rotor(const RmaxParams& p, const StateView& s, const Vector3d& v_rel_B, Vector3d* n_out,
                Loads* L, double* xd, const char** failure) {
  const double rho = p.air_density;
  const Vector3d& w = s.w;
  const double a1 = s.a1, b1 = s.b1, omega = s.omega;
  const Vector3d v_hub = v_rel_B + w.cross(p.r_hub_B);
  const double sa = std::sin(a1), ca = std::cos(a1), sb = std::sin(b1), cb = std::cos(b1);
  const Vector3d n(sa, sb * ca, ca * cb);
  const double v_ax = v_hub.dot(n);
  const Vector3d v_ip = v_hub - v_ax * n;
  L->mr = solve_rotor_speeds(p.main_rotor, rho, omega, s.act[0], v_ip.norm(), v_ax);
  const RotorSolution& mr = L->mr;
  if (!mr.ok) {
    if (failure) *failure = "main rotor inflow/thrust";
    return false;
  }
  const Vector3d F_mr = mr.thrust * n;
  L->F_B += F_mr;
  L->M_B += p.r_hub_B.cross(F_mr);
  L->M_B += Vector3d(-p.hub_stiffness * b1, p.hub_stiffness * a1, 0.0);
  L->M_B.z() -= mr.torque;  // reaction of a rotor turning about +z

  const double tip = omega * p.main_rotor.radius;
  double fb_x = 0.0, fb_y = 0.0;
  if (std::abs(tip) >= 1.0) {
    const double k = p.flapback_factor * 2.0 * (4.0 / 3.0 * s.act[0] - mr.lambda);
    fb_x = k * v_ip.x() / tip;
    fb_y = k * v_ip.y() / tip;
  }
  L->a1_ss = p.lon_cyclic_gain * s.act[1] - fb_x;
  L->b1_ss = -p.lat_cyclic_gain * s.act[2] - fb_y;
  xd[st::kA1] = -w.y() - (a1 - L->a1_ss) / p.flap_time_constant;
  xd[st::kB1] = w.x() - (b1 - L->b1_ss) / p.flap_time_constant;
  *n_out = n;
  return true;
}

// Tail rotor: thrust along -y_B.
bool tail_rotor(const RmaxParams& p, const StateView& s, const Vector3d& v_rel_B, Loads* L,
                const char** failure) {
  const Vector3d v_tr = v_rel_B + s.w.cross(p.r_tail_B);
  const double v_ax_tr = -v_tr.y();
  const double v_ip_tr = std::sqrt(v_tr.x() * v_tr.x() + v_tr.z() * v_tr.z());
  L->tr = solve_rotor_speeds(p.tail_rotor, p.air_density, s.omega * p.tail_gear_ratio, s.act[3],
                             v_ip_tr, v_ax_tr);
  if (!L->tr.ok) {
    if (failure) *failure = "tail rotor inflow/thrust";
    return false;
  }
  const Vector3d F_tr(0.0, -L->tr.thrust, 0.0);
  L->F_B += F_tr;
  L->M_B += p.r_tail_B.cross(F_tr);
  return true;
}

// Fuselage drag in three axes (including the rotor downwash), horizontal stabiliser (normal z_B,
// in the main-rotor downwash), vertical fin (normal y_B, optionally in the tail-rotor wash).
void fuselage_and_surfaces(const RmaxParams& p, const StateView& s, const Vector3d& v_rel_B,
                           const Vector3d& n, Loads* L) {
  const double rho = p.air_density;
  const Vector3d& w = s.w;
  {
    const Vector3d vf = v_rel_B + p.fuselage_downwash_factor * L->mr.v_induced * n;
    const double V = vf.norm();
    const Vector3d& S = p.fuselage_drag_area;
    const Vector3d F_f = -0.5 * rho * V * Vector3d(S.x() * vf.x(), S.y() * vf.y(), S.z() * vf.z());
    L->F_B += F_f;
    L->fus_power = -F_f.dot(v_rel_B);
  }
  {
    const Vector3d vs =
        v_rel_B + w.cross(p.r_stab_B) + p.stab_downwash_factor * L->mr.v_induced * n;
    const double ua = std::sqrt(vs.x() * vs.x() + vs.y() * vs.y());
    const Vector3d F_s(
        0.0, 0.0, surface_force(rho, p.stab_area, p.stab_lift_slope, p.surface_cd90, vs.z(), ua));
    L->F_B += F_s;
    L->M_B += p.r_stab_B.cross(F_s);
  }
  {
    const Vector3d vf = v_rel_B + w.cross(p.r_fin_B) +
                        p.fin_wash_factor * L->tr.v_induced * Vector3d(0.0, -1.0, 0.0);
    const double ua = std::sqrt(vf.x() * vf.x() + vf.z() * vf.z());
    const Vector3d F_v(
        0.0, surface_force(rho, p.fin_area, p.fin_lift_slope, p.surface_cd90, vf.y(), ua), 0.0);
    L->F_B += F_v;
    L->M_B += p.r_fin_B.cross(F_v);
  }
}

// Skids: spring-damper normal force and regularised Coulomb friction at four points.
void skid_contacts(const RmaxParams& p, const RmaxInputs& in, const StateView& s, Loads* L) {
  const Eigen::Matrix3d& R = s.R;
  for (const Vector3d& rc : p.skid_points_B) {
    const Vector3d pc = s.p_W + R * rc;
    const double depth = in.ground_height - pc.z();
    if (depth <= 0.0) continue;
    const Vector3d vc = s.v_W + R * s.w.cross(rc);
    const double fn = p.ground_stiffness * depth - p.ground_damping * vc.z();
    if (fn <= 0.0) continue;
    const double vt =
        std::sqrt(vc.x() * vc.x() + vc.y() * vc.y() + p.friction_speed * p.friction_speed);
    const Vector3d Fc(-p.ground_friction * fn * vc.x() / vt, -p.ground_friction * fn * vc.y() / vt,
                      fn);
    L->F_gW += Fc;
    L->M_B += rc.cross(R.transpose() * Fc);
    ++L->contacts;
    L->ground_n += fn;
  }
}

// All aerodynamic and ground loads, in the order of the header's list.
bool aerodynamic_loads(const RmaxParams& p, const RmaxInputs& in, const StateView& s, Loads* L,
                       double* xd, const char** failure) {
  const Vector3d v_rel_B = s.R.transpose() * (s.v_W - in.wind_W);
  Vector3d n;
  if (!main_rotor(p, s, v_rel_B, &n, L, xd, failure)) return false;
  if (!tail_rotor(p, s, v_rel_B, L, failure)) return false;
  L->q_load = L->mr.torque + p.tail_gear_ratio * L->tr.torque;
  fuselage_and_surfaces(p, s, v_rel_B, n, L);
  skid_contacts(p, in, s, L);
  return true;
}

// Engine and governor: PI power command on the relative speed error, limited by the available
// power (torque-limited below the governed speed), integrator frozen while saturated.
Governor engine_and_governor(const RmaxParams& p, const RmaxInputs& in, const StateView& s,
                             double q_load, double* xd) {
  Governor g;
  const double omega = s.omega;
  const double e = (p.rotor_speed - omega) / p.rotor_speed;
  g.p_cmd = p.rated_power_W * (p.governor_kp * e + p.governor_ki * s.gov);
  g.p_lim = std::max(in.available_power_W, 0.0) * std::clamp(omega / p.rotor_speed, 0.0, 1.0);
  g.p_eng = std::clamp(g.p_cmd, 0.0, g.p_lim);
  g.saturated = g.p_cmd > g.p_lim || g.p_cmd < 0.0;
  const bool wind_up = (g.p_cmd >= g.p_lim && e > 0.0) || (g.p_cmd <= 0.0 && e < 0.0);
  xd[st::kGov] = wind_up ? 0.0 : e;
  const double q_eng = g.p_eng / std::max(omega, 1.0);
  xd[st::kOmega] = (q_eng - q_load) / p.rotor_inertia;
  return g;
}

// Rigid body: translational in W, rotational in B.
void rigid_body(const RmaxParams& p, const StateView& s, const Loads& L, Vector3d* a_W_out,
                Vector3d* w_dot_out, double* xd) {
  const Vector3d& w = s.w;
  const Vector3d a_W = (s.R * L.F_B + L.F_gW) / p.mass - Vector3d(0.0, 0.0, p.gravity);
  Eigen::Matrix3d I;
  I << p.inertia_diag.x(), 0.0, -p.ixz, 0.0, p.inertia_diag.y(), 0.0, -p.ixz, 0.0,
      p.inertia_diag.z();
  const Vector3d w_dot = I.inverse() * (L.M_B - w.cross(I * w));
  for (int i = 0; i < 3; ++i) {
    xd[st::kV + i] = a_W[i];
    xd[st::kW + i] = w_dot[i];
  }
  *a_W_out = a_W;
  *w_dot_out = w_dot;
}

// False, naming the first non-finite quantity, if any derivative is not finite.
bool derivatives_finite(const double* xd, const Vector3d& a_W, const Vector3d& w_dot,
                        const char** failure) {
  bool finite = true;
  for (int i = 0; i < st::kN; ++i) finite = finite && std::isfinite(xd[i]);
  if (finite) return true;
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

void fill_outputs(const StateView& s, const Loads& L, const Governor& g, const Vector3d& a_W,
                  const Vector3d& w_dot, RmaxOutputs* out) {
  out->a_W = a_W;
  out->w_dot_B = w_dot;
  out->force_B = L.F_B;
  out->moment_B = L.M_B;
  out->main = L.mr;
  out->tail = L.tr;
  out->shaft_power_W = L.q_load * s.omega;
  out->engine_power_W = g.p_eng;
  out->power_command_W = g.p_cmd;
  out->power_limit_W = g.p_lim;
  out->governor_saturated = g.saturated;
  out->fuselage_drag_power_W = L.fus_power;
  out->a1_steady = L.a1_ss;
  out->b1_steady = L.b1_ss;
  out->contacts = L.contacts;
  out->ground_force_N = L.ground_n;
}

}  // namespace

bool rmax_derivatives(const RmaxParams& p, const RmaxInputs& in, const double* x, double* xd,
                      RmaxOutputs* out, const char** failure) {
  StateView s;
  if (!read_state(x, &s)) {
    if (failure) *failure = "attitude quaternion";
    return false;
  }
  kinematics(s, xd);
  actuator_rates(p, in, s, xd);
  Loads loads;
  Governor gov;
  if (p.aerodynamics) {
    if (!aerodynamic_loads(p, in, s, &loads, xd, failure)) return false;
    gov = engine_and_governor(p, in, s, loads.q_load, xd);
  } else {
    xd[st::kA1] = 0.0;
    xd[st::kB1] = 0.0;
    xd[st::kOmega] = 0.0;
    xd[st::kGov] = 0.0;
  }
  Vector3d a_W, w_dot;
  rigid_body(p, s, loads, &a_W, &w_dot, xd);
  if (!derivatives_finite(xd, a_W, w_dot, failure)) return false;
  if (out) fill_outputs(s, loads, gov, a_W, w_dot, out);
  return true;
}

// Bridges ARKODE's C callback to the model.
struct RmaxModelAccess {
  static int rhs(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user) {
    auto* m = static_cast<RmaxModel*>(user);
    const char* what = nullptr;
    if (!rmax_derivatives(m->params_, m->held_inputs(), N_VGetArrayPointer(y),
                          N_VGetArrayPointer(ydot), nullptr, &what)) {
      m->failure_ = what;
      return -1;
    }
    return 0;
  }
};

RmaxModel::RmaxModel(const RmaxParams& params, std::uint64_t seed) : params_(params) {
  rt_.available_power_W = params_.initial_available_power();
  rt_.steady_wind_W = params_.wind_W;
  wind_W_ = rt_.steady_wind_W;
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
  ERKStepSetErrFile(mem, nullptr);  // failures are reported through Status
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
  rt_.ground_height = ground_height;
  double lowest = 0.0;
  for (const auto& rc : params_.skid_points_B) lowest = std::min(lowest, rc.z());
  const double deflection = params_.mass * params_.gravity / (4.0 * params_.ground_stiffness);
  const Vector3d p(p_xy_W.x(), p_xy_W.y(), ground_height - lowest - deflection);
  cmd_ = c;
  x_ = make_rmax_state(p, Vector3d::Zero(), rmax_attitude(0.0, 0.0, yaw), Vector3d::Zero(), c,
                       params_.rotor_speed, 0.0);
  t_ = 0.0;
  update_outputs();
  // Start the governor integrator at the power the rotor absorbs at rest.
  x_[st::kGov] = governor_state_for_power(params_, out_.shaft_power_W);
  outputs_valid_ = false;
}

core::VehicleState RmaxModel::state() const {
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
  if (!rmax_derivatives(params_, held_inputs(), x_.data(), xd.data(), &out_, &output_failure_)) {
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

core::Status RmaxModel::integrate(double h) {
  if (!(h > 0.0) || !std::isfinite(h)) return core::failure("rmax: step must be > 0");
  if (params_.turbulence.enabled) {
    turbulence_.step(h);
    wind_W_ = rt_.steady_wind_W + turbulence_.velocity_W();
  } else {
    wind_W_ = rt_.steady_wind_W;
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
    return core::failure(std::string("rmax: non-finite ") +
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
        return core::failure(std::string("rmax: non-finite ") + b.name +
                             " at t=" + std::to_string(t_));
    }
  }
  std::copy(yd, yd + st::kN, x_.data());
  const double qn = x_.segment<4>(st::kQ).norm();
  x_.segment<4>(st::kQ) /= qn;
  t_ += h;
  outputs_valid_ = false;
  return core::Status::good();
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
