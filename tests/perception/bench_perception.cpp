// Perception benchmarks (issue 6 targets, one core): a grid update (one scan of ~300 points
// mapped with the margin, saturation bookkeeping, filter) <= 1 ms; cuboid extraction plus the
// global path with 50 cuboids <= 10 ms.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/rng.h"
#include "core/types.h"
#include "guidance/intoptoa/perception/cuboid_db.h"
#include "guidance/intoptoa/perception/global_path.h"
#include "guidance/intoptoa/perception/obstacle_grid.h"
#include "guidance/intoptoa/perception/saturation.h"

namespace {

using namespace ofn;
using namespace ofn::perception;

// One vertical scan (300 beams over +-30 deg elevation) from (x, 0, 10) at azimuth az, against
// a 20 m tall building whose front face is at x + 40 m, 30 m wide, over flat ground.
std::vector<core::LidarReturn> scan(double x, double az) {
  std::vector<core::LidarReturn> out(300);
  const Eigen::Vector3d o(x, 0.0, 10.0);
  for (int k = 0; k < 300; ++k) {
    const double el = (-30.0 + 60.0 * k / 299.0) * std::numbers::pi / 180.0;
    const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    core::LidarReturn& r = out[static_cast<std::size_t>(k)];
    r.origin_W = o;
    double t = 60.0;
    const double tw = 40.0 / d.x();
    const Eigen::Vector3d pw = o + tw * d;
    if (std::abs(pw.y()) < 15.0 && pw.z() < 20.0 && pw.z() > 0.0 && tw < t) {
      t = tw;
      r.hit = true;
    } else if (d.z() < 0.0 && -10.0 / d.z() < t) {
      t = -10.0 / d.z();
      r.hit = true;
    }
    r.range = t;
    r.point_W = o + t * d;
  }
  return out;
}

void BM_GridMapScan300(benchmark::State& st) {
  ObstacleGrid g(GridParams{});
  g.follow({0, 0}, 0.0);
  const auto s = scan(0.0, 0.1);
  for (auto _ : st) {
    benchmark::DoNotOptimize(g.map_points(s));
  }
}
BENCHMARK(BM_GridMapScan300)->Unit(benchmark::kMicrosecond);

void BM_GridFilter(benchmark::State& st) {
  GridParams p;
  p.filter = st.range(0) == 0 ? GridFilter::kAverage : GridFilter::kFirstOrder;
  ObstacleGrid g(p);
  g.follow({0, 0}, 0.0);
  g.map_points(scan(0.0, 0.1));
  for (auto _ : st) {
    benchmark::DoNotOptimize(g.filter().ok);
  }
  st.SetLabel(st.range(0) == 0 ? "average 7x7" : "first order");
}
BENCHMARK(BM_GridFilter)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The whole 0.1 s update: follow (a one-cell shift every iteration), saturation add + evaluate +
// classify of 300 beams, mapping with the 1.5 m margin, averaging filter. Arg 1: with the
// lateral continuation of unseen faces (10.29 m, bench.yaml's): each hit's trace marked seen,
// and the continuation pass before the filter.
void BM_GridUpdateFull(benchmark::State& st) {
  GridParams p;
  if (st.range(0) == 1) p.unseen_lateral_extent = 10.287;
  ObstacleGrid g(p);
  SaturationDetector det(SaturationParams{});
  std::vector<std::vector<core::LidarReturn>> scans;
  for (int k = 0; k < 16; ++k) scans.push_back(scan(0.0, 0.35 * std::sin(0.4 * k)));
  double x = 0.0, t = 0.0;
  std::size_t k = 0;
  for (auto _ : st) {
    x += g.cell_size();
    t += 0.1;
    g.follow({x, 0.0}, 0.0);
    const auto& s = scans[k++ % scans.size()];
    for (const auto& r : s) det.add(r.origin_W, r.point_W, r.hit, t, 0.0);
    det.evaluate(t);
    for (const auto& r : s) {
      if (!r.hit) continue;
      g.map_point(r.point_W, det.classify(r.origin_W, r.point_W, 0.0));
      g.mark_seen(r.origin_W, r.point_W);
    }
    benchmark::DoNotOptimize(g.filter().ok);
  }
  st.SetLabel(st.range(0) == 1 ? "with the lateral continuation" : "continuation off");
}
BENCHMARK(BM_GridUpdateFull)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

std::vector<Cuboid> field(int n, std::uint64_t seed) {
  core::Rng rng(seed, "bench.field");
  std::vector<Cuboid> cs;
  for (int k = 0; k < n; ++k) {
    Cuboid c;
    c.center_W = {rng.uniform(40, 560), rng.uniform(-120, 120)};
    c.half_size = {rng.uniform(3, 12), rng.uniform(3, 12)};
    c.yaw = rng.uniform(-0.3, 0.3);
    c.z_max = rng.uniform(6, 40);
    c.extends_up = rng.bernoulli(0.1);
    cs.push_back(c);
  }
  return cs;
}

// A grid holding 12 blocks, extracted into an empty database each iteration.
void BM_CuboidExtraction(benchmark::State& st) {
  GridParams p;
  ObstacleGrid g(p);
  g.follow({0, 0}, 0.0);
  core::Rng rng(3, "bench.blocks");
  for (int b = 0; b < 12; ++b) {
    const int i0 = static_cast<int>(rng.uniform(22, 90)), j0 = static_cast<int>(rng.uniform(2, 90));
    const double z = rng.uniform(5, 30);
    for (int i = i0; i < i0 + 6; ++i)
      for (int j = j0; j < j0 + 6; ++j) {
        const Eigen::Vector2d c = g.cell_center_W(i, j);
        g.map_point({c.x(), c.y(), z});
      }
  }
  if (const ofn::core::Status f = g.filter(); !f.ok) {
    st.SkipWithError(f.what.c_str());
    return;
  }
  std::size_t n = 0;
  for (auto _ : st) {
    CuboidDatabase db;
    db.update_from_grid(g);
    n = db.size();
    benchmark::DoNotOptimize(n);
  }
  st.counters["cuboids"] = static_cast<double>(n);
}
BENCHMARK(BM_CuboidExtraction)->Unit(benchmark::kMicrosecond);

void BM_GlobalPath(benchmark::State& st) {
  const auto cs = field(static_cast<int>(st.range(0)), 7);
  GlobalPathParams p;
  GlobalPath path;
  for (auto _ : st) {
    path = plan_global_path({0, 0, 10}, {600, 0, 10}, 0.0, cs, p);
    benchmark::DoNotOptimize(path.cost);
  }
  st.counters["nodes"] = path.nodes;
  st.counters["edges"] = path.edges;
  st.counters["ok"] = path.status == PathStatus::kOk;
  st.counters["rej_accel"] = path.rejected_accel;
  st.counters["rej_hit"] = path.rejected_intersection;
}
BENCHMARK(BM_GlobalPath)->Arg(10)->Arg(50)->Unit(benchmark::kMillisecond);

// The 1 Hz step as the plug-in runs it: extraction into a database that already holds 50
// cuboids, then the global path over all of them.
void BM_CuboidsPlusGlobalPath50(benchmark::State& st) {
  GridParams gp;
  ObstacleGrid g(gp);
  g.follow({0, 0}, 0.0);
  g.map_points(scan(0.0, 0.0));
  g.map_points(scan(0.0, 0.2));
  g.map_points(scan(0.0, -0.2));
  if (const ofn::core::Status f = g.filter(); !f.ok) {
    st.SkipWithError(f.what.c_str());
    return;
  }
  const auto cs = field(50, 11);
  GlobalPathParams p;
  GlobalPath path;
  for (auto _ : st) {
    CuboidDatabase db;
    db.set(cs);
    db.update_from_grid(g);
    path = plan_global_path({0, 0, 10}, {600, 0, 10}, 0.0, db.cuboids(), p);
    benchmark::DoNotOptimize(path.cost);
  }
  st.counters["nodes"] = path.nodes;
  st.counters["edges"] = path.edges;
  st.counters["ok"] = path.status == PathStatus::kOk;
  st.counters["rej_accel"] = path.rejected_accel;
  st.counters["rej_hit"] = path.rejected_intersection;
}
BENCHMARK(BM_CuboidsPlusGlobalPath50)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
