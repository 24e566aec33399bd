// A synthetic run folder of benchmark size for benchmarks and visual checks: a 40 s flight over
// a 20 m wall (thesis benchmark case 3 geometry in metres) with LIDAR hits, horizon solves,
// cuboids, an obstacle grid and a global path, in the formats render_run reads.
#pragma once

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace ofn::render::testing {

/// Writes the run into `dir` (created). `with_scene` adds scenario.resolved.yaml with an inline
/// scene (needs ofn::scenes to be drawn).
inline void write_synthetic_run(const std::filesystem::path& dir, bool with_scene = true) {
  namespace fs = std::filesystem;
  fs::create_directories(dir / "guidance");
  // Path: start (0, 0, 10), climb over the wall at x = 50 (top 20 m) to 28 m, land at goal 100 m.
  auto z_of = [](double x) {
    const double u = (x - 50.0) / 22.0;
    return 10.0 + 18.0 * std::exp(-u * u);
  };
  const double T = 40.0;
  std::ofstream ts(dir / "timeseries.csv");
  ts << "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,qw,qx,qy,qz,speed_mps,status\n";
  for (int i = 0; i <= 400; ++i) {
    const double t = 0.1 * i;
    const double s = 0.5 - 0.5 * std::cos(M_PI * t / T);  // rest to rest
    const double x = 100.0 * s;
    const double vx = 100.0 * 0.5 * M_PI / T * std::sin(M_PI * t / T);
    const double dz = (z_of(x + 0.01) - z_of(x - 0.01)) / 0.02;
    char buf[256];
    std::snprintf(buf, sizeof(buf), "%.2f,%.4f,%.4f,%.4f,%.4f,0,%.4f,1,0,0,0,%.4f,%s\n", t, x,
                  1.5 * std::sin(t / 6.0), z_of(x), vx, dz * vx, std::hypot(vx, dz * vx),
                  i < 400 ? "running" : "arrived");
    ts << buf;
  }
  // LIDAR: a vertical scan of the wall face at x = 49.5, 60 beams x 10 scans a second, while the
  // vehicle is upstream.
  std::ofstream lh(dir / "lidar_hits.csv");
  lh << "t_s,x_m,y_m,z_m,class\n";
  for (int k = 0; k < 200; ++k) {
    const double t = 0.1 * k;
    for (int b = 0; b < 60; ++b) {
      const double y = -30.0 + b + 0.5 * std::sin(0.7 * k + b);
      const double z = std::fmod(3.0 + 0.37 * b + 1.7 * k, 20.0);
      lh << t << ",49.5," << y << "," << z << ",building\n";
    }
  }
  // Horizon solves every second: 40 samples ahead, rising towards the wall.
  std::ofstream sv(dir / "guidance/solves.csv");
  sv << "solve,t_solve_s,x_m,y_m,z_m\n";
  for (int k = 0; k < 40; ++k) {
    const double t = k;
    const double x0 = 100.0 * (0.5 - 0.5 * std::cos(M_PI * t / T));
    for (int j = 0; j < 40; ++j) {
      const double x = x0 + 1.0 * j;
      sv << k << "," << t << "," << x << "," << 0.3 * std::sin(0.2 * j + k) << ","
         << z_of(x) + 0.08 * j * std::sin(0.5 * k) << "\n";
    }
  }
  std::ofstream gp(dir / "guidance/global_path.csv");
  gp << "plan,t_s,x_m,y_m,z_m\n0,2,0,0,10\n0,2,40,0,28\n0,2,60,0,28\n0,2,100,0,10\n";
  std::ofstream cb(dir / "guidance/cuboids.csv");
  cb << "t_s,id,cx_m,cy_m,hx_m,hy_m,yaw_rad,z_min_m,z_max_m\n";
  for (int k = 1; k <= 10; ++k)
    cb << k * 2.0 << ",0,50,0,1," << std::min(2.0 + 3.0 * k, 30.0) << ",0,0,"
       << std::min(8.0 + 2.0 * k, 20.0) << "\n";
  // Obstacle grid snapshots every 5 s: 2 m cells over 40 x 60 m around the wall.
  std::ofstream gr(dir / "guidance/grid.csv");
  gr << "t_s,x_m,y_m,h_m,cell_m\n";
  for (int k = 1; k <= 8; ++k)
    for (int ix = 0; ix < 20; ++ix)
      for (int iy = 0; iy < 30; ++iy) {
        const double x = 31.0 + 2.0 * ix, y = -29.0 + 2.0 * iy;
        const double h = std::abs(x - 50.0) < 2.5 ? 20.0 + 6.0 : 0.3;
        gr << 5.0 * k << "," << x << "," << y << "," << h << ",2\n";
      }
  if (with_scene) {
    std::ofstream sc(dir / "scenario.resolved.yaml");
    sc << "scene:\n"
          "  name: synthetic_wall\n"
          "  ground: {height: 0 m}\n"
          "  objects:\n"
          "    - {name: wall, shape: box, class: wall, base: [50 m, 0 m, 0 m], size: [1 m, 60 m, "
          "20 m]}\n"
          "    - {name: pole, shape: cylinder, class: pole, base: [75 m, 12 m, 0 m], radius: 0.5 "
          "m, height: 15 m}\n"
          "    - {name: tank, shape: sphere, class: rock, center: [20 m, -15 m, 4 m], radius: 4 "
          "m}\n"
          "  benchmark:\n"
          "    start: [0 m, 0 m, 10 m]\n"
          "    goal: [100 m, 0 m, 10 m]\n";
  }
}

}  // namespace ofn::render::testing
