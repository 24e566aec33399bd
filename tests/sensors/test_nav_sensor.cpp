// Navigation sensor: perfect by default, latency, bias, noise statistics, determinism.
#include <gtest/gtest.h>

#include <cmath>

#include "core/config.h"
#include "sensors/nav_sensor.h"

namespace ofn::sensors {
namespace {

NavParams nav_params(const std::string& yaml) {
  const core::ConfigNode root = core::parse_yaml(yaml, "nav.yaml");
  core::Section s(&root, "");
  return parse_nav(s);
}

core::VehicleState ramp(double t) {
  core::VehicleState x;
  x.p_W = Eigen::Vector3d(10 * t, -2 * t, 5 + t);
  x.v_W = Eigen::Vector3d(10, -2, 1);
  x.a_W = Eigen::Vector3d(0.1, 0.2, 0.3);
  x.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * t, Eigen::Vector3d::UnitZ()));
  x.w_B = Eigen::Vector3d(0, 0, 0.1);
  return x;
}

TEST(NavSensor, PerfectByDefault) {
  NavSensor nav(nav_params("{}"), 1);
  EXPECT_TRUE(nav.params().perfect());
  for (int k = 0; k < 10; ++k) {
    const double t = 0.01 * k;
    const core::NavState m = nav.measure(t, ramp(t));
    EXPECT_EQ(m.t_s, t);
    EXPECT_EQ(m.p_W, ramp(t).p_W);
    EXPECT_EQ(m.v_W, ramp(t).v_W);
    EXPECT_EQ(m.q_WB.coeffs(), ramp(t).q_WB.coeffs());
  }
}

TEST(NavSensor, LatencyReturnsTheOlderTruth) {
  NavSensor nav(nav_params("{latency: 50 ms}"), 1);
  for (int k = 0; k < 100; ++k) {
    const double t = 0.01 * k;
    const core::NavState m = nav.measure(t, ramp(t));
    const double tv = std::max(0.0, 0.01 * (k - 5));
    EXPECT_NEAR(m.t_s, tv, 1e-12) << k;
    EXPECT_NEAR(m.p_W.x(), 10 * tv, 1e-9);
  }
  ASSERT_TRUE(nav.set_runtime("latency_s", 0.0).ok);
  EXPECT_NEAR(nav.measure(1.0, ramp(1.0)).t_s, 1.0, 1e-12);
  EXPECT_FALSE(nav.set_runtime("bogus", 1.0).ok);
}

TEST(NavSensor, BiasAndNoiseStatistics) {
  NavSensor nav(nav_params("{position_bias: [1, 0, -0.5], heading_bias: 2 deg, "
                           "position_noise_sigma: 0.2, velocity_noise_sigma: 0.05}"),
                9);
  const int n = 5000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  double vsum2 = 0;
  for (int k = 0; k < n; ++k) {
    const double t = 0.01 * k;
    const core::NavState m = nav.measure(t, ramp(t));
    const Eigen::Vector3d e = m.p_W - ramp(t).p_W;
    sum += e;
    sum2 += e.cwiseProduct(e);
    vsum2 += (m.v_W - ramp(t).v_W).squaredNorm();
    EXPECT_NEAR(
        std::remainder(core::yaw_of(m.q_WB) - core::yaw_of(ramp(t).q_WB) - 2.0 * M_PI / 180.0,
                       2 * M_PI),
        0.0, 1e-9);
  }
  const Eigen::Vector3d mean = sum / n;
  const double tol_mean = 4 * 0.2 / std::sqrt(n);
  EXPECT_NEAR(mean.x(), 1.0, tol_mean);
  EXPECT_NEAR(mean.y(), 0.0, tol_mean);
  EXPECT_NEAR(mean.z(), -0.5, tol_mean);
  for (int i = 0; i < 3; ++i) {
    const double sd = std::sqrt(sum2[i] / n - mean[i] * mean[i]);
    EXPECT_NEAR(sd, 0.2, 4 * 0.2 / std::sqrt(2.0 * n));
  }
  // Velocity noise: E|e|^2 = 3 sigma^2.
  EXPECT_NEAR(vsum2 / n, 3 * 0.05 * 0.05, 4 * 3 * 0.0025 * std::sqrt(2.0 / (3.0 * n)));
}

TEST(NavSensor, SameSeedSameOutput) {
  const NavParams p = nav_params("{position_noise_sigma: 0.3, attitude_noise_sigma: 1 deg}");
  NavSensor a(p, 5), b(p, 5), c(p, 6);
  for (int k = 0; k < 50; ++k) {
    const double t = 0.01 * k;
    const auto ma = a.measure(t, ramp(t)), mb = b.measure(t, ramp(t)), mc = c.measure(t, ramp(t));
    EXPECT_EQ(ma.p_W, mb.p_W);
    EXPECT_EQ(ma.q_WB.coeffs(), mb.q_WB.coeffs());
    EXPECT_NE(ma.p_W, mc.p_W);
  }
  EXPECT_THROW(nav_params("{position_noise: 1}"), core::ConfigError);
}

}  // namespace
}  // namespace ofn::sensors
