#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "guidance/intoptoa/trajectory.h"
#include "test_maps.h"

namespace ofn::intoptoa {
namespace {

// A trajectory whose guidance-frame outputs are known polynomials in t (exactly representable:
// degree <= 5), in a rotated, shifted frame.
struct Known {
  BSplineSpec spec{6, 4, 5};
  double T = 8.0;
  GuidanceFrame frame{{100.0, -50.0, 0.0}, 0.7};
  static Eigen::Vector3d p(double t) {
    return {2.0 * t + 0.1 * t * t, 0.05 * t * t * t, 10.0 + 0.5 * t};
  }
  static Eigen::Vector3d v(double t) { return {2.0 + 0.2 * t, 0.15 * t * t, 0.5}; }
  static Eigen::Vector3d a(double t) { return {0.2, 0.3 * t, 0.0}; }
  static Eigen::Vector3d j(double) { return {0.0, 0.3, 0.0}; }
  Trajectory make(double t0, const Eigen::Vector3d& lag) const {
    const BSpline b(spec);
    std::vector<double> x(3 * b.num_coefficients() + 1);
    std::vector<double> ts, ys;
    for (int i = 0; i <= 50; ++i) ts.push_back(i / 50.0);
    for (int d = 0; d < 3; ++d) {
      ys.clear();
      for (double s : ts) ys.push_back(p(s * T)[d]);
      const std::vector<double> c = fit_bspline(b, ts, ys, 0.0);
      std::copy(c.begin(), c.end(), x.begin() + d * b.num_coefficients());
    }
    x.back() = T;
    return Trajectory(spec, x, frame, t0, lag);
  }
};

TEST(Trajectory, SamplesMatchAnalyticDerivativesInWorldFrame) {
  const Known k;
  const Eigen::Vector3d lag(0.3, 0.5, 0.2);
  const Trajectory tr = k.make(100.0, lag);
  EXPECT_DOUBLE_EQ(tr.t_end(), 108.0);
  for (int i = 0; i <= 40; ++i) {
    const double t = k.T * i / 40;
    const TrajectorySample s = tr.sample(100.0 + t);
    EXPECT_TRUE(s.in_horizon);
    EXPECT_NEAR((s.p_W - k.frame.to_world(Known::p(t))).norm(), 0.0, 1e-8);
    EXPECT_NEAR((s.v_W - k.frame.vec_to_world(Known::v(t))).norm(), 0.0, 1e-8);
    EXPECT_NEAR((s.a_W - k.frame.vec_to_world(Known::a(t))).norm(), 0.0, 1e-7);
    EXPECT_NEAR((s.jerk_W - k.frame.vec_to_world(Known::j(t))).norm(), 0.0, 1e-6);
    const Eigen::Vector3d ac = Known::a(t) + lag.cwiseProduct(Known::j(t));  // Eq. 71
    EXPECT_NEAR((s.a_cmd_W - k.frame.vec_to_world(ac)).norm(), 0.0, 1e-6);
    // Yaw along the horizontal velocity and its rate (v x a)_z / |v_h|^2.
    EXPECT_NEAR(std::remainder(s.yaw - std::atan2(s.v_W.y(), s.v_W.x()), 2 * std::numbers::pi), 0.0,
                1e-12);
    const Eigen::Vector3d vg = Known::v(t), ag = Known::a(t);
    const double rate = (vg.x() * ag.y() - vg.y() * ag.x()) / (vg.x() * vg.x() + vg.y() * vg.y());
    EXPECT_NEAR(s.yaw_rate, rate, 1e-7);
  }
}

TEST(Trajectory, ExtrapolatesAtConstantVelocityAfterTheEnd) {
  const Known k;
  const Trajectory tr = k.make(0.0, Eigen::Vector3d::Zero());
  const TrajectorySample end = tr.sample(k.T);
  const TrajectorySample after = tr.sample(k.T + 2.0);
  EXPECT_FALSE(after.in_horizon);
  EXPECT_FALSE(after.to_command().valid);
  EXPECT_NEAR((after.p_W - (end.p_W + 2.0 * end.v_W)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(after.a_W.norm(), 0.0, 0.0);
  EXPECT_FALSE(Trajectory().valid());
}

TEST(Trajectory, FeasibilityCheckFindsViolationsBetweenNodes) {
  // The known trajectory climbs from 10 to 14 m; a bump 12 m high at x_G = 8 (world position
  // through the frame) with clearance 3 m is violated around there, and the checker says so.
  const Known k;
  const Trajectory tr = k.make(0.0, Eigen::Vector3d::Zero());
  const Eigen::Vector3d c = k.frame.to_world(Known::p(3.6));
  testing::BumpMap bump(12.0, c.x(), c.y(), 2.0, 2.0);
  HorizonParams p;
  p.clearance = 3.0;
  p.v_max = 20.0;  // isolate the clearance: v reaches 9.6 m/s at the end
  p.accel_max = {5.0, 5.0, 5.0};
  HorizonInput in;
  in.frame = k.frame;
  in.p0_G = Known::p(0.0);
  in.v0_G = Known::v(0.0);
  in.a0_G = Known::a(0.0);
  in.x_final_G = Known::p(k.T).x();
  in.map = &bump;
  const FeasibilityReport r = check_feasibility(tr, p, in, 2000);
  // At t = 3.6: z = 11.8, h = 12 -> clearance violated by 3.2 m.
  EXPECT_NEAR(r.clearance_m, 3.2, 0.05);
  EXPECT_EQ(r.worst, "clearance");
  EXPECT_NEAR(r.worst_time_s, 3.6, 0.05);
  EXPECT_LT(r.initial, 1e-8);
  // Terminal: x matches, w = 0.5 m/s is not 0.
  EXPECT_NEAR(r.terminal, 0.5, 1e-8);
}

}  // namespace
}  // namespace ofn::intoptoa

namespace ofn::intoptoa {
namespace {

// The final approach's move (rest_to_rest_line): at rest at both ends, on the straight line,
// within the speed bounds and the acceleration ellipsoid, and as short as the tightest of them
// allows (one is reached within 1 %).
TEST(Trajectory, RestToRestLineEndsAtRestOnTheGoalWithinTheLimits) {
  HorizonParams P;
  P.u_min = 0.0;  // going back along x uses the forward bound's magnitude
  P.u_max = 3.0;
  P.v_min = -2.0;
  P.v_max = 2.0;
  P.w_min = -1.5;
  P.w_max = 1.0;
  P.speed_max = 4.0;
  P.accel_max = {0.8, 0.8, 0.5};
  const GuidanceFrame F{{10.0, 20.0, 0.0}, 0.4};
  YawPolicy yaw;
  yaw.along_velocity = false;
  yaw.hold_yaw = 0.3;
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(0.0, 0.0, -2.3), Eigen::Vector3d(-1.0, 2.0, 0.5),
                                   Eigen::Vector3d(30.0, -4.0, 6.0)}) {
    const Eigen::Vector3d p0(50.0, 40.0, 12.0), p1 = p0 + F.vec_to_world(d);
    const Trajectory t = rest_to_rest_line(P, F, p0, p1, 5.0, 0.5, yaw);
    ASSERT_TRUE(t.valid());
    EXPECT_DOUBLE_EQ(t.t_start(), 5.0);
    const TrajectorySample a = t.sample(5.0), b = t.sample(t.t_end());
    EXPECT_LT((a.p_W - p0).norm(), 1e-9);
    EXPECT_LT((b.p_W - p1).norm(), 1e-9);
    EXPECT_LT(a.v_W.norm() + b.v_W.norm() + a.a_W.norm() + b.a_W.norm(), 1e-9);
    double worst = 0.0;  // largest ratio of a quantity to its bound
    for (int k = 0; k <= 2000; ++k) {
      const double ts = 5.0 + t.duration() * k / 2000.0;
      const TrajectorySample s = t.sample(ts);
      const Eigen::Vector3d v = F.vec_to_guidance(s.v_W), ac = F.vec_to_guidance(s.a_W);
      // On the line: the offset from p0 is parallel to d.
      EXPECT_LT((F.vec_to_guidance(s.p_W - p0)).cross(d).norm(), 1e-9 * (1.0 + d.norm()));
      EXPECT_NEAR(s.yaw, 0.3, 1e-12);
      const double r[] = {std::abs(v.x()) / 3.0, v.y() >= 0 ? v.y() / 2.0 : -v.y() / 2.0,
                          v.z() >= 0 ? v.z() / 1.0 : -v.z() / 1.5, v.norm() / 4.0,
                          ac.cwiseQuotient(P.accel_max).norm()};
      for (double q : r) {
        EXPECT_LE(q, 1.0 + 1e-3) << "d = " << d.transpose() << " t = " << ts;
        worst = std::max(worst, q);
      }
    }
    EXPECT_GT(worst, 0.99) << "d = " << d.transpose();  // the shortest duration
  }
  // Equal points: nothing to fly.
  EXPECT_FALSE(rest_to_rest_line(P, F, {1, 2, 3}, {1, 2, 3}, 0.0, 0.5, yaw).valid());
}

}  // namespace
}  // namespace ofn::intoptoa
