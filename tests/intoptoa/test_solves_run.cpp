// guidance/solves.csv through the simulator: a short INTOPTOA flight (ofnsim's kernel, the
// project's LIDAR, perception and the planner with their defaults) towards a wall; the logged
// command trajectories must start where the vehicle was when each was solved (nav = truth by
// default), be in order, climb over the wall, and be read by `ofnsim render`'s run loader.
#include <gtest/gtest.h>
#include "tests/test_tmp.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "sim/app/app.h"
#include "sim/render/csv_table.h"
#include "sim/render/run_replay.h"
#include "sim/scenario.h"
#include "sim/simulation.h"

namespace ofn::intoptoa {
namespace {

namespace fs = std::filesystem;

// A 12 m wall across the leg 40 m ahead; the default clearance (6 m) puts the plan above 18 m.
fs::path fly(const std::string& name, const std::string& duration, const std::string& extra) {
  const fs::path dir = ofn::test::process_tmp() / ("intoptoa_solves_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "s.yaml") << R"(scene:
  ground: {height: 0 m}
  objects:
    - {name: wall, shape: box, class: building, base: [40 m, 0 m, 0 m], size: [2 m, 40 m, 12 m]}
mission: {start: [0 m, 0 m, 8 m], waypoints: [[100 m, 0 m, 8 m]]}
sensors: {lidar: {}}
guidance: {plugin: builtin:intoptoa)"
                                << extra << R"(}
run: {duration: )" << duration << R"(, stop_on_collision: false, record_wall_time: false}
)";
  sim::Simulation s(sim::load_scenario(dir / "s.yaml", {}, std::nullopt, false),
                    app::builtin_guidance());
  s.run(dir / "out", nullptr);
  return dir / "out";
}

std::vector<double> column(const render::CsvTable& t, const char* name) {
  const core::Result<std::vector<double>> c = t.numbers(name);
  EXPECT_TRUE(c) << c.error();
  return c ? *c : std::vector<double>{};
}

TEST(IntoptoaSolvesLog, RealRunWritesOrderedTrajectoriesFromTheVehicleThatRenderLoads) {
  const fs::path out = fly("on", "6 s", "");
  const fs::path file = out / "guidance" / "solves.csv";
  ASSERT_TRUE(fs::exists(file));
  {
    std::ifstream in(file);
    std::string header;
    std::getline(in, header);
    EXPECT_EQ(header, "solve,t_solve_s,x_m,y_m,z_m,t_s,t_active_s,status");
  }
  render::CsvTable tab;
  const core::Status loaded = tab.load(file);
  ASSERT_TRUE(loaded) << loaded.what;
  const auto id = column(tab, "solve"), ts = column(tab, "t_solve_s"), x = column(tab, "x_m"),
             y = column(tab, "y_m"), z = column(tab, "z_m"), t = column(tab, "t_s"),
             ta = column(tab, "t_active_s");
  ASSERT_GT(tab.rows(), 0u);
  render::CsvTable series;
  const core::Status series_loaded = series.load(out / "timeseries.csv");
  ASSERT_TRUE(series_loaded) << series_loaded.what;
  const auto st = column(series, "t_s"), sx = column(series, "x_m"), sy = column(series, "y_m"),
             sz = column(series, "z_m");
  ASSERT_GE(st.size(), 2u);
  // The logged true position at time q, linear between rows (10 Hz).
  auto truth = [&](double q) {
    const auto it = std::lower_bound(st.begin(), st.end(), q - 1e-9);
    const std::size_t j = std::clamp<std::size_t>(it - st.begin(), 1, st.size() - 1);
    const double f = std::clamp((q - st[j - 1]) / (st[j] - st[j - 1]), 0.0, 1.0);
    return Eigen::Vector3d(sx[j - 1] + f * (sx[j] - sx[j - 1]), sy[j - 1] + f * (sy[j] - sy[j - 1]),
                           sz[j - 1] + f * (sz[j] - sz[j - 1]));
  };
  int solves = 0;
  double z_max = -1e9;
  for (std::size_t r = 0; r < tab.rows(); ++r) {
    z_max = std::max(z_max, z[r]);
    if (r == 0 || id[r] != id[r - 1]) {
      ++solves;
      if (r > 0) {
        EXPECT_GT(id[r], id[r - 1]) << "row " << r;
        EXPECT_GE(ts[r], ts[r - 1]) << "row " << r;
      }
      // A solve's first sample is its start state: the nav state at the solve, which is the
      // truth here (no nav noise or latency). Both files print millimetres, and interpolating
      // the 10 Hz rows at |a| <= 2 m/s^2 errs by at most a dt^2 / 8 = 2.5 mm: 1 cm.
      EXPECT_DOUBLE_EQ(t[r], ts[r]);
      EXPECT_GE(ta[r], ts[r]);
      const Eigen::Vector3d d = Eigen::Vector3d(x[r], y[r], z[r]) - truth(ts[r]);
      EXPECT_LT(d.norm(), 0.01) << "solve " << id[r] << " at " << ts[r] << " s";
    } else {
      EXPECT_EQ(ts[r], ts[r - 1]);
      EXPECT_GT(t[r], t[r - 1]);
      EXPECT_LE(t[r] - t[r - 1], 0.2 + 1e-3);  // the default spacing (the end may come sooner)
    }
  }
  // Decimated to at most one per second (the default interval) over 6 s.
  EXPECT_GE(solves, 5);
  EXPECT_LE(solves, 7);
  EXPECT_GT(z_max, 12.0) << "no planned trajectory climbs over the 12 m wall";
  // `ofnsim render`'s loader reads them as the commands layer.
  const core::Result<render::RunData> loaded_run = render::load_run(out);
  ASSERT_TRUE(loaded_run) << loaded_run.error();
  const render::RunData& run = *loaded_run;
  ASSERT_EQ(run.solves.size(), static_cast<std::size_t>(solves));
  EXPECT_FLOAT_EQ(run.solves.front().points.front().x(), static_cast<float>(x[0]));
  EXPECT_DOUBLE_EQ(run.solves.front().t_s, ts[0]);
  for (const auto& n : run.notes) EXPECT_EQ(n.find("solves.csv"), std::string::npos) << n;
}

TEST(IntoptoaSolvesLog, SwitchedOffWritesNoFileAndIntervalZeroLogsEverySolve) {
  const fs::path off = fly("off", "1 s", ", intoptoa: {log_solves: {enabled: false}}");
  EXPECT_TRUE(fs::exists(off / "guidance" / "grid.csv"));
  EXPECT_FALSE(fs::exists(off / "guidance" / "solves.csv"));
  const fs::path all = fly("all", "1 s", ", intoptoa: {log_solves: {interval: 0 s, spacing: 1 s}}");
  render::CsvTable tab;
  const core::Status loaded = tab.load(all / "guidance" / "solves.csv");
  ASSERT_TRUE(loaded) << loaded.what;
  const auto ts = column(tab, "t_solve_s");
  std::vector<double> starts;
  for (std::size_t r = 0; r < ts.size(); ++r)
    if (r == 0 || ts[r] != ts[r - 1]) starts.push_back(ts[r]);
  // Guidance at 10 Hz, latency one step: solves at 0, 0.1, ... each active a step later; the
  // one accepted at t = 1 s (started at 0.9 s) is the last in a 1 s run.
  ASSERT_GE(starts.size(), 5u);
  for (std::size_t k = 1; k < starts.size(); ++k) EXPECT_NEAR(starts[k] - starts[k - 1], 0.1, 1e-6);
}

}  // namespace
}  // namespace ofn::intoptoa
