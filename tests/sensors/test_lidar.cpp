// LIDAR: exact ranges against analytic shapes, a hand-computed scan line, motion during a scan,
// each fault's statistics against its parameters, latency, determinism, parsing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/config.h"
#include "scenes/scene.h"
#include "scenes/scene_world.h"
#include "sensors/lidar.h"

namespace ofn::sensors {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kExact = 1e-9;  // exact double geometry: rounding only

scenes::SceneDesc scene(const std::string& yaml) {
  const core::ConfigNode root = core::parse_yaml(yaml, "scene.yaml");
  core::Section s(&root, "");
  return scenes::parse_scene(s);
}

LidarParams lidar_params(const std::string& yaml) {
  const core::ConfigNode root = core::parse_yaml(yaml, "lidar.yaml");
  core::Section s(&root, "");
  return parse_lidar(s);
}

Pose at(double x, double y, double z, double yaw = 0.0) {
  Pose p;
  p.p_W = Eigen::Vector3d(x, y, z);
  p.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return p;
}

// Runs a stationary sensor for n complete scans and returns them.
std::vector<core::LidarScan> scans_at(Lidar& lidar, const Pose& pose,
                                      const scenes::SceneWorld& world, int n) {
  std::vector<core::LidarScan> out;
  const double h = 0.01;
  core::LidarScan s;
  for (int k = 0; static_cast<int>(out.size()) < n && k < 100000; ++k) {
    EXPECT_TRUE(lidar.advance(k * h, pose, (k + 1) * h, pose, world).ok);
    while (lidar.poll((k + 1) * h, s)) out.push_back(s);
  }
  return out;
}

TEST(LidarScan, BeamHitsSingleBoxAtExactRange) {
  const scenes::SceneDesc d = scene(
      "objects: [{name: b, shape: box, class: building, center: [20, 0, 0], size: [1, 40, 40]}]\n");
  const scenes::SceneWorld w(d);
  Lidar lidar(lidar_params("{fov: 20 deg, resolution: 10 deg}"), w.classes(), 1);
  ASSERT_EQ(lidar.params().steps(), 3);
  const auto scans = scans_at(lidar, at(0, 0, 0), w, 1);
  ASSERT_EQ(scans.size(), 1u);
  ASSERT_EQ(scans[0].returns.size(), 3u);
  for (int j = 0; j < 3; ++j) {
    const core::LidarReturn& r = scans[0].returns[static_cast<std::size_t>(j)];
    const double a = (j - 1) * 10 * kDeg;
    EXPECT_NEAR(r.angle, a, 1e-15);
    ASSERT_TRUE(r.hit);
    EXPECT_NEAR(r.range, 19.5 / std::cos(a), kExact);
    EXPECT_NEAR(r.point_W.x(), 19.5, kExact);
    EXPECT_NEAR(r.point_W.z(), 19.5 * std::tan(a), kExact);  // vertical scan plane
    EXPECT_EQ(d.classes[static_cast<std::size_t>(r.object_class)], "building");
  }
}

TEST(LidarScan, ExactRangesAgainstSphereCylinderAndPlaneAtIncidence) {
  // One beam (fov 0): straight ahead, or pitched down by the mount.
  const scenes::SceneDesc d = scene(R"(
ground: {height: 0}
objects:
  - {name: s, shape: sphere, class: tree_crown, center: [30, 1, 10], radius: 2}
  - {name: c, shape: cylinder, class: pole, base: [40, -20, 0], radius: 0.5, height: 30}
)");
  const scenes::SceneWorld w(d);
  const auto one_beam = [&](const std::string& yaml, const Pose& pose) {
    Lidar lidar(lidar_params(yaml), w.classes(), 3);
    const auto scans = scans_at(lidar, pose, w, 1);
    return scans.at(0).returns.at(0);
  };
  // Sphere offset 1 m from the beam: range 30 - sqrt(3).
  core::LidarReturn r = one_beam("{fov: 0 deg, resolution: 1 deg}", at(0, 0, 10));
  ASSERT_TRUE(r.hit);
  EXPECT_NEAR(r.range, 30.0 - std::sqrt(3.0), kExact);
  // Cylinder seen with yaw 45 deg from (20, 0): offset 0.3 m across the beam.
  const double yaw = -std::atan2(20.0, 20.0);
  const Eigen::Vector2d left(-std::sin(yaw), std::cos(yaw));
  const Eigen::Vector2d o = Eigen::Vector2d(20, 0) + 0.3 * left;
  r = one_beam("{fov: 0 deg, resolution: 1 deg}", at(o.x(), o.y(), 5, yaw));
  ASSERT_TRUE(r.hit);
  EXPECT_NEAR(r.range, std::sqrt(800.0) - std::sqrt(0.25 - 0.09), kExact);
  // Ground plane at 30 deg depression from 10 m: range 20; the mount is 1 m ahead of the c.g.
  r = one_beam("{fov: 0 deg, resolution: 1 deg, mount: {position: [1, 0, 0], pitch_deg: 30}}",
               at(100, 50, 10));
  ASSERT_TRUE(r.hit);
  EXPECT_NEAR(r.range, 20.0, kExact);
  EXPECT_NEAR(r.point_W.x(), 101.0 + 20.0 * std::cos(30 * kDeg), kExact);
  EXPECT_NEAR(r.origin_W.x(), 101.0, kExact);
}

TEST(LidarScan, HandComputedScanLine) {
  // Sensor at (0, 0, 10) m, scan angles -30..30 deg every 10 deg (vertical plane), max range
  // 50 m. Ground z = 0; a wall 1 m thick from x = 20 m, 15 m tall.
  //   -30: ground at x = 10/tan30 = 17.32 < 20 -> range 10/sin30 = 20
  //   -20: ground at 27.5 m is behind the wall -> wall face 20/cos20 = 21.2836 (z = 2.72)
  //   -10: 20/cos10 = 20.3085 (z = 6.47);  0: 20;  +10: 20.3085 (z = 13.53 < 15)
  //   +20: at x = 20 z = 17.28 > 15 and at x = 21 z = 17.64: over the wall -> no return
  //   +30: no return
  const scenes::SceneDesc d = scene(R"(
ground: {height: 0}
objects: [{name: wall, shape: box, class: wall, center: [20.5, 0, 7.5], size: [1, 100, 15]}]
)");
  const scenes::SceneWorld w(d);
  Lidar lidar(lidar_params("{fov: 60 deg, resolution: 10 deg, max_range: 50}"), w.classes(), 1);
  const auto scans = scans_at(lidar, at(0, 0, 10), w, 1);
  ASSERT_EQ(scans.at(0).returns.size(), 7u);
  const double kNo = -1;
  const double expect[7] = {20.0, 21.283555449518, 20.308532237, 20.0, 20.308532237, kNo, kNo};
  const char* cls[7] = {"ground", "wall", "wall", "wall", "wall", "", ""};
  for (int j = 0; j < 7; ++j) {
    const core::LidarReturn& r = scans[0].returns[static_cast<std::size_t>(j)];
    SCOPED_TRACE(j);
    if (expect[j] < 0) {
      EXPECT_FALSE(r.hit);
      EXPECT_EQ(r.object_class, -1);
      EXPECT_EQ(r.range, 50.0);
      continue;
    }
    ASSERT_TRUE(r.hit);
    EXPECT_NEAR(r.range, expect[j], 1e-8);  // table rounded to ~1e-9
    EXPECT_EQ(d.classes[static_cast<std::size_t>(r.object_class)], cls[j]);
  }
}

TEST(LidarScan, MovingSensorAgainstPlaneGivesExpectedSkew) {
  // Flying at 10 m/s toward a wall at x = 50 m with uneven ticks. Beam j of a scan is cast at
  // its own time t_j from x(t_j) = 10 t_j, so its range is (49.5 - 10 t_j) / cos(a_j): later
  // beams of the same scan are shorter, by 10 m/s times their delay.
  const scenes::SceneDesc d = scene(
      "objects: [{name: wall, shape: box, class: wall, center: [50, 0, 0], size: [1, 200, "
      "200]}]\n");
  const scenes::SceneWorld w(d);
  Lidar lidar(lidar_params("{rate: 10 Hz, fov: 40 deg, resolution: 10 deg, sweep_fraction: 0.5}"),
              w.classes(), 1);
  const double v = 10.0;
  std::vector<core::LidarScan> scans;
  core::LidarScan s;
  double t = 0.0;
  for (int k = 0; t < 1.0; ++k) {
    const double h = (k % 3 == 0) ? 0.0037 : 0.0081;
    ASSERT_TRUE(lidar.advance(t, at(v * t, 0, 0), t + h, at(v * (t + h), 0, 0), w).ok);
    t += h;
    while (lidar.poll(t, s)) scans.push_back(s);
  }
  ASSERT_GE(scans.size(), 9u);
  for (const auto& sc : scans) {
    ASSERT_EQ(sc.returns.size(), 5u);
    for (int j = 0; j < 5; ++j) {
      const core::LidarReturn& r = sc.returns[static_cast<std::size_t>(j)];
      EXPECT_NEAR(r.t_s, lidar.beam_time(static_cast<std::int64_t>(sc.sequence), j), 1e-12);
      EXPECT_NEAR(r.t_s - sc.t_start_s, j * 0.01, 1e-12);  // sweep 0.05 s over 5 steps
      ASSERT_TRUE(r.hit);
      EXPECT_NEAR(r.range, (49.5 - v * r.t_s) / std::cos(r.angle), 1e-9);
    }
    // The skew: the horizontal beam range minus its value at the scan start.
    const double skew = sc.returns[4].range * std::cos(sc.returns[4].angle) -
                        sc.returns[0].range * std::cos(sc.returns[0].angle);
    EXPECT_NEAR(skew, -v * 0.04, 1e-9);
  }
}

TEST(LidarScan, YawingSensorUsesSlerpedAttitude) {
  // Yawing at 100 deg/s in front of a wall x = 20 m (face 19.5): the horizontal beam has
  // range 19.5 / cos(psi(t)) with psi linear in t (slerp about one axis is linear in angle).
  const scenes::SceneDesc d = scene(
      "objects: [{name: wall, shape: box, class: wall, center: [20, 0, 0], size: [1, 400, 50]}]\n");
  const scenes::SceneWorld w(d);
  Lidar lidar(lidar_params("{rate: 50 Hz, fov: 0 deg, resolution: 1 deg}"), w.classes(), 1);
  const double rate = 100 * kDeg;
  core::LidarScan s;
  int n = 0;
  for (int k = 0; k < 30; ++k) {
    const double t0 = k * 0.01, t1 = t0 + 0.01;
    ASSERT_TRUE(lidar.advance(t0, at(0, 0, 0, rate * t0), t1, at(0, 0, 0, rate * t1), w).ok);
    while (lidar.poll(t1, s)) {
      const auto& r = s.returns.at(0);
      ASSERT_TRUE(r.hit);
      EXPECT_NEAR(r.range, 19.5 / std::cos(rate * r.t_s), 1e-9);
      ++n;
    }
  }
  EXPECT_EQ(n, 15);
}

// Fault statistics. Tolerances are 4 standard errors of the estimate, so a correct model fails
// with probability < 1e-4 (and the seeds are fixed, so the outcome is reproducible anyway).
double binomial_tol(double p, int n) {
  return 4.0 * std::sqrt(p * (1 - p) / n);
}

const char* kWallAt20 =
    "ground: {height: -1000}\n"
    "objects: [{name: wall, shape: box, class: wall, center: [20.5, 0, 0], size: [1, 400, 400]}]\n";

TEST(LidarFault, RangeNoiseMeanAndSigma) {
  const scenes::SceneDesc d = scene(kWallAt20);
  const scenes::SceneWorld w(d);
  Lidar lidar(lidar_params("{fov: 40 deg, resolution: 2 deg, faults: {range_noise_sigma: 0.05}}"),
              w.classes(), 7);
  const auto scans = scans_at(lidar, at(0, 0, 0), w, 200);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (const auto& sc : scans)
    for (const auto& r : sc.returns) {
      ASSERT_TRUE(r.hit);
      const double e = r.range - 20.0 / std::cos(r.angle);
      sum += e;
      sum2 += e * e;
      ++n;
    }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * 0.05 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.05, 4 * 0.05 / std::sqrt(2.0 * n));
}

TEST(LidarFault, DropoutRate) {
  const scenes::SceneDesc d = scene(kWallAt20);
  const scenes::SceneWorld w(d);
  Lidar lidar(lidar_params("{fov: 40 deg, resolution: 2 deg, faults: {dropout_probability: 0.3}}"),
              w.classes(), 11);
  const auto scans = scans_at(lidar, at(0, 0, 0), w, 200);
  int n = 0, lost = 0;
  for (const auto& sc : scans)
    for (const auto& r : sc.returns) {
      ++n;
      lost += !r.hit;
    }
  EXPECT_NEAR(static_cast<double>(lost) / n, 0.3, binomial_tol(0.3, n));
}

TEST(LidarFault, ClassDependentDetectionRange) {
  // Trees only within 100 ft; walls at any range. Crowns at 25 m and 35 m, a wall at 45 m.
  const scenes::SceneDesc d = scene(R"(
objects:
  - {name: near_tree, shape: sphere, class: tree_crown, center: [25, 0, 2], radius: 1}
  - {name: far_tree, shape: sphere, class: tree_crown, center: [35, 0, -2], radius: 1}
  - {name: wall, shape: box, class: wall, center: [45, 0, 0], size: [1, 100, 100]}
)");
  const scenes::SceneWorld w(d);
  // Beams at +4.57 and -3.27 deg hit the near and the far crown centre lines.
  Lidar lidar(lidar_params("{fov: 0 deg, resolution: 1 deg, layers: 1, center_angle: " +
                           std::to_string(std::atan2(2.0, 25.0)) +
                           ", faults: {class_max_range: {tree_crown: 100 ft}}}"),
              w.classes(), 1);
  auto r = scans_at(lidar, at(0, 0, 0), w, 1).at(0).returns.at(0);
  ASSERT_TRUE(r.hit);
  EXPECT_EQ(d.classes[static_cast<std::size_t>(r.object_class)], "tree_crown");
  Lidar far(lidar_params("{fov: 0 deg, resolution: 1 deg, center_angle: " +
                         std::to_string(std::atan2(-2.0, 35.0)) +
                         ", faults: {class_max_range: {tree_crown: 100 ft}}}"),
            w.classes(), 1);
  r = scans_at(far, at(0, 0, 0), w, 1).at(0).returns.at(0);
  EXPECT_FALSE(r.hit);  // 34 m > 30.48 m: the crown gives no return
  Lidar wall(lidar_params("{fov: 0 deg, resolution: 1 deg, center_angle: 0.3, "
                          "faults: {class_max_range: {tree_crown: 100 ft}}}"),
             w.classes(), 1);
  r = scans_at(wall, at(0, 0, 0), w, 1).at(0).returns.at(0);
  ASSERT_TRUE(r.hit);
  EXPECT_NEAR(r.range, 44.5 / std::cos(0.3), kExact);
}

TEST(LidarFault, SparseCrownTopMissedAtItsRate) {
  // A crown of radius 5 m centred 30 m ahead; the top 2 m of it (z > 3 m) is sparse with miss
  // probability 0.5. A clean scanner gives the truth beam by beam.
  const scenes::SceneDesc d = scene(
      "objects: [{name: t, shape: sphere, class: tree_crown, center: [30, 0, 0], radius: 5}]\n");
  const scenes::SceneWorld w(d);
  const std::string base = "{fov: 20 deg, resolution: 0.25 deg";
  Lidar clean(lidar_params(base + "}"), w.classes(), 5);
  Lidar sparse(lidar_params(base + ", faults: {sparse_classes: [tree_crown], sparse_top_depth: 2, "
                                   "sparse_miss_probability: 0.5}}"),
               w.classes(), 5);
  const auto truth = scans_at(clean, at(0, 0, 0), w, 100);
  const auto seen = scans_at(sparse, at(0, 0, 0), w, 100);
  int top = 0, top_missed = 0;
  for (std::size_t k = 0; k < truth.size(); ++k)
    for (std::size_t i = 0; i < truth[k].returns.size(); ++i) {
      const auto& t = truth[k].returns[i];
      const auto& s = seen[k].returns[i];
      if (!t.hit) {
        EXPECT_FALSE(s.hit);
        continue;
      }
      if (t.point_W.z() > 3.0) {
        ++top;
        top_missed += !s.hit;
      } else {
        EXPECT_TRUE(s.hit);  // below the sparse top nothing is lost
      }
    }
  ASSERT_GT(top, 500);
  EXPECT_NEAR(static_cast<double>(top_missed) / top, 0.5, binomial_tol(0.5, top));
}

TEST(LidarFault, PollenReturnsNearTheSensor) {
  const scenes::SceneDesc d = scene(kWallAt20);
  const scenes::SceneWorld w(d);
  Lidar lidar(lidar_params("{fov: 40 deg, resolution: 2 deg, min_range: 0.5, "
                           "faults: {pollen_probability: 0.1, pollen_max_range: 3}}"),
              w.classes(), 13);
  const auto scans = scans_at(lidar, at(0, 0, 0), w, 200);
  int n = 0, pollen = 0;
  double sum = 0;
  for (const auto& sc : scans)
    for (const auto& r : sc.returns) {
      ++n;
      ASSERT_TRUE(r.hit);
      if (r.object_class == -1) {
        ++pollen;
        sum += r.range;
        EXPECT_GE(r.range, 0.5);
        EXPECT_LE(r.range, 3.0);
      }
    }
  EXPECT_NEAR(static_cast<double>(pollen) / n, 0.1, binomial_tol(0.1, n));
  // Uniform on [0.5, 3]: mean 1.75, sd 2.5 / sqrt(12).
  EXPECT_NEAR(sum / pollen, 1.75, 4 * 2.5 / std::sqrt(12.0 * pollen));
}

TEST(LidarFault, SunFalseReturnsOnlyAlongTheLineOfSight) {
  // The sun straight ahead at 10 deg elevation; cone 1.5 deg; beams every 1 deg from -10 to 30:
  // only the beams at 9, 10 and 11 deg are in the cone.
  const scenes::SceneDesc d = scene(kWallAt20);
  const scenes::SceneWorld w(d);
  Lidar lidar(lidar_params("{fov: 40 deg, resolution: 1 deg, center_angle: 10 deg, "
                           "faults: {sun_probability: 0.4, sun_azimuth: 0 deg, "
                           "sun_elevation: 10 deg, sun_cone_half_angle: 1.5 deg}}"),
              w.classes(), 17);
  const auto scans = scans_at(lidar, at(0, 0, 0), w, 300);
  int in_cone = 0, false_hits = 0;
  for (const auto& sc : scans)
    for (const auto& r : sc.returns) {
      const bool cone = std::abs(r.angle - 10 * kDeg) < 1.5 * kDeg;
      if (!cone) {
        EXPECT_NE(r.object_class, -1);
        continue;
      }
      ++in_cone;
      if (r.object_class == -1) {
        ++false_hits;
        EXPECT_LE(r.range, 20.0 / std::cos(r.angle) + 1e-9);  // in front of the true return
        // On the line of sight: the point is on the beam.
        EXPECT_NEAR((r.point_W - r.origin_W).norm(), r.range, 1e-9);
      }
    }
  EXPECT_EQ(in_cone, 3 * 300);
  EXPECT_NEAR(static_cast<double>(false_hits) / in_cone, 0.4, binomial_tol(0.4, in_cone));
}

TEST(LidarFault, GlossyShallowIncidenceMissed) {
  // A glossy road (class road) seen from 10 m: a beam at depression delta meets it at incidence
  // 90 - delta from the normal. With a 60 deg limit, beams steeper than 30 deg down return.
  const scenes::SceneDesc d = scene(
      "objects: [{name: r, shape: box, class: road, center: [0, 0, -0.5], size: [400, 400, 1]}]\n");
  const scenes::SceneWorld w(d);
  Lidar lidar(lidar_params("{fov: 60 deg, resolution: 5 deg, center_angle: -50 deg, "
                           "faults: {glossy_classes: [road], glossy_max_incidence: 60 deg}}"),
              w.classes(), 1);
  const auto sc = scans_at(lidar, at(0, 0, 10), w, 1).at(0);
  for (const auto& r : sc.returns) {
    const double depression = -r.angle / kDeg;
    if (depression > 30.5) {
      EXPECT_TRUE(r.hit) << depression;
    }
    if (depression < 29.5) {
      EXPECT_FALSE(r.hit) << depression;
    }
  }
  // With miss probability 0.25 a quarter of the shallow hits are lost.
  Lidar half(lidar_params("{fov: 10 deg, resolution: 1 deg, center_angle: -22 deg, "
                          "faults: {glossy_classes: [road], glossy_max_incidence: 60 deg, "
                          "glossy_miss_probability: 0.25}}"),
             w.classes(), 19);
  int n = 0, lost = 0;
  for (const auto& s : scans_at(half, at(0, 0, 10), w, 200))
    for (const auto& r : s.returns) {
      ++n;
      lost += !r.hit;
    }
  EXPECT_NEAR(static_cast<double>(lost) / n, 0.25, binomial_tol(0.25, n));
}

TEST(LidarLatency, DeliveredAfterLatencyAndChangeableAtRunTime) {
  const scenes::SceneDesc d = scene(kWallAt20);
  const scenes::SceneWorld w(d);
  Lidar lidar(lidar_params("{rate: 10 Hz, fov: 10 deg, resolution: 1 deg, latency: 0.2 s}"),
              w.classes(), 1);
  const double h = 0.01;
  core::LidarScan s;
  std::vector<std::pair<double, core::LidarScan>> got;  // (poll time, scan)
  for (int k = 0; k < 150; ++k) {
    const double t0 = k * h, t1 = (k + 1) * h;
    if (k == 80) {
      ASSERT_TRUE(lidar.set_runtime("latency_s", 0.0).ok);
    }
    ASSERT_TRUE(lidar.advance(t0, at(0, 0, 0), t1, at(0, 0, 0), w).ok);
    while (lidar.poll(t1, s)) got.emplace_back(t1, s);
  }
  ASSERT_GE(got.size(), 10u);
  double prev = -1e9;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const auto& [t, sc] = got[i];
    EXPECT_EQ(sc.sequence, i);  // in order, none lost
    // Latency 0.2 s for scans completed before the change at t = 0.8 s, 0 after; a scan is
    // never delivered before an earlier one (FIFO), so the first one after the change waits.
    const double lat = sc.t_end_s < 0.8 ? 0.2 : 0.0;
    const double due = std::max(sc.t_end_s + lat, prev);
    prev = due;
    EXPECT_GE(t + 1e-12, due) << i;
    EXPECT_LT(t, due + h + 1e-12) << i;  // polled at the first tick at or after `due`
  }
  // Before the change: exactly 0.2 s late (to the tick).
  EXPECT_NEAR(got[0].first - got[0].second.t_end_s, 0.2, h);
  EXPECT_FALSE(lidar.set_runtime("latency_s", -1).ok);
  EXPECT_FALSE(lidar.set_runtime("no_such_key", 1).ok);
}

TEST(LidarDeterminism, SameSeedSameScansOtherSeedDiffers) {
  const scenes::SceneDesc d = scene(kWallAt20);
  const scenes::SceneWorld w(d);
  const std::string cfg =
      "{fov: 40 deg, resolution: 2 deg, faults: {range_noise_sigma: 0.1, dropout_probability: "
      "0.2, pollen_probability: 0.05, sun_probability: 0.5, sun_elevation: 5 deg, "
      "sun_cone_half_angle: 5 deg}}";
  const auto run = [&](std::uint64_t seed) {
    Lidar l(lidar_params(cfg), w.classes(), seed);
    std::string csv;
    for (const auto& s : scans_at(l, at(0, 0, 0), w, 20)) append_hits_csv(s, csv);
    return csv;
  };
  const std::string a = run(42), b = run(42), c = run(43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_GT(a.size(), 1000u);
}

TEST(LidarConfig, ParsesUnitsAndRejectsBadKeys) {
  const LidarParams p = lidar_params(
      "{rate: 12.5 Hz, fov: 110 deg, resolution: 0.25 deg, layers: 4, layer_spacing: 0.8 deg, "
      "max_range: 200 ft, latency: 200 ms, mount: {position: [1.2, 0, -0.3], pitch_deg: 5}}");
  EXPECT_NEAR(p.fov, 110 * kDeg, 1e-12);
  EXPECT_EQ(p.steps(), 441);
  EXPECT_NEAR(p.max_range, 60.96, 1e-9);
  EXPECT_NEAR(p.latency, 0.2, 1e-12);
  EXPECT_NEAR(p.sweep_fraction, 110.0 / 360.0, 1e-12);
  EXPECT_THROW(lidar_params("{fov: 110 deg, resolutoin: 1 deg}"), core::ConfigError);
  EXPECT_THROW(lidar_params("{layers: 0}"), core::ConfigError);
  EXPECT_THROW(lidar_params("{min_range: 100, max_range: 50}"), core::ConfigError);
  EXPECT_THROW(lidar_params("{faults: {dropout_probability: 1.5}}"), core::ConfigError);
  // A class the scene does not have is an error at the key that names it.
  const scenes::SceneDesc d = scene(kWallAt20);
  const scenes::SceneWorld w(d);
  try {
    Lidar l(lidar_params("{faults: {glossy_classes: [chrome]}}"), w.classes(), 1);
    ADD_FAILURE() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("faults.glossy_classes.0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("chrome"), std::string::npos);
  }
  // Schema mode documents every key.
  core::SchemaRecorder rec;
  core::Section s = core::Section::schema(&rec, "lidar");
  parse_lidar(s);
  std::string keys;
  for (const auto& e : rec.entries()) keys += e.key + "\n";
  EXPECT_NE(keys.find("lidar.faults.sun_probability\n"), std::string::npos) << keys;
  EXPECT_NE(keys.find("lidar.mount.pitch_deg\n"), std::string::npos);
}

TEST(LidarConfig, MountOverridesAnEarlierMountKeyByKey) {
  // The vehicle file's mount, then the sensor's: absent keys keep the earlier value.
  const core::ConfigNode veh = core::parse_yaml("{position: [1, 0, -2], roll_deg: 90}", "v.yaml");
  core::Section vs(&veh, "vehicle.lidar_mount");
  const LidarMount base = parse_lidar_mount(vs);
  EXPECT_EQ(base.position, Eigen::Vector3d(1, 0, -2));
  EXPECT_EQ(base.roll_deg, 90.0);
  const core::ConfigNode root = core::parse_yaml("{mount: {position: [0, 0, -1]}}", "l.yaml");
  core::Section s(&root, "");
  const LidarParams p = parse_lidar(s, base);
  EXPECT_EQ(p.p_BS, Eigen::Vector3d(0, 0, -1));
  EXPECT_TRUE(p.q_BS.isApprox(base.attitude(), 1e-15));
  EXPECT_NEAR(std::abs(p.q_BS.dot(
                  Eigen::Quaterniond(Eigen::AngleAxisd(90 * kDeg, Eigen::Vector3d::UnitX())))),
              1.0, 1e-12);
  // No mount anywhere: S = B, exactly.
  const LidarParams d = lidar_params("{}");
  EXPECT_EQ(d.p_BS, Eigen::Vector3d::Zero());
  EXPECT_EQ(d.q_BS.coeffs(), Eigen::Quaterniond::Identity().coeffs());
  // A bad value names the file, line and key of the earlier map.
  const core::ConfigNode bad = core::parse_yaml("position: [0, 0, 0]\npitch_deg: 720\n", "v.yaml");
  core::Section bs(&bad, "vehicle.lidar_mount");
  try {
    parse_lidar_mount(bs);
    ADD_FAILURE() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("v.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("vehicle.lidar_mount.pitch_deg"), std::string::npos);
  }
}

TEST(LidarScan, LayersFanSidewaysAndNonFinitePoseFails) {
  const scenes::SceneDesc d = scene(kWallAt20);
  const scenes::SceneWorld w(d);
  Lidar lidar(lidar_params("{fov: 0 deg, resolution: 1 deg, layers: 4, layer_spacing: 1 deg}"),
              w.classes(), 1);
  const auto sc = scans_at(lidar, at(0, 0, 0), w, 1).at(0);
  ASSERT_EQ(sc.returns.size(), 4u);
  for (int l = 0; l < 4; ++l) {
    const double e = (l - 1.5) * kDeg;
    EXPECT_NEAR(sc.returns[static_cast<std::size_t>(l)].point_W.y(), 20.0 * std::tan(e), kExact);
    EXPECT_NEAR(sc.returns[static_cast<std::size_t>(l)].point_W.z(), 0.0, kExact);
  }
  Pose bad = at(0, 0, 0);
  bad.p_W.x() = std::nan("");
  EXPECT_FALSE(lidar.advance(1.0, bad, 1.01, bad, w).ok);
}

}  // namespace
}  // namespace ofn::sensors

namespace ofn::sensors {
namespace {

TEST(LidarFlight, YawingFlightTowardBenchmarkWallSeesItsFace) {
  // Benchmark case 3 (the shipped scene): 10 ft/s along +x at 33 ft, yawing 0.2 Hz +-20 deg
  // (thesis §5.4), LD-MRS-like 110 deg / 0.5 deg, 200 ft range, 0.2 s latency, for 12 s.
  const scenes::SceneDesc d = scenes::load_scene_file(
      (std::filesystem::path(OFN_SOURCE_DIR) / "scenes/benchmark/case3.yaml").string());
  const scenes::SceneWorld w(d);
  Lidar lidar(lidar_params("{max_range: 200 ft, latency: 0.2 s}"), w.classes(), 1);
  const double ft = 0.3048, v = 10 * ft, face = 163.5 * ft;
  const auto pose = [&](double t) {
    return at(v * t, 0, 33 * ft, 20 * kDeg * std::sin(2 * std::numbers::pi * 0.2 * t));
  };
  const int wall = d.class_index("wall"), ground = d.class_index("ground");
  double y_min = 0, y_max = 0;
  int wall_hits = 0, ground_hits = 0, scans = 0;
  std::string csv = lidar_hits_csv_header();
  std::size_t logged_hits = 0;
  core::LidarScan s;
  for (int k = 0; k < 1200; ++k) {
    const double t0 = k * 0.01, t1 = t0 + 0.01;
    ASSERT_TRUE(lidar.advance(t0, pose(t0), t1, pose(t1), w).ok);
    while (lidar.poll(t1, s)) {
      ++scans;
      EXPECT_GE(t1 + 1e-12, s.t_end_s + 0.2);
      for (const auto& r : s.returns) {
        if (!r.hit) continue;
        EXPECT_LE(r.range, 200 * ft + 1e-9);
        if (r.object_class == wall) {
          ++wall_hits;
          // The near face, seen from the pose at the beam's own time.
          EXPECT_NEAR(r.point_W.x(), face, 1e-9);
          EXPECT_NEAR(r.origin_W.x(), v * r.t_s, 1e-9);
          y_min = std::min(y_min, r.point_W.y());
          y_max = std::max(y_max, r.point_W.y());
        } else {
          EXPECT_EQ(r.object_class, ground);
          EXPECT_NEAR(r.point_W.z(), 0.0, 1e-9);
          ++ground_hits;
        }
      }
      if (scans <= 3) {
        append_hits_csv(s, csv);
        logged_hits += static_cast<std::size_t>(
            std::count_if(s.returns.begin(), s.returns.end(), [](const auto& r) { return r.hit; }));
      }
    }
  }
  // Scan k ends at 0.08 k + 0.0243 s and is delivered 0.2 s later: k = 0..147 by t = 12 s.
  EXPECT_EQ(scans, 148);
  EXPECT_GT(wall_hits, 10000);
  EXPECT_GT(ground_hits, 10000);
  // The yaw sweep spreads the vertical scans across the wall: a vertical scan at heading psi
  // meets the face at y = (face - x) tan(psi), largest near the yaw extremes at 1.25 s (+20 deg,
  // x = 12.5 ft) and 3.75 s (-20 deg, x = 37.5 ft); scans come every 0.08 s.
  EXPECT_NEAR(y_max, (face - v * 1.25) * std::tan(20 * kDeg), 0.2);
  EXPECT_NEAR(y_min, -(face - v * 3.75) * std::tan(20 * kDeg), 0.2);
  // The log (the kernel's lidar_hits.csv writer) has one header and one row per hit, 9 columns.
  std::size_t rows = 0, pos = 0;
  while ((pos = csv.find('\n', pos)) != std::string::npos) ++rows, ++pos;
  EXPECT_GT(logged_hits, 3 * 100u);
  EXPECT_EQ(rows, 1 + logged_hits);
  const std::string first_row =
      csv.substr(csv.find('\n') + 1, csv.find('\n', csv.find('\n') + 1) - csv.find('\n') - 1);
  EXPECT_EQ(std::count(first_row.begin(), first_row.end(), ','), 8) << first_row;
}

}  // namespace
}  // namespace ofn::sensors
