// RMAX-class model: trim, power required, Appendix A comparison, climb limits, hover modes.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <cstdio>

#include "vehicle/power_estimate.h"
#include "vehicle/trim.h"

namespace ofn::vehicle {
namespace {

namespace st = rmax_state;
using Eigen::Vector3d;
constexpr double kFt = 0.3048;
constexpr double kLb = 0.45359237;
constexpr double kG = 9.80665;

std::vector<double> curve_speeds() {
  std::vector<double> v;
  for (int i = 0; i <= 12; ++i) v.push_back(i * 5.0 * kFt);  // 0..60 ft/s
  return v;
}

TEST(RmaxTrim, HoverAndLevelFlightTo60FtpsTrimBelowMicroG) {
  const RmaxParams p;
  TrimResult prev;
  for (double v : curve_speeds()) {
    TrimRequest req;
    req.speed = v;
    const TrimResult t = trim_rmax(p, req);
    ASSERT_TRUE(t.converged) << v;
    EXPECT_LT(t.residual_accel, 1e-6 * kG) << v;
    EXPECT_LT(t.residual_ang_accel, 1e-6) << v;
    EXPECT_TRUE(t.controls_within_limits) << v;
    EXPECT_FALSE(t.power_limited) << v;
    // Plausible helicopter trim: tail rotor pushing right against the torque, rolled left a few
    // degrees in hover, nose-down pitch growing with speed beyond 10 ft/s.
    EXPECT_GT(t.controls.pedal, 0.0);
    EXPECT_LT(t.roll, 0.0);
    EXPECT_GT(t.roll, -0.1);
    if (v > 10 * kFt) {
      EXPECT_LT(t.pitch, prev.pitch) << v;
      EXPECT_LT(t.pitch, 0.0) << v;
    }
    EXPECT_GT(t.pitch, -0.2) << v;
    prev = t;
    std::printf(
        "trim V=%5.1f ft/s: coll %.4f lon %.4f lat %.4f ped %.4f rad, roll %.4f pitch "
        "%.4f rad, P %.0f W, res %.1e m/s^2\n",
        v / kFt, t.controls.collective, t.controls.lon_cyclic, t.controls.lat_cyclic,
        t.controls.pedal, t.roll, t.pitch, t.power.total, t.residual_accel);
  }
}

TEST(RmaxTrim, DescentsTrimThroughTheVortexRingRegion) {
  const RmaxParams p;
  TrimResult prev;
  for (const auto& [v, vc] : std::vector<std::pair<double, double>>{{0.0, -1.0},
                                                                    {0.0, -3.0},
                                                                    {0.0, -6.0},
                                                                    {0.0, -10.0},
                                                                    {3.0, -3.0},
                                                                    {8.0, -4.0},
                                                                    {15.0, -5.0}}) {
    TrimRequest req;
    req.speed = v;
    req.climb = vc;
    const TrimResult t = trim_rmax(p, req, prev.converged ? &prev : nullptr);
    ASSERT_TRUE(t.converged) << v << " " << vc;
    EXPECT_LT(t.residual_accel, 1e-6 * kG) << v << " " << vc;
    std::printf(
        "descent trim V=%4.1f vc=%5.1f m/s: collective %.4f rad, power %.0f W (induced "
        "%.0f W, v_i %.2f m/s)\n",
        v, vc, t.controls.collective, t.power.total, t.power.induced, t.outputs.main.v_induced);
    prev = t;
  }
}

TEST(RmaxTrim, PowerComponentsSumAndMatchComponentPhysics) {
  const RmaxParams p;
  TrimRequest req;
  req.speed = 12.0;
  const TrimResult t = trim_rmax(p, req);
  ASSERT_TRUE(t.converged);
  const PowerBreakdown& b = t.power;
  EXPECT_NEAR(b.induced + b.profile + b.parasite + b.tail + b.climb, b.total, 1e-9);
  EXPECT_NEAR(b.climb, 0.0, 1e-12);
  // Level flight: the main rotor's work along its axis is the drag power of fuselage and tail
  // surfaces (energy balance); the fuselage alone is most of it.
  EXPECT_NEAR(b.parasite, t.outputs.fuselage_drag_power_W, 0.15 * b.parasite);
  TrimRequest climb = req;
  climb.climb = 2.0;
  const TrimResult c = trim_rmax(p, climb);
  ASSERT_TRUE(c.converged);
  EXPECT_NEAR(c.power.climb, p.mass * p.gravity * 2.0, 1e-9);
}

TEST(RmaxTrim, PowerCurveHasBucketShape) {
  const RmaxParams p;
  std::vector<double> pw;
  for (double v : curve_speeds()) pw.push_back(power_required(p, v, 0.0, p.mass));
  const auto it = std::min_element(pw.begin(), pw.end());
  const std::size_t imin = static_cast<std::size_t>(it - pw.begin());
  EXPECT_GT(imin, 2u);
  EXPECT_LT(imin, pw.size() - 1);
  for (std::size_t i = 1; i <= imin; ++i) EXPECT_LT(pw[i], pw[i - 1]) << i;
  for (std::size_t i = imin + 1; i < pw.size(); ++i) EXPECT_GT(pw[i], pw[i - 1]) << i;
  EXPECT_GT(pw.front() / *it, 1.2);  // hover well above the bucket
  EXPECT_GT(pw.back() / *it, 1.03);  // rising again by 60 ft/s
}

TEST(RmaxTrim, AppendixAHoverReferenceValues) {
  // Thesis Appendix A at 200 lb, sea level, R = 5.11 ft: v_h ~ 22.6 ft/s, P_h ~ 4,530 lbf ft/s.
  const RmaxParams p;
  const AppendixAPower a = appendix_a_power(p, 0.0, 0.0, 200 * kLb);
  EXPECT_NEAR(a.v_hover / kFt, 22.6, 0.2);
  EXPECT_NEAR(a.power_hover / 1.3558179483314, 4530, 45);
  // Eq. 103 at zero climb is P_h; in a climb it is W (v_c + v_i) with the momentum v_i.
  const AppendixAPower c = appendix_a_power(p, 0.0, 5.0, 200 * kLb);
  const double W = 200 * kLb * p.gravity;
  const double vi = -2.5 + std::sqrt(6.25 + a.v_hover * a.v_hover);
  EXPECT_NEAR(c.climb + c.induced / p.main_rotor.induced_power_factor, W * (5.0 + vi), 1e-6);
}

TEST(RmaxTrim, AgreesWithAppendixAWithin15Percent) {
  const RmaxParams p;
  for (double v : curve_speeds()) {
    const double model = power_required(p, v, 0.0, p.mass);
    const AppendixAPower a = appendix_a_power(p, v, 0.0, p.mass);
    EXPECT_NEAR(model / a.total, 1.0, 0.15) << v;
    std::printf("power V=%5.1f ft/s: model %.0f W, Appendix A %.0f W, ratio %.3f\n", v / kFt, model,
                a.total, model / a.total);
  }
  // Also in vertical climb.
  for (double vc : {2.0, 5.0, 8.0}) {
    const double model = power_required(p, 0.0, vc, p.mass);
    const AppendixAPower a = appendix_a_power(p, 0.0, vc, p.mass);
    EXPECT_NEAR(model / a.total, 1.0, 0.15) << vc;
  }
}

TEST(RmaxTrim, MaxClimbRateIs30FtpsAt200LbAndFallsWithWeightAndPower) {
  const RmaxParams p;
  const double P = p.rated_power_W;
  const double v200 = max_vertical_climb_rate(p, 200 * kLb, P);
  const double v166 = max_vertical_climb_rate(p, 166 * kLb, P);
  const double v250 = max_vertical_climb_rate(p, 250 * kLb, P);
  const double v200_90 = max_vertical_climb_rate(p, 200 * kLb, 0.9 * P);
  std::printf(
      "max vertical climb: 166 lb %.2f, 200 lb %.2f, 250 lb %.2f ft/s; 200 lb at 90 %% "
      "power %.2f ft/s\n",
      v166 / kFt, v200 / kFt, v250 / kFt, v200_90 / kFt);
  EXPECT_NEAR(v200 / kFt, 30.0, 0.15 * 30.0);
  EXPECT_GT(v166, v200);
  EXPECT_GT(v200, v250);
  EXPECT_GT(v250, 0.0);
  EXPECT_LT(v200_90, v200);
  // The answer is a steady trim using exactly the available power.
  TrimRequest req;
  req.climb = v200;
  const TrimResult t = trim_rmax(p, req);
  ASSERT_TRUE(t.converged);
  EXPECT_NEAR(t.power.total / P, 1.0, 1e-4);
  EXPECT_TRUE(t.controls_within_limits);
}

TEST(RmaxTrim, PowerFractionThatSaturatesClimbAt18Ftps) {
  const RmaxParams p;
  TrimRequest req;
  req.climb = 18 * kFt;
  const TrimResult t = trim_rmax(p, req);
  ASSERT_TRUE(t.converged);
  const double fraction = t.power.total / p.rated_power_W;
  const double hover_fraction = power_required(p, 0.0, 0.0, p.mass) / p.rated_power_W;
  std::printf(
      "power fraction for an 18 ft/s climb limit: %.4f (%.0f W = %.0f lbf ft/s); hover "
      "needs %.4f\n",
      fraction, t.power.total, t.power.total / 1.3558179483314, hover_fraction);
  RecordProperty("power_fraction_18ftps", std::to_string(fraction));
  EXPECT_GT(fraction, hover_fraction);
  EXPECT_LT(fraction, 1.0);
  // Consistency: at that power the maximum climb is 18 ft/s.
  EXPECT_NEAR(max_vertical_climb_rate(p, p.mass, t.power.total) / kFt, 18.0, 1e-3);
}

TEST(RmaxTrim, ForwardClimbBeatsVerticalClimb) {
  const RmaxParams p;
  const double vv = max_vertical_climb_rate(p, p.mass, p.rated_power_W);
  const ForwardClimb f = max_forward_climb_rate(p, p.mass, p.rated_power_W, 25.0);
  std::printf("max climb forward %.3f m/s at %.2f m/s (vertical %.3f m/s)\n", f.climb_rate, f.speed,
              vv);
  EXPECT_GT(f.climb_rate, vv);
  EXPECT_GT(f.speed, 3.0);
  EXPECT_LT(f.speed, 25.0);
}

TEST(RmaxTrim, PlacedTrimIsStillATrim) {
  const RmaxParams p;
  TrimRequest req;
  req.speed = 9.0;
  req.climb = 1.5;
  const TrimResult t = trim_rmax(p, req);
  ASSERT_TRUE(t.converged);
  const RmaxStateVector x = place_trim(t, Vector3d(10, -20, 55), 2.0);
  EXPECT_NEAR(x[st::kV], 9.0 * std::cos(2.0), 1e-12);
  EXPECT_NEAR(x[st::kV + 1], 9.0 * std::sin(2.0), 1e-12);
  EXPECT_NEAR(
      rmax_euler(Eigen::Quaterniond(x[st::kQ], x[st::kQ + 1], x[st::kQ + 2], x[st::kQ + 3])).z(),
      2.0, 1e-12);
  RmaxInputs in;
  in.cmd = t.controls;
  in.available_power_W = p.rated_power_W;
  RmaxStateVector xd;
  ASSERT_TRUE(rmax_derivatives(p, in, x.data(), xd.data(), nullptr));
  EXPECT_LT(xd.segment<3>(st::kV).norm(), 1e-9);
  EXPECT_LT(xd.segment<3>(st::kW).norm(), 1e-9);
  EXPECT_LT(std::abs(xd[st::kOmega]), 1e-9);  // governor state set for the trim power
}

TEST(RmaxTrim, JsonHasTheDocumentedKeys) {
  const RmaxParams p;
  TrimRequest req;
  req.speed = 5.0;
  req.climb = 1.0;
  req.mass = 95.0;
  req.available_power_W = 12000.0;
  const nlohmann::json j = trim_json(p, req);
  for (const char* k : {"controls", "attitude_rad", "rotor_speed_rad_s", "power_required_W",
                        "residual_accel_mps2", "power_available_W", "mass_kg"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"induced", "profile", "parasite", "tail", "climb", "total"})
    EXPECT_TRUE(j["power_required_W"].contains(k)) << k;
  EXPECT_TRUE(j["controls"].contains("collective_rad"));
  EXPECT_EQ(j["mass_kg"].get<double>(), 95.0);
  EXPECT_EQ(j["power_available_W"].get<double>(), 12000.0);
  EXPECT_TRUE(j["converged"].get<bool>());
  CurveRequest cr;
  cr.speed_step = 6.096;  // 20 ft/s: keeps the test short
  const nlohmann::json c = performance_json(p, cr);
  EXPECT_EQ(c["points"].size(), 4u);
  for (const char* k : {"max_climb_rate_mps", "max_climb_rate_forward_mps",
                        "max_climb_forward_speed_mps", "power_fraction_for_18ftps_climb"})
    EXPECT_TRUE(c.contains(k)) << k;
}

// Linearised hover: finite-difference Jacobian in minimal coordinates (attitude as a body-frame
// rotation vector; position left out) and its eigenvalues.
TEST(RmaxTrim, HoverEigenvaluesArePlausible) {
  const RmaxParams p;
  const TrimResult t = trim_rmax(p, TrimRequest{});
  ASSERT_TRUE(t.converged);
  const Eigen::Quaterniond q0(t.state[st::kQ], t.state[st::kQ + 1], t.state[st::kQ + 2],
                              t.state[st::kQ + 3]);
  constexpr int n = 17;  // v(3) dtheta(3) w(3) a1 b1 Omega gov act(4)
  RmaxInputs in;
  in.cmd = t.controls;
  in.available_power_W = p.rated_power_W;
  auto full = [&](const Eigen::Matrix<double, n, 1>& z) {
    RmaxStateVector x = t.state;
    x.segment<3>(st::kV) += z.segment<3>(0);
    const Vector3d th = z.segment<3>(3);
    const Eigen::Quaterniond dq(Eigen::AngleAxisd(
        th.norm(), th.norm() > 0 ? Vector3d(th.normalized()) : Vector3d::UnitX()));
    const Eigen::Quaterniond q = q0 * dq;
    x[st::kQ] = q.w();
    x[st::kQ + 1] = q.x();
    x[st::kQ + 2] = q.y();
    x[st::kQ + 3] = q.z();
    x.segment<3>(st::kW) += z.segment<3>(6);
    for (int i = 0; i < 8; ++i) x[st::kA1 + i] += z[9 + i];
    return x;
  };
  auto f = [&](const Eigen::Matrix<double, n, 1>& z) {
    const RmaxStateVector x = full(z);
    RmaxStateVector d;
    EXPECT_TRUE(rmax_derivatives(p, in, x.data(), d.data(), nullptr));
    Eigen::Matrix<double, n, 1> out;
    out.segment<3>(0) = d.segment<3>(st::kV);
    out.segment<3>(3) = x.segment<3>(st::kW);  // dtheta_dot = w to first order
    out.segment<3>(6) = d.segment<3>(st::kW);
    for (int i = 0; i < 8; ++i) out[9 + i] = d[st::kA1 + i];
    return out;
  };
  Eigen::Matrix<double, n, n> A;
  for (int j = 0; j < n; ++j) {
    Eigen::Matrix<double, n, 1> zp = Eigen::Matrix<double, n, 1>::Zero(), zm = zp;
    const double h = j == 11 ? 1e-4 : (j == 12 ? 1e-7 : 1e-6);
    zp[j] = h;
    zm[j] = -h;
    A.col(j) = (f(zp) - f(zm)) / (2 * h);
  }
  Eigen::EigenSolver<Eigen::Matrix<double, n, n>> es(A);
  const auto ev = es.eigenvalues();
  double max_re = -1e9;
  bool heave = false;
  for (int i = 0; i < n; ++i) {
    const auto l = ev[i];
    max_re = std::max(max_re, l.real());
    // Heave subsidence: real, dominated by vertical velocity.
    // Dominant rigid-body component of the eigenvector (velocities, angles, rates).
    const Eigen::VectorXcd vec = es.eigenvectors().col(i);
    int dom = 0;
    for (int k = 0; k < 9; ++k)
      if (std::abs(vec[k]) > std::abs(vec[dom])) dom = k;
    if (std::abs(l.imag()) < 1e-9 && dom == 2 && l.real() < -0.1 && l.real() > -3.0) heave = true;
    std::printf("hover eigenvalue %2d: %9.4f %+9.4fi  dominant %s\n", i, l.real(), l.imag(),
                std::array<const char*, 9>{"u", "v", "w", "roll", "pitch", "yaw", "p", "q",
                                           "r"}[static_cast<std::size_t>(dom)]);
  }
  // Unaugmented small helicopter in hover: heave subsidence, no fast divergence (the
  // pitch/roll phugoid-type modes may be unstable but slow), heading neutral.
  EXPECT_TRUE(heave);
  EXPECT_LT(max_re, 1.5);
  int neutral = 0;
  for (int i = 0; i < n; ++i) neutral += std::abs(ev[i]) < 1e-6 ? 1 : 0;
  EXPECT_GE(neutral, 1);  // heading
}

}  // namespace
}  // namespace ofn::vehicle
