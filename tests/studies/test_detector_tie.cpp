// The climb-rate limit detector (guidance/intoptoa/climb_limit.h, thesis Fig. 44) shapes the
// command with the adaptive controller's vertical reference model and forms the composite error
// with the controller's vertical PD gains (thesis Eq. 83). The guidance is not handed the
// vehicle's configuration, so the tie is by defaults: this test holds the detector's defaults
// equal to the controller's vertical channel.
#include <gtest/gtest.h>

#include "guidance/intoptoa/climb_limit.h"
#include "vehicle/adaptive_controller.h"

namespace {

TEST(StudiesDetectorTie, DetectorDefaultsAreTheControllersVerticalChannel) {
  const ofn::vehicle::ControllerParams c;
  const ofn::intoptoa::ClimbLimitParams d;
  EXPECT_DOUBLE_EQ(d.omega, c.rm_wn_outer.z());
  EXPECT_DOUBLE_EQ(d.zeta, c.rm_zeta_outer);
  EXPECT_DOUBLE_EQ(d.kp, c.pd_wn_outer.z() * c.pd_wn_outer.z());
  EXPECT_DOUBLE_EQ(d.kd, 2.0 * c.pd_zeta_outer * c.pd_wn_outer.z());
  EXPECT_DOUBLE_EQ(d.max_accel, c.max_accel_vertical);
  EXPECT_DOUBLE_EQ(d.max_climb_rate, c.max_climb_rate);
  EXPECT_DOUBLE_EQ(d.max_descent_rate, c.max_descent_rate);
  EXPECT_DOUBLE_EQ(d.step, 0.0);  // the run's control period
  // The thesis's filter and threshold (§4.3.2): tau 0.1 s, 15 ft/s^2.
  EXPECT_DOUBLE_EQ(d.filter_tau, 0.1);
  EXPECT_NEAR(d.threshold, 15 * 0.3048, 1e-12);
}

}  // namespace
