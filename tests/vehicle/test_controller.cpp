// Tests of the adaptive controller (vehicle/adaptive_controller.h, vehicle/nn.h) and the rmax
// vehicle (vehicle/rmax_vehicle.h), flown closed loop without the kernel at h = 0.01 s with the
// controller every step (the kernel's defaults).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "vehicle/adaptive_controller.h"
#include "vehicle/nn.h"
#include "vehicle/rmax_vehicle.h"
#include "vehicle/trim.h"

using namespace ofn;
using namespace ofn::vehicle;
using Eigen::Vector3d;

namespace {

constexpr double kFt = 0.3048;
constexpr double kH = 0.01;

RmaxVehicleConfig base_config() {
  RmaxVehicleConfig c;
  c.controller.yaw_osc_enabled = false;
  return c;
}

/// Closed loop: `command(t)` gives the command; `each(t, v)` sees every step.
struct Flight {
  double max_e_outer = 0.0;  ///< max |p_rm - p| [m]
  double rms_e_outer = 0.0;  ///< RMS |p_rm - p| [m]
  double max_w_norm = 0.0;
  double max_v_norm = 0.0;
  bool ok = true;
  std::string what;
};

Flight fly(RmaxVehicle& v, double duration,
           const std::function<core::CommandSample(double)>& command,
           const std::function<void(double, RmaxVehicle&)>& each = nullptr, double settle = 0.0) {
  Flight f;
  const long n = std::lround(duration / kH);
  double se = 0.0;
  long ne = 0;
  for (long k = 0; k < n; ++k) {
    const double t = k * kH;
    const core::CommandSample c = command(t);
    core::NavState nav = v.truth_nav();
    nav.t_s = t;
    auto st = v.control(t, c, nav);
    if (st.ok) st = v.integrate(kH);
    if (!st.ok) {
      f.ok = false;
      f.what = st.what;
      return f;
    }
    if (each) each(t + kH, v);
    const auto& s = v.controller().signals();
    if (t >= settle) {
      f.max_e_outer = std::max(f.max_e_outer, s.e_outer);
      se += s.e_outer * s.e_outer;
      ++ne;
    }
    f.max_w_norm = std::max(f.max_w_norm, s.w_norm);
    f.max_v_norm = std::max(f.max_v_norm, s.v_norm);
  }
  f.rms_e_outer = ne ? std::sqrt(se / ne) : 0.0;
  return f;
}

core::CommandSample hold(const Vector3d& p, double yaw = 0.0) {
  core::CommandSample c;
  c.p_W = p;
  c.yaw = yaw;
  c.valid = true;
  return c;
}

}  // namespace

TEST(ControllerLyapunov, SolvesTheLyapunovEquation) {
  for (double kp : {1.0, 2.25, 25.0})
    for (double kd : {1.8, 3.0, 8.0}) {
      const Vector3d P = lyapunov_2x2(kp, kd, 1.0, 2.0);
      Eigen::Matrix2d A, Pm, Q;
      A << 0, 1, -kp, -kd;
      Pm << P[0], P[1], P[1], P[2];
      Q << 1, 0, 0, 2;
      const Eigen::Matrix2d R = A.transpose() * Pm + Pm * A + Q;
      EXPECT_LT(R.norm(), 1e-12);
      // P positive definite (the error dynamics are stable).
      EXPECT_GT(P[0], 0.0);
      EXPECT_GT(P[0] * P[2] - P[1] * P[1], 0.0);
    }
}

TEST(ControllerHover, HoldsTrimmedHoverNearlyStill) {
  RmaxVehicle v(base_config(), 1);
  InitialCondition ic;
  ic.p_W = Vector3d(0, 0, 30);
  ASSERT_TRUE(v.reset(ic).ok);
  const Flight f = fly(v, 20.0, [&](double) { return hold(ic.p_W); });
  ASSERT_TRUE(f.ok) << f.what;
  const Vector3d e = v.state().p_W - ic.p_W;
  std::printf("[hover] max |p_rm-p| %.4f m, final |p-p_c| %.4f m\n", f.max_e_outer, e.norm());
  EXPECT_LT(e.norm(), 0.3);
}

TEST(ControllerClimb, Fig45HeightStep50To200FtFollowsTheReferenceModel) {
  RmaxVehicleConfig cfg = base_config();
  RmaxVehicle v(cfg, 1);
  InitialCondition ic;
  ic.p_W = Vector3d(0, 0, 50 * kFt);
  ASSERT_TRUE(v.reset(ic).ok);
  double max_vz = 0.0, max_h = 0.0;
  const Flight f = fly(
      v, 40.0, [&](double) { return hold(Vector3d(0, 0, 200 * kFt)); },
      [&](double, RmaxVehicle& x) {
        max_vz = std::max(max_vz, x.state().v_W.z());
        max_h = std::max(max_h, std::abs(x.controller().signals().a_h.z()));
      });
  ASSERT_TRUE(f.ok) << f.what;
  std::printf(
      "[fig45] max |p_rm-p| %.3f m (%.2f ft), rms %.3f m, max climb %.2f ft/s, max |a_h,z| "
      "%.3f m/s2, final h %.2f ft, |W| %.3f |V| %.3f\n",
      f.max_e_outer, f.max_e_outer / kFt, f.rms_e_outer, max_vz / kFt, max_h,
      v.state().p_W.z() / kFt, f.max_w_norm, f.max_v_norm);
  EXPECT_NEAR(v.state().p_W.z(), 200 * kFt, 0.5);
  EXPECT_LT(f.max_e_outer, 1.0);
}

namespace {

/// Fig. 45/46 climb at available power fraction `frac` (hedge on or off); prints a summary.
struct ClimbResult {
  Flight f;
  double max_vz_rm = 0.0;    ///< max climb rate of the (hedged) reference model [m/s]
  double max_vz = 0.0;       ///< max climb rate of the vehicle [m/s]
  double max_hedge_z = 0.0;  ///< max |a_h,z| [m/s^2]
  double final_h = 0.0;      ///< [m]
  double limited_s = 0.0;    ///< time with the power bound active [s]
};

ClimbResult climb(double frac, bool power_hedge, double duration, bool oracle = false,
                  bool rotor_speed_hedge = true) {
  RmaxVehicleConfig cfg = base_config();
  cfg.flown.available_power_fraction = frac;
  cfg.controller.power_hedge = power_hedge;
  cfg.controller.rotor_speed_hedge = rotor_speed_hedge;
  if (oracle) cfg.controller.power_source = ControllerParams::PowerSource::kOracle;
  RmaxVehicle v(cfg, 1);
  InitialCondition ic;
  ic.p_W = Vector3d(0, 0, 50 * kFt);
  EXPECT_TRUE(v.reset(ic).ok);
  ClimbResult r;
  r.f = fly(
      v, duration, [&](double) { return hold(Vector3d(0, 0, 200 * kFt)); },
      [&](double, RmaxVehicle& x) {
        const auto& s = x.controller().signals();
        r.max_vz_rm = std::max(r.max_vz_rm, s.v_rm.z());
        r.max_vz = std::max(r.max_vz, x.state().v_W.z());
        r.max_hedge_z = std::max(r.max_hedge_z, std::abs(s.a_h.z()));
        if (s.power_limited) r.limited_s += kH;
      });
  r.final_h = v.state().p_W.z();
  std::printf(
      "[climb %.0f%% bound %s%s%s] max |p_rm-p| %.3f m (%.2f ft), rms %.3f m, max climb ref "
      "%.2f / vehicle %.2f ft/s, max |a_h,z| %.2f m/s2, power-limited %.1f s, final h "
      "%.1f ft, max |W| %.3f |V| %.3f\n",
      100 * frac, power_hedge ? "on" : "off", oracle ? " (oracle)" : "",
      rotor_speed_hedge ? "" : " rotor-speed hedge off", r.f.max_e_outer, r.f.max_e_outer / kFt,
      r.f.rms_e_outer, r.max_vz_rm / kFt, r.max_vz / kFt, r.max_hedge_z, r.limited_s,
      r.final_h / kFt, r.f.max_w_norm, r.f.max_v_norm);
  return r;
}

}  // namespace

// Thesis Fig. 46. This model cannot hover below 61.9 % of the rated power (docs/vehicle.md), so
// the thesis's 60 % is replaced by 70 % (steady vertical climb limit 8.0 ft/s): the hedge must
// slow the reference model to what the power allows while the error to it stays small.
TEST(ControllerClimb, Fig46ReducedPowerHedgeSlowsTheReferenceModel) {
  const ClimbResult r = climb(0.70, true, 50.0);
  ASSERT_TRUE(r.f.ok) << r.f.what;
  EXPECT_GT(r.limited_s, 1.0);                       // the power bound was active
  EXPECT_LT(r.max_vz_rm, 12.0 * kFt);                // reference slowed (nominal reaches ~21 ft/s)
  EXPECT_LT(r.f.max_e_outer, 1.0);                   // error to the hedged reference stays small
  EXPECT_LT(r.f.max_w_norm + r.f.max_v_norm, 20.0);  // weights bounded
  EXPECT_NEAR(r.final_h, 200 * kFt, 1.0);
  // Without the power bound in the hedge the reference runs away from the vehicle.
  // Without the power bound, the sensed rotor-speed droop alone hedges the reference (thrust ~
  // Omega^2): it stays with the vehicle.
  const ClimbResult d = climb(0.70, false, 50.0);
  ASSERT_TRUE(d.f.ok) << d.f.what;
  EXPECT_LT(d.f.max_e_outer, 1.0);
  // Without either, the reference runs away from the vehicle.
  const ClimbResult u = climb(0.70, false, 50.0, false, false);
  ASSERT_TRUE(u.f.ok) << u.f.what;
  EXPECT_GT(u.f.max_e_outer, 2.0 * r.f.max_e_outer);
  // For comparison: the bound on the model's true available power (power_source oracle).
  const ClimbResult o = climb(0.70, true, 50.0, true);
  ASSERT_TRUE(o.f.ok) << o.f.what;
  EXPECT_NEAR(o.final_h, 200 * kFt, 1.0);
}

TEST(ControllerClimb, SixtyPercentPowerCannotHoverAndTheReferenceDescendsWithTheVehicle) {
  // Below the hover power the bound is under the hover collective: the hedged reference
  // model descends with the vehicle instead of running away from it.
  const ClimbResult r = climb(0.60, true, 10.0);
  ASSERT_TRUE(r.f.ok) << r.f.what;
  EXPECT_LT(r.final_h, 50 * kFt);
  EXPECT_LT(r.f.max_e_outer, 1.0);
}

TEST(ControllerNn, AdaptationDrivesTheOutputToATargetAndResetIsDeterministic) {
  NnParams p;
  p.e_mod = 0.0;
  AdaptiveNetwork a(5, 3, p), b(5, 3, p);
  Eigen::VectorXd x(5), target(3), r(3);
  x << 0.3, -0.2, 0.5, 0.1, -0.4;
  target << 0.5, -1.0, 0.25;
  double err0 = 0.0;
  for (int k = 0; k < 2000; ++k) {
    // r = y - target: the update laws (W' = -Gamma sigma r^T ...) descend 1/2 |y - target|^2.
    r = a.evaluate(x) - target;
    if (k == 0) err0 = r.norm();
    a.adapt(r, 0.0, 0.01);
  }
  r = a.evaluate(x) - target;
  EXPECT_LT(r.norm(), 1e-3 * err0);
  a.reset();
  EXPECT_EQ(a.w_norm(), 0.0);
  EXPECT_DOUBLE_EQ(a.v_norm(), b.v_norm());
  // One small step decreases the squared error at first order: check against the analytic
  // rate -Gamma_W |sigma|^2 |r|^2 - Gamma_V |xbar|^2 |sigma'^T W r|^2 (finite step 1e-6).
  AdaptiveNetwork c(5, 3, p);
  for (int k = 0; k < 50; ++k) c.adapt(c.evaluate(x) - target, 0.0, 0.01);
  const Eigen::VectorXd y0 = c.evaluate(x);
  const Eigen::VectorXd r0 = y0 - target;
  const double e0 = 0.5 * r0.squaredNorm();
  c.adapt(r0, 0.0, 1e-6);
  const double e1 = 0.5 * (c.evaluate(x) - target).squaredNorm();
  EXPECT_LT(e1, e0);
}

TEST(ControllerNn, EModificationBoundsTheWeightsUnderAPersistentSignal) {
  NnParams p;
  p.e_mod = 1.0;
  AdaptiveNetwork a(3, 2, p);
  Eigen::VectorXd x(3), r(2);
  x << 0.2, 0.1, -0.3;
  r << 1.0, -1.0;
  double n_prev = 0.0;
  for (int k = 0; k < 20000; ++k) {
    a.evaluate(x);
    a.adapt(r, 1.0, 0.01);
    if (k == 9999) n_prev = a.w_norm();
  }
  // Without e-modification W grows linearly forever; with it the norm settles.
  EXPECT_TRUE(a.finite());
  EXPECT_NEAR(a.w_norm(), n_prev, 1e-3 * n_prev);
}

TEST(ControllerGuard, NonFiniteNavigationIsAFailureNamingTheSignal) {
  RmaxVehicle v(base_config(), 1);
  InitialCondition ic;
  ic.p_W = Vector3d(0, 0, 30);
  ASSERT_TRUE(v.reset(ic).ok);
  core::NavState nav = v.truth_nav();
  nav.v_W.x() = std::nan("");
  const auto st = v.control(0.0, hold(ic.p_W), nav);
  EXPECT_FALSE(st.ok);
  EXPECT_NE(st.what.find("non-finite"), std::string::npos) << st.what;
}

TEST(ControllerModes, TakesOffFromTheGroundHoversAndLands) {
  RmaxVehicle v(base_config(), 1);
  InitialCondition ic;
  ic.p_W = Vector3d(5, -3, 2.0);  // ground at 2 m
  ic.on_ground = true;
  ASSERT_TRUE(v.reset(ic).ok);
  EXPECT_TRUE(v.state().on_ground || v.rmax().outputs().contacts > 0);
  core::CommandSample none;  // no guidance command: take-off then hover hold
  double max_h = 0.0;
  Flight f = fly(
      v, 15.0, [&](double) { return none; },
      [&](double, RmaxVehicle& x) { max_h = std::max(max_h, x.state().p_W.z()); });
  ASSERT_TRUE(f.ok) << f.what;
  EXPECT_EQ(v.controller().mode(), FlightMode::kHover);
  const double h_skid = v.state().p_W.z() - 2.0 - 0.62;
  std::printf("[takeoff] height of the skids %.2f m after 15 s, drift %.2f m\n", h_skid,
              (v.state().p_W.head<2>() - ic.p_W.head<2>()).norm());
  EXPECT_NEAR(h_skid, 3.0, 0.3);
  EXPECT_LT((v.state().p_W.head<2>() - ic.p_W.head<2>()).norm(), 0.5);
  ASSERT_TRUE(v.set_runtime("land", 1.0).ok);
  f = fly(v, 15.0, [&](double) { return none; });
  ASSERT_TRUE(f.ok) << f.what;
  EXPECT_EQ(v.controller().mode(), FlightMode::kGround);
  EXPECT_GT(v.rmax().outputs().contacts, 0);
  EXPECT_LT(v.state().v_W.norm(), 0.05);
}

namespace {

struct Perturbation {
  const char* name;
  std::function<void(RmaxVehicleConfig&)> apply;
};

/// A manoeuvre that excites all axes: 5 m/s along x with a lateral weave and a height step.
core::CommandSample manoeuvre(double t, const Vector3d& p0) {
  core::CommandSample c;
  const double w = 2.0 * M_PI / 20.0;
  const double ramp = std::min(t / 5.0, 1.0);
  const double vx = 5.0 * ramp;
  c.p_W = p0 + Vector3d(t < 5.0 ? 0.5 * t * t : 2.5 * 5.0 + 5.0 * (t - 5.0), 5.0 * std::sin(w * t),
                        t > 10.0 ? 10.0 : 0.0);
  c.v_W = Vector3d(vx, 5.0 * w * std::cos(w * t), 0.0);
  c.a_W = Vector3d(t < 5.0 ? 1.0 : 0.0, -5.0 * w * w * std::sin(w * t), 0.0);
  c.valid = true;
  return c;
}

double rms_tracking(const RmaxVehicleConfig& cfg, double* rms_cmd) {
  RmaxVehicle v(cfg, 1);
  InitialCondition ic;
  ic.p_W = Vector3d(0, 0, 30);
  EXPECT_TRUE(v.reset(ic).ok);
  double se = 0.0;
  long n = 0;
  const Flight f = fly(
      v, 60.0, [&](double t) { return manoeuvre(t, ic.p_W); },
      [&](double t, RmaxVehicle& x) {
        if (t > 20.0) {
          se += (manoeuvre(t, ic.p_W).p_W - x.state().p_W).squaredNorm();
          ++n;
        }
      },
      20.0);
  EXPECT_TRUE(f.ok) << f.what;
  if (!f.ok) return 1e9;
  if (rms_cmd) *rms_cmd = std::sqrt(se / n);
  return f.rms_e_outer;
}

/// The robustness cases: the flown vehicle differs from the design model.
std::vector<Perturbation> robustness_cases() {
  return {
      {"nominal", [](RmaxVehicleConfig&) {}},
      {"mass +20%", [](RmaxVehicleConfig& c) { c.flown.mass *= 1.2; }},
      {"mass -20%", [](RmaxVehicleConfig& c) { c.flown.mass *= 0.8; }},
      {"cg +0.05 m x, +0.02 m y",
       [](RmaxVehicleConfig& c) { apply_cg_offset(c.flown, Vector3d(0.05, 0.02, 0.0)); }},
      {"fuselage drag x2", [](RmaxVehicleConfig& c) { c.flown.fuselage_drag_area *= 2.0; }},
      {"actuator delay +80 ms", [](RmaxVehicleConfig& c) { c.actuator_delay = 0.08; }},
  };
}

}  // namespace

// Robustness: the flown vehicle differs from the design model; the tracking error (to the
// hedged reference model and to the command, RMS over 20-60 s after learning) with the network
// on and off.
TEST(ControllerRobustness, NetworkReducesTrackingErrorUnderModelErrors) {
  const std::vector<Perturbation> cases = robustness_cases();
  int improved = 0;
  for (const auto& pc : cases) {
    RmaxVehicleConfig on = base_config();
    pc.apply(on);
    RmaxVehicleConfig off = on;
    off.controller.nn_enabled = false;
    double cmd_on = 0.0, cmd_off = 0.0;
    const double e_on = rms_tracking(on, &cmd_on);
    const double e_off = rms_tracking(off, &cmd_off);
    std::printf(
        "[robust] %-26s rms |p_rm-p| NN on %.4f m, off %.4f m; rms |p_c-p| on %.4f m, "
        "off %.4f m\n",
        pc.name, e_on, e_off, cmd_on, cmd_off);
    EXPECT_LT(e_on, 1.0) << pc.name;
    if (e_on < e_off) ++improved;
  }
  // The network must help in the majority of the cases (it is measured, not assumed).
  EXPECT_GE(improved, 4);
}

// The robustifying term of the network, v_r = -K_r (|Z|_F + Zbar) r with Z = blockdiag(W, V)
// (Johnson & Kannan 2005), against its analytic form: value, sign, scaling with K_r, zero at
// K_r = 0, independent of the network input.
TEST(ControllerNn, RobustifyingTermMatchesItsAnalyticForm) {
  NnParams p;
  p.robust_gain = 0.3;
  p.z_bar = 7.0;
  NnParams p2 = p;
  p2.robust_gain = 0.6;
  NnParams p0 = p;
  p0.robust_gain = 0.0;
  AdaptiveNetwork a(5, 3, p), b(5, 3, p2), c(5, 3, p0);
  Eigen::VectorXd x(5), target(3), r(3), out_a(3), out_b(3), out_c(3);
  x << 0.3, -0.2, 0.5, 0.1, -0.4;
  target << 0.5, -1.0, 0.25;
  // Train the three identically (K_r does not enter the update laws) so that W != 0.
  for (int k = 0; k < 100; ++k) {
    a.adapt(a.evaluate(x) - target, 0.1, 0.01);
    b.adapt(b.evaluate(x) - target, 0.1, 0.01);
    c.adapt(c.evaluate(x) - target, 0.1, 0.01);
  }
  ASSERT_GT(a.w_norm(), 0.01);
  EXPECT_EQ(a.W(), b.W());
  EXPECT_EQ(a.V(), b.V());
  r << 0.4, -0.2, 0.1;
  a.robust_term(r, out_a);
  b.robust_term(r, out_b);
  c.robust_term(r, out_c);
  const double z = std::sqrt(a.W().squaredNorm() + a.V().squaredNorm());
  EXPECT_NEAR(z, std::hypot(a.w_norm(), a.v_norm()), 1e-12);
  const Eigen::VectorXd expected = -0.3 * (z + 7.0) * r;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(out_a[i], expected[i], 1e-12 * expected.norm());
  // Sign: anti-parallel to the training signal. nu_ad is subtracted from the pseudo-control
  // (a_des = a_rm + a_pd - a_ad), so the term adds +K_r (|Z| + Zbar) r to a_des: it pushes
  // along r = p12 e + p22 e_dot, e = reference - vehicle, i.e. against the tracking error.
  EXPECT_LT(out_a.dot(r), 0.0);
  EXPECT_NEAR(out_a.normalized().dot(r.normalized()), -1.0, 1e-12);
  // Linear in K_r, exactly zero at K_r = 0.
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(out_b[i], 2.0 * out_a[i]);
  EXPECT_EQ(out_c.norm(), 0.0);
  // Linear in r, and independent of the last input: another forward pass changes nothing.
  Eigen::VectorXd out_2r(3);
  a.evaluate(-x);
  a.robust_term(2.0 * r, out_2r);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(out_2r[i], 2.0 * out_a[i]);
  // Grows with the weights: at reset W = 0 and only |V| + Zbar remains.
  a.reset();
  a.robust_term(r, out_a);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(out_a[i], -0.3 * (a.v_norm() + 7.0) * r[i], 1e-12);
}

// Closed loop: the term is in the pseudo-control. Two vehicles (mass +20 %), K_r = 0 and
// K_r = 0.5, fly the same manoeuvre; while their states are still identical, the first update
// with a non-zero training signal must differ in the logged network output by exactly
// R_H (-K_r (|Z| + Zbar) r_outer) and in a_des by its negative; then both must stay stable.
TEST(ControllerRobustness, RobustifyingTermIsWiredIntoThePseudoControl) {
  RmaxVehicleConfig c0 = base_config();
  c0.flown.mass *= 1.2;
  RmaxVehicleConfig ck = c0;
  c0.controller.nn.robust_gain = 0.0;
  ck.controller.nn.robust_gain = 0.5;
  RmaxVehicle v0(c0, 1), vk(ck, 1);
  InitialCondition ic;
  ic.p_W = Vector3d(0, 0, 30);
  ASSERT_TRUE(v0.reset(ic).ok);
  ASSERT_TRUE(vk.reset(ic).ok);
  const ControllerParams& cp = c0.controller;
  Vector3d p12, p22;
  for (int i = 0; i < 3; ++i) {
    const double wn = cp.pd_wn_outer[i];
    const Vector3d P =
        lyapunov_2x2(wn * wn, 2.0 * cp.pd_zeta_outer * wn, cp.lyap_q_e, cp.lyap_q_edot);
    p12[i] = P[1];
    p22[i] = P[2];
  }
  bool checked = false;
  double max_diff = 0.0, se0 = 0.0, sek = 0.0, max_wk = 0.0;
  long n = 0;
  const long steps = std::lround(60.0 / kH);
  for (long k = 0; k < steps; ++k) {
    const double t = k * kH;
    const core::CommandSample cmd = manoeuvre(t, ic.p_W);
    core::NavState n0 = v0.truth_nav(), nk = vk.truth_nav();
    n0.t_s = nk.t_s = t;
    // Expected outer robust term from the state before this update (valid while identical).
    const ControllerSignals before = v0.controller().signals();
    const double zf =
        std::hypot(v0.controller().network().w_norm(), v0.controller().network().v_norm());
    const Eigen::Matrix3d R_H =
        Eigen::AngleAxisd(core::yaw_of(n0.q_WB), Vector3d::UnitZ()).toRotationMatrix();
    const Vector3d e_H = R_H.transpose() * (before.p_rm - n0.p_W);
    const Vector3d ed_H = R_H.transpose() * (before.v_rm - n0.v_W);
    const Vector3d r_o = p12.cwiseProduct(e_H) + p22.cwiseProduct(ed_H);
    auto s0 = v0.control(t, cmd, n0);
    auto sk = vk.control(t, cmd, nk);
    ASSERT_TRUE(s0.ok) << s0.what;
    ASSERT_TRUE(sk.ok) << sk.what;
    const ControllerSignals& g0 = v0.controller().signals();
    const ControllerSignals& gk = vk.controller().signals();
    const Vector3d d_ad = gk.a_ad - g0.a_ad;
    if (!checked && k >= 1 && r_o.norm() > 1e-9) {
      // First update with r != 0 (at k = 0 the reference starts at the state: r = 0).
      const Vector3d expected = R_H * (-0.5 * (zf + ck.controller.nn.z_bar) * r_o);
      EXPECT_GT(expected.norm(), 0.0);
      EXPECT_LT((d_ad - expected).norm(), 1e-9 * expected.norm() + 1e-15) << "k=" << k;
      EXPECT_LT((gk.a_des - g0.a_des + expected).norm(), 1e-9 * expected.norm() + 1e-15);
      // The inner loop gets its share too (its r is non-zero once the attitude moves).
      checked = true;
    }
    max_diff = std::max(max_diff, d_ad.norm() + (gk.al_ad - g0.al_ad).norm());
    s0 = v0.integrate(kH);
    sk = vk.integrate(kH);
    ASSERT_TRUE(s0.ok) << s0.what;
    ASSERT_TRUE(sk.ok) << sk.what;
    max_wk = std::max(max_wk, gk.w_norm);
    if (t > 20.0) {
      se0 += g0.e_outer * g0.e_outer;
      sek += gk.e_outer * gk.e_outer;
      ++n;
    }
  }
  EXPECT_TRUE(checked);
  const double rms0 = std::sqrt(se0 / n), rmsk = std::sqrt(sek / n);
  std::printf(
      "[robust term wired] mass +20%%: rms |p_rm-p| K_r=0 %.4f m, K_r=0.5 %.4f m; max "
      "|a_ad diff| + |al_ad diff| %.3f; max |W| (K_r=0.5) %.3f\n",
      rms0, rmsk, max_diff, max_wk);
  EXPECT_GT(max_diff, 1e-2);  // the logged network output differs
  EXPECT_LT(rmsk, 1.0);       // stable, bounded tracking
  EXPECT_LT(max_wk, 10.0);    // bounded weights
}

// The robustifying gain on the robustness cases: RMS tracking error (to the hedged reference
// and to the command, 20-60 s) at K_r = 0 and at the values measured for docs/controller.md.
TEST(ControllerRobustness, RobustifyingGainOnTheRobustnessCases) {
  const double k_default = NnParams{}.robust_gain;
  const double gains[] = {0.0, 0.05, 0.1, 0.2};
  for (const auto& pc : robustness_cases()) {
    double e0 = 0.0, e_def = -1.0;
    for (double g : gains) {
      RmaxVehicleConfig cfg = base_config();
      pc.apply(cfg);
      cfg.controller.nn.robust_gain = g;
      double cmd = 0.0;
      const double e = rms_tracking(cfg, &cmd);
      std::printf("[robust gain] %-26s K_r %.2f: rms |p_rm-p| %.4f m, rms |p_c-p| %.4f m\n",
                  pc.name, g, e, cmd);
      EXPECT_LT(e, 1.0) << pc.name << " K_r " << g;
      if (g == 0.0) e0 = e;
      if (g == k_default) e_def = e;
    }
    // The default gain must not degrade the tracking of any case.
    if (e_def >= 0.0) {
      EXPECT_LE(e_def, 1.02 * e0) << pc.name;
    }
  }
}

namespace {

struct SquareResult {
  double max_cross = 0.0, rms_cross = 0.0;  ///< legs only, 5 s after each corner excluded [m]
  double max_along = 0.0, rms_along = 0.0;  ///< [m]
  double max_cross_all = 0.0;               ///< including the corners [m]
  double yaw_amp = 0.0;                     ///< half the measured yaw excursion on the legs [rad]
  bool ok = true;
};

/// Square course of side `side` at speed `speed`, yaw oscillation on (defaults 0.2 Hz, 40 deg).
SquareResult square(double speed, double side) {
  RmaxVehicleConfig cfg;  // yaw oscillation on (default)
  RmaxVehicle v(cfg, 1);
  InitialCondition ic;
  ic.p_W = Vector3d(0, 0, 30);
  EXPECT_TRUE(v.reset(ic).ok);
  const Vector3d corners[5] = {Vector3d(0, 0, 30), Vector3d(side, 0, 30), Vector3d(side, side, 30),
                               Vector3d(0, side, 30), Vector3d(0, 0, 30)};
  const double t_leg = side / speed;
  auto leg_of = [&](double t) { return std::min(static_cast<int>(t / t_leg), 3); };
  auto command = [&](double t) {
    const int k = leg_of(t);
    const Vector3d d = (corners[k + 1] - corners[k]).normalized();
    const double s = std::min(t - k * t_leg, t_leg) * speed;
    core::CommandSample c;
    c.p_W = corners[k] + s * d;
    c.v_W = (t < 4 * t_leg) ? Vector3d(speed * d) : Vector3d::Zero();
    c.yaw = std::atan2(d.y(), d.x());
    c.valid = true;
    return c;
  };
  SquareResult r;
  double sc = 0.0, sa = 0.0, ymin = 1e9, ymax = -1e9;
  long n = 0;
  const Flight f = fly(v, 4 * t_leg, command, [&](double t, RmaxVehicle& x) {
    const int k = leg_of(t);
    const Vector3d d = (corners[k + 1] - corners[k]).normalized();
    const Vector3d rel = x.state().p_W - corners[k];
    const Vector3d nrm(-d.y(), d.x(), 0.0);
    const double cross = std::abs(rel.dot(nrm));
    const double along = command(t).p_W.dot(d) - x.state().p_W.dot(d);
    r.max_cross_all = std::max(r.max_cross_all, cross);
    if (t - k * t_leg > 5.0) {
      r.max_cross = std::max(r.max_cross, cross);
      r.max_along = std::max(r.max_along, std::abs(along));
      sc += cross * cross;
      sa += along * along;
      ++n;
      if (k == 1) {
        const double y = core::yaw_of(x.state().q_WB) - M_PI / 2;
        ymin = std::min(ymin, y);
        ymax = std::max(ymax, y);
      }
    }
  });
  EXPECT_TRUE(f.ok) << f.what;
  r.ok = f.ok;
  r.rms_cross = std::sqrt(sc / std::max(n, 1L));
  r.rms_along = std::sqrt(sa / std::max(n, 1L));
  r.yaw_amp = 0.5 * (ymax - ymin);
  std::printf(
      "[square %.0f ft/s, side %.0f m, yaw osc] cross-track max %.2f m rms %.2f m (with "
      "corners max %.2f m); along-track max %.2f m rms %.2f m; yaw half-sweep %.1f deg\n",
      speed / kFt, side, r.max_cross, r.rms_cross, r.max_cross_all, r.max_along, r.rms_along,
      r.yaw_amp * 180 / M_PI);
  return r;
}

}  // namespace

TEST(ControllerCourse, SquareAt15And25FtpsWithYawOscillation) {
  const SquareResult a = square(15 * kFt, 100.0);
  const SquareResult b = square(25 * kFt, 100.0);
  ASSERT_TRUE(a.ok && b.ok);
  // Corners are commanded as velocity steps (no corner smoothing in this command): at 25 ft/s
  // the accel-limited (10 ft/s^2) reference model overshoots each corner by several metres and
  // the 13 s legs are not long enough to settle. Bounds: measured values plus ~25 %.
  EXPECT_LT(a.max_cross, 2.5);
  EXPECT_LT(a.rms_cross, 0.5);
  EXPECT_LT(a.rms_along, 1.0);
  EXPECT_LT(b.max_cross, 14.0);
  EXPECT_LT(b.rms_along, 7.5);
  // The oscillation is flown: about +-20 deg on the legs.
  EXPECT_NEAR(a.yaw_amp, 20.0 * M_PI / 180, 6.0 * M_PI / 180);
}

TEST(ControllerHover, PositionHoldInModerateDrydenTurbulence) {
  RmaxVehicleConfig cfg = base_config();
  cfg.flown.turbulence.enabled = true;
  cfg.flown.turbulence.wind_speed_20ft = 15.43;  // MIL-F-8785C "moderate": W20 = 30 kn
  cfg.flown.turbulence.altitude = 30.0;
  cfg.flown.turbulence.airspeed = 5.0;
  RmaxVehicle v(cfg, 7);
  InitialCondition ic;
  ic.p_W = Vector3d(0, 0, 30);
  ASSERT_TRUE(v.reset(ic).ok);
  double se = 0.0, emax = 0.0, ezmax = 0.0, wmax = 0.0;
  long n = 0;
  const Flight f = fly(
      v, 120.0, [&](double) { return hold(ic.p_W); },
      [&](double t, RmaxVehicle& x) {
        if (t < 10.0) return;
        const Vector3d e = x.state().p_W - ic.p_W;
        se += e.squaredNorm();
        ++n;
        emax = std::max(emax, e.head<2>().norm());
        ezmax = std::max(ezmax, std::abs(e.z()));
        wmax = std::max(wmax, x.rmax().wind_W().norm());
      });
  ASSERT_TRUE(f.ok) << f.what;
  const double rms = std::sqrt(se / n);
  std::printf(
      "[turbulence W20 30 kn] hold error rms %.2f m, max horizontal %.2f m, max vertical "
      "%.2f m (gusts up to %.1f m/s), max |W| %.2f |V| %.2f\n",
      rms, emax, ezmax, wmax, f.max_w_norm, f.max_v_norm);
  EXPECT_GT(wmax, 2.0);  // the turbulence is really there
  EXPECT_LT(rms, 2.0);
  EXPECT_LT(f.max_w_norm + f.max_v_norm, 50.0);
}

TEST(ControllerDeterminism, SameSeedSameFlightBitForBit) {
  auto run = [] {
    RmaxVehicleConfig cfg;
    cfg.flown.turbulence.enabled = true;
    cfg.flown.turbulence.wind_speed_20ft = 7.7;
    RmaxVehicle v(cfg, 3);
    InitialCondition ic;
    ic.p_W = Vector3d(0, 0, 30);
    EXPECT_TRUE(v.reset(ic).ok);
    fly(v, 5.0, [&](double t) { return manoeuvre(t, ic.p_W); });
    std::vector<double> out;
    v.log_values(out);
    out.push_back(v.state().p_W.x());
    return out;
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << i;
  RmaxVehicle v(RmaxVehicleConfig{}, 1);
  EXPECT_EQ(v.log_columns().size(), a.size() - 1);
}

TEST(ControllerConfig, FactoryBuildsRmaxWithUnitsAndRejectsUnknownKeys) {
  const core::ConfigNode root = core::parse_yaml(
      "model: rmax\n"
      "mass_properties: {mass: 240 lb}\n"
      "actuator_delay: 40 ms\n"
      "controller:\n"
      "  max_accel_vertical: 10 ft/s^2\n"
      "  yaw_oscillation: {sweep: 40 deg, frequency: 0.2 Hz}\n"
      "  nn: {enabled: false}\n",
      "inline.yaml");
  core::Section s(&root, "vehicle");
  auto v = make_vehicle(s, 1);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->model(), "rmax");
  auto* r = dynamic_cast<RmaxVehicle*>(v.get());
  ASSERT_NE(r, nullptr);
  EXPECT_NEAR(r->config().flown.mass, 240 * 0.45359237, 1e-9);
  EXPECT_NEAR(r->config().design.mass, RmaxParams{}.mass, 1e-12);  // designed on nominal
  EXPECT_NEAR(r->config().actuator_delay, 0.04, 1e-12);
  EXPECT_NEAR(r->config().controller.max_accel_vertical, 3.048, 1e-9);
  EXPECT_NEAR(r->config().controller.yaw_sweep, 40 * M_PI / 180, 1e-12);
  EXPECT_FALSE(r->config().controller.nn_enabled);
  for (const char* k : {"available_power_fraction", "available_power", "land", "takeoff"})
    EXPECT_TRUE(v->set_runtime(k, 0.9).ok) << k;
  EXPECT_FALSE(v->set_runtime("no_such_key", 1.0).ok);
  EXPECT_NEAR(r->rmax().available_power_W(), 0.9, 1e-12);  // the last one set was in W

  const core::ConfigNode bad =
      core::parse_yaml("model: rmax\ncontroller: {pd_wn_outr: [1, 1, 1]}\n", "bad.yaml");
  core::Section sb(&bad, "vehicle");
  EXPECT_THROW(make_vehicle(sb, 1), core::ConfigError);
}

TEST(ControllerConfig, SchemaModeDocumentsTheControllerKeys) {
  core::SchemaRecorder rec;
  core::Section s = core::Section::schema(&rec, "vehicle");
  EXPECT_EQ(make_vehicle(s, 1), nullptr);
  const std::string md = rec.markdown();
  for (const char* k : {"vehicle.controller.pd_wn_outer", "vehicle.controller.nn.e_mod",
                        "vehicle.controller.yaw_oscillation.sweep", "vehicle.actuator_delay",
                        "vehicle.design_params", "vehicle.cg_offset"})
    EXPECT_NE(md.find(k), std::string::npos) << k;
}

// The estimator's model: calibrated on the design hover power exactly, and max_specific_thrust
// inverts required_power (bisection) at hover, in climb and in forward flight.
TEST(ControllerPower, EstimatorIsCalibratedAtHoverAndItsInverseRoundTrips) {
  const InversionModel m = design_inversion(RmaxParams{});
  const AvailablePowerEstimator e(m.design, m.hover_power_W, PowerEstimatorParams{});
  const double g = m.design.gravity;
  EXPECT_NEAR(e.required_power(Vector3d::Zero(), g), m.hover_power_W, 1e-6 * m.hover_power_W);
  std::printf("[power estimate] calibration %.4f, hover %.1f W, nominal %.1f W\n", e.calibration(),
              m.hover_power_W, e.nominal_W());
  for (const Vector3d& v :
       {Vector3d(0, 0, 0), Vector3d(0, 0, 5), Vector3d(9, 0, 3), Vector3d(0, 12, 0)}) {
    for (double f : {0.5 * g, g, 1.4 * g}) {
      const double P = e.required_power(v, f);
      EXPECT_NEAR(e.max_specific_thrust(P, v), f, 1e-6) << v.transpose() << " f " << f;
    }
    // More power, more thrust.
    EXPECT_GT(e.max_specific_thrust(1.1 * e.required_power(v, g), v), g);
  }
  EXPECT_EQ(e.max_specific_thrust(0.0, Vector3d::Zero()), 0.0);
}

// `n` controllers of cfg's design reset to the state of `v`: copies that are fed the same
// signals beside the vehicle's own controller.
std::vector<AdaptiveController> controllers_beside(const RmaxVehicleConfig& cfg,
                                                   const RmaxVehicle& v, int n) {
  std::vector<AdaptiveController> c(
      static_cast<std::size_t>(n),
      AdaptiveController(cfg.controller, design_inversion(cfg.design)));
  for (auto& x : c) x.reset(v.truth_nav(), v.rmax().actuator_positions(), false, -1e9);
  return c;
}

// Power is not measured (thesis §3.2.1): with power_source estimated the controller's output
// must not depend on the true available power it is handed. Three controllers are fed the same
// sensed and measured signals from one flight (a climb at 80 % power, which saturates the power
// and droops the rotor) but different "true" powers (NaN, 0 W, 1e9 W): their commands must be
// bit-identical at every step. The same check with power_source oracle must see them differ
// (the test can fail).
TEST(ControllerPower, NoEstimatedPathReadsTheTrueAvailablePower) {
  for (bool oracle : {false, true}) {
    RmaxVehicleConfig cfg = base_config();
    cfg.flown.available_power_fraction = 0.80;
    if (oracle) cfg.controller.power_source = ControllerParams::PowerSource::kOracle;
    RmaxVehicle v(cfg, 1);
    InitialCondition ic;
    ic.p_W = Vector3d(0, 0, 50 * kFt);
    ASSERT_TRUE(v.reset(ic).ok);
    std::vector<AdaptiveController> c = controllers_beside(cfg, v, 3);
    const double truth[3] = {std::nan(""), 0.0, 1e9};
    const core::CommandSample cmd = hold(Vector3d(0, 0, 200 * kFt));
    long differ = 0, saturated = 0, limited = 0;
    for (long k = 0; k < 2500; ++k) {
      const double t = k * kH;
      core::NavState nav = v.truth_nav();
      nav.t_s = t;
      PowerSensing ps;
      ps.rotor_speed_rad_s = v.rmax().state().rotor_speed_rad_s;
      ps.throttle_saturated =
          v.rmax().outputs().governor_saturated && v.rmax().outputs().power_command_W > 0.0;
      RmaxControls out[3];
      for (int i = 0; i < 3; ++i) {
        const auto st = c[i].update(t, cmd, nav, false, ps, truth[i], out[i]);
        if (!oracle) {
          ASSERT_TRUE(st.ok) << st.what;
        }
      }
      for (int i = 1; i < 3; ++i)
        if (out[i].as_array() != out[0].as_array()) ++differ;
      // The flight itself is flown by the vehicle's own controller (estimated or oracle).
      ASSERT_TRUE(v.control(t, cmd, nav).ok);
      ASSERT_TRUE(v.integrate(kH).ok);
      if (v.controller().signals().power_saturation_sensed) ++saturated;
      if (v.controller().signals().power_limited) ++limited;
    }
    std::printf(
        "[power oracle-independence %s] steps with differing commands %ld, saturation "
        "sensed %.2f s, bound active %.2f s, estimate %.0f W (true %.0f W)\n",
        oracle ? "oracle" : "estimated", differ, saturated * kH, limited * kH,
        v.controller().power_estimator().estimate_W(), v.rmax().available_power_W());
    if (oracle) {
      EXPECT_GT(differ, 0);
    } else {
      EXPECT_EQ(differ, 0);
      EXPECT_GT(saturated, 0);  // the flight did saturate: the check is not vacuous
      EXPECT_GT(limited, 0);
    }
  }
}

// The estimate from sensed signals converges on the true available power once the climb has
// saturated it: its lowest value (reached while saturated) is the true power within 5 %. (While
// the bound holds the power below saturation the estimate creeps back up at recover_rate and is
// pulled down again at the next saturation: the mean while saturated is printed.)
TEST(ControllerPower, EstimateFindsTheAvailablePowerBySaturating) {
  for (double frac : {0.75, 0.83, 0.90}) {
    RmaxVehicleConfig cfg = base_config();
    cfg.flown.available_power_fraction = frac;
    RmaxVehicle v(cfg, 1);
    InitialCondition ic;
    ic.p_W = Vector3d(0, 0, 50 * kFt);
    ASSERT_TRUE(v.reset(ic).ok);
    double est_min = 1e12, est_sum = 0.0, max_vz = 0.0;
    long n_sat = 0;
    const Flight f = fly(
        v, 25.0, [&](double) { return hold(Vector3d(0, 0, 800 * kFt)); },
        [&](double t, RmaxVehicle& x) {
          const auto& pe = x.controller().power_estimator();
          est_min = std::min(est_min, pe.estimate_W());
          max_vz = std::max(max_vz, x.state().v_W.z());
          if (t > 5.0 && pe.saturated()) {
            est_sum += pe.estimate_W();
            ++n_sat;
          }
        });
    ASSERT_TRUE(f.ok) << f.what;
    const double truth = v.rmax().available_power_W();
    const double mean = n_sat ? est_sum / static_cast<double>(n_sat) : std::nan("");
    std::printf(
        "[power estimate %.0f%%] true %.0f W, estimate mean while saturated (after 5 s) "
        "%.0f W (%.3f), min "
        "%.0f W, max climb %.2f ft/s, max |p_rm-p| %.3f m\n",
        100 * frac, truth, mean, mean / truth, est_min, max_vz / kFt, f.max_e_outer);
    // The lowest estimate, reached while saturated, is the true available power within 5 %.
    EXPECT_NEAR(est_min / truth, 1.0, 0.05);
    EXPECT_LT(f.max_e_outer, 2.0);
  }
}

// The rotor-speed hedge's deadband: the governor's own transients (droops of up to 0.32 % in
// benchmark case 4) are not hedged, a droop beyond the deadband is, and the scale is continuous at
// the edge. Four controllers see the same navigation and command and differ only in the sensed
// rotor speed: at the governed speed, inside the deadband, just past its edge, and well past it.
TEST(ControllerHedge, RotorSpeedDeadbandIgnoresTheGovernorsDroop) {
  for (double deadband : {0.01, 0.0}) {
    RmaxVehicleConfig cfg = base_config();
    cfg.controller.rotor_speed_hedge_deadband = deadband;
    RmaxVehicle v(cfg, 1);
    InitialCondition ic;
    ic.p_W = Vector3d(0, 0, 50 * kFt);
    ASSERT_TRUE(v.reset(ic).ok);
    const double ratios[4] = {1.0, 0.995, 0.98999, 0.95};
    const double omega_ref = design_inversion(cfg.design).rotor_speed_ref;
    std::vector<AdaptiveController> c = controllers_beside(cfg, v, 4);
    const core::CommandSample cmd = hold(Vector3d(0, 0, 60 * kFt));
    double max_diff[4] = {0, 0, 0, 0};
    for (long k = 0; k < 200; ++k) {
      core::NavState nav = v.truth_nav();
      nav.t_s = k * kH;
      RmaxControls out[4];
      for (int i = 0; i < 4; ++i) {
        PowerSensing ps;
        ps.rotor_speed_rad_s = ratios[i] * omega_ref;
        ASSERT_TRUE(c[i].update(nav.t_s, cmd, nav, false, ps, std::nan(""), out[i]).ok);
        max_diff[i] = std::max(max_diff[i], (c[i].signals().a_h - c[0].signals().a_h).norm());
      }
    }
    SCOPED_TRACE("deadband " + std::to_string(deadband));
    if (deadband > 0.0) {
      EXPECT_EQ(max_diff[1], 0.0);   // inside: no hedge at all
      EXPECT_LT(max_diff[2], 1e-3);  // just past the edge: continuous (thrust scale 1 - 2e-5)
      EXPECT_GT(max_diff[3], 0.1);   // 5 % droop: hedged (thrust ~ (0.95 / 0.99)^2)
    } else {
      EXPECT_GT(max_diff[1], 0.05);  // without a deadband the 0.5 % droop is hedged (~1 % of g)
    }
  }
}
