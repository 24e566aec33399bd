// The false-return filter (issue 19 item 8): a wall survives whole, isolated returns at random
// ranges do not, ground returns are never touched, the sun cone, scan boundaries, the counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/rng.h"
#include "guidance/intoptoa/perception/return_filter.h"

namespace ofn::perception {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
const Eigen::Vector3d kOrigin(0.0, 0.0, 20.0);

// One vertical scan (x-z plane) of `n` beams 0.5 deg apart from -27.5 deg, 0.2 ms apart, each
// with range ranges[i] (<= 0: no return); obstacle = true for every return; class 0, or -1 for
// the beams listed in `false_beams`.
std::vector<FilterBeam> scan(const std::vector<double>& ranges, double t0 = 0.0,
                             const std::vector<int>& false_beams = {}) {
  std::vector<FilterBeam> out;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const double el = (-27.5 + 0.5 * static_cast<double>(i)) * kDegree;
    const Eigen::Vector3d d(std::cos(el), 0.0, std::sin(el));
    const bool hit = ranges[i] > 0.0;
    int cls = 0;
    for (int f : false_beams) cls = f == static_cast<int>(i) ? -1 : cls;
    out.push_back({t0 + 2e-4 * static_cast<double>(i), kOrigin,
                   kOrigin + (hit ? ranges[i] : 60.0) * d, hit, hit, cls});
  }
  return out;
}

ReturnFilterParams consistency_on() {
  ReturnFilterParams p;
  p.consistency = true;
  return p;
}

TEST(ReturnFilter, OffKeepsEverything) {
  ReturnFilter f;
  EXPECT_FALSE(f.enabled());
  std::vector<std::uint8_t> keep;
  f.apply(scan({10.0, 40.0, 25.0}), keep);
  EXPECT_EQ(keep, (std::vector<std::uint8_t>{1, 1, 1}));
}

TEST(ReturnFilter, KeepsAWallAtObliqueIncidence) {
  // A vertical wall x = 30 m seen by the whole scan: the range along a beam at elevation e is
  // 30 / cos(e); adjacent beams differ by ~30 tan(e) * 0.5 deg <= 0.15 m at 27.5 deg.
  std::vector<double> r;
  for (int i = 0; i < 111; ++i) r.push_back(30.0 / std::cos((-27.5 + 0.5 * i) * kDegree));
  ReturnFilter f(consistency_on());
  std::vector<std::uint8_t> keep;
  f.apply(scan(r), keep);
  for (std::size_t i = 0; i < keep.size(); ++i) EXPECT_EQ(keep[i], 1) << "beam " << i;
  EXPECT_EQ(f.stats().obstacle_returns, 111u);
  EXPECT_EQ(f.stats().rejected_consistency, 0u);
  EXPECT_EQ(f.stats().true_rejected, 0u);
}

TEST(ReturnFilter, RejectsIsolatedReturnsAndCountsThem) {
  // Beams 1, 3, 5 hit at ranges 10 m apart (no neighbour agrees); 7 and 8 agree within
  // 0.5 m + 1 % of 30 m; beam 10 is one beam wide (a thin pole): rejected, counted as true.
  std::vector<double> r = {0, 12, 0, 22, 0, 32, 0, 30.0, 30.7, 0, 41, 0};
  ReturnFilter f(consistency_on());
  std::vector<std::uint8_t> keep;
  f.apply(scan(r, 0.0, {1, 3, 5}), keep);
  EXPECT_EQ(keep, (std::vector<std::uint8_t>{1, 0, 1, 0, 1, 0, 1, 1, 1, 1, 0, 1}));
  const ReturnFilterStats& s = f.stats();
  EXPECT_EQ(s.obstacle_returns, 6u);
  EXPECT_EQ(s.rejected_consistency, 4u);
  EXPECT_EQ(s.false_returns, 3u);
  EXPECT_EQ(s.false_accepted, 0u);
  EXPECT_EQ(s.true_returns, 3u);
  EXPECT_EQ(s.true_rejected, 1u);  // the pole
  // Beyond the tolerance (0.5 + 0.01 * 30 = 0.8 m) the pair is rejected too.
  ReturnFilter g(consistency_on());
  g.apply(scan({0, 30.0, 30.9, 0}), keep);
  EXPECT_EQ(keep, (std::vector<std::uint8_t>{1, 0, 0, 1}));
}

TEST(ReturnFilter, NeighboursWidenTheSearch) {
  ReturnFilterParams p = consistency_on();
  ReturnFilter one(p);
  std::vector<std::uint8_t> keep;
  one.apply(scan({20.0, 0, 20.2}), keep);  // a missing beam between two returns of one surface
  EXPECT_EQ(keep, (std::vector<std::uint8_t>{0, 1, 0}));
  p.neighbours = 2;
  ReturnFilter two(p);
  two.apply(scan({20.0, 0, 20.2}), keep);
  EXPECT_EQ(keep, (std::vector<std::uint8_t>{1, 1, 1}));
}

TEST(ReturnFilter, AScanBoundaryEndsTheNeighbourhood) {
  // Two scans 0.1 s apart, each ending/starting with one return at the same range: they are not
  // neighbours (neighbour_max_dt 0.01 s).
  std::vector<FilterBeam> b = scan({0, 0, 25.0});
  const std::vector<FilterBeam> b2 = scan({25.0, 0, 0}, 0.1);
  b.insert(b.end(), b2.begin(), b2.end());
  ReturnFilter f(consistency_on());
  std::vector<std::uint8_t> keep;
  f.apply(b, keep);
  EXPECT_EQ(keep[2], 0);
  EXPECT_EQ(keep[3], 0);
}

TEST(ReturnFilter, GroundReturnsAreNeverRejected) {
  std::vector<FilterBeam> b = scan({0, 15.0, 0, 45.0});
  for (auto& x : b) x.obstacle = false;  // below the obstacle threshold
  ReturnFilter f(consistency_on());
  std::vector<std::uint8_t> keep;
  f.apply(b, keep);
  EXPECT_EQ(keep, (std::vector<std::uint8_t>{1, 1, 1, 1}));
  EXPECT_EQ(f.stats().obstacle_returns, 0u);
}

TEST(ReturnFilter, SunConeRejectsBeamsTowardTheSun) {
  // Sun in the scan plane, 10 deg up: with a 3 deg cone, beams at 7.5..12.5 deg are rejected
  // (beam i at -27.5 + 0.5 i deg: i = 70..80, edges at exactly 3 deg included).
  ReturnFilterParams p;
  p.sun_rejection = true;
  p.sun_direction_W = Eigen::Vector3d(std::cos(10 * kDegree), 0.0, std::sin(10 * kDegree));
  p.sun_cone_half_angle = 3.0 * kDegree;
  ReturnFilter f(p);
  std::vector<double> r(111, 40.0);
  std::vector<std::uint8_t> keep;
  f.apply(scan(r), keep);
  for (int i = 0; i < 111; ++i) {
    const double off = std::abs(-27.5 + 0.5 * i - 10.0);
    if (off < 2.9) {
      EXPECT_EQ(keep[i], 0) << i;
    }
    if (off > 3.1) {
      EXPECT_EQ(keep[i], 1) << i;
    }
  }
  EXPECT_EQ(f.stats().rejected_sun, 111u - static_cast<std::uint64_t>(std::count(
                                               keep.begin(), keep.end(), std::uint8_t{1})));
}

TEST(ReturnFilter, RandomFalseReturnsLeakAtTheAnalyticRate) {
  // Every beam of a sky scan returns falsely with probability 1/2 at a range uniform in
  // [1, 61] m (the sun fault's model). A false return is accepted iff a neighbour also returned
  // and agrees within tol(r) = 0.5 + 0.01 r: P = 1 - (1 - q)^2 with q = 1/2 * P(|r' - r| <=
  // tol(r)) per neighbour (the two neighbours independent given r). The measured rate over 2e5
  // beams is within 5 sigma of the expectation, evaluated by quadrature.
  core::Rng rng(7, "test.return_filter");
  const int n = 200000;
  std::vector<double> r(n);
  for (auto& x : r) x = rng.uniform() < 0.5 ? 1.0 + 60.0 * rng.uniform() : 0.0;
  std::vector<FilterBeam> b;
  b.reserve(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d(1.0, 0.0, 0.0);
    b.push_back(
        {2e-4 * i, kOrigin, kOrigin + (r[i] > 0 ? r[i] : 60.0) * d, r[i] > 0, r[i] > 0, -1});
  }
  ReturnFilter f(consistency_on());
  std::vector<std::uint8_t> keep;
  f.apply(b, keep);
  double expect = 0.0;
  const int m = 6000;
  for (int k = 0; k < m; ++k) {
    const double x = 1.0 + 60.0 * (k + 0.5) / m;
    const double tol = 0.5 + 0.01 * x;
    const double p_agree = (std::min(61.0, x + tol) - std::max(1.0, x - tol)) / 60.0;
    const double q = 0.5 * p_agree;
    expect += (1.0 - (1.0 - q) * (1.0 - q)) / m;
  }
  const ReturnFilterStats& s = f.stats();
  const double rate = static_cast<double>(s.false_accepted) / static_cast<double>(s.false_returns);
  const double sigma = std::sqrt(expect * (1.0 - expect) / static_cast<double>(s.false_returns));
  EXPECT_NEAR(rate, expect, 5.0 * sigma) << "expected " << expect;
  EXPECT_LT(rate, 0.03);
}

}  // namespace
}  // namespace ofn::perception
