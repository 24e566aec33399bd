// Run replay tests: CSV reading by column name, run folders with and without optional files,
// interpolation, stills and frames written by render_run, scene adapter and outline JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "sim/render/csv_table.h"
#include "sim/render/run_replay.h"
#include "tests/render/render_test_util.h"
#include "tests/render/synthetic_run.h"

#include <fcntl.h>
#include <unistd.h>

#include "core/error.h"
#include "core/process.h"

namespace fs = std::filesystem;

namespace ofn::render {
namespace {

// A fresh folder under the build tree for one test.
fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(OFN_BINARY_DIR) / "test_tmp" / "render" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// A straight, level flight along +x at 3 m/s and 10 m height for 4 s, sampled at 10 Hz, with an
// extra column the reader must ignore and a status column.
std::string straight_timeseries() {
  std::string s = "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,qw,qx,qy,qz,speed_mps,rotor_rpm,status\n";
  for (int i = 0; i <= 40; ++i) {
    const double t = 0.1 * i;
    char buf[256];
    std::snprintf(buf, sizeof(buf), "%.1f,%.3f,0,10,3,0,0,1,0,0,0,3,850,%s\n", t, 3.0 * t,
                  i < 40 ? "running" : "arrived");
    s += buf;
  }
  return s;
}

TEST(CsvTable, ReadsColumnsByNameAndIgnoresUnknownOnes) {
  CsvTable t;
  const core::Status parsed = t.parse("# comment\nb_m, a_s ,junk\n1, 2, x\n\n3,4,y\n", "mem");
  ASSERT_TRUE(parsed) << parsed.what;
  EXPECT_EQ(t.rows(), 2u);
  const core::Result<std::vector<double>> a = t.numbers("a_s");
  ASSERT_TRUE(a) << a.error();
  EXPECT_EQ(*a, (std::vector<double>{2, 4}));
  EXPECT_EQ((*t.strings("junk"))[1], "y");
  const core::Result<std::vector<double>> missing = t.numbers("c_m");
  EXPECT_FALSE(missing);
  EXPECT_EQ(missing.error(), "mem: missing column 'c_m'");
  const core::Result<std::vector<double>> text = t.numbers("junk");
  EXPECT_FALSE(text);
  EXPECT_EQ(text.error(), "mem: row 1 column junk: 'x' is not a finite number");
  // An optional column: absent is no failure (nullopt), present is its values, and a value that
  // is not a number is a failure as in numbers().
  const core::Result<std::optional<std::vector<double>>> absent = t.numbers_opt("c_m");
  ASSERT_TRUE(absent) << absent.error();
  EXPECT_FALSE(*absent);
  const core::Result<std::optional<std::vector<double>>> present = t.numbers_opt("b_m");
  ASSERT_TRUE(present) << present.error();
  ASSERT_TRUE(*present);
  EXPECT_EQ(**present, (std::vector<double>{1, 3}));
  const core::Result<std::optional<std::vector<double>>> bad = t.numbers_opt("junk");
  EXPECT_FALSE(bad);
  EXPECT_EQ(bad.error(), text.error());
}

TEST(CsvTable, RowWithWrongFieldCountIsAnErrorWithLine) {
  CsvTable t;
  const core::Status short_row = t.parse("a,b\n1,2\n3\n", "f.csv");
  EXPECT_FALSE(short_row);
  EXPECT_NE(short_row.what.find("f.csv:3"), std::string::npos) << short_row.what;
  const core::Status empty = t.parse("", "empty.csv");
  EXPECT_FALSE(empty);
  EXPECT_NE(empty.what.find("no header"), std::string::npos) << empty.what;
}

TEST(RunReplay, LoadsTrackAndInterpolates) {
  const fs::path d = temp_dir("load_track");
  write(d / "timeseries.csv", straight_timeseries());
  const core::Result<RunData> loaded = load_run(d);
  ASSERT_TRUE(loaded) << loaded.error();
  const RunData& run = *loaded;
  ASSERT_EQ(run.track.t.size(), 41u);
  EXPECT_TRUE(run.track.has_attitude);
  EXPECT_EQ(run.track.status.back(), "arrived");
  // Linear interpolation between samples: x = 3 t exactly.
  const VehicleView v = vehicle_at(run.track, 1.234);
  EXPECT_NEAR(v.p_W.x(), 3.0 * 1.234, 1e-9);
  EXPECT_NEAR(v.p_W.z(), 10.0, 1e-12);
  // Clamped outside the span.
  EXPECT_NEAR(vehicle_at(run.track, 99.0).p_W.x(), 12.0, 1e-9);
  // The absent optional files are noted, not errors.
  ASSERT_FALSE(run.notes.empty());
  EXPECT_NE(run.notes[0].find("scenario.resolved.yaml"), std::string::npos);
}

TEST(RunReplay, StatusFromSummaryAndClearanceBoxColumn) {
  const fs::path d = temp_dir("status");
  write(d / "timeseries.csv",
        "t_s,x_m,y_m,z_m,in_clearance_box\n0,0,0,5,0\n1,1,0,5,1\n2,2,0,5,0\n");
  write(d / "summary.json", R"({"status": "arrived", "sim_time_s": 2.0})");
  const core::Result<RunData> loaded = load_run(d);
  ASSERT_TRUE(loaded) << loaded.error();
  const RunData& run = *loaded;
  EXPECT_EQ(run.track.final_status, "arrived");
  auto last_line = [&](double t) { return build_frame(run, {}, t, FrameStyle{}).text.back(); };
  EXPECT_EQ(last_line(0.5), "status flying");
  EXPECT_EQ(last_line(1.5), "status flying, IN CLEARANCE BOX");
  EXPECT_EQ(last_line(2.0), "status arrived");
}

TEST(RunReplay, MissingRequiredColumnIsNamed) {
  const fs::path d = temp_dir("missing_col");
  write(d / "timeseries.csv", "t_s,x_m,y_m\n0,0,0\n");
  const core::Result<RunData> no_z = load_run(d);
  EXPECT_FALSE(no_z);
  EXPECT_NE(no_z.error().find("z_m"), std::string::npos) << no_z.error();
  const core::Result<RunData> no_folder = load_run(d / "nope");
  EXPECT_FALSE(no_folder);
  EXPECT_NE(no_folder.error().find("timeseries.csv"), std::string::npos) << no_folder.error();
}

TEST(RunReplay, HeadingFollowsVelocityWithoutAttitudeColumns) {
  const fs::path d = temp_dir("heading");
  // Flying along +y: heading +90 deg.
  write(d / "timeseries.csv", "t_s,x_m,y_m,z_m\n0,0,0,5\n1,0,2,5\n2,0,4,5\n");
  const core::Result<RunData> loaded = load_run(d);
  ASSERT_TRUE(loaded) << loaded.error();
  const RunData& run = *loaded;
  EXPECT_FALSE(run.track.has_attitude);
  const Eigen::Vector3d fwd = run.track.q[1] * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(fwd.y(), 1.0, 1e-12);
  EXPECT_NEAR(run.track.speed[1], 2.0, 1e-12);  // central difference
}

TEST(RunReplay, OptionalGuidanceFilesAreReadOrSkippedWithANote) {
  const fs::path d = temp_dir("guidance");
  write(d / "timeseries.csv", straight_timeseries());
  write(d / "lidar_hits.csv", "t_s,x_m,y_m,z_m,class\n0.5,20,0,5,3\n0.2,20,1,5,3\n3.9,21,0,6,3\n");
  write(d / "guidance/solves.csv",
        "solve,t_solve_s,x_m,y_m,z_m\n0,0.0,0,0,10\n0,0.0,5,0,10\n1,1.0,3,0,10\n1,1.0,8,0,11\n");
  write(
      d / "guidance/cuboids.csv",
      "t_s,id,cx_m,cy_m,hx_m,hy_m,yaw_rad,z_min_m,z_max_m\n1,0,20,0,2,3,0,0,8\n2,0,20,0,2,3,0,0,9\n"
      "2,1,30,5,1,1,0.3,0,4\n");
  write(d / "guidance/grid.csv", "t_s,x_m,y_m,h_m\n1,20,0,8\n1,22,0,7\n1,20,2,8\n");
  write(d / "guidance/global_path.csv", "plan,t_s,x_m\n0,0,1\n");  // malformed: skipped
  const core::Result<RunData> loaded = load_run(d);
  ASSERT_TRUE(loaded) << loaded.error();
  const RunData& run = *loaded;
  ASSERT_EQ(run.lidar_t.size(), 3u);
  EXPECT_EQ(run.lidar_t[0], 0.2);  // sorted by time
  ASSERT_EQ(run.solves.size(), 2u);
  EXPECT_EQ(run.solves[1].points.size(), 2u);
  ASSERT_EQ(run.cuboids.size(), 2u);
  EXPECT_EQ(run.cuboids[1].boxes.size(), 2u);
  ASSERT_EQ(run.grids.size(), 1u);
  EXPECT_DOUBLE_EQ(run.grids[0].cell_m, 2.0);
  EXPECT_TRUE(run.global_paths.empty());
  bool noted = false;
  for (const auto& n : run.notes) noted |= n.find("global_path.csv") != std::string::npos;
  EXPECT_TRUE(noted);

  // At t = 1.5: one solve of two visible, first cuboid snapshot (4 boxes' worth of edges: 12
  // segments = 24 points for one box), LIDAR window of 5 s holds the two hits before 1.5 s.
  FrameStyle st;
  const Frame f = build_frame(run, {}, 1.5, st);
  int commands = 0, cuboid_pts = 0;
  for (const auto& l : f.lines) {
    if (l.layer == kLayerCommands) ++commands;
    if (l.layer == kLayerCuboids) cuboid_pts += static_cast<int>(l.points.size());
  }
  EXPECT_EQ(commands, 2);
  EXPECT_EQ(cuboid_pts, 24);
  ASSERT_FALSE(f.points.empty());
  EXPECT_EQ(f.points[0].points.size(), 2u);
  ASSERT_EQ(f.surfaces.size(), 1u);
  EXPECT_EQ(f.surfaces[0].mesh.triangle_count(), 6u);
  // Text overlay: time, speed, altitude, status.
  ASSERT_GE(f.text.size(), 4u);
  EXPECT_NE(f.text[0].find("1.50 s"), std::string::npos);
  EXPECT_NE(f.text[1].find("3.00 m/s"), std::string::npos);
  EXPECT_NE(f.text[2].find("10.00 m"), std::string::npos);
  EXPECT_NE(f.text.back().find("running"), std::string::npos);
}

TEST(RunReplay, StillShowsVehicleInFollowView) {
  const fs::path d = temp_dir("still");
  write(d / "timeseries.csv", straight_timeseries());
  RenderOptions o;
  o.run_dir = d;
  o.view = View::kFollow;
  o.width = 160;
  o.height = 120;
  o.time_s = 2.0;
  o.layers = *parse_layers("-trajectory,-text,-ground");
  core::Result<RenderSummary> sum = render_run(o);
  ASSERT_TRUE(sum) << sum.error();
  ASSERT_EQ(sum->images.size(), 1u);
  EXPECT_EQ(sum->images[0], d / "render" / "still_follow_t2.00.png");
  const core::Result<Image> img = read_png(sum->images[0]);
  ASSERT_TRUE(img) << img.error();
  ASSERT_EQ(img->width, 160);
  testing::maybe_dump(*img, "still_follow");
  // The follow camera looks at the vehicle: the image centre shows it (body under the
  // translucent rotor disc); without the vehicle layer it is background.
  const Rgba c = img->at(80, 60);
  o.layers &= ~kLayerVehicle;
  sum = render_run(o);
  ASSERT_TRUE(sum) << sum.error();
  const core::Result<Image> bare = read_png(sum->images[0]);
  ASSERT_TRUE(bare) << bare.error();
  ASSERT_EQ(bare->width, 160);
  EXPECT_FALSE(testing::near_color(c, bare->at(80, 60), 40));
  EXPECT_TRUE(testing::near_color(img->at(5, 5), bare->at(5, 5), 0));
}

TEST(RunReplay, FramesAreNumberedAndCountMatchesFps) {
  const fs::path d = temp_dir("frames");
  write(d / "timeseries.csv", straight_timeseries());
  RenderOptions o;
  o.run_dir = d;
  o.view = View::kChase;
  o.width = 96;
  o.height = 64;
  o.frames = true;
  o.fps = 5.0;
  o.video = false;
  // A first render at 10 fps writes 41 frames; the 5 fps render after it removes the frames the
  // first one wrote (listed in the folder's manifest) and keeps a file it did not write.
  o.fps = 10.0;
  core::Result<RenderSummary> sum = render_run(o);
  ASSERT_TRUE(sum) << sum.error();
  ASSERT_EQ(sum->images.size(), 41u);
  write(d / "render/frames_chase/notes.txt", "mine");
  o.fps = 5.0;
  sum = render_run(o);
  ASSERT_TRUE(sum) << sum.error();
  // 4 s at 5 fps: t = 0, 0.2, ..., 4.0 -> 21 frames.
  ASSERT_EQ(sum->images.size(), 21u);
  EXPECT_EQ(sum->images.back().filename(), "frame_00020.png");
  EXPECT_TRUE(fs::exists(d / "render/frames_chase/frame_00020.png"));
  EXPECT_FALSE(fs::exists(d / "render/frames_chase/frame_00021.png"));
  EXPECT_FALSE(fs::exists(d / "render/frames_chase/frame_00040.png"));
  EXPECT_TRUE(fs::exists(d / "render/frames_chase/notes.txt"));
  EXPECT_TRUE(sum->video.empty());
  // A frame name taken by a file render did not write is an error, and the file is kept: at 4 fps
  // (17 frames) the manifest forgets frame_00020, which is then planted.
  o.fps = 4.0;
  sum = render_run(o);
  ASSERT_TRUE(sum) << sum.error();
  write(d / "render/frames_chase/frame_00020.png", "old");
  o.fps = 5.0;
  RenderFailure failure = RenderFailure::kBadInput;
  const core::Result<RenderSummary> refused = render_run(o, &failure);
  ASSERT_FALSE(refused);
  EXPECT_EQ(failure, RenderFailure::kFailed);
  const std::string& err = refused.error();
  EXPECT_NE(err.find("refusing to replace"), std::string::npos) << err;
  EXPECT_NE(err.find("frame_00020.png"), std::string::npos) << err;  // the name that is taken
  std::ifstream planted(d / "render/frames_chase/frame_00020.png");
  std::string text;
  std::getline(planted, text);
  EXPECT_EQ(text, "old");
}

TEST(RunReplay, VideoIsMadeWhenFfmpegIsOnPathAndSkippedWithANoteOtherwise) {
  const fs::path d = temp_dir("video");
  write(d / "timeseries.csv", straight_timeseries());
  RenderOptions o;
  o.run_dir = d;
  o.view = View::kSide;
  o.width = 64;
  o.height = 48;
  o.frames = true;
  o.fps = 2.0;
  const std::string saved_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", (d / "empty_bin").c_str(), 1);
  core::Result<RenderSummary> sum = render_run(o);
  ::setenv("PATH", saved_path.c_str(), 1);
  ASSERT_TRUE(sum) << sum.error();
  EXPECT_TRUE(sum->video.empty());
  ASSERT_FALSE(sum->notes.empty());
  EXPECT_NE(sum->notes.back().find("ffmpeg not on PATH"), std::string::npos) << sum->notes.back();
  if (find_on_path("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg not installed";
  sum = render_run(o);
  ASSERT_TRUE(sum) << sum.error();
  ASSERT_FALSE(sum->video.empty());
  EXPECT_EQ(sum->video, d / "render" / "replay_side.mp4");
  EXPECT_GT(fs::file_size(sum->video), 100u);
  EXPECT_FALSE(fs::exists(d / "render" / ".replay_side.tmp.mp4"));
}

TEST(RunReplay, BadOptionsAreRejected) {
  RenderOptions o;
  // Each is bad input, with its failure's text.
  auto rejected = [](const RenderOptions& opt) {
    RenderFailure failure = RenderFailure::kFailed;
    const core::Result<RenderSummary> r = render_run(opt, &failure);
    EXPECT_FALSE(r);
    EXPECT_EQ(failure, RenderFailure::kBadInput);
    return r.error();
  };
  std::string err = rejected(o);
  EXPECT_NE(err.find("run folder or --scene"), std::string::npos) << err;
  o.run_dir = "x";
  o.width = 0;
  err = rejected(o);
  EXPECT_NE(err.find("--size 0x720"), std::string::npos) << err;
  o.width = 64;
  o.frames = true;
  o.fps = 0;
  err = rejected(o);
  EXPECT_NE(err.find("--fps"), std::string::npos) << err;
  // A run folder without its time series.
  o.frames = false;
  o.run_dir = temp_dir("bad_input_run");
  err = rejected(o);
  EXPECT_NE(err.find("timeseries.csv"), std::string::npos) << err;
}

TEST(RunReplay, NiceGridSpacing) {
  EXPECT_DOUBLE_EQ(nice_grid_spacing(100.0), 5.0);
  EXPECT_DOUBLE_EQ(nice_grid_spacing(30.0), 2.0);
  EXPECT_DOUBLE_EQ(nice_grid_spacing(1000.0), 50.0);
  EXPECT_DOUBLE_EQ(nice_grid_spacing(150.0), 10.0);
}

TEST(SceneDrawables, ConvexHullOfSquareWithInteriorPoints) {
  const auto h = convex_hull({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.2, 0.7}, {1, 0.5}});
  ASSERT_EQ(h.size(), 4u);
  double area = 0.0;  // shoelace, positive when counter-clockwise
  for (std::size_t i = 0; i < h.size(); ++i) {
    const auto& a = h[i];
    const auto& b = h[(i + 1) % h.size()];
    area += 0.5 * (a.x() * b.y() - b.x() * a.y());
  }
  EXPECT_DOUBLE_EQ(area, 1.0);
}

constexpr const char* kInlineScenario = R"(scene:
  name: two_boxes
  ground: {height: 0 m}
  objects:
    - {name: a, shape: box, class: building, base: [20 m, 0 m, 0 m], size: [4 m, 6 m, 8 m]}
    - {name: b, shape: box, class: building, base: [30 m, 5 m, 0 m], size: [2 m, 2 m, 4 m],
       yaw_deg: 45}
  benchmark:
    start: [0 m, 0 m, 10 m]
    goal: [40 m, 0 m, 10 m]
mission:
  waypoints: [[40 m, 0 m, 10 m]]
)";

TEST(SceneDrawables, InlineSceneIsDrawnAndOutlined) {
  const fs::path d = temp_dir("inline_scene");
  write(d / "timeseries.csv", straight_timeseries());
  write(d / "scenario.resolved.yaml", kInlineScenario);
  const core::Result<RunData> loaded = load_run(d);
  ASSERT_TRUE(loaded) << loaded.error();
  const RunData& run = *loaded;
  ASSERT_TRUE(run.scene);
  // Both boxes are of one class: merged into one mesh of 2 x 12 triangles.
  ASSERT_EQ(run.scene->items.size(), 1u);
  EXPECT_EQ(run.scene->items[0].mesh.triangle_count(), 24u);
  EXPECT_NEAR(mesh_volume(run.scene->items[0].mesh), 4 * 6 * 8 + 2 * 2 * 4, 1e-3);
  EXPECT_NEAR(run.scene->bounds.hi.z(), 8.0, 1e-5);
  ASSERT_EQ(run.waypoints.size(), 1u);

  const auto j = nlohmann::json::parse(run.scene_outline);
  EXPECT_EQ(j["format"], "ofnsim-scene-outline");
  ASSERT_EQ(j["objects"].size(), 2u);
  // Box a: footprint 4 x 6 centred at (20, 0); box b rotated 45 deg: footprint area still 4.
  for (int k = 0; k < 2; ++k) {
    const auto& fp = j["objects"][k]["footprint_m"];
    double area = 0.0;
    for (std::size_t i = 0; i < fp.size(); ++i) {
      const auto& a = fp[i];
      const auto& b = fp[(i + 1) % fp.size()];
      area +=
          0.5 * (a[0].get<double>() * b[1].get<double>() - b[0].get<double>() * a[1].get<double>());
    }
    EXPECT_NEAR(area, k == 0 ? 24.0 : 4.0, 1e-9);
  }
  EXPECT_NEAR(j["objects"][0]["z_max_m"].get<double>(), 8.0, 1e-12);
  EXPECT_TRUE(j.contains("clearance_horizontal_m"));

  // Rendered from the top, the box at (20, 0) must appear where the camera projects it.
  RenderOptions o;
  o.run_dir = d;
  o.view = View::kTop;
  o.width = 200;
  o.height = 100;
  o.layers = *parse_layers("-text,-vehicle,-trajectory,-waypoints");
  const core::Result<RenderSummary> sum = render_run(o);
  ASSERT_TRUE(sum) << sum.error();
  EXPECT_TRUE(fs::exists(sum->outline_json));
  const core::Result<Image> read = read_png(sum->images.at(0));
  ASSERT_TRUE(read) << read.error();
  const Image& img = *read;
  ASSERT_FALSE(img.empty());
  testing::maybe_dump(img, "inline_top");
  const Camera cam = fit_camera(View::kTop, run_bounds(run), 2.0, {});
  const auto px = cam.project({20, 0, 8}, 200, 100);
  ASSERT_TRUE(px);
  const Rgba building = class_color("building");
  const Rgba c = img.at(static_cast<int>(px->x()), static_cast<int>(px->y()));
  // Seen from above: the roof (n = +z) is shaded 0.30 + 0.15 + 0.60 * L.z of the class colour.
  const double shade = 0.45 + 0.60 * kLightDirW.z();
  EXPECT_NEAR(c.r, shade * building.r, 3);
  EXPECT_NEAR(c.g, shade * building.g, 3);
}

TEST(SceneDrawables, BadSceneInScenarioIsAnErrorWithLocation) {
  const fs::path d = temp_dir("bad_scene");
  write(d / "timeseries.csv", straight_timeseries());
  write(d / "scenario.resolved.yaml", "scene:\n  objects:\n    - {shape: blob}\n");
  const core::Result<RunData> loaded = load_run(d);
  EXPECT_FALSE(loaded);
  EXPECT_NE(loaded.error().find("scenario.resolved.yaml:"), std::string::npos) << loaded.error();
}

TEST(SceneDrawables, SceneFileRendersAlone) {
  const fs::path scene = fs::path(OFN_SOURCE_DIR) / "scenes/benchmark/case4.yaml";
  if (!fs::exists(scene)) GTEST_SKIP() << "no " << scene;
  const fs::path d = temp_dir("scene_alone");
  RenderOptions o;
  o.scene_file = scene;
  o.out_dir = d;
  o.width = 160;
  o.height = 90;
  const core::Result<RenderSummary> sum = render_run(o);
  ASSERT_TRUE(sum) << sum.error();
  ASSERT_EQ(sum->images.size(), 1u);
  EXPECT_EQ(sum->images[0].filename(), "case4_iso.png");
  EXPECT_TRUE(fs::exists(d / "scene_outline.json"));
  // Frames need a time series: a scene alone has none, which is bad input.
  o.frames = true;
  RenderFailure failure = RenderFailure::kFailed;
  const core::Result<RenderSummary> frames = render_run(o, &failure);
  EXPECT_FALSE(frames);
  EXPECT_EQ(failure, RenderFailure::kBadInput);
  EXPECT_EQ(frames.error(), "--frames needs a run with a time series");
}

}  // namespace
}  // namespace ofn::render

namespace ofn::render {
namespace {

// scripts/plot_run.py on a synthetic run: three PNGs, and exit code 2 naming a missing column.
// Skipped where Debian's python3-matplotlib is not installed.
TEST(PlotRun, WritesFiguresAndNamesMissingColumns) {
  const fs::path d = temp_dir("plot_run");
  // Runs /usr/bin/python3 with `args` (core::run_process, as the bench starts the script),
  // stdout and stderr into `log`; its exit code, or -1 if it could not be started.
  auto python = [](std::vector<std::string> args, const fs::path& log) {
    args.insert(args.begin(), "/usr/bin/python3");
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    core::ProcessOptions po;
    po.stdout_fd = fd;
    po.stderr_fd = fd;
    int rc = -1;
    try {
      rc = core::run_process(args, po);
    } catch (const core::SpawnError&) {
    }
    if (fd >= 0) ::close(fd);
    return rc;
  };
  if (python({"-c", "import matplotlib, numpy"}, d / "probe.txt") != 0)
    GTEST_SKIP() << "no /usr/bin/python3 with matplotlib and numpy (python3-matplotlib)";
  testing::write_synthetic_run(d, false);
  const std::string script = std::string(OFN_SOURCE_DIR) + "/scripts/plot_run.py";
  ASSERT_EQ(python({script, d.string(), "--out", (d / "plots").string()}, d / "log.txt"), 0)
      << "see " << (d / "log.txt");
  for (const char* f : {"top.png", "side.png", "history.png"}) {
    const core::Result<Image> img = read_png(d / "plots" / f);
    EXPECT_TRUE(img) << f << ": " << img.error();
    if (img) {
      EXPECT_GT(img->width, 500) << f;
    }
  }
  write(d / "timeseries.csv", "t_s,x_m,y_m\n0,0,0\n");
  EXPECT_EQ(python({script, d.string()}, d / "err.txt"), 2);
  std::ifstream in(d / "err.txt");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("missing column 'z_m'"), std::string::npos) << text;
}

}  // namespace
}  // namespace ofn::render
