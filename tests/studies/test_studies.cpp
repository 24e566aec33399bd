#include <gtest/gtest.h>
#include "tests/test_tmp.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/config.h"
#include "guidance/studies/reference.h"
#include "guidance/studies/runner.h"
#include "guidance/studies/studies.h"
#include "guidance/studies/terrain.h"
#include "tests/nlp_check.h"

namespace ofn::studies {
namespace {

// A two-phase problem with every row kind: node bounds, the acceleration ellipsoid, a p-norm
// obstacle (Eq. 77), a manifold end (Eq. 78), links and a node cost (Eq. 79-like).
struct Fixture {
  ManifoldLayer layer{30.0, CubicSpline({-20, -5, 0, 5, 20}, {10, 14, 6, 12, 9})};
  MonotoneCubic terrain{{0, 10, 12, 30, 60}, {0, 0, 8, 8, 2}};
  MultiPhaseOcp ocp{{PhaseSpec{}, PhaseSpec{{6, 4, 5}, 12}}};
  Fixture() {
    ocp.add_row(
        0, 0, [](const Q& q) { return q[kX]; }, 0, 0);
    ocp.add_path_rows(
        0, [](const Q& q) { return sq(q[kU]) + sq(q[kV]) + sq(q[kW]); }, 0, 100);
    ocp.add_path_rows(
        0, [](const Q& q) { return sq(q[kAx] + Hq(0.3) * q[kJx]) + sq(q[kAz] * Hq(0.5)); }, -1e20,
        1.0);
    PNormObstacle o{20, 1, 4, 6, 7};
    ocp.add_path_rows(
        1,
        [o](const Q& q) {
          const Hq s = pow(sq((q[kX] - Hq(o.x)) * Hq(1 / o.a)), 4.0) +
                       pow(sq((q[kY] - Hq(o.y)) * Hq(1 / o.b)), 4.0) +
                       pow(sq(q[kZ] * Hq(1 / o.c)), 4.0);
          return pow(s, 1.0 / 8.0) - Hq(1.0);
        },
        0, 1e20);
    const ManifoldLayer* L = &layer;
    ocp.add_row(
        1, -1,
        [L](const Q& q) {
          const Eval1d m = L->shape(q[kY].v);
          return q[kZ] - compose(q[kY], m.f, m.df, m.d2f);
        },
        0, 1e20);
    const MonotoneCubic* t = &terrain;
    ocp.add_path_rows(
        0,
        [t](const Q& q) {
          const Eval1d e = (*t)(q[kX].v);
          return q[kZ] - compose(q[kX], e.f, e.df, e.d2f);
        },
        1, 1e20);
    // Rows on the control points of the velocity, the acceleration and the command a + tau j.
    ocp.add_hull_rows(
        0, [](const Q& q) { return sq(q[kU]) + sq(q[kW]); }, -1e20, 400.0, 1);
    ocp.add_hull_rows(
        1, [](const Q& q) { return sq(q[kAx] * Hq(0.4)) + sq(q[kAz] * Hq(0.7)); }, -1e20, 1.0, 2);
    ocp.add_command_hull_rows(
        1, [](const Q& q) { return sq(q[kAx] + Hq(0.3) * q[kJx]) + sq(q[kAz] + Hq(0.3) * q[kJz]); },
        -1e20, 50.0);
    for (int i = 0; i < 9; ++i) ocp.add_link(0, -1, 1, 0, i);
    for (int j = 0; j < 30; j += 3) {
      ocp.add_cost(
          0, j,
          [t](const Q& q) {
            const Eval1d e = (*t)(q[kX].v);
            return q[kT] * (q[kZ] - compose(q[kX], e.f, e.df, e.d2f));
          },
          0.1);
    }
  }
  std::vector<double> point() const {
    return ocp.guess(
        [](int k, double tau) {
          return std::array<double, 3>{k * 15.0 + 15.0 * tau + 0.3 * std::sin(3 * tau),
                                       -1.0 + 2.0 * tau * k, 3.0 + 4.0 * tau + k};
        },
        {2.3, 1.7});
  }
};

// Cost gradient, Jacobian and Hessian of the Lagrangian through the one finite-difference
// harness (tests/nlp_check.h).
TEST(StudiesOcp, DerivativesMatchFiniteDifferences) {
  Fixture f;
  const auto& ocp = f.ocp;
  const std::vector<double> x = f.point();
  const int m = ocp.num_constraints();
  std::vector<double> lambda(m);
  for (int k = 0; k < m; ++k) lambda[k] = 0.1 + 0.01 * (k % 7);
  test::NlpCheckOptions o;
  o.second_step = 1e-6;
  test::expect_nlp_derivatives(ocp, x, lambda, 0.7, "multi-phase OCP", o);
}

// The hull nodes hold the control points of the derivatives: the curve's velocity,
// acceleration and command a + tau j stay within their ranges, and for a quadratic position
// (linear velocity) the velocity points lie on the velocity itself (linear precision).
TEST(StudiesOcp, HullPointsBoundTheDerivativesEverywhere) {
  for (const intoptoa::BSplineSpec spec :
       {intoptoa::BSplineSpec{6, 4, 1}, intoptoa::BSplineSpec{6, 4, 3},
        intoptoa::BSplineSpec{7, 5, 4}}) {
    MultiPhaseOcp ocp({PhaseSpec{spec, 5}});
    const double tau = 0.37;
    const int nv = ocp.add_hull_rows(
        0, [](const Q& q) { return q[kW]; }, -1e20, 1e20, 1);
    const int na = ocp.add_hull_rows(
        0, [](const Q& q) { return q[kAz]; }, -1e20, 1e20, 2);
    const int nc = ocp.add_command_hull_rows(
        0, [tau](const Q& q) { return q[kAz] + Hq(tau) * q[kJz]; }, -1e20, 1e20);
    ASSERT_EQ(nv, ocp.hull_points(0, 1));
    ASSERT_EQ(na, ocp.hull_points(0, 2));
    ASSERT_EQ(nc, ocp.command_points(0));
    // Pseudo-random coefficients, T = 1.7 s.
    std::vector<double> x(ocp.num_variables(), 0.0);
    unsigned seed = 12345;
    auto rnd = [&seed] {
      seed = seed * 1103515245u + 12345u;
      return ((seed >> 8) % 10000) / 1000.0 - 5.0;
    };
    for (double& v : x) v = rnd();
    const double T = 1.7;
    x[ocp.t_index(0)] = T;
    auto range = [&](int first, int n) {
      double lo = 1e300, hi = -1e300;
      for (int r = first; r < first + n; ++r) {
        lo = std::min(lo, ocp.row_value(x.data(), r));
        hi = std::max(hi, ocp.row_value(x.data(), r));
      }
      return std::pair<double, double>{lo, hi};
    };
    const auto [vlo, vhi] = range(0, nv);
    const auto [alo, ahi] = range(nv, na);
    const auto [clo, chi] = range(nv + na, nc);
    for (int j = 0; j <= 400; ++j) {
      const auto q = ocp.quantities(x.data(), 0, j / 400.0);
      EXPECT_GE(q[kW], vlo - 1e-9);
      EXPECT_LE(q[kW], vhi + 1e-9);
      EXPECT_GE(q[kAz], alo - 1e-9);
      EXPECT_LE(q[kAz], ahi + 1e-9);
      EXPECT_GE(q[kAz] + tau * q[kJz], clo - 1e-9);
      EXPECT_LE(q[kAz] + tau * q[kJz], chi + 1e-9);
    }
    // The command points are those of a + tau j in one basis: at tau = 0 and for a position
    // z = 3 t^2 (a = 6, j = 0) every point is 6.
    const int p = ocp.basis(0).num_coefficients();
    std::vector<double> t(4 * p), y(4 * p);
    for (int j = 0; j < 4 * p; ++j) {
      t[j] = static_cast<double>(j) / (4 * p - 1);
      y[j] = 3.0 * (T * t[j]) * (T * t[j]);
    }
    const auto c = intoptoa::fit_bspline(ocp.basis(0), t, y, 0.0);
    for (int i = 0; i < p; ++i) x[2 * p + i] = c[i];
    for (int r = 0; r < nc; ++r) EXPECT_NEAR(ocp.row_value(x.data(), nv + na + r), 6.0, 1e-6);
    for (int r = 0; r < na; ++r) EXPECT_NEAR(ocp.row_value(x.data(), nv + r), 6.0, 1e-6);
    // Linear velocity w = 6 t: its control points lie on it, between 0 and 6 T.
    const auto [wlo, whi] = range(0, nv);
    EXPECT_NEAR(wlo, 0.0, 1e-6);
    EXPECT_NEAR(whi, 6.0 * T, 1e-6);
  }
}

TEST(Studies, ClosedFormBangCoastBang) {
  // 0.5 g up and down, 30 ft/s: 1.865 s to reach the limit, 27.97 ft each way.
  const double a = 0.5 * 9.80665, w = 30 * 0.3048;
  const double dz = 170 * 0.3048;
  EXPECT_NEAR(bang_coast_bang_time(dz, a, a, w), 2 * w / a + (dz - w * w / a) / w, 1e-12);
  // Triangular profile below the coast distance.
  EXPECT_NEAR(bang_coast_bang_time(4.0, 2.0, 2.0, 100.0), 2.0 * std::sqrt(4.0 / 2.0), 1e-12);
  EXPECT_EQ(bang_coast_bang_time(0.0, a, a, w), 0.0);
}

TEST(Studies, ZeroLagTimeOptimalApproachesTheClosedFormFromAbove) {
  FreeStart s;
  s.z = 50 * 0.3048;
  s.speed = 40 * 0.3048;
  Limits lim;
  lim.u_max = s.speed;
  EndCondition e{680 * 0.3048, 0.0, 220 * 0.3048, nullptr, true};
  const double tc = bang_coast_bang_time(e.z - s.z, lim.accel_max[2], lim.accel_max[2], lim.w_max);
  intoptoa::SolverOptions opt;
  opt.tol = 1e-8;
  opt.max_iter = 3000;
  double prev = 1e9;
  for (int l : {5, 20}) {
    Discretisation d;
    d.transcription = Transcription::kThesisBasis;
    d.spline.intervals = l;
    d.nodes = 8 * l;
    const Solution sol = solve_time_optimal(s, {e}, {}, lim, d, opt);
    ASSERT_TRUE(sol.ok) << sol.status;
    EXPECT_GT(sol.t_f, tc);
    EXPECT_LT(sol.t_f, prev);
    prev = sol.t_f;
  }
  EXPECT_LT(prev / tc - 1.0, 0.025);  // measured 1.9 % at 20 intervals
}

// The phases transcription reaches the zero-lag closed form (well within 0.1 %) with at most
// 40 nodes plus control points, on climbs with and without a coast arc and on a sideways step.
TEST(Studies, PhasesMatchTheZeroLagClosedFormWithin40Points) {
  const double ft = 0.3048, g = 9.80665;
  intoptoa::SolverOptions opt;
  opt.tol = 1e-8;
  opt.acceptable_tol = 1e-6;
  opt.constr_viol_tol = 1e-6;
  opt.max_iter = 3000;
  opt.mu_strategy = "adaptive";
  struct Case {
    double z0, z1, y1;
  };
  for (const Case c : {Case{10, 220, 0}, Case{50, 220, 0}, Case{0, 220, 0}, Case{190, 220, 0},
                       Case{50, 50, 75}, Case{50, 50, 200}}) {
    FreeStart s;
    s.z = c.z0 * ft;
    s.speed = 40 * ft;
    Limits lim;
    lim.accel_max = {0.3 * g, 0.3 * g, 0.5 * g};
    lim.u_max = s.speed;
    const bool vertical = c.y1 == 0;
    if (vertical) {
      lim.v_min = lim.v_max = 0.0;
    } else {
      lim.w_min = lim.w_max = 0.0;
      lim.v_min = -30 * ft;
      lim.v_max = 30 * ft;
    }
    EndCondition e{680 * ft, c.y1 * ft, c.z1 * ft, nullptr, true};
    const double tc =
        vertical ? bang_coast_bang_time(e.z - s.z, lim.accel_max[2], lim.accel_max[2], lim.w_max)
                 : bang_coast_bang_time(e.y, lim.accel_max[1], lim.accel_max[1], lim.v_max);
    const Solution sol = solve_time_optimal(s, {e}, {}, lim, Discretisation{}, opt);
    ASSERT_TRUE(sol.ok) << sol.status << " z0 " << c.z0 << " y1 " << c.y1;
    EXPECT_LE(sol.nodes + sol.hull_points, 40);
    EXPECT_NEAR(sol.t_f / tc - 1.0, 0.0, 1e-6) << "z0 " << c.z0 << " y1 " << c.y1;
    // The bounds hold along the sampled trajectory, not only at nodes.
    for (const auto& r : sol.samples) {
      EXPECT_LE(r[1 + kW], lim.w_max + 1e-6);
      EXPECT_LE(std::abs(r[1 + kV]), 30 * ft + 1e-6);
      const double ex = r[1 + kAx] / lim.accel_max[0], ey = r[1 + kAy] / lim.accel_max[1],
                   ez = r[1 + kAz] / lim.accel_max[2];
      EXPECT_LE(ex * ex + ey * ey + ez * ez, 1.0 + 1e-6);
    }
  }
}

// The thesis basis at its own resolution is far from the closed form (7.5-8 %), which is why
// the phases are the default.
TEST(Studies, ThesisBasisIsSelectableAndStaysAboveTheClosedForm) {
  FreeStart s;
  s.z = 10 * 0.3048;
  s.speed = 40 * 0.3048;
  Limits lim;
  lim.u_max = s.speed;
  lim.v_min = lim.v_max = 0.0;
  EndCondition e{680 * 0.3048, 0.0, 220 * 0.3048, nullptr, true};
  const double tc = bang_coast_bang_time(e.z - s.z, lim.accel_max[2], lim.accel_max[2], lim.w_max);
  Discretisation d;
  d.transcription = Transcription::kThesisBasis;
  intoptoa::SolverOptions opt;
  opt.tol = 1e-8;
  opt.max_iter = 3000;
  const Solution sol = solve_time_optimal(s, {e}, {}, lim, d, opt);
  ASSERT_TRUE(sol.ok);
  EXPECT_EQ(sol.nodes, 30);
  EXPECT_GT(sol.t_f / tc - 1.0, 0.05);
  EXPECT_LT(sol.t_f / tc - 1.0, 0.12);
}

// Without timing, two runs of a study write byte-identical result.json (the solve times are
// the only measured values).
TEST(Studies, ResultIsByteIdenticalWithoutTiming) {
  const auto dir = ofn::test::process_tmp() / "studies_determinism";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto f = dir / "s.yaml";
  {
    FILE* fp = std::fopen(f.c_str(), "w");
    std::fputs(
        "study: time_optimal\n"
        "cases:\n"
        "  - {name: a, start: {z: 10 ft, speed: 40 ft/s}, obstacle: {x_min: 700 ft, height: "
        "200 ft}, clearance: 20 ft, directions: vertical, check_phase_intervals: [1]}\n",
        fp);
    std::fclose(fp);
  }
  auto read = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const auto j1 = run_study_file(f, dir / "o1", false);
  run_study_file(f, dir / "o2", false);
  EXPECT_TRUE(j1["cases"][0]["directions"]["vertical"]["solve_ms"].is_null());
  EXPECT_EQ(read(dir / "o1/result.json"), read(dir / "o2/result.json"));
  EXPECT_EQ(read(dir / "o1/a_vertical.csv"), read(dir / "o2/a_vertical.csv"));
  const auto j3 = run_study_file(f, dir / "o3", true);
  EXPECT_TRUE(j3["cases"][0]["directions"]["vertical"]["solve_ms"].is_number());
  std::filesystem::remove_all(dir);
}

TEST(Studies, BadStudyFileNamesTheKey) {
  const auto dir = ofn::test::process_tmp() / "studies_bad";
  std::filesystem::create_directories(dir);
  const auto f = dir / "bad.yaml";
  {
    FILE* fp = std::fopen(f.c_str(), "w");
    std::fputs("study: manifold\nlayers:\n  - {x: 10, y: [1, 0], z: [1, 2]}\n", fp);
    std::fclose(fp);
  }
  try {
    run_study_file(f, dir / "out");
    FAIL() << "expected ConfigError";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("layers.0.y"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml:3"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ofn::studies
