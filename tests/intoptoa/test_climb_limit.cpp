#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "guidance/intoptoa/climb_limit.h"

namespace ofn::intoptoa {
namespace {

constexpr double kDt = 0.01;

TEST(ClimbLimit, PerfectTrackingNeverTriggers) {
  // The vehicle flies exactly the shaped command: zero error, the limit stays nominal.
  ClimbLimitParams p;
  ClimbLimitDetector det(p);
  det.reset(10.0, 0.0);
  for (int i = 0; i < 3000; ++i) {
    const double t = i * kDt;
    const double w_cmd = 2.5, z_cmd = 10.0 + 2.5 * t;
    // Feed the reference model's own output back as the measurement.
    det.update(kDt, z_cmd, w_cmd, det.z_ref() + kDt * det.w_ref(), det.w_ref());
    EXPECT_FALSE(det.triggered());
  }
  EXPECT_DOUBLE_EQ(det.limit(), p.nominal_limit);
  EXPECT_LT(std::abs(det.filtered_error()), 0.5);
}

TEST(ClimbLimit, SaturatedClimbLowersLimitToActualClimbRate) {
  // Command a 3 m/s climb; the vehicle can only climb at 1.5 m/s (power limited). The height
  // error grows ~1.5 m/s, the composite error passes 15 ft/s^2 within seconds, and the limit
  // is lowered at lower_rate (1 m/s^2) to the vehicle's 1.5 m/s.
  ClimbLimitParams p;
  ClimbLimitDetector det(p);
  det.reset(0.0, 0.0);
  double z = 0.0, t_trigger = -1.0;
  for (int i = 0; i < 2000; ++i) {
    const double t = i * kDt;
    const double w = std::min(1.5, 1.5 * t);  // vehicle climb rate
    z += w * kDt;
    det.update(kDt, 3.0 * t, 3.0, z, w);
    if (det.triggered() && t_trigger < 0.0) t_trigger = t;
  }
  ASSERT_GT(t_trigger, 0.0);
  // Height error ~1.5 (t - ~2 s) m, climb-rate error 1.5 m/s (kp 2.25, kd 3): the threshold
  // 4.57 m/s^2 is crossed within a few seconds.
  EXPECT_GT(t_trigger, 0.5);
  EXPECT_LT(t_trigger, 8.0);
  EXPECT_NEAR(det.limit(), 1.5, 1e-9);
  EXPECT_GT(det.filtered_error(), p.threshold);
}

TEST(ClimbLimit, LowersAtTheSetRate) {
  ClimbLimitParams p;
  p.lower_rate = 0.5;
  ClimbLimitDetector det(p);
  det.reset(0.0, 0.0);
  // A huge constant height error while climbing: triggered after the filter rises.
  double prev = det.limit();
  int lowered_steps = 0;
  // (The reference model, velocity- and acceleration-limited like the controller's, takes ~1 s
  // to build the error up.)
  for (int i = 0; i < 300; ++i) {
    det.update(kDt, 100.0, 3.0, 0.0, 0.5);
    if (det.triggered()) {
      EXPECT_NEAR(prev - det.limit(), std::min(p.lower_rate * kDt, prev - 0.5), 1e-12);
      ++lowered_steps;
    }
    prev = det.limit();
  }
  EXPECT_GT(lowered_steps, 150);
}

TEST(ClimbLimit, RecoversAtRaiseRateDuringUntriggeredClimb) {
  ClimbLimitParams p;
  ClimbLimitDetector det(p);
  det.reset(0.0, 0.0);
  for (int i = 0; i < 500; ++i) det.update(kDt, 100.0, 3.0, 0.0, 0.5);  // trigger, lower
  const double low = det.limit();
  ASSERT_LT(low, p.nominal_limit - 1.0);
  // Now perfect tracking of a climb: no trigger once the filter decays; limit rises at
  // raise_rate (0.1 m/s^2) until nominal.
  det.reset(0.0, 0.0);
  for (int i = 0; i < 1000; ++i) {
    det.update(kDt, 1.0 * i * kDt, 1.0, det.z_ref() + kDt * det.w_ref(), det.w_ref());
  }
  EXPECT_NEAR(det.limit(), std::min(p.nominal_limit, low + p.raise_rate * 10.0), 1e-6);
  // Level flight (not climbing): no recovery with the thesis setting.
  const double before = det.limit();
  for (int i = 0; i < 100; ++i) det.update(kDt, 0.0, 0.0, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(det.limit(), before);
}

TEST(ClimbLimit, FilterHasTheConfiguredTimeConstant) {
  // Constant composite error E (z_rm - z = E with kp = 1, everything else frozen): after
  // tau = 0.1 s the filtered error reaches 1 - e^-1 of E (backward Euler at dt = 1 ms: ~0.3 %).
  ClimbLimitParams p;
  p.omega = 0.0;  // reference model frozen at its reset state
  p.kp = 1.0;
  p.kd = 0.0;
  ClimbLimitDetector det(p);
  det.reset(2.0, 0.0);
  const double dt = 1e-3;
  for (int i = 0; i < 100; ++i) det.update(dt, 0.0, 0.0, 0.0, 0.0);
  EXPECT_NEAR(det.composite_error(), 2.0, 1e-12);
  EXPECT_NEAR(det.filtered_error() / 2.0, 1.0 - std::exp(-1.0), 5e-3);
}

TEST(ClimbLimit, IgnoresNonFiniteInput) {
  ClimbLimitDetector det;
  det.reset(0.0, 0.0);
  det.update(0.01, NAN, 1.0, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(det.filtered_error(), 0.0);
  EXPECT_DOUBLE_EQ(det.limit(), ClimbLimitParams{}.nominal_limit);
}

// The detector's reference model is the controller's vertical one without the hedge
// (vehicle/adaptive_controller.cpp): velocity-limited second order with the command's
// acceleration fed forward, semi-implicit Euler. Checked against that law written out here.
TEST(ClimbLimit, ReferenceModelIsTheControllersVerticalModel) {
  ClimbLimitParams p;
  ClimbLimitDetector det(p);
  det.reset(10.0, 0.0);
  double z = 10.0, w = 0.0;
  const double kp = p.omega * p.omega, kd = 2.0 * p.zeta * p.omega;
  double max_w = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const double t = i * kDt;
    const double zc = t < 20.0 ? 10.0 + 60.0 * std::min(1.0, t / 5.0) : 10.0;  // 60 m step-ramp
    const double wc = t < 5.0 ? 12.0 : 0.0, ac = t < 0.5 ? 2.0 : 0.0;
    det.propagate(kDt, zc, wc, ac);
    const double w_des = std::clamp(wc + kp / kd * (zc - z), -p.max_descent_rate, p.max_climb_rate);
    const double a = std::clamp(ac + kd * (w_des - w), -p.max_accel, p.max_accel);
    w += kDt * a;
    z += kDt * w;
    ASSERT_NEAR(det.z_ref(), z, 1e-9) << t;
    ASSERT_NEAR(det.w_ref(), w, 1e-9) << t;
    max_w = std::max(max_w, w);
  }
  EXPECT_GT(max_w, 5.0);  // the limits were exercised, not only the linear part
  // Defaults: the controller's vertical channel (rm 0.5 rad/s, PD 1.5 rad/s, zeta 1).
  EXPECT_DOUBLE_EQ(p.omega, 0.5);
  EXPECT_DOUBLE_EQ(p.kp, 1.5 * 1.5);
  EXPECT_DOUBLE_EQ(p.kd, 2.0 * 1.5);
}

}  // namespace
}  // namespace ofn::intoptoa
