// Perception through the simulator: two staggered 40 ft cubes (benchmark case 6 as it was at
// commit 49b07b7, inlined so that the test does not follow changes of the benchmark files) flown
// by ofnsim's kernel with the project's LIDAR and the INTOPTOA plug-in in perception-only mode
// (the waypoint follower flies, perception runs and logs into RUN/guidance/). The logged cuboid
// database is checked against the scene's true boxes, and two runs must give byte-identical logs.
#include "tests/test_tmp.h"
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "guidance/intoptoa/perception/cuboid_json.h"
#include "sim/app/app.h"
#include "sim/scenario.h"
#include "sim/simulation.h"

namespace ofn::perception {
namespace {

namespace fs = std::filesystem;
constexpr double kFt = 0.3048;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fly_two_cubes(const std::string& name) {
  const fs::path dir = ofn::test::process_tmp() / ("perception_run_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "s.yaml") << R"(scene:
  ground: {height: 0 m}
  objects:
    - {name: cube_a, shape: box, class: building, base: [110 ft, -30 ft, 0 ft], size: [40 ft, 40 ft, 40 ft]}
    - {name: cube_b, shape: box, class: building, base: [220 ft, 30 ft, 0 ft], size: [40 ft, 40 ft, 40 ft]}
mission: {start: [0 ft, 0 ft, 33 ft], waypoints: [[330 ft, 0 ft, 33 ft]]}
sensors: {lidar: {}}
guidance: {plugin: builtin:intoptoa, perception_only: {enabled: true, cruise_speed: 10 ft/s}}
run: {duration: 20 s, stop_on_collision: false, record_wall_time: false}
)";
  sim::Simulation s(sim::load_scenario(dir / "s.yaml", {}, std::nullopt, false),
                    app::builtin_guidance());
  s.run(dir / "out", nullptr);
  return dir / "out";
}

// A true box of the scene (axis-aligned): footprint [x0, x1] x [y0, y1], top z1.
struct TrueBox {
  double x0, x1, y0, y1, z1;
};

TEST(PerceptionRun, LoggedCuboidsMatchTheSceneBoxesAndRunsAreByteIdentical) {
  const fs::path out = fly_two_cubes("a");
  // The plug-in's files are in the folder the host gave it.
  for (const char* f : {"grid.csv", "cuboids.csv", "global_path.csv", "cuboids.json"})
    EXPECT_TRUE(fs::exists(out / "guidance" / f)) << f;
  EXPECT_FALSE(fs::exists(out / "guidance" / "grid_snapshots.bin"));
  const std::vector<Cuboid> db = load_cuboids_file(out / "guidance" / "cuboids.json");
  // cube_a: base [110, -30, 0] ft, cube_b: base [220, 30, 0] ft (bottom-face centres), 40 ft.
  const TrueBox boxes[] = {{90 * kFt, 130 * kFt, -50 * kFt, -10 * kFt, 40 * kFt},
                           {200 * kFt, 240 * kFt, 10 * kFt, 50 * kFt, 40 * kFt}};
  ASSERT_EQ(db.size(), 2u);
  // Each side of a cuboid lies outside the true face by at most the safety margin plus the
  // spread of the 7 x 7 average above the blob threshold plus a cell (1.5 + 4 * 0.762 m), and
  // inside it by at most 3.5 m where the +-20 deg sweep has not seen the whole face yet.
  const double grow = 1.5 + 4 * 0.762, shrink = 3.5;
  for (const TrueBox& b : boxes) {
    const Cuboid* m = nullptr;
    for (const Cuboid& c : db) {
      EXPECT_NEAR(c.yaw, 0.0, 1e-12);  // leg along x: the grid frame is the world frame
      const double cx0 = c.center_W.x() - c.half_size.x(), cx1 = c.center_W.x() + c.half_size.x();
      const double cy0 = c.center_W.y() - c.half_size.y(), cy1 = c.center_W.y() + c.half_size.y();
      if (cx1 > b.x0 && cx0 < b.x1 && cy1 > b.y0 && cy0 < b.y1) {
        EXPECT_EQ(m, nullptr) << "two cuboids on one box";
        m = &c;
        EXPECT_NEAR(c.z_max, b.z1, 0.3);
        EXPECT_NEAR(c.z_min, 0.0, 1e-9);
        for (double g : {b.x0 - cx0, cx1 - b.x1, b.y0 - cy0, cy1 - b.y1}) {
          EXPECT_LE(g, grow);
          EXPECT_GE(g, -shrink);
        }
        EXPECT_FALSE(c.extends_up);
      }
    }
    EXPECT_NE(m, nullptr) << "no cuboid on the box at x " << b.x0;
  }
  // The global path was searched and logged; the grid shows both cubes' tops.
  const std::string path = read(out / "guidance" / "global_path.csv");
  EXPECT_GT(std::count(path.begin(), path.end(), '\n'), 20);
  // Same scenario and seed: byte-identical perception logs.
  const fs::path again = fly_two_cubes("b");
  for (const char* f : {"grid.csv", "cuboids.csv", "global_path.csv", "cuboids.json"})
    EXPECT_EQ(read(out / "guidance" / f), read(again / "guidance" / f)) << f;
  // The final database can be loaded before the next flight.
  EXPECT_EQ(load_cuboids_file(again / "guidance" / "cuboids.json").size(), db.size());
}

}  // namespace
}  // namespace ofn::perception
