// The hyper-dual numbers against derivatives worked out by hand.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "guidance/intoptoa/hyperdual.h"

namespace ofn::intoptoa {
namespace {

using H2 = HD<2>;

TEST(Hyperdual, ProductQuotientAndPowerOfTwoVariables) {
  const double x0 = 1.3, y0 = -0.7;
  const H2 x = H2::variable(x0, 0), y = H2::variable(y0, 1);
  // f = x^2 y / (1 + x): by hand with u = x^2 y, w = 1 + x.
  const H2 f = x * x * y / (H2(1.0) + x);
  const double w = 1.0 + x0;
  EXPECT_DOUBLE_EQ(f.v, x0 * x0 * y0 / w);
  const double fx = y0 * (x0 * x0 + 2 * x0) / (w * w);  // y d/dx (x^2 / (1 + x))
  const double fy = x0 * x0 / w;
  EXPECT_NEAR(f.g[0], fx, 1e-14);
  EXPECT_NEAR(f.g[1], fy, 1e-14);
  EXPECT_NEAR(f.h[0], y0 * 2.0 / (w * w * w), 1e-13);  // d2/dx2 (x^2 / (1 + x)) = 2 / (1 + x)^3
  EXPECT_NEAR(f.h[1], (x0 * x0 + 2 * x0) / (w * w), 1e-14);
  EXPECT_NEAR(f.h[2], f.h[1], 0.0);
  EXPECT_EQ(f.h[3], 0.0);
}

TEST(Hyperdual, ElementaryFunctions) {
  const double a = 0.8;
  const HD<1> x = HD<1>::variable(a, 0);
  const HD<1> e = exp(x * x), l = log(x), s = sqrt(x), p = pow(x, 2.5);
  EXPECT_NEAR(e.g[0], 2 * a * std::exp(a * a), 1e-14);
  EXPECT_NEAR(e.h[0], (2 + 4 * a * a) * std::exp(a * a), 1e-13);
  EXPECT_NEAR(l.g[0], 1 / a, 1e-15);
  EXPECT_NEAR(l.h[0], -1 / (a * a), 1e-14);
  EXPECT_NEAR(s.g[0], 0.5 / std::sqrt(a), 1e-15);
  EXPECT_NEAR(s.h[0], -0.25 / (a * std::sqrt(a)), 1e-14);
  EXPECT_NEAR(p.g[0], 2.5 * std::pow(a, 1.5), 1e-14);
  EXPECT_NEAR(p.h[0], 3.75 * std::sqrt(a), 1e-14);
}

TEST(Hyperdual, Compose2IsTheChainRuleOfATwoVariableFunction) {
  // g(s, t) = h(u, v) with u = s t, v = s + t and h(u, v) = sin(u) v^2, through compose2,
  // against the same function written with elementary operations.
  const double s0 = 0.4, t0 = 1.9;
  const H2 s = H2::variable(s0, 0), t = H2::variable(t0, 1);
  const H2 u = s * t, v = s + t;
  const double su = std::sin(u.v), cu = std::cos(u.v);
  const H2 g = compose2(u, v, su * v.v * v.v, cu * v.v * v.v, 2 * su * v.v, -su * v.v * v.v,
                        2 * cu * v.v, 2 * su);
  const H2 ref = compose(u, su, cu, -su) * v * v;
  EXPECT_NEAR(g.v, ref.v, 1e-15);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(g.g[i], ref.g[i], 1e-14) << i;
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(g.h[i], ref.h[i], 1e-13) << i;
}

TEST(Hyperdual, ScatterPlacesDerivativesAtTheirSlots) {
  const double q[5] = {0.0, 2.0, 0.0, 3.0, 0.0};
  // Variable 0 is slot 3, variable 1 slot 1.
  const std::array<HD<2>, 2> v = {HD<2>::variable(q[3], 0), HD<2>::variable(q[1], 1)};
  const HD<2> f = v[0] * v[0] * v[1];
  double g[5] = {}, H[25] = {};
  const int idx[2] = {3, 1};
  scatter(f, idx, 2.0, g, H, 5);
  EXPECT_EQ(g[3], 2.0 * 2 * 3.0 * 2.0);  // 2 d/dq3 (q3^2 q1)
  EXPECT_EQ(g[1], 2.0 * 9.0);
  EXPECT_EQ(H[3 * 5 + 3], 2.0 * 2 * 2.0);
  EXPECT_EQ(H[3 * 5 + 1], 2.0 * 2 * 3.0);
  EXPECT_EQ(H[1 * 5 + 3], 2.0 * 2 * 3.0);
  EXPECT_EQ(H[1 * 5 + 1], 0.0);
  EXPECT_EQ(g[0] + g[2] + g[4], 0.0);
}

}  // namespace
}  // namespace ofn::intoptoa
