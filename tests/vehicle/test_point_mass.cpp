#include <gtest/gtest.h>

#include <cmath>

#include "vehicle/point_mass.h"

using ofn::vehicle::point_mass_propagate;

// Closed-form step response of Eq. 69-71 from rest under a constant command a_c:
// a(t) = a_c (1 - e^{-t/tau}), v(t) = a_c (t - tau (1 - e^{-t/tau})),
// p(t) = a_c (t^2/2 - tau t + tau^2 (1 - e^{-t/tau})).
TEST(PointMass, StepResponseMatchesClosedForm) {
  const Eigen::Vector3d tau(0.3, 0.5, 0.8);
  const Eigen::Vector3d ac(1.0, -2.0, 0.5);
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = p, a = p;
  const double h = 0.01;
  for (int k = 0; k < 500; ++k) point_mass_propagate(tau, ac, h, p, v, a);
  const double t = 5.0;
  for (int i = 0; i < 3; ++i) {
    const double e = std::exp(-t / tau[i]);
    EXPECT_NEAR(a[i], ac[i] * (1 - e), 1e-12);
    EXPECT_NEAR(v[i], ac[i] * (t - tau[i] * (1 - e)), 1e-10);
    EXPECT_NEAR(p[i], ac[i] * (t * t / 2 - tau[i] * t + tau[i] * tau[i] * (1 - e)), 1e-9);
  }
}

TEST(PointMass, StepSizeDoesNotChangeTheSolution) {
  // The discretisation is exact for a constant command: one 1 s step equals 100 small ones.
  const Eigen::Vector3d tau = Eigen::Vector3d::Constant(0.4);
  const Eigen::Vector3d ac(0.7, 0.1, -0.3);
  Eigen::Vector3d p1(1, 2, 3), v1(0.5, 0, 0), a1(0.1, 0.2, 0.3);
  Eigen::Vector3d p2 = p1, v2 = v1, a2 = a1;
  point_mass_propagate(tau, ac, 1.0, p1, v1, a1);
  for (int k = 0; k < 100; ++k) point_mass_propagate(tau, ac, 0.01, p2, v2, a2);
  EXPECT_LT((p1 - p2).norm(), 1e-12);
  EXPECT_LT((v1 - v2).norm(), 1e-12);
  EXPECT_LT((a1 - a2).norm(), 1e-12);
}

TEST(PointMass, SpeedAndAccelerationLimitsHold) {
  ofn::vehicle::PointMassParams prm;
  prm.max_speed_horizontal = 3.048;
  prm.max_climb_rate = 1.524;
  prm.max_accel = 0.5;
  ofn::vehicle::PointMassVehicle veh(prm);
  ASSERT_TRUE(veh.reset({}).ok);
  ofn::core::CommandSample cmd;
  cmd.valid = true;
  cmd.p_W = Eigen::Vector3d(1000, 0, 500);  // far away: saturates everything
  double max_h = 0, max_z = 0;
  for (int k = 0; k < 6000; ++k) {
    ofn::core::NavState nav;
    nav.p_W = veh.state().p_W;
    nav.v_W = veh.state().v_W;
    nav.a_W = veh.state().a_W;
    ASSERT_TRUE(veh.control(k * 0.01, cmd, nav).ok);
    EXPECT_LE(veh.accel_command().norm(), prm.max_accel + 1e-12);
    ASSERT_TRUE(veh.integrate(0.01).ok);
    max_h = std::max(max_h, veh.state().v_W.head<2>().norm());
    max_z = std::max(max_z, veh.state().v_W.z());
  }
  // The limiter approaches the limits critically damped: reached, not overshot.
  EXPECT_NEAR(max_h, prm.max_speed_horizontal, 1e-3);
  EXPECT_LE(max_h, prm.max_speed_horizontal + 1e-9);
  EXPECT_NEAR(max_z, prm.max_climb_rate, 1e-3);
  EXPECT_LE(max_z, prm.max_climb_rate + 1e-9);
}

TEST(PointMass, NonFiniteCommandIsReported) {
  ofn::vehicle::PointMassVehicle veh({});
  ASSERT_TRUE(veh.reset({}).ok);
  ofn::core::CommandSample cmd;
  cmd.valid = true;
  cmd.p_W.x() = std::nan("");
  const auto st = veh.control(0, cmd, {});
  EXPECT_FALSE(st.ok);
  EXPECT_NE(st.what.find("non-finite"), std::string::npos);
}
