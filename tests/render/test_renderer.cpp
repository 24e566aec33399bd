// Renderer tests: OSMesa context without a display, visibility of objects in front of and
// behind the camera, layers, blending, lines clipped at the near plane, reference image.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "sim/render/renderer.h"
#include "sim/render/text_overlay.h"
#include "tests/render/render_test_util.h"

namespace ofn::render {
namespace {

using testing::maybe_dump;
using testing::near_color;
using testing::reddish;

constexpr Rgba kBg{205, 220, 235, 255};

std::unique_ptr<Renderer> make(int w, int h, int msaa = 0) {
  core::Result<std::unique_ptr<Renderer>> r = Renderer::create(w, h, msaa);
  EXPECT_TRUE(r) << r.error();
  return r ? std::move(*r) : nullptr;
}

// A Status as a test assertion that shows what failed: ASSERT_TRUE(succeeded(st)).
::testing::AssertionResult succeeded(const core::Status& st) {
  if (st) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << st.what;
}

Camera look_from(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  Camera c;
  c.eye = eye;
  c.target = target;
  c.fov_y_deg = 40.0;
  c.near_m = 0.5;
  c.far_m = 1000.0;
  return c;
}

bool all_background(const Image& img, Rgba bg) {
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (!near_color(img.at(x, y), bg, 0)) return false;
  return true;
}

TEST(Renderer, RejectsBadSizeWithClearMessage) {
  const core::Result<std::unique_ptr<Renderer>> zero = Renderer::create(0, 100);
  EXPECT_FALSE(zero);
  EXPECT_EQ(zero.error(), "renderer: image size 0x100 out of range (1..8192 each side)");
  const core::Result<std::unique_ptr<Renderer>> tall = Renderer::create(100, kMaxImageSide + 1);
  EXPECT_FALSE(tall);
  EXPECT_NE(tall.error().find("100x8193"), std::string::npos) << tall.error();
  const core::Result<std::unique_ptr<Renderer>> msaa = Renderer::create(64, 64, -1);
  EXPECT_FALSE(msaa);
  EXPECT_EQ(msaa.error(), "renderer: msaa_samples -1 out of range (0..16)");
}

TEST(Renderer, WorksWithNoDisplaySet) {
  ::unsetenv("DISPLAY");
  ::unsetenv("WAYLAND_DISPLAY");
  core::Result<std::unique_ptr<Renderer>> created = Renderer::create(32, 24, 0);
  ASSERT_TRUE(created) << created.error();
  const std::unique_ptr<Renderer>& r = *created;
  EXPECT_FALSE(r->gl_info().empty());
  Frame f;
  f.background = {10, 20, 30, 255};
  Image img;
  ASSERT_TRUE(succeeded(r->render(f, Camera{}, &img)));
  ASSERT_EQ(img.width, 32);
  ASSERT_EQ(img.height, 24);
  EXPECT_TRUE(all_background(img, f.background));
}

TEST(Renderer, ObjectInFrontIsSeenAndBehindIsNot) {
  auto r = make(96, 72);
  ASSERT_TRUE(r);
  const MeshId box = r->add_mesh(make_box({2, 2, 2}));
  ASSERT_GE(box, 0);
  Frame f;
  f.background = kBg;
  MeshDraw d;
  d.mesh = box;
  d.color = {220, 30, 30, 255};
  f.meshes.push_back(d);
  Image img;
  // Box 20 m ahead along +x: the image centre must be red.
  ASSERT_TRUE(succeeded(r->render(f, look_from({-20, 0, 0}, {0, 0, 0}), &img)));
  maybe_dump(img, "front");
  EXPECT_TRUE(reddish(img.at(48, 36)));
  EXPECT_TRUE(near_color(img.at(2, 2), kBg, 0));
  // Same eye, looking away (+x is now behind): nothing but background.
  ASSERT_TRUE(succeeded(r->render(f, look_from({-20, 0, 0}, {-40, 0, 0}), &img)));
  EXPECT_TRUE(all_background(img, kBg));
}

TEST(Renderer, BoxAppearsWhereTheCameraProjectsIt) {
  auto r = make(160, 120);
  ASSERT_TRUE(r);
  const MeshId box = r->add_mesh(make_box({1, 1, 1}));
  Frame f;
  f.background = kBg;
  MeshDraw d;
  d.mesh = box;
  d.color = {220, 30, 30, 255};
  const Eigen::Vector3d where(6.0, 4.0, 2.0);
  d.model.block<3, 1>(0, 3) = where.cast<float>();
  f.meshes.push_back(d);
  const Camera cam = look_from({-30, -25, 20}, {0, 0, 0});
  Image img;
  ASSERT_TRUE(succeeded(r->render(f, cam, &img)));
  const auto px = cam.project(where, 160, 120);
  ASSERT_TRUE(px);
  EXPECT_TRUE(reddish(img.at(static_cast<int>(px->x()), static_cast<int>(px->y()))));
  // The world origin projects to the centre, where nothing is drawn.
  EXPECT_TRUE(near_color(img.at(80, 60), kBg, 0));
}

TEST(Renderer, LayerSwitchedOffIsNotDrawn) {
  auto r = make(64, 48);
  ASSERT_TRUE(r);
  Frame f;
  f.background = kBg;
  MeshDraw d;
  d.mesh = r->add_mesh(make_sphere(3.0f));
  d.color = {220, 30, 30, 255};
  d.layer = kLayerScene;
  f.meshes.push_back(d);
  Image img;
  const Camera cam = look_from({-20, 0, 0}, {0, 0, 0});
  ASSERT_TRUE(succeeded(r->render(f, cam, &img)));
  EXPECT_TRUE(reddish(img.at(32, 24)));
  f.layers = *parse_layers("-scene");
  ASSERT_TRUE(succeeded(r->render(f, cam, &img)));
  EXPECT_TRUE(all_background(img, kBg));
}

TEST(Renderer, TranslucentSurfaceBlendsWithBackground) {
  auto r = make(40, 30);
  ASSERT_TRUE(r);
  Frame f;
  f.background = {255, 255, 255, 255};
  Surface s;
  // One horizontal quad seen from straight above. Its shade is 0.30 + 0.15 * hemi + 0.60 * diff
  // with hemi = 1 and diff = L.z (renderer.h), so blue = 255 * shade blended at alpha 128/255
  // over white; red and green are 0 blended over 255: 255 * (1 - 128/255) = 127.
  s.mesh.positions = {{-50, -50, 0}, {50, -50, 0}, {50, 50, 0}, {-50, 50, 0}};
  s.mesh.normals.assign(4, Eigen::Vector3f::UnitZ());
  s.mesh.indices = {0, 1, 2, 0, 2, 3};
  s.color = {0, 0, 255, 128};
  s.layer = kLayerGrid;
  f.surfaces.push_back(s);
  Camera cam;
  cam.orthographic = true;
  cam.eye = {0, 0, 20};
  cam.target = {0, 0, 0};
  cam.up = {0, 1, 0};
  cam.ortho_half_height = 10.0;
  Image img;
  ASSERT_TRUE(succeeded(r->render(f, cam, &img)));
  const Rgba c = img.at(20, 15);
  const double shade = 0.45 + 0.60 * kLightDirW.z();
  const double a = 128.0 / 255.0;
  EXPECT_NEAR(c.r, 255.0 * (1.0 - a), 3);
  EXPECT_NEAR(c.g, 255.0 * (1.0 - a), 3);
  EXPECT_NEAR(c.b, 255.0 * shade * a + 255.0 * (1.0 - a), 3);
}

TEST(Renderer, LinePassingBehindCameraIsClippedAtNearPlane) {
  auto r = make(120, 90);
  ASSERT_TRUE(r);
  Frame f;
  f.background = kBg;
  LineStrip l;
  // From 30 m ahead of the camera to 30 m behind it, offset 2 m to the left (+y): visible part
  // runs from the vanishing point towards the left edge; nothing may appear right of centre.
  l.points = {{30, 2, 0}, {-30, 2, 0}};
  l.color = {220, 30, 30, 255};
  l.width_px = 3.0f;
  f.lines.push_back(l);
  const Camera cam = look_from({0, 0, 0}, {10, 0, 0});
  Image img;
  ASSERT_TRUE(succeeded(r->render(f, cam, &img)));
  maybe_dump(img, "line_clip");
  const auto far_px = cam.project({30, 2, 0}, 120, 90);
  ASSERT_TRUE(far_px);
  int red_left = 0, red_right = 0;
  for (int y = 0; y < 90; ++y)
    for (int x = 0; x < 120; ++x) {
      if (!reddish(img.at(x, y))) continue;
      (x < static_cast<int>(far_px->x()) + 3 ? red_left : red_right)++;
    }
  EXPECT_GT(red_left, 50);
  EXPECT_EQ(red_right, 0);
}

TEST(Renderer, DashedLineHasGaps) {
  auto r = make(200, 40);
  ASSERT_TRUE(r);
  Frame f;
  f.background = kBg;
  LineStrip l;
  l.points = {{0, -10, 0}, {0, 10, 0}};
  l.color = {0, 0, 0, 255};
  l.width_px = 3.0f;
  l.dash_m = 2.0f;
  f.lines.push_back(l);
  Camera cam;
  cam.orthographic = true;
  cam.eye = {-10, 0, 0};
  cam.target = {0, 0, 0};
  cam.ortho_half_height = 2.0;  // 20 m wide at aspect 5
  Image img;
  ASSERT_TRUE(succeeded(r->render(f, cam, &img)));
  // Walk along the middle row: 10 dashes of 55 % duty, so both dark and background runs.
  int dark = 0, transitions = 0;
  bool prev = false;
  for (int x = 0; x < 200; ++x) {
    const bool d = img.at(x, 20).r < 60;
    dark += d;
    if (x > 0 && d != prev) ++transitions;
    prev = d;
  }
  EXPECT_NEAR(dark / 200.0, 0.55, 0.08);
  EXPECT_GE(transitions, 17);
}

TEST(Renderer, PointsAreDrawnAtTheirProjection) {
  auto r = make(80, 60);
  ASSERT_TRUE(r);
  Frame f;
  f.background = kBg;
  PointCloud pc;
  pc.points = {{0, 0, 0}, {0, 3, 2}};
  pc.color = {220, 30, 30, 255};
  pc.size_px = 5.0f;
  f.points.push_back(pc);
  const Camera cam = look_from({-20, 0, 0}, {0, 0, 0});
  Image img;
  ASSERT_TRUE(succeeded(r->render(f, cam, &img)));
  for (const auto& p : pc.points) {
    const auto px = cam.project(p.cast<double>(), 80, 60);
    ASSERT_TRUE(px);
    EXPECT_TRUE(reddish(img.at(static_cast<int>(px->x()), static_cast<int>(px->y()))));
  }
  EXPECT_EQ(r->last_stats().points, 2u);
}

TEST(Renderer, VehicleIsDrawnAtItsPose) {
  auto r = make(120, 90);
  ASSERT_TRUE(r);
  Frame f;
  f.background = kBg;
  VehicleDraw v;
  v.p_W = {50, 20, 10};
  v.color = {220, 30, 30, 255};
  f.vehicle = v;
  const Camera cam = look_from({40, 10, 14}, {50, 20, 10});
  Image img;
  ASSERT_TRUE(succeeded(r->render(f, cam, &img)));
  maybe_dump(img, "vehicle");
  EXPECT_TRUE(reddish(img.at(60, 45)));
  f.layers = *parse_layers("-vehicle");
  ASSERT_TRUE(succeeded(r->render(f, cam, &img)));
  EXPECT_TRUE(all_background(img, kBg));
}

TEST(Renderer, UnknownMeshIdIsAnError) {
  auto r = make(16, 16);
  ASSERT_TRUE(r);
  Frame f;
  MeshDraw d;
  d.mesh = 7;
  f.meshes.push_back(d);
  Image img;
  const core::Status st = r->render(f, Camera{}, &img);
  EXPECT_FALSE(st);
  EXPECT_EQ(st.what, "render: mesh id 7 was not added to this renderer");
  Mesh bad = make_box({1, 1, 1});
  bad.normals.pop_back();
  EXPECT_EQ(r->add_mesh(bad), -1);
}

TEST(Renderer, SameFrameRendersByteIdentical) {
  auto r = make(64, 48, 4);
  ASSERT_TRUE(r);
  Frame f;
  MeshDraw d;
  d.mesh = r->add_mesh(make_sphere(3.0f));
  f.meshes.push_back(d);
  f.text = {"T 1.0 s"};
  const Camera cam = look_from({-12, -9, 6}, {0, 0, 0});
  Image a, b;
  ASSERT_TRUE(succeeded(r->render(f, cam, &a)));
  ASSERT_TRUE(succeeded(r->render(f, cam, &b)));
  EXPECT_EQ(a.rgb, b.rgb);
}

// The reference scene: ground with grid, a red box, a green cylinder, a blue sphere, a dashed
// black path, yellow points, a translucent surface, the helicopter and a text line.
Frame reference_frame(Renderer& r) {
  Frame f;
  f.ground = GroundPlane{{0, 0}, 40.0f, 0.0f, 5.0f, {196, 200, 186, 255}};
  MeshDraw box;
  box.mesh = r.add_mesh(make_box({3, 2, 4}));
  box.model.block<3, 1>(0, 3) = Eigen::Vector3f(8, 0, 4);
  box.color = {200, 60, 50, 255};
  MeshDraw cyl;
  cyl.mesh = r.add_mesh(make_cylinder(2.0f, 10.0f, 24));
  cyl.model.block<3, 1>(0, 3) = Eigen::Vector3f(-6, 8, 5);
  cyl.color = {70, 150, 70, 255};
  MeshDraw sph;
  sph.mesh = r.add_mesh(make_sphere(3.0f, 12, 24));
  sph.model.block<3, 1>(0, 3) = Eigen::Vector3f(-4, -8, 3);
  sph.color = {60, 90, 200, 255};
  f.meshes = {box, cyl, sph};
  LineStrip path;
  for (int i = 0; i <= 20; ++i) path.points.emplace_back(-20.0f + 2.0f * i, -2.0f, 6.0f + 0.2f * i);
  path.dash_m = 3.0f;
  f.lines.push_back(path);
  PointCloud pc;
  for (int i = 0; i < 10; ++i) pc.points.emplace_back(5.0f, -2.0f + 0.4f * i, 2.0f + 0.5f * i);
  pc.color = {250, 220, 0, 255};
  f.points.push_back(pc);
  Surface s;
  s.mesh = make_box({2, 6, 0.05f});
  for (auto& p : s.mesh.positions) p += Eigen::Vector3f(14, 6, 9);
  f.surfaces.push_back(s);
  VehicleDraw v;
  v.p_W = {-12, -2, 9};
  v.scale = 2.0;
  f.vehicle = v;
  f.text = {"t 12.5 s"};
  f.text_scale = 1;
  return f;
}

TEST(Renderer, TinySceneMatchesCommittedReference) {
  auto r = make(160, 120, 4);
  ASSERT_TRUE(r);
  const Frame f = reference_frame(*r);
  Camera cam = look_from({-35, -40, 30}, {0, 0, 4});
  Image img;
  ASSERT_TRUE(succeeded(r->render(f, cam, &img)));
  const std::filesystem::path ref =
      std::filesystem::path(OFN_SOURCE_DIR) / "tests/render/data/reference_tiny.png";
  if (std::getenv("OFN_UPDATE_REFERENCE")) {
    ASSERT_TRUE(succeeded(write_png(ref, img)));
    GTEST_SKIP() << "reference image rewritten: " << ref;
  }
  maybe_dump(img, "reference_now");
  const core::Result<Image> read = read_png(ref);
  ASSERT_TRUE(read) << read.error();
  const Image& want = *read;
  ASSERT_FALSE(want.empty());
  const ImageDiff d = compare_images(img, want, 40);
  ASSERT_TRUE(d.same_size);
  // llvmpipe is deterministic on one machine; the tolerance allows other Mesa versions to
  // differ in rasterisation rules at edges (a few percent of pixels) and in shading rounding.
  EXPECT_LT(d.mean_abs, 2.0);
  EXPECT_LT(d.fraction_over, 0.02);
}

}  // namespace
}  // namespace ofn::render
