// Tests of the adaptive controller (vehicle/adaptive_controller.h, vehicle/nn.h) and the rmax
// vehicle (vehicle/rmax_vehicle.h), flown closed loop without the kernel at h = 0.01 s with the
// controller every step (the kernel's defaults).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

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
