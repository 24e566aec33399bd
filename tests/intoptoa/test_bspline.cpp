#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/config.h"
#include "core/rng.h"
#include "guidance/intoptoa/bspline.h"

namespace ofn::intoptoa {
namespace {

TEST(BSpline, ThesisParametersGiveFourteenCoefficients) {
  // Thesis §3.2.1: k = 6, multiplicity 2, smoothness 4, l = 5 -> 14 (Eq. 53).
  EXPECT_EQ(BSpline({6, 4, 5}).num_coefficients(), 14);
  // Thesis Fig. 6: l = 6, k = 4, s = 3 -> 9 control points.
  EXPECT_EQ(BSpline({4, 3, 6}).num_coefficients(), 9);
  const BSpline b({6, 4, 5});
  EXPECT_EQ(b.knots().size(), 14u + 6u);
  EXPECT_DOUBLE_EQ(b.knots().front(), 0.0);
  EXPECT_DOUBLE_EQ(b.knots().back(), 1.0);
}

TEST(BSpline, RejectsInvalidSpec) {
  EXPECT_THROW(BSpline({0, 0, 5}), ofn::core::ConfigError);
  EXPECT_THROW(BSpline({6, 6, 5}), ofn::core::ConfigError);
  EXPECT_THROW(BSpline({6, 4, 0}), ofn::core::ConfigError);
}

TEST(BSpline, PartitionOfUnityAndNonNegative) {
  for (const BSplineSpec spec :
       {BSplineSpec{6, 4, 5}, BSplineSpec{4, 3, 6}, BSplineSpec{5, 1, 3}}) {
    const BSpline b(spec);
    for (int j = 0; j <= 1000; ++j) {
      const double t = j / 1000.0;
      double sum = 0.0, dsum = 0.0;
      for (int i = 0; i < b.num_coefficients(); ++i) {
        const double v = b.basis(i, t, 0);
        EXPECT_GE(v, -1e-14);
        sum += v;
        dsum += b.basis(i, t, 1);
      }
      EXPECT_NEAR(sum, 1.0, 1e-13) << "t=" << t;
      EXPECT_NEAR(dsum, 0.0, 1e-10) << "t=" << t;
    }
  }
}

TEST(BSpline, DerivativesMatchFiniteDifferences) {
  const BSpline b({6, 4, 5});
  core::Rng rng(7, "test.bspline");
  std::vector<double> c(b.num_coefficients());
  for (double& v : c) v = rng.uniform(-10.0, 10.0);
  const double h = 1e-5;
  for (int j = 0; j < 200; ++j) {
    double t = rng.uniform(h, 1.0 - h);
    // Keep the central difference inside one polynomial piece (breakpoints at multiples of 0.2).
    const double frac = std::fmod(t, 0.2);
    if (frac < 2 * h || frac > 0.2 - 2 * h) t += 4 * h;
    for (int r = 0; r < 5; ++r) {
      const double fd = (b.eval(c.data(), t + h, r) - b.eval(c.data(), t - h, r)) / (2 * h);
      const double an = b.eval(c.data(), t, r + 1);
      // Central difference error ~ h^2 f''' ; the values here are O(1e3..1e5) at r = 4.
      EXPECT_NEAR(an, fd, 1e-5 * (1.0 + std::abs(an))) << "r=" << r << " t=" << t;
    }
  }
}

TEST(BSpline, GradedBreakpointsArePowersOfTheUniformOnes) {
  BSplineSpec spec{6, 4, 5};
  spec.grading = 1.5;
  const BSpline b(spec);
  ASSERT_EQ(b.num_coefficients(), 14);
  // Clamped ends (6 each), interior breakpoints (b/5)^1.5 with multiplicity k - s = 2.
  const std::vector<double>& U = b.knots();
  ASSERT_EQ(U.size(), 20u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(U[i], 0.0);
    EXPECT_EQ(U[14 + i], 1.0);
  }
  for (int br = 1; br < 5; ++br) {
    EXPECT_DOUBLE_EQ(U[6 + 2 * (br - 1)], std::pow(br / 5.0, 1.5));
    EXPECT_DOUBLE_EQ(U[7 + 2 * (br - 1)], std::pow(br / 5.0, 1.5));
  }
  // Still a partition of unity, and the derivatives are still those of the curve.
  core::Rng rng(11, "test.bspline.graded");
  std::vector<double> c(b.num_coefficients());
  for (double& v : c) v = rng.uniform(-10.0, 10.0);
  const double h = 1e-5;
  for (int j = 0; j < 200; ++j) {
    double t = rng.uniform(2 * h, 1.0 - 2 * h);
    double sum = 0.0;
    for (int i = 0; i < b.num_coefficients(); ++i) sum += b.basis(i, t, 0);
    EXPECT_NEAR(sum, 1.0, 1e-13) << "t=" << t;
    bool near_break = false;
    for (int br = 1; br < 5; ++br) near_break |= std::abs(t - std::pow(br / 5.0, 1.5)) < 3 * h;
    if (near_break) continue;
    for (int r = 0; r < 5; ++r) {
      const double fd = (b.eval(c.data(), t + h, r) - b.eval(c.data(), t - h, r)) / (2 * h);
      const double an = b.eval(c.data(), t, r + 1);
      EXPECT_NEAR(an, fd, 1e-5 * (1.0 + std::abs(an))) << "r=" << r << " t=" << t;
    }
  }
  // Grading 1 is the uniform basis, bit for bit.
  spec.grading = 1.0;
  EXPECT_EQ(BSpline(spec).knots(), BSpline({6, 4, 5}).knots());
  spec.grading = 0.5;
  EXPECT_THROW(BSpline{spec}, ofn::core::ConfigError);
  spec.grading = 4.5;
  EXPECT_THROW(BSpline{spec}, ofn::core::ConfigError);
}

TEST(BSpline, DerivativeAboveDegreeIsZero) {
  const BSpline b({4, 3, 6});
  std::vector<double> c = {1, -2, 3, 0.5, 4, -1, 2, 2, 7};
  EXPECT_EQ(b.eval(c.data(), 0.37, 4), 0.0);
  double buf[5 * 4];
  b.eval_basis(0.37, 4, buf);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(buf[4 * 4 + i], 0.0);
}

TEST(BSpline, FitReproducesQuinticExactly) {
  // A quintic lies in the span of order-6 splines: the least-squares fit must reproduce it and
  // its derivatives to rounding (regulariser off).
  const BSpline b({6, 4, 5});
  auto f = [](double t) {
    return 3.0 - 2.0 * t + 5.0 * t * t - 7.0 * std::pow(t, 3) + 1.5 * std::pow(t, 5);
  };
  auto d3 = [](double t) { return -42.0 + 90.0 * t * t; };
  std::vector<double> ts, ys;
  for (int j = 0; j <= 60; ++j) {
    ts.push_back(j / 60.0);
    ys.push_back(f(j / 60.0));
  }
  const std::vector<double> c = fit_bspline(b, ts, ys, 0.0);
  for (int j = 0; j <= 97; ++j) {
    const double t = j / 97.0;
    EXPECT_NEAR(b.eval(c.data(), t, 0), f(t), 1e-9);
    EXPECT_NEAR(b.eval(c.data(), t, 3), d3(t), 1e-5);
  }
  // Clamped ends: the curve starts at the first and ends at the last coefficient.
  EXPECT_NEAR(c.front(), f(0.0), 1e-9);
  EXPECT_NEAR(c.back(), f(1.0), 1e-9);
}

TEST(BSpline, ContinuityAtBreakpointsMatchesSmoothness) {
  // s = 4: value, first, second and third derivatives continuous at t = 0.4; the fourth jumps
  // for generic coefficients.
  const BSpline b({6, 4, 5});
  core::Rng rng(11, "test.bspline.cont");
  std::vector<double> c(b.num_coefficients());
  for (double& v : c) v = rng.uniform(-1.0, 1.0);
  const double e = 1e-9;
  for (int r = 0; r < 4; ++r) {
    EXPECT_NEAR(b.eval(c.data(), 0.4 - e, r), b.eval(c.data(), 0.4 + e, r),
                1e-5 * (1.0 + std::abs(b.eval(c.data(), 0.4, r))))
        << "r=" << r;
  }
  EXPECT_GT(std::abs(b.eval(c.data(), 0.4 - e, 4) - b.eval(c.data(), 0.4 + e, 4)), 1e-3);
}

}  // namespace
}  // namespace ofn::intoptoa
