// Ray-cast throughput (one core): the LIDAR's beam pattern against the benchmark scenes, the
// village, and synthetic meshes of 10k, 100k and 1M triangles; and the full Lidar::advance
// (LD-MRS-like: 4 layers, 0.25 deg, 110 deg, 12.5 Hz) on the village. items_per_second = rays/s.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "scenes/scene.h"
#include "scenes/scene_world.h"
#include "sensors/lidar.h"

namespace {

using ofn::scenes::SceneDesc;
using ofn::scenes::SceneWorld;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kFt = 0.3048;

// A fan of beam directions: vertical scan -55..+55 deg every 0.5 deg, yawed over +-20 deg.
std::vector<Eigen::Vector3d> beam_fan(double center_pitch) {
  std::vector<Eigen::Vector3d> d;
  for (int y = -20; y <= 20; y += 5)
    for (int a = -110; a <= 110; ++a) {
      const double el = center_pitch + a * 0.5 * kDeg, az = y * kDeg;
      d.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    }
  return d;
}

// Casts every direction from every origin, max_range long, and counts rays and hits.
void cast_all(benchmark::State& state, const SceneWorld& w,
              const std::vector<Eigen::Vector3d>& origins, const std::vector<Eigen::Vector3d>& dirs,
              double max_range) {
  std::int64_t rays = 0, hits = 0;
  for (auto _ : state) {
    for (const auto& o : origins)
      for (const auto& d : dirs) {
        const ofn::scenes::RayHit h = w.ray_cast(o, o + max_range * d);
        hits += h.hit;
        benchmark::DoNotOptimize(h);
      }
    rays += static_cast<std::int64_t>(origins.size() * dirs.size());
  }
  state.SetItemsProcessed(rays);
  state.counters["hit_fraction"] = rays ? static_cast<double>(hits) / rays : 0.0;
  state.counters["triangles"] = static_cast<double>(w.triangle_count());
}

std::string source(const std::string& rel) {
  return (std::filesystem::path(OFN_SOURCE_DIR) / rel).string();
}

void BM_RayCastBenchmarkCase(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const SceneDesc d =
      ofn::scenes::load_scene_file(source("scenes/benchmark/case" + std::to_string(k) + ".yaml"));
  const SceneWorld w(d);
  std::vector<Eigen::Vector3d> origins;
  for (int i = 0; i <= 10; ++i) origins.emplace_back(i * 30 * kFt, 0, 33 * kFt);
  cast_all(state, w, origins, beam_fan(0.0), 200 * kFt);
}
BENCHMARK(BM_RayCastBenchmarkCase)->DenseRange(1, 6);

void BM_RayCastVillage(benchmark::State& state) {
  const SceneDesc d = ofn::scenes::load_scene_file(source("scenes/village.yaml"));
  const SceneWorld w(d);
  std::vector<Eigen::Vector3d> origins;
  const auto& wp = d.course->waypoints_W;
  for (std::size_t i = 0; i < wp.size(); ++i)
    for (int s = 0; s < 4; ++s)
      origins.push_back(wp[i] + (wp[(i + 1) % wp.size()] - wp[i]) * (s / 4.0));
  cast_all(state, w, origins, beam_fan(-20 * kDeg), 200 * kFt);
}
BENCHMARK(BM_RayCastVillage);

// A bumpy sheet of n x n cells (2 triangles each) over 400 m x 400 m as one mesh object.
SceneDesc bumpy_mesh(int cells) {
  SceneDesc d;
  d.classes = ofn::scenes::builtin_classes();
  d.ground_class.assign(d.classes.size(), false);
  ofn::scenes::SceneObject o;
  o.name = "sheet";
  o.cls = "rock";
  o.class_index = d.class_index("rock");
  o.shape = ofn::scenes::ShapeKind::kMesh;
  const double step = 400.0 / cells;
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) {
      const double x = -200 + i * step, y = -200 + j * step;
      o.mesh.vertices.emplace_back(x, y, 3.0 * std::sin(0.13 * x) * std::cos(0.11 * y));
    }
  const auto idx = [&](int i, int j) { return static_cast<std::uint32_t>(j * (cells + 1) + i); };
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      o.mesh.triangles.push_back({idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)});
      o.mesh.triangles.push_back({idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)});
    }
  d.objects.push_back(std::move(o));
  return d;
}

void BM_RayCastMesh(benchmark::State& state) {
  const int triangles = static_cast<int>(state.range(0));
  const int cells = static_cast<int>(std::lround(std::sqrt(triangles / 2.0)));
  const SceneWorld w(bumpy_mesh(cells));
  std::vector<Eigen::Vector3d> origins;
  for (int i = 0; i < 8; ++i) origins.emplace_back(-150 + 40 * i, 10 * i - 40, 20);
  // Looking forward and down at the sheet: every beam below the horizon hits within 200 ft.
  cast_all(state, w, origins, beam_fan(-35 * kDeg), 200 * kFt);
}
BENCHMARK(BM_RayCastMesh)->Arg(10'000)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);

void BM_LidarAdvanceVillage(benchmark::State& state) {
  const SceneDesc d = ofn::scenes::load_scene_file(source("scenes/village.yaml"));
  const SceneWorld w(d);
  ofn::sensors::LidarParams p;
  p.layers = 4;
  p.resolution = 0.25 * kDeg;
  p.max_range = 200 * kFt;
  ofn::sensors::Lidar lidar(p, w.classes(), 1);
  const auto& wp = d.course->waypoints_W;
  const double h = 0.01;
  double t = 0.0;
  std::int64_t rays = 0;
  ofn::core::LidarScan scan;
  const auto pose = [&](double tt) {
    ofn::sensors::Pose q;
    const double s = std::fmod(tt * 7.62 / 243.84, 1.0);  // 25 ft/s along the south leg
    q.p_W = wp[0] + (wp[1] - wp[0]) * s;
    // The thesis's yaw oscillation for the 2D LIDAR: 0.2 Hz, 40 deg sweep.
    q.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(
        20 * kDeg * std::sin(2 * std::numbers::pi * 0.2 * tt), Eigen::Vector3d::UnitZ()));
    return q;
  };
  for (auto _ : state) {
    const auto st = lidar.advance(t, pose(t), t + h, pose(t + h), w);
    benchmark::DoNotOptimize(st);
    while (lidar.poll(t + h, scan)) rays += static_cast<std::int64_t>(scan.returns.size());
    t += h;
  }
  state.SetItemsProcessed(rays);
}
BENCHMARK(BM_LidarAdvanceVillage);

}  // namespace

BENCHMARK_MAIN();
