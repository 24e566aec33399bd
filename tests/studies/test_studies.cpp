#include "tests/test_tmp.h"
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "guidance/studies/studies.h"
#include "guidance/studies/terrain.h"
#include "sim/core/config.h"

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

TEST(StudiesOcp, JacobianMatchesFiniteDifferences) {
  Fixture f;
  const auto& ocp = f.ocp;
  std::vector<double> x = f.point();
  const int n = ocp.num_variables(), m = ocp.num_constraints(), nnz = ocp.jacobian_nnz();
  std::vector<int> r(nnz), c(nnz);
  ocp.jacobian_structure(r.data(), c.data());
  std::vector<double> J(nnz), dense(static_cast<std::size_t>(m) * n, 0.0);
  ASSERT_TRUE(ocp.eval_jac_g(x.data(), J.data()));
  for (int e = 0; e < nnz; ++e) dense[static_cast<std::size_t>(r[e]) * n + c[e]] += J[e];
  std::vector<double> gp(m), gm(m);
  for (int i = 0; i < n; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[i]));
    auto xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    ASSERT_TRUE(ocp.eval_g(xp.data(), gp.data()));
    ASSERT_TRUE(ocp.eval_g(xm.data(), gm.data()));
    for (int k = 0; k < m; ++k) {
      const double fd = (gp[k] - gm[k]) / (2 * h);
      EXPECT_NEAR(dense[static_cast<std::size_t>(k) * n + i], fd,
                  1e-5 * std::max(1.0, std::abs(fd)))
          << "row " << k << " var " << i;
    }
  }
}

TEST(StudiesOcp, HessianMatchesFiniteDifferencesOfTheLagrangianGradient) {
  Fixture f;
  const auto& ocp = f.ocp;
  std::vector<double> x = f.point();
  const int n = ocp.num_variables(), m = ocp.num_constraints();
  std::vector<double> lambda(m);
  for (int k = 0; k < m; ++k) lambda[k] = 0.1 + 0.01 * (k % 7);
  const double sigma = 0.7;
  const int nnz = ocp.jacobian_nnz();
  std::vector<int> r(nnz), c(nnz);
  ocp.jacobian_structure(r.data(), c.data());
  auto lag_grad = [&](const std::vector<double>& xx) {
    std::vector<double> g(n), J(nnz);
    EXPECT_TRUE(ocp.eval_grad_f(xx.data(), g.data()));
    EXPECT_TRUE(ocp.eval_jac_g(xx.data(), J.data()));
    for (int i = 0; i < n; ++i) g[i] *= sigma;
    for (int e = 0; e < nnz; ++e) g[c[e]] += lambda[r[e]] * J[e];
    return g;
  };
  const int hn = ocp.hessian_nnz();
  std::vector<int> hr(hn), hc(hn);
  ocp.hessian_structure(hr.data(), hc.data());
  std::vector<double> H(hn), dense(static_cast<std::size_t>(n) * n, 0.0);
  ASSERT_TRUE(ocp.eval_h(x.data(), sigma, lambda.data(), H.data()));
  for (int e = 0; e < hn; ++e) {
    ASSERT_GE(hr[e], hc[e]);
    dense[static_cast<std::size_t>(hr[e]) * n + hc[e]] += H[e];
  }
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    auto xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const auto gp = lag_grad(xp), gm = lag_grad(xm);
    for (int i = j; i < n; ++i) {
      const double fd = (gp[i] - gm[i]) / (2 * h);
      EXPECT_NEAR(dense[static_cast<std::size_t>(i) * n + j], fd,
                  2e-4 * std::max(1.0, std::abs(fd)))
          << "(" << i << ", " << j << ")";
    }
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

TEST(Studies, Fig12EndToEnd) {
  const auto out = ofn::test::process_tmp() / "studies_fig12";
  std::filesystem::remove_all(out);
  const auto j = run_study_file(
      std::filesystem::path(OFN_SOURCE_DIR) / "scenes/studies/study_fig12_time_optimal.yaml", out);
  ASSERT_EQ(j["cases"][0]["name"], "fig12");
  // Measured 8.0995 s (z0 = 50 ft, 40 ft/s; the thesis's 8.894 s has an unstated start).
  EXPECT_NEAR(j["cases"][0]["t_f_s"].get<double>(), 8.0995, 0.01);
  // Fig. 11 / Eq. 74: the 150 ft wide obstacle (Fig. 20 case 2) is avoided sideways.
  EXPECT_EQ(j["cases"][4]["chosen"], "horizontal");
  EXPECT_TRUE(std::filesystem::exists(out / "fig12_vertical.csv"));
  std::filesystem::remove_all(out);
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
