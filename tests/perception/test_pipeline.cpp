// The perception schedule on synthetic flights: a vertically scanning, yawing LIDAR (ray cast
// here against boxes and flat ground) approaches a cube (benchmark case 4) and a wide wall
// (case 3, with the saturation switch on and off); the grid, the cuboids and the global path
// are built online and checked against the true obstacles. Also the log files and determinism.
#include <gtest/gtest.h>
#include "tests/test_tmp.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "core/config.h"
#include "guidance/intoptoa/perception/cuboid_json.h"
#include "guidance/intoptoa/perception/perception.h"
#include "ofnsim/guidance_plugin.h"

namespace ofn::perception {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Box {
  Eigen::Vector3d lo, hi;
};

// Closest hit of the ray o + t d, 0 < t <= t_max, with the boxes and the ground z = 0.
bool cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
          const std::vector<Box>& boxes, double& t_hit) {
  t_hit = t_max;
  bool hit = false;
  if (d.z() < 0.0 && -o.z() / d.z() < t_hit) {
    t_hit = -o.z() / d.z();
    hit = true;
  }
  for (const Box& b : boxes) {
    double t0 = 0.0, t1 = t_hit;
    bool miss = false;
    for (int k = 0; k < 3 && !miss; ++k) {
      if (std::abs(d[k]) < 1e-15) {
        miss = o[k] < b.lo[k] || o[k] > b.hi[k];
        continue;
      }
      double ta = (b.lo[k] - o[k]) / d[k], tb = (b.hi[k] - o[k]) / d[k];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      miss = t0 > t1;
    }
    if (!miss && t0 > 0.0 && t0 < t_hit) {
      t_hit = t0;
      hit = true;
    }
  }
  return hit;
}

// One vertical scan: 121 beams over +-30 deg elevation at heading yaw, 60 m range.
// With `sun`, the beam at +20 deg returns falsely at a range in [15, 55) m that changes from
// scan to scan (a sun-blinded beam: thesis §3.1), object class -1.
std::vector<ofn_lidar_point> scan(double t, const Eigen::Vector3d& o, double yaw,
                                  const std::vector<Box>& boxes, bool sun = false) {
  std::vector<ofn_lidar_point> out(121);
  for (int k = 0; k < 121; ++k) {
    const double el = (-30.0 + 0.5 * k) * kDeg;
    const Eigen::Vector3d d(std::cos(el) * std::cos(yaw), std::cos(el) * std::sin(yaw),
                            std::sin(el));
    double th = 0.0;
    bool hit = cast(o, d, 60.0, boxes, th);
    if (sun && k == 100) {
      const double u = t * 7.31 - std::floor(t * 7.31);
      th = 15.0 + 40.0 * u;
      hit = true;
    }
    const Eigen::Vector3d p = o + th * d;
    ofn_lidar_point& q = out[static_cast<std::size_t>(k)];
    q.t_s = t;
    for (int i = 0; i < 3; ++i) {
      q.origin_W[i] = o[i];
      q.point_W[i] = p[i];
    }
    q.range = th;
    q.hit = hit ? 1 : 0;
    q.object_class = hit && !(sun && k == 100) ? 0 : -1;  // the ground and the cube are class 0
  }
  return out;
}

// Flies (x0,0,10) -> (x0 + 2 t, 0, 10) for `seconds` at 10 scans/s, yawing +-yaw_amp at
// 0.2 Hz, with a perception step every 0.1 s towards the goal (130, 0, 10).
struct FlightResult {
  Eigen::Vector3d p_end;
  std::string cuboids_json;
  bool saw_lateral = false, saw_top_unseen = false;
  int grid_updates = 0, cuboid_updates = 0, path_updates = 0, snapshots = 0;
  std::vector<PathStatus> statuses;  ///< of every search, in order
  std::vector<double> zmax, ymax;    ///< highest waypoint, widest |y| of every search
};
FlightResult fly(Perception& perc, const std::vector<Box>& boxes, double seconds,
                 PerceptionLog* log = nullptr, double x0 = 0.0, double yaw_amp = 20.0 * kDeg,
                 bool sun = false) {
  FlightResult r;
  const Eigen::Vector3d goal(130, 0, 10);
  const int steps = static_cast<int>(std::lround(seconds * 10.0));
  for (int k = 0; k <= steps; ++k) {
    const double t = 0.1 * k;
    const Eigen::Vector3d p(x0 + 2.0 * t, 0.0, 10.0);
    const double yaw = yaw_amp * std::sin(2.0 * std::numbers::pi * 0.2 * t);
    const auto pts = scan(t, p, yaw, boxes, sun);
    perc.add_points(std::span<const ofn_lidar_point>(pts));
    PerceptionStepInfo info;
    EXPECT_TRUE(perc.step(t, p, 0.0, goal, &info).ok);
    if (log) log->record(perc, info, t);
    r.grid_updates += info.grid_updated;
    r.cuboid_updates += info.cuboids_updated;
    r.path_updates += info.path_updated;
    if (info.path_updated) {
      r.statuses.push_back(perc.global_path().status);
      double zm = 0, ym = 0;
      for (const auto& q : perc.global_path().waypoints_W) {
        zm = std::max(zm, q.z());
        ym = std::max(ym, std::abs(q.y()));
      }
      r.zmax.push_back(zm);
      r.ymax.push_back(ym);
    }
    r.snapshots += info.snapshot_due;
    r.saw_lateral = r.saw_lateral || perc.saturation().lateral;
    r.saw_top_unseen = r.saw_top_unseen || perc.saturation().top_unseen;
    r.p_end = p;
  }
  r.cuboids_json = cuboids_to_json(perc.cuboids().cuboids());
  return r;
}

Cuboid as_cuboid(const Box& b) {
  Cuboid c;
  c.center_W = 0.5 * (b.lo + b.hi).head<2>();
  c.half_size = 0.5 * (b.hi - b.lo).head<2>();
  c.z_min = b.lo.z();
  c.z_max = b.hi.z();
  return c;
}

TEST(PerceptionPipeline, CubeIsMappedIntoACuboidAndThePathAvoidsIt) {
  const std::vector<Box> boxes = {{{50, -10, 0}, {70, 10, 20}}};
  Perception perc{PerceptionParams{}};
  const FlightResult r = fly(perc, boxes, 10.0);
  EXPECT_EQ(r.grid_updates, 101);
  EXPECT_EQ(r.cuboid_updates, 11);
  EXPECT_EQ(r.path_updates, 11);
  EXPECT_FALSE(r.saw_lateral);
  // One cuboid: its front face near x = 50 (the 1.5 m margin and the 7x7 averaging window move
  // the thresholded edge by a few cells of 0.762 m), its top at the cube's 20 m.
  ASSERT_EQ(perc.cuboids().size(), 1u);
  const Cuboid& c = perc.cuboids().cuboids()[0];
  const double front = c.center_W.x() - c.half_size.x();
  EXPECT_NEAR(front, 50.0 - 1.5, 2.5);
  EXPECT_NEAR(c.z_max, 20.0, 0.6);
  // Seen laterally within the +-20 deg sweep: y from about -10 to 10 plus the margin.
  EXPECT_NEAR(c.center_W.y(), 0.0, 1.5);
  EXPECT_NEAR(c.half_size.y(), 10.0 + 1.5, 2.5);
  // The grid over the front face, on the leg: the raw cell holds the top; the 7 x 7 averaging
  // window blunts a face seen only ~4 cells deep (margin 1.5 m) to about 4/7 of it (§5.4.1).
  const Eigen::Vector2d u = perc.grid().grid_coords({50.2, 0.0});
  EXPECT_NEAR(perc.grid().raw(static_cast<int>(u.x()), static_cast<int>(u.y())), 20.0, 0.6);
  EXPECT_GT(perc.height_map().sample(50.2, 0.0).h, 0.5 * 20.0);
  // Paths: feasible while the cube is far; at 30 m the side-step of ~19 m at 3 m/s exceeds the
  // Eq. 93 limit and the least-violating path is offered.
  EXPECT_EQ(r.statuses.at(1), PathStatus::kOk);
  const GlobalPath& g = perc.global_path();
  EXPECT_EQ(g.status, PathStatus::kAccelLimited);
  // The global path misses the true cube (also its unseen back half).
  for (std::size_t k = 0; k + 1 < g.waypoints_W.size(); ++k) {
    EXPECT_FALSE(
        segment_hits_cuboid(as_cuboid(boxes[0]), g.waypoints_W[k], g.waypoints_W[k + 1], 0, 0));
  }
  EXPECT_GT(g.waypoints_W.size(), 2u);
  EXPECT_NEAR(g.samples.front().t_s, 10.0, 1e-9);
  EXPECT_NEAR(g.samples.front().p_W.x(), r.p_end.x(), 1e-9);
}

// Sun false returns (one beam per scan at a random range) build a phantom above the cube's
// top unless the false-return filter is on; with it the database is the cube alone and every
// false obstacle return is counted as rejected.
TEST(PerceptionPipeline, SunFalseReturnsMakeAPhantomUnlessFiltered) {
  const std::vector<Box> boxes = {{{50, -10, 0}, {70, 10, 20}}};
  Perception raw{PerceptionParams{}};
  fly(raw, boxes, 10.0, nullptr, 0.0, 20.0 * kDeg, true);
  double top = 0.0;
  for (const Cuboid& c : raw.cuboids().cuboids()) top = std::max(top, c.z_max);
  EXPECT_GT(top, 22.0);  // a phantom (false hits at 15-29 m) above the cube's 20 m
  EXPECT_FALSE(raw.return_filter().enabled());
  for (const bool sun_cone : {false, true}) {
    PerceptionParams pp;
    if (sun_cone) {
      pp.returns.sun_rejection = true;
      pp.returns.sun_direction_W = Eigen::Vector3d(std::cos(20 * kDeg), 0, std::sin(20 * kDeg));
    } else {
      pp.returns.consistency = true;
    }
    Perception perc{pp};
    fly(perc, boxes, 10.0, nullptr, 0.0, 0.0, true);  // no yaw: the sun stays in the scan
    SCOPED_TRACE(sun_cone ? "sun cone" : "consistency");
    ASSERT_EQ(perc.cuboids().size(), 1u);
    EXPECT_NEAR(perc.cuboids().cuboids()[0].z_max, 20.0, 0.6);
    const ReturnFilterStats& st = perc.return_filter().stats();
    EXPECT_GT(st.false_returns, 90u);  // one per scan above the ground threshold
    EXPECT_EQ(st.false_accepted, 0u);
    // The cost: true returns rejected (the cube's top edge inside the sun cone; one-beam-wide
    // returns for the consistency check) stay a small part.
    EXPECT_LT(st.true_rejected, st.true_returns / 20)
        << st.true_rejected << " of " << st.true_returns;
  }
}

TEST(PerceptionPipeline, Case3WallIsOverflownWithSaturationAndPassedAroundWithout) {
  // A 28 m wall 200 m wide, 4 m thick, 58 m ahead at the start; a +-10 deg sweep sees about
  // +-9 m of it. From 10 m, climbing over it (to 28 + 6 m) is a larger detour than stepping
  // round the seen part (~18 m with margin and clearance), so only the saturation logic makes
  // the global path go over.
  const std::vector<Box> boxes = {{{48, -100, 0}, {52, 100, 28}}};
  double z_on = 0.0, y_on = 0.0, z_off = 0.0, y_off = 0.0;
  for (bool enabled : {true, false}) {
    PerceptionParams p;
    p.saturation.enabled = enabled;
    Perception perc(p);
    const FlightResult r = fly(perc, boxes, 6.0, nullptr, -10.0, 10.0 * kDeg);
    EXPECT_EQ(r.saw_lateral, enabled);
    EXPECT_FALSE(r.saw_top_unseen);  // the +30 deg beams pass over the 28 m top beyond 36 m
    ASSERT_GE(perc.cuboids().size(), 1u);
    bool lateral = false;
    for (const Cuboid& c : perc.cuboids().cuboids()) lateral = lateral || c.extends_lateral;
    EXPECT_EQ(lateral, enabled);
    const GlobalPath& g = perc.global_path();
    // Going round is within the Eq. 93 limit; the 24 m climb over the wall within ~37 m is
    // just beyond it (accel_limited: the least-violating path is offered).
    EXPECT_EQ(g.status, enabled ? PathStatus::kAccelLimited : PathStatus::kOk);
    (enabled ? z_on : z_off) = r.zmax.back();
    (enabled ? y_on : y_off) = r.ymax.back();
  }
  // With the case-3 fix the path climbs over the wall (top + vertical clearance) near the leg;
  // without it, it goes round the part of the wall the sweep has seen at cruise height, into
  // the unseen rest of the wall.
  const GlobalPathParams gp;
  EXPECT_GE(z_on, 28.0 + gp.clearance_vertical - 0.6);
  EXPECT_LT(y_on, 5.0);
  EXPECT_NEAR(z_off, 10.0, 1e-9);
  EXPECT_GT(y_off, 9.0 + gp.clearance_horizontal);
  EXPECT_LT(y_off, 100.0);
}

TEST(PerceptionPipeline, SameInputsGiveIdenticalResultsAndLogs) {
  const std::vector<Box> boxes = {{{50, -10, 0}, {70, 10, 20}}, {{60, 25, 0}, {75, 40, 12}}};
  const auto dir = ofn::test::process_tmp() / "perception_log_test";
  std::filesystem::remove_all(dir);
  const char* files[] = {"grid.csv", "grid_snapshots.bin", "cuboids.csv", "global_path.csv",
                         "cuboids.json"};
  // Each run writes its own folder (a run folder's earlier files are the kernel's to remove; the
  // log refuses to replace a file it did not write).
  auto run_dir = [&](int run) { return dir / ("run" + std::to_string(run)); };
  int current = 0;
  auto read = [&](const char* name) {
    std::ifstream in(run_dir(current) / name, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  std::vector<std::string> first;
  for (int run = 0; run < 2; ++run) {
    current = run;
    PerceptionParams params;
    params.grid.snapshot_binary = true;
    Perception perc{params};
    PerceptionLog log(run_dir(run), params.grid);
    const FlightResult r = fly(perc, boxes, 6.0, &log);
    // Until the end of the run the logs are temporary files: a killed run leaves none.
    EXPECT_FALSE(std::filesystem::exists(run_dir(run) / "grid.csv"));
    log.finish(perc);
    EXPECT_EQ(r.snapshots, 7);
    // Whole-grid snapshots: 7 records of 8 + 12 + 24 + 100 * 100 * 9 bytes.
    EXPECT_EQ(std::filesystem::file_size(run_dir(run) / "grid_snapshots.bin"),
              7u * (8u + 12u + 24u + 90000u));
    const auto back = load_cuboids_file(run_dir(run) / "cuboids.json");
    EXPECT_EQ(back.size(), perc.cuboids().size());
    EXPECT_EQ(read("global_path.csv").rfind("plan,t_s,status,index,t_path_s,x_m,y_m,z_m\n", 0), 0u);
    EXPECT_EQ(read("cuboids.csv").rfind("t_s,id,cx_m,cy_m,hx_m,hy_m,yaw_rad,z_min_m,z_max_m,", 0),
              0u);
    // The sparse grid log holds only cells above the ground: far fewer than 7 * 100 * 100.
    const std::string grid = read("grid.csv");
    const auto rows = std::count(grid.begin(), grid.end(), '\n') - 1;
    EXPECT_GT(rows, 100);
    EXPECT_LT(rows, 7 * 100 * 100 / 4);
    const std::string cub = read("cuboids.csv");
    EXPECT_GT(std::count(cub.begin(), cub.end(), '\n'), 1);
    for (std::size_t f = 0; f < std::size(files); ++f) {
      if (run == 0) {
        first.push_back(read(files[f]));
        EXPECT_FALSE(first.back().empty()) << files[f];
      } else {
        EXPECT_EQ(read(files[f]), first[f]) << files[f];
      }
    }
  }
  // Without snapshot_binary the whole-grid file is not written.
  {
    Perception perc{PerceptionParams{}};
    PerceptionLog log(dir / "plain");
    log.finish(perc);
    EXPECT_TRUE(std::filesystem::exists(dir / "plain" / "grid.csv"));
    EXPECT_FALSE(std::filesystem::exists(dir / "plain" / "grid_snapshots.bin"));
  }
  // A name taken by a file the log did not write is refused, and the file is kept.
  {
    std::filesystem::create_directories(dir / "taken");
    std::ofstream(dir / "taken" / "grid.csv") << "mine\n";
    Perception perc{PerceptionParams{}};
    PerceptionLog log(dir / "taken");
    EXPECT_THROW(log.finish(perc), core::OutputError);
    std::ifstream in(dir / "taken" / "grid.csv");
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "mine");
  }
  std::filesystem::remove_all(dir);
}

TEST(PerceptionPipeline, CuboidFileIsLoadedAtConstruction) {
  const auto path = ofn::test::process_tmp() / "perception_preload.json";
  Cuboid c;
  c.center_W = {60, 0};
  c.half_size = {10, 10};
  c.z_max = 20;
  save_cuboids_file(path, {c});
  PerceptionParams p;
  p.cuboid_file = path;
  Perception perc(p);
  ASSERT_EQ(perc.cuboids().size(), 1u);
  EXPECT_EQ(perc.cuboids().cuboids()[0].source, "grid");  // as written in the file
  std::filesystem::remove(path);
  p.cuboid_file = "/nonexistent/cuboids.json";
  EXPECT_THROW(Perception bad(p), core::ConfigError);
}

TEST(PerceptionPipeline, PreloadedCuboidsPlanBeforeAnythingIsSeen) {
  Perception perc{PerceptionParams{}};
  Cuboid c;
  c.center_W = {60, 0};
  c.half_size = {10, 10};
  c.z_max = 20;
  c.source = "file";
  perc.preload_cuboids({c});
  ASSERT_TRUE(perc.step(0.0, {0, 0, 10}, 0.0, {130, 0, 10}).ok);
  ASSERT_EQ(perc.global_path().status, PathStatus::kOk);
  EXPECT_GT(perc.global_path().waypoints_W.size(), 2u);
  EXPECT_FALSE(perc.step(0.1, {std::nan(""), 0, 10}, 0.0, {130, 0, 10}).ok);
  std::vector<double> vals;
  perception_log_values(perc, vals);
  EXPECT_EQ(vals.size(), perception_log_columns().size());
  EXPECT_EQ(vals[2], 1.0);
}

}  // namespace
}  // namespace ofn::perception
