// RMAX-class model: parameters, rotor, turbulence, integrator, rigid body, actuators, ground,
// open-loop responses. Trim and performance are in test_rmax_trim.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "vehicle/rmax.h"
#include "vehicle/trim.h"

namespace ofn::vehicle {
namespace {

namespace st = rmax_state;
using Eigen::Vector3d;

std::filesystem::path rmax_file() {
  return default_rmax_file(OFN_SOURCE_DIR);
}

TEST(RmaxParams, FileEqualsInClassDefaults) {
  const RmaxParams f = load_rmax_params(rmax_file());
  const RmaxParams d;
  EXPECT_DOUBLE_EQ(f.mass, d.mass);
  EXPECT_DOUBLE_EQ(f.rotor_speed, d.rotor_speed);
  EXPECT_DOUBLE_EQ(f.rated_power_W, d.rated_power_W);
  EXPECT_EQ(f.inertia_diag, d.inertia_diag);
  EXPECT_DOUBLE_EQ(f.main_rotor.radius, d.main_rotor.radius);
  EXPECT_DOUBLE_EQ(f.main_rotor.chord, d.main_rotor.chord);
  EXPECT_DOUBLE_EQ(f.main_rotor.cd0, d.main_rotor.cd0);
  EXPECT_DOUBLE_EQ(f.main_rotor.induced_power_factor, d.main_rotor.induced_power_factor);
  EXPECT_DOUBLE_EQ(f.tail_rotor.radius, d.tail_rotor.radius);
  EXPECT_DOUBLE_EQ(f.tail_rotor.chord, d.tail_rotor.chord);
  EXPECT_DOUBLE_EQ(f.tail_gear_ratio, d.tail_gear_ratio);
  EXPECT_EQ(f.r_hub_B, d.r_hub_B);
  EXPECT_EQ(f.r_tail_B, d.r_tail_B);
  EXPECT_EQ(f.fuselage_drag_area, d.fuselage_drag_area);
  EXPECT_DOUBLE_EQ(f.hub_stiffness, d.hub_stiffness);
  EXPECT_DOUBLE_EQ(f.flap_time_constant, d.flap_time_constant);
  EXPECT_DOUBLE_EQ(f.rotor_inertia, d.rotor_inertia);
  EXPECT_DOUBLE_EQ(f.governor_kp, d.governor_kp);
  EXPECT_DOUBLE_EQ(f.governor_ki, d.governor_ki);
  for (int i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(f.actuators[i].min, d.actuators[i].min) << i;
    EXPECT_DOUBLE_EQ(f.actuators[i].max, d.actuators[i].max) << i;
    EXPECT_DOUBLE_EQ(f.actuators[i].rate_max, d.actuators[i].rate_max) << i;
    EXPECT_EQ(f.skid_points_B[i], d.skid_points_B[i]) << i;
  }
  EXPECT_NEAR(f.appendix_a_airplane_speed, d.appendix_a_airplane_speed, 1e-9);
  EXPECT_DOUBLE_EQ(f.friction_speed, d.friction_speed);
  EXPECT_DOUBLE_EQ(f.ground_stiffness, d.ground_stiffness);
  EXPECT_DOUBLE_EQ(f.ground_damping, d.ground_damping);
  // The file's SI values are the published 200 lb and 850 rpm, rounded as its comments say.
  EXPECT_NEAR(f.mass, 200 * 0.45359237, 0.5e-3);
  EXPECT_NEAR(f.rotor_speed, 850 * 2 * std::numbers::pi / 60, 0.5e-2);
}

TEST(RmaxParams, OverridesUnitsAndUnknownKeys) {
  const RmaxParams p = load_rmax_params(
      rmax_file(), {"mass_properties.mass=250 lb", "engine.available_power=6300 lbf*ft/s",
                    "main_rotor.blades.chord=0.14"});
  EXPECT_NEAR(p.mass, 250 * 0.45359237, 1e-9);
  EXPECT_NEAR(p.initial_available_power(), 6300 * 1.3558179483314, 1e-6);
  EXPECT_DOUBLE_EQ(p.main_rotor.chord, 0.14);
  EXPECT_THROW(load_rmax_params(rmax_file(), {"main_rotor.blades.cord=0.14"}), core::ConfigError);
  EXPECT_THROW(load_rmax_params(rmax_file(), {"mass_properties.mass=-3"}), core::ConfigError);
  EXPECT_THROW(load_rmax_params(rmax_file(), {"actuators.pedal.max=-0.5"}), core::ConfigError);
}

TEST(RmaxParams, SchemaModeDocumentsEveryKey) {
  core::SchemaRecorder rec;
  core::Section s = core::Section::schema(&rec);
  const RmaxParams p = parse_rmax_params(s);
  EXPECT_DOUBLE_EQ(p.mass, RmaxParams{}.mass);
  EXPECT_GT(rec.entries().size(), 70u);
  bool found = false;
  for (const auto& e : rec.entries()) found = found || e.key == "main_rotor.blades.chord";
  EXPECT_TRUE(found);
}

// Axial flight has the closed-form momentum solution lambda_i = -lc/2 + sqrt((lc/2)^2 + CT/2).
TEST(RmaxRotor, AxialInflowMatchesMomentumTheory) {
  const RotorParams r;
  for (double lc : {0.0, 0.02, 0.05, 0.1}) {
    const RotorSolution s = solve_rotor(r, 1.225, 89.0, 0.2, 0.0, lc);
    ASSERT_TRUE(s.ok);
    const double li = -0.5 * lc + std::sqrt(0.25 * lc * lc + 0.5 * s.ct);
    EXPECT_NEAR(s.lambda_i, li, 1e-12) << lc;
    // Blade-element thrust at that inflow.
    const double ct = 0.5 * r.lift_slope * r.solidity() * (0.2 / 3.0 - 0.5 * (lc + s.lambda_i));
    EXPECT_NEAR(s.ct, ct, 1e-14);
  }
}

TEST(RmaxRotor, ForwardFlightSatisfiesGlauertAndPowerSplits) {
  RotorParams r;
  r.vortex_ring_model = false;  // Glauert everywhere (descent is tested below)
  const double rho = 1.225, omega = 89.0, tip = omega * r.radius;
  for (double mu : {0.02, 0.1, 0.2}) {
    for (double lc : {-0.03, 0.0, 0.03}) {
      const RotorSolution s = solve_rotor(r, rho, omega, 0.17, mu, lc);
      ASSERT_TRUE(s.ok);
      EXPECT_NEAR(s.lambda_i * 2.0 * std::sqrt(mu * mu + s.lambda * s.lambda), s.ct, 1e-13);
      const double pscale = rho * r.area() * tip * tip * tip;
      EXPECT_NEAR(s.power_profile,
                  pscale * r.solidity() * r.cd0 / 8.0 * (1 + r.profile_k * mu * mu), 1e-9);
      EXPECT_NEAR(s.power_induced, r.induced_power_factor * s.thrust * s.v_induced, 1e-9);
      EXPECT_NEAR(s.power_axial, s.thrust * lc * tip, 1e-9);
      EXPECT_NEAR(s.torque * omega, s.power, 1e-9);
    }
  }
  // Negative collective gives negative thrust with the matching inflow sign.
  const RotorSolution n = solve_rotor(r, rho, omega, -0.05, 0.05, 0.0);
  EXPECT_TRUE(n.ok);
  EXPECT_LT(n.thrust, 0.0);
  EXPECT_LT(n.lambda_i, 0.0);
}

// Hover heave derivative: dC_T/dlambda_c = -2 a sigma lambda_i / (16 lambda_i + a sigma) for
// uniform inflow (momentum + blade element), against a central difference of the solver.
TEST(RmaxRotor, HoverThrustDerivativeMatchesClosedForm) {
  const RotorParams r;
  const double d = 1e-6;
  const RotorSolution h = solve_rotor(r, 1.225, 89.0, 0.17, 0.0, 0.0);
  const RotorSolution up = solve_rotor(r, 1.225, 89.0, 0.17, 0.0, d);
  const RotorSolution dn = solve_rotor(r, 1.225, 89.0, 0.17, 0.0, -d);
  const double fd = (up.ct - dn.ct) / (2 * d);
  const double as = r.lift_slope * r.solidity();
  const double exact = -2.0 * as * h.lambda_i / (16.0 * h.lambda_i + as);
  EXPECT_NEAR(fd, exact, 1e-7 * std::abs(exact));
}

// Galilean check of the wind path: hovering in a 7 m/s headwind is the same trim as flying at
// 7 m/s airspeed in still air.
TEST(RmaxWind, HeadwindHoverEqualsForwardFlightTrim) {
  const RmaxParams p;
  TrimRequest req;
  req.speed = 7.0;
  const TrimResult t = trim_rmax(p, req);
  ASSERT_TRUE(t.converged);
  RmaxStateVector x = t.state;
  x.segment<3>(st::kV).setZero();
  RmaxInputs in;
  in.cmd = t.controls;
  in.available_power_W = p.rated_power_W;
  in.wind_W = Vector3d(-7.0, 0.0, 0.0);
  RmaxStateVector xd;
  RmaxOutputs out;
  ASSERT_TRUE(rmax_derivatives(p, in, x.data(), xd.data(), &out));
  EXPECT_LT(xd.segment<3>(st::kV).norm(), 1e-9);
  EXPECT_LT(xd.segment<3>(st::kW).norm(), 1e-9);
  EXPECT_NEAR(out.shaft_power_W, t.power.total, 1e-6);
}

TEST(RmaxRotor, AxialDescentRatioShape) {
  EXPECT_DOUBLE_EQ(axial_descent_ratio(0.0), 1.0);
  // Same slope as the momentum climb solution -x/2 + sqrt(x^2/4 + 1) at hover (-1/2).
  EXPECT_NEAR((axial_descent_ratio(-1e-6) - 1.0) / -1e-6, -0.5, 1e-5);
  // Empirical vortex-ring values, windmill-brake momentum values below -2.
  EXPECT_NEAR(axial_descent_ratio(-1.0), 1.0 + 1.112 - 1.372 + 1.718 - 0.655, 1e-12);
  EXPECT_NEAR(axial_descent_ratio(-2.0), 1.0, 1e-12);
  EXPECT_NEAR(axial_descent_ratio(-3.0), 1.5 - std::sqrt(1.25), 1e-12);
  // Continuous: no step above 0.01 over 1e-5 (the windmill-brake branch has a square-root
  // slope just below x = -2).
  for (double x = 0.0; x > -4.0; x -= 1e-5)
    EXPECT_LT(std::abs(axial_descent_ratio(x - 1e-5) - axial_descent_ratio(x)), 0.01) << x;
}

// In slow axial descent the solver's inflow satisfies lambda_i = lambda_h F(lambda_c / lambda_h)
// with lambda_h = sqrt(C_T / 2) of its own thrust, and the blade-element thrust.
TEST(RmaxRotor, AxialDescentFollowsVortexRingCurve) {
  const RotorParams r;
  const double as = r.lift_slope * r.solidity();
  for (double lc : {-0.005, -0.02, -0.05, -0.08, -0.12, -0.2}) {
    const RotorSolution s = solve_rotor(r, 1.225, 89.0, 0.17, 0.0, lc);
    ASSERT_TRUE(s.ok) << lc;
    const double lh = std::sqrt(0.5 * s.ct);
    EXPECT_NEAR(s.lambda_i / lh, axial_descent_ratio(lc / lh), 1e-9) << lc;
    EXPECT_NEAR(s.ct, 0.5 * as * (0.17 / 3.0 - 0.5 * s.lambda), 1e-14) << lc;
  }
  // Switched off (tail rotor): plain momentum theory, lower induced velocity in the ring state.
  RotorParams plain = r;
  plain.vortex_ring_model = false;
  const RotorSolution h = solve_rotor(r, 1.225, 89.0, 0.17, 0.0, 0.0);
  const RotorSolution v = solve_rotor(r, 1.225, 89.0, 0.17, 0.0, -h.lambda_i);
  const RotorSolution g = solve_rotor(plain, 1.225, 89.0, 0.17, 0.0, -h.lambda_i);
  EXPECT_GT(v.lambda_i, g.lambda_i);
  EXPECT_NEAR(g.lambda_i * 2.0 * std::abs(g.lambda), g.ct, 1e-13);
}

// Thrust is continuous over descent rates and edgewise speeds, including the blend boundaries
// and the windmill-brake region (plain Glauert jumps between branches there at mu = 0).
TEST(RmaxRotor, DescentThrustIsContinuous) {
  const RotorParams r;
  const double c1 = 0.25 * r.lift_slope * r.solidity();
  for (double mu : {0.0, 0.004, 0.015, 0.03, 0.06, 0.12}) {
    double prev = solve_rotor(r, 1.225, 89.0, 0.17, mu, 0.01).ct;
    for (double lc = 0.01 - 1e-4; lc > -0.35; lc -= 1e-4) {
      const RotorSolution s = solve_rotor(r, 1.225, 89.0, 0.17, mu, lc);
      ASSERT_TRUE(s.ok) << mu << " " << lc;
      EXPECT_LT(std::abs(s.ct - prev), 10.0 * c1 * 1e-4) << mu << " " << lc;
      prev = s.ct;
    }
  }
  for (double lc : {-0.02, -0.05, -0.1}) {
    double prev = solve_rotor(r, 1.225, 89.0, 0.17, 0.0, lc).ct;
    for (double mu = 1e-4; mu < 0.2; mu += 1e-4) {
      const RotorSolution s = solve_rotor(r, 1.225, 89.0, 0.17, mu, lc);
      ASSERT_TRUE(s.ok);
      EXPECT_LT(std::abs(s.ct - prev), 10.0 * c1 * 1e-4) << mu << " " << lc;
      prev = s.ct;
    }
  }
}

TEST(RmaxWind, DrydenVariancesAndCorrelation) {
  const DrydenScales sc = dryden_low_altitude(30.0, 15.0);
  // MIL-F-8785C at 98.4 ft: sigma_w = 1.5 m/s, L_w = 30 m.
  EXPECT_NEAR(sc.sigma.z(), 1.5, 1e-12);
  EXPECT_NEAR(sc.length.z(), 30.0, 1e-9);
  EXPECT_GT(sc.sigma.x(), sc.sigma.z());
  DrydenTurbulence t(sc, 10.0, 42);
  const double h = 0.05;
  const int n = 400000;  // 20000 s, ~ 2000-6000 correlation times
  Vector3d sum = Vector3d::Zero(), sum2 = Vector3d::Zero();
  const int lag = static_cast<int>(std::round(sc.length.x() / 10.0 / h));
  std::vector<double> u(n);
  for (int k = 0; k < n; ++k) {
    t.step(h);
    const Vector3d v = t.velocity_W();
    sum += v;
    sum2 += v.cwiseProduct(v);
    u[k] = v.x();
  }
  const Vector3d mean = sum / n;
  const Vector3d var = sum2 / n - mean.cwiseProduct(mean);
  // Relative standard error of a variance over N_eff independent samples is sqrt(2/N_eff); with
  // ~2000 correlation times that is ~3 %; 10 % is > 3 sigma.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::sqrt(var[i]) / sc.sigma[i], 1.0, 0.05) << i;
  // u is first order: autocorrelation at lag L/V is exp(-1).
  double c = 0.0;
  for (int k = 0; k + lag < n; ++k) c += (u[k] - mean.x()) * (u[k + lag] - mean.x());
  c /= (n - lag) * var.x();
  EXPECT_NEAR(c, std::exp(-1.0), 0.05);
}

TEST(RmaxWind, TurbulenceIsDeterministicPerSeed) {
  RmaxParams p;
  p.turbulence.enabled = true;
  p.turbulence.wind_speed_20ft = 10.0;
  const TrimResult tr = trim_rmax(p, TrimRequest{});
  auto run = [&](std::uint64_t seed) {
    RmaxModel m(p, seed);
    m.set_state_vector(tr.state);
    m.set_controls(tr.controls);
    for (int k = 0; k < 300; ++k) EXPECT_TRUE(m.integrate(0.01).ok);
    return m.state_vector();
  };
  const RmaxStateVector a = run(7), b = run(7), c = run(8);
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), sizeof(double) * st::kN));
  EXPECT_NE(0, std::memcmp(a.data(), c.data(), sizeof(double) * st::kN));
}

// One integrate() is exactly one classical RK4 step of rmax_derivatives (plus the quaternion
// renormalisation): ARKODE with our Butcher table, nothing else.
TEST(RmaxModel, StepIsClassicalRk4OfTheDerivatives) {
  RmaxParams p;
  TrimRequest req;
  req.speed = 8.0;
  const TrimResult tr = trim_rmax(p, req);
  ASSERT_TRUE(tr.converged);
  RmaxStateVector x0 = tr.state;
  x0[st::kW] = 0.2;  // some motion
  x0[st::kW + 2] = -0.1;
  RmaxControls c = tr.controls;
  c.collective += 0.02;
  RmaxModel m(p);
  m.set_state_vector(x0);
  m.set_controls(c);
  const double h = 0.01;
  ASSERT_TRUE(m.integrate(h).ok);
  RmaxInputs in;
  in.cmd = c;
  in.available_power_W = p.initial_available_power();
  auto f = [&](const RmaxStateVector& x) {
    RmaxStateVector d;
    EXPECT_TRUE(rmax_derivatives(p, in, x.data(), d.data(), nullptr));
    return d;
  };
  const RmaxStateVector k1 = f(x0), k2 = f(x0 + 0.5 * h * k1), k3 = f(x0 + 0.5 * h * k2),
                        k4 = f(x0 + h * k3);
  RmaxStateVector x1 = x0 + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  x1.segment<4>(st::kQ).normalize();
  for (int i = 0; i < st::kN; ++i)
    EXPECT_NEAR(m.state_vector()[i], x1[i], 1e-12 * (1 + std::abs(x1[i]))) << i;
}

// Bare rigid body (aerodynamics off, gravity on): energy and world angular momentum are
// conserved to the RK4 truncation error, which falls as h^4.
TEST(RmaxModel, BareRigidBodyConservesEnergyAndAngularMomentum) {
  RmaxParams p;
  p.aerodynamics = false;
  p.ixz = 0.8;
  const Vector3d w0(1.5, 2.0, -1.0);  // tumbling, mostly about the intermediate axis
  const Vector3d v0(3.0, -1.0, 10.0);
  Eigen::Matrix3d I;
  I << p.inertia_diag.x(), 0, -p.ixz, 0, p.inertia_diag.y(), 0, -p.ixz, 0, p.inertia_diag.z();
  auto invariants = [&](const RmaxModel& m) {
    const auto s = m.state();
    const double e = 0.5 * p.mass * s.v_W.squaredNorm() + 0.5 * s.w_B.dot(I * s.w_B) +
                     p.mass * p.gravity * s.p_W.z();
    const Vector3d L = s.q_WB.normalized() * (I * s.w_B);
    return std::make_pair(e, L);
  };
  auto drift = [&](double h) {
    RmaxModel m(p);
    m.set_state_vector(make_rmax_state(Vector3d(0, 0, 50), v0, rmax_attitude(0.2, 0.1, 0.3), w0,
                                       RmaxControls{}, 0.0, 0.0));
    const auto [e0, L0] = invariants(m);
    double de = 0.0, dl = 0.0;
    const int n = static_cast<int>(std::round(10.0 / h));
    for (int k = 0; k < n; ++k) {
      EXPECT_TRUE(m.integrate(h).ok);
      const auto [e, L] = invariants(m);
      de = std::max(de, std::abs(e - e0) / e0);
      dl = std::max(dl, (L - L0).norm() / L0.norm());
    }
    return std::make_pair(de, dl);
  };
  const auto [de1, dl1] = drift(0.01);
  const auto [de2, dl2] = drift(0.005);
  std::printf(
      "bare rigid body drift over 10 s: energy %.3e (h=0.01) %.3e (h=0.005), momentum "
      "%.3e %.3e\n",
      de1, de2, dl1, dl2);
  RecordProperty("energy_drift_h0.01", std::to_string(de1));
  RecordProperty("momentum_drift_h0.01", std::to_string(dl1));
  // Energy: translation under constant gravity is integrated exactly by RK4 and the rotational
  // energy error is at round-off level here; 1e-10 relative over 1000 steps.
  EXPECT_LT(de1, 1e-10);
  EXPECT_LT(de2, 1e-10);
  EXPECT_LT(dl1, 1e-7);
  // Angular momentum: truncation error of a 4th-order method, halving h divides it by ~16.
  EXPECT_GT(dl1 / dl2, 10.0);
  EXPECT_LT(dl1 / dl2, 22.0);
}

TEST(RmaxModel, ActuatorsLimitRateAndPosition) {
  RmaxParams p;
  RmaxModel m(p);
  const TrimResult tr = trim_rmax(p, TrimRequest{});
  m.set_state_vector(tr.state);
  RmaxControls c = tr.controls;
  c.collective = 1.0;   // far beyond the 0.30 rad limit
  c.lon_cyclic = -1.0;  // far below -0.15
  m.set_controls(c);
  const double c0 = tr.controls.collective, l0 = tr.controls.lon_cyclic;
  for (int k = 0; k < 2; ++k) ASSERT_TRUE(m.integrate(0.01).ok);
  // Rate limited for 0.02 s at 1.5 rad/s and 2 rad/s (the servo lag would be faster: the
  // distance to the limit over tau stays above the rate limit during these two steps).
  EXPECT_NEAR(m.actuator_positions().collective - c0, 1.5 * 0.02, 1e-12);
  EXPECT_NEAR(m.actuator_positions().lon_cyclic - l0, -2.0 * 0.02, 1e-12);
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(m.integrate(0.01).ok);
  EXPECT_NEAR(m.actuator_positions().collective, p.actuators[0].max, 1e-6);
  EXPECT_NEAR(m.actuator_positions().lon_cyclic, p.actuators[1].min, 1e-6);
  EXPECT_EQ(m.controls().collective, 1.0);  // the command itself is kept
}

TEST(RmaxModel, NormalizedControlsMapToLimits) {
  RmaxParams p;
  const RmaxControls lo = controls_from_normalized(p, {-1, -1, -1, -1});
  const RmaxControls hi = controls_from_normalized(p, {1, 1, 1, 1});
  EXPECT_DOUBLE_EQ(lo.collective, p.actuators[0].min);
  EXPECT_DOUBLE_EQ(hi.pedal, p.actuators[3].max);
  const auto n = normalized_from_controls(p, RmaxControls{0.1, 0.02, -0.03, 0.2});
  const RmaxControls back = controls_from_normalized(p, n);
  EXPECT_NEAR(back.collective, 0.1, 1e-15);
  EXPECT_NEAR(back.lat_cyclic, -0.03, 1e-15);
}

TEST(RmaxModel, NonFiniteStateIsReportedByName) {
  RmaxParams p;
  RmaxModel m(p);
  const TrimResult tr = trim_rmax(p, TrimRequest{});
  RmaxStateVector x = tr.state;
  x[st::kV + 2] = std::nan("");
  m.set_state_vector(x);
  const core::Status s = m.integrate(0.01);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.what.find("non-finite"), std::string::npos) << s.what;
  RmaxModel m2(p);
  EXPECT_FALSE(m2.integrate(0.0).ok);
}

// Attitude hold on cyclic and pedal (collective left to the test): keeps open-loop runs upright.
void hold_attitude(RmaxModel& m, const RmaxControls& trim, const Vector3d& rpy0) {
  const Vector3d e = rmax_euler(m.state().q_WB);
  const Vector3d w = m.state().w_B;
  RmaxControls c = m.controls();
  c.lon_cyclic = trim.lon_cyclic + 0.5 * (e.y() - rpy0.y()) + 0.15 * (-w.y());
  c.lat_cyclic = trim.lat_cyclic - 0.3 * (e.x() - rpy0.x()) - 0.08 * w.x();
  c.pedal = trim.pedal - 0.5 * (e.z() - rpy0.z()) - 0.15 * w.z();
  m.set_controls(c);
}

// Control signs as documented in RmaxControls: +lon nose down, +lat roll right, +pedal nose
// left, +collective up (responses 0.3 s after a 0.02 rad step from the hover trim).
TEST(RmaxModel, ControlSignsFromHover) {
  RmaxParams p;
  const TrimResult tr = trim_rmax(p, TrimRequest{});
  auto respond = [&](int channel) {
    RmaxModel m(p);
    m.set_state_vector(tr.state);
    auto c = tr.controls.as_array();
    c[static_cast<std::size_t>(channel)] += 0.02;
    m.set_controls(RmaxControls::from_array(c));
    for (int k = 0; k < 30; ++k) EXPECT_TRUE(m.integrate(0.01).ok);
    return std::make_pair(m.state().w_B, m.state().v_W);
  };
  const auto [wc, vc] = respond(0);
  EXPECT_GT(vc.z(), 0.1);
  const auto [wl, vl] = respond(1);
  EXPECT_GT(wl.y(), 0.05);  // +y rate in FLU: nose down
  const auto [wa, va] = respond(2);
  EXPECT_GT(wa.x(), 0.05);  // +x rate: right wing down
  const auto [wp, vp] = respond(3);
  EXPECT_GT(wp.z(), 0.05);  // +z rate: nose left
}

TEST(RmaxModel, TrimmedHoverStaysPut) {
  RmaxParams p;
  const TrimResult tr = trim_rmax(p, TrimRequest{});
  ASSERT_TRUE(tr.converged);
  RmaxModel m(p);
  m.set_state_vector(tr.state);
  m.set_controls(tr.controls);
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(m.integrate(0.01).ok);
  // Open loop, unstable modes start from ~1e-12 residuals: still at the trim point after 2 s.
  EXPECT_LT((m.state().p_W - tr.state.segment<3>(st::kP)).norm(), 1e-6);
  EXPECT_NEAR(m.rotor_speed(), p.rotor_speed, 1e-6);
  EXPECT_NEAR(m.state().power_W, tr.power.total, 1e-3);
}

TEST(RmaxModel, CollectiveStepFromHoverClimbs) {
  RmaxParams p;
  const TrimResult tr = trim_rmax(p, TrimRequest{});
  RmaxModel m(p);
  m.set_state_vector(tr.state);
  m.set_controls(tr.controls);
  const Vector3d rpy0(tr.roll, tr.pitch, 0.0);
  RmaxControls c = tr.controls;
  c.collective += 0.03;  // +1.7 deg
  m.set_controls(c);
  double vz_max = 0.0;
  for (int k = 0; k < 300; ++k) {
    hold_attitude(m, tr.controls, rpy0);
    ASSERT_TRUE(m.integrate(0.01).ok);
    vz_max = std::max(vz_max, m.state().v_W.z());
  }
  std::printf(
      "collective step +0.03 rad from hover: after 3 s climb %.3f m/s, height +%.3f m, "
      "power %.0f W, rotor %.2f rad/s\n",
      m.state().v_W.z(), m.state().p_W.z() - tr.state[st::kP + 2], m.state().power_W,
      m.rotor_speed());
  // Climbs, with the heave damping bringing it towards a steady climb rate.
  EXPECT_GT(m.state().p_W.z(), tr.state[st::kP + 2] + 1.0);
  EXPECT_GT(m.state().v_W.z(), 1.0);
  EXPECT_GT(m.state().power_W, tr.power.total);
  EXPECT_NEAR(m.rotor_speed(), p.rotor_speed, 0.03 * p.rotor_speed);  // governed
}

TEST(RmaxModel, PowerCutInClimbSaturatesClimbAndDroopsRotor) {
  RmaxParams p;
  TrimRequest req;
  req.climb = 5.0;
  const TrimResult tr = trim_rmax(p, req);
  ASSERT_TRUE(tr.converged);
  ASSERT_FALSE(tr.power_limited);
  RmaxModel m(p);
  m.set_state_vector(tr.state);
  m.set_controls(tr.controls);
  const Vector3d rpy0(tr.roll, tr.pitch, 0.0);
  for (int k = 0; k < 100; ++k) {
    hold_attitude(m, tr.controls, rpy0);
    ASSERT_TRUE(m.integrate(0.01).ok);
  }
  EXPECT_NEAR(m.state().v_W.z(), 5.0, 0.05);
  EXPECT_FALSE(m.outputs().governor_saturated);
  // Cut the available power to half-way between hover and this climb (collective held).
  const double hover_power = trim_rmax(p, TrimRequest{}).power.total;
  const double cut = 0.5 * (hover_power + tr.power.total);
  m.set_available_power_W(cut);
  for (int k = 0; k < 800; ++k) {
    hold_attitude(m, tr.controls, rpy0);
    ASSERT_TRUE(m.integrate(0.01).ok);
  }
  const RmaxOutputs& o = m.outputs();
  EXPECT_TRUE(o.governor_saturated);
  EXPECT_NEAR(o.engine_power_W, o.power_limit_W, 1e-9);
  EXPECT_LT(m.rotor_speed(), 0.98 * p.rotor_speed);  // droop
  EXPECT_LT(m.state().v_W.z(), 0.8 * 5.0);           // climb rate saturated below 5 m/s
  EXPECT_GT(m.state().v_W.z(), 0.0);                 // but still climbing
  EXPECT_LT(m.state().power_W, cut * 1.02);
  std::printf(
      "power cut to %.0f W in a 5 m/s climb: after 8 s climb %.3f m/s, rotor %.2f rad/s "
      "(%.1f %% droop), engine %.0f W\n",
      cut, m.state().v_W.z(), m.rotor_speed(), 100 * (1 - m.rotor_speed() / p.rotor_speed),
      o.engine_power_W);
  RecordProperty("climb_after_cut_mps", std::to_string(m.state().v_W.z()));
  RecordProperty("rotor_speed_after_cut", std::to_string(m.rotor_speed()));
}

// Ends on the ground: from hover with the skids 1 m up, lowered collective, attitude held: touches
// down, settles on four skids, comes to rest.
TEST(RmaxModel, DescendsAndLandsOnSkids) {
  RmaxParams p;
  const TrimResult tr = trim_rmax(p, TrimRequest{});
  RmaxModel m(p);
  const double ground = 5.0;
  m.set_ground_height(ground);
  m.set_state_vector(place_trim(tr, Vector3d(0, 0, ground + 0.62 + 1.0), 0.0));
  RmaxControls c = tr.controls;
  c.collective -= 0.01;
  m.set_controls(c);
  const Vector3d rpy0(tr.roll, tr.pitch, 0.0);
  double max_sink = 0.0;
  bool touched = false;
  for (int k = 0; k < 800; ++k) {
    if (!m.state().on_ground) hold_attitude(m, tr.controls, rpy0);
    RmaxControls now = m.controls();
    now.collective = c.collective;
    if (m.state().on_ground) {  // collective and pedal down after touchdown
      now.collective = 0.0;
      now.pedal = 0.06;
    }
    m.set_controls(now);
    ASSERT_TRUE(m.integrate(0.01).ok) << k;
    max_sink = std::max(max_sink, -m.state().v_W.z());
    touched = touched || m.state().on_ground;
  }
  std::printf("landed: w_B %.4f %.4f %.4f v %.4f %.4f %.4f contacts %d z %.4f\n", m.state().w_B.x(),
              m.state().w_B.y(), m.state().w_B.z(), m.state().v_W.x(), m.state().v_W.y(),
              m.state().v_W.z(), m.outputs().contacts, m.state().p_W.z());
  EXPECT_TRUE(touched);
  EXPECT_TRUE(m.state().on_ground);
  EXPECT_EQ(m.outputs().contacts, 4);
  EXPECT_LT(m.state().v_W.norm(), 0.05);
  EXPECT_LT(m.state().w_B.norm(), 0.05);
  EXPECT_LT(max_sink, 3.0);
  EXPECT_NEAR(m.state().p_W.z(), ground + 0.62, 0.05);
}

TEST(RmaxModel, RestsOnSkidsAndLiftsOff) {
  RmaxParams p;
  RmaxModel m(p);
  RmaxControls idle{0.0, 0.0, 0.0, 0.05};
  m.reset_on_ground(Eigen::Vector2d(5.0, -2.0), 0.7, 10.0, idle);
  ASSERT_TRUE(m.state().on_ground);
  for (int k = 0; k < 300; ++k) ASSERT_TRUE(m.integrate(0.01).ok);
  EXPECT_TRUE(m.state().on_ground);
  EXPECT_LT(m.state().v_W.norm(), 0.02);
  EXPECT_NEAR(m.outputs().contacts, 4, 0);
  // Normal force + rotor thrust carry the weight.
  EXPECT_NEAR(m.outputs().ground_force_N + m.outputs().main.thrust, p.mass * p.gravity,
              0.05 * p.mass * p.gravity);
  // Pull collective to the climb value: lifts off.
  RmaxControls up = idle;
  up.collective = 0.21;
  up.pedal = 0.25;
  m.set_controls(up);
  for (int k = 0; k < 300; ++k) ASSERT_TRUE(m.integrate(0.01).ok);
  EXPECT_FALSE(m.state().on_ground);
  EXPECT_GT(m.state().p_W.z(), 10.0 + 0.62 + 0.3);
}

TEST(RmaxModel, LogColumnsMatchValues) {
  RmaxParams p;
  RmaxModel m(p);
  const TrimResult tr = trim_rmax(p, TrimRequest{});
  m.set_state_vector(tr.state);
  m.set_controls(tr.controls);
  ASSERT_TRUE(m.integrate(0.01).ok);
  std::vector<double> v;
  rmax_log_values(m, v);
  const auto cols = rmax_log_columns();
  ASSERT_EQ(cols.size(), v.size());
  EXPECT_EQ(cols[0], "rotor_speed_rad_s");
  EXPECT_DOUBLE_EQ(v[0], m.rotor_speed());
  EXPECT_DOUBLE_EQ(v[4], p.rated_power_W);
  EXPECT_DOUBLE_EQ(v[6], m.actuator_positions().collective);
  EXPECT_NEAR(v[1], tr.power.total, 1e-3);
}

}  // namespace
}  // namespace ofn::vehicle
