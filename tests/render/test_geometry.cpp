// Meshes, cameras, layers, PNG files and the bitmap font: analytic checks.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "sim/render/camera.h"
#include "sim/render/image.h"
#include "sim/render/mesh.h"
#include "sim/render/text_overlay.h"

namespace fs = std::filesystem;

namespace ofn::render {
namespace {

constexpr double kPi = std::numbers::pi;

// Every triangle's geometric normal points away from the origin (convex shapes centred on it).
void expect_outward(const Mesh& m) {
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const Eigen::Vector3f a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]],
                          c = m.positions[m.indices[t + 2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.norm() < 1e-9f) continue;  // degenerate pole triangles
    EXPECT_GT(n.dot((a + b + c) / 3.0f), 0.0f) << "triangle " << t / 3;
  }
}

TEST(Mesh, BoxVolumeAndNormalsAreExact) {
  const Mesh m = make_box({1.0f, 2.0f, 3.0f});
  EXPECT_EQ(m.triangle_count(), 12u);
  EXPECT_NEAR(mesh_volume(m), 2.0 * 4.0 * 6.0, 1e-5);
  expect_outward(m);
}

TEST(Mesh, CylinderVolumeIsThePolygonPrism) {
  // An n-gon of circumradius r has area n r^2 sin(2 pi / n) / 2.
  const int n = 12;
  const Mesh m = make_cylinder(2.0f, 5.0f, n);
  EXPECT_NEAR(mesh_volume(m), 0.5 * n * 4.0 * std::sin(2 * kPi / n) * 5.0, 1e-4);
  expect_outward(m);
}

TEST(Mesh, SphereVolumeApproachesAnalyticFromBelow) {
  const double exact = 4.0 / 3.0 * kPi * 27.0;
  const double coarse = mesh_volume(make_sphere(3.0f, 8, 16));
  const double fine = mesh_volume(make_sphere(3.0f, 32, 64));
  // Inscribed polyhedra: below the sphere, and the error shrinks about 16x for 4x the
  // resolution (second order); at 32 x 64 it is under 0.5 %.
  EXPECT_LT(coarse, exact);
  EXPECT_LT(fine, exact);
  EXPECT_LT(exact - fine, 0.005 * exact);
  EXPECT_GT((exact - coarse) / (exact - fine), 10.0);
  expect_outward(make_sphere(3.0f, 8, 16));
  for (const auto& p : make_sphere(3.0f, 8, 16).positions) EXPECT_NEAR(p.norm(), 3.0f, 1e-5f);
}

TEST(Mesh, PrismOfSquareOutline) {
  const Mesh m = make_prism({{0, 0}, {2, 0}, {2, 3}, {0, 3}}, 1.0f, 5.0f);
  EXPECT_NEAR(mesh_volume(m), 2.0 * 3.0 * 4.0, 1e-5);
}

TEST(Mesh, HeightFieldNormalsOfAPlaneAreExact) {
  // z = 0.5 x - 0.25 y on a 5 x 4 grid with 2 m x 1 m spacing: normal (-0.5, 0.25, 1)/|.|.
  const int nx = 5, ny = 4;
  std::vector<float> h;
  for (int iy = 0; iy < ny; ++iy)
    for (int ix = 0; ix < nx; ++ix) h.push_back(0.5f * (2.0f * ix) - 0.25f * (1.0f * iy));
  const Mesh m = make_height_field(h, nx, ny, 0.0f, 0.0f, 2.0f, 1.0f);
  EXPECT_EQ(m.triangle_count(), 2u * (nx - 1) * (ny - 1));
  EXPECT_EQ(m.colors.size(), m.positions.size());
  const Eigen::Vector3f want = Eigen::Vector3f(-0.5f, 0.25f, 1.0f).normalized();
  for (const auto& n : m.normals) EXPECT_LT((n - want).norm(), 1e-5f);
  // The split diagonal runs from (ix, iy) to (ix + 1, iy + 1), as scenes::HeightField.
  EXPECT_EQ(m.indices[0], 0u);
  EXPECT_EQ(m.indices[2], static_cast<std::uint32_t>(nx + 1));
}

TEST(Mesh, AppendTransformsPositionsNormalsAndPadsColours) {
  Mesh a = make_height_field({0, 0, 0, 0}, 2, 2, 0, 0, 1, 1);  // has colours
  const std::size_t n0 = a.positions.size();
  Eigen::Affine3f T = Eigen::Affine3f::Identity();
  T.translate(Eigen::Vector3f(10, 0, 0))
      .rotate(Eigen::AngleAxisf(float(kPi / 2), Eigen::Vector3f::UnitZ()));
  a.append(make_box({1, 1, 1}), T);
  EXPECT_EQ(a.colors.size(), a.positions.size());
  // The box's +x face normal turned 90 deg about z becomes +y.
  EXPECT_LT((a.normals[n0] - Eigen::Vector3f::UnitY()).norm(), 1e-6f);
  EXPECT_LT((a.positions[n0] - (T * Eigen::Vector3f(1, -1, -1))).norm(), 1e-6f);
}

TEST(Mesh, HelicopterHasRmaxSize) {
  const HelicopterModel h = make_helicopter();
  Eigen::Vector3f lo, hi;
  h.rotor.bounds(&lo, &hi);
  EXPECT_NEAR(hi.y() - lo.y(), 3.1f, 0.01f);  // main rotor diameter
  h.body.bounds(&lo, &hi);
  EXPECT_NEAR(hi.x() - lo.x(), 3.6f, 0.2f);  // nose to fin
  EXPECT_GT(h.body.triangle_count(), 100u);
}

TEST(Camera, TargetProjectsToImageCentre) {
  Camera c;
  c.eye = {3, -7, 5};
  c.target = {10, 2, 1};
  const auto p = c.project(c.target, 200, 100);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 100.0, 1e-9);
  EXPECT_NEAR(p->y(), 50.0, 1e-9);
  // A point behind the eye does not project.
  EXPECT_FALSE(c.project(c.eye - (c.target - c.eye), 200, 100));
}

TEST(Camera, IsoFitKeepsEveryCornerInTheImage) {
  Bounds b;
  b.extend(Eigen::Vector3d(-10, 0, 0));
  b.extend(Eigen::Vector3d(110, 60, 25));
  for (double aspect : {16.0 / 9.0, 1.0, 0.5}) {
    const int w = static_cast<int>(400 * aspect), h = 400;
    const Camera c = fit_camera(View::kIso, b, double(w) / h);
    double max_frac = 0.0;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d p(i & 1 ? b.hi.x() : b.lo.x(), i & 2 ? b.hi.y() : b.lo.y(),
                              i & 4 ? b.hi.z() : b.lo.z());
      const auto px = c.project(p, w, h);
      ASSERT_TRUE(px) << "corner " << i;
      max_frac =
          std::max({max_frac, std::abs(px->x() / w - 0.5) * 2, std::abs(px->y() / h - 0.5) * 2});
    }
    // Fitted to 92 % of the image (within the 2 % steps of the final adjustment), and tight.
    EXPECT_LE(max_frac, 0.925);
    EXPECT_GT(max_frac, 0.85);
  }
}

TEST(Camera, TopViewHasXRightAndYUp) {
  Bounds b;
  b.extend(Eigen::Vector3d(0, 0, 0));
  b.extend(Eigen::Vector3d(100, 50, 20));
  const Camera c = fit_camera(View::kTop, b, 2.0);
  const auto o = c.project({0, 0, 0}, 200, 100), ex = c.project({10, 0, 0}, 200, 100),
             ey = c.project({0, 10, 0}, 200, 100);
  ASSERT_TRUE(o && ex && ey);
  EXPECT_GT(ex->x(), o->x());
  EXPECT_NEAR(ex->y(), o->y(), 1e-9);
  EXPECT_LT(ey->y(), o->y());  // up in the image is +y
  EXPECT_NEAR(ey->x(), o->x(), 1e-9);
  // Orthographic: height does not move a point.
  const auto oz = c.project({0, 0, 15}, 200, 100);
  ASSERT_TRUE(oz);
  EXPECT_NEAR((*oz - *o).norm(), 0.0, 1e-9);
}

TEST(Camera, SideViewHasXRightAndZUp) {
  Bounds b;
  b.extend(Eigen::Vector3d(0, -5, 0));
  b.extend(Eigen::Vector3d(100, 5, 30));
  const Camera c = fit_camera(View::kSide, b, 2.0);
  const auto o = c.project({50, 0, 10}, 200, 100), ex = c.project({60, 0, 10}, 200, 100),
             ez = c.project({50, 0, 20}, 200, 100), ey = c.project({50, 4, 10}, 200, 100);
  ASSERT_TRUE(o && ex && ez && ey);
  EXPECT_GT(ex->x(), o->x());
  EXPECT_LT(ez->y(), o->y());
  EXPECT_NEAR((*ey - *o).norm(), 0.0, 1e-9);
}

TEST(Camera, ChaseIsBehindAndAboveTheVehicle) {
  VehicleView v;
  v.p_W = {10, 20, 30};
  v.v_W = {0, 3, 0};  // flying north
  const Camera c = fit_camera(View::kChase, Bounds{}, 1.5, v);
  EXPECT_NEAR(c.eye.y(), 20.0 - 22.0, 1e-9);
  EXPECT_NEAR(c.eye.z(), 37.0, 1e-9);
  EXPECT_TRUE(c.project(v.p_W, 300, 200));
  // Hovering: along the heading instead (yaw 180 deg: looking -x, so the camera is at +x).
  v.v_W.setZero();
  v.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()));
  const Camera h = fit_camera(View::kChase, Bounds{}, 1.5, v);
  EXPECT_NEAR(h.eye.x(), 32.0, 1e-9);
}

TEST(Camera, ParseViewAndLayers) {
  EXPECT_EQ(parse_view("follow"), View::kFollow);
  EXPECT_FALSE(parse_view("fisheye"));
  EXPECT_EQ(*parse_layers("none,scene,vehicle"), kLayerScene | kLayerVehicle);
  EXPECT_EQ(*parse_layers("-lidar, -grid"), kLayerAll & ~kLayerLidar & ~kLayerGrid);
  EXPECT_FALSE(parse_layers("scene,bogus"));
  EXPECT_EQ(layer_names().size(), 12u);
}

TEST(Image, PngRoundTripIsExactAndAtomic) {
  const fs::path dir = fs::path(OFN_BINARY_DIR) / "test_tmp" / "render" / "png";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Image img(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x)
      img.set(x, y,
              {static_cast<std::uint8_t>(30 * x), static_cast<std::uint8_t>(50 * y), 77, 255});
  const core::Status written = write_png(dir / "a.png", img);
  ASSERT_TRUE(written) << written.what;
  EXPECT_FALSE(fs::exists(dir / "a.png.tmp"));
  const core::Result<Image> back = read_png(dir / "a.png");
  ASSERT_TRUE(back) << back.error();
  ASSERT_EQ(back->width, 7);
  EXPECT_EQ(back->rgb, img.rgb);
  const ImageDiff d = compare_images(img, *back, 0);
  EXPECT_TRUE(d.same_size);
  EXPECT_EQ(d.max_abs, 0);
  // Errors are reported, not thrown.
  const core::Status no_dir = write_png(dir / "no_such_dir" / "b.png", img);
  EXPECT_FALSE(no_dir);
  EXPECT_NE(no_dir.what.find("cannot create"), std::string::npos) << no_dir.what;
  // An existing file is replaced only when the caller says it wrote it.
  const core::Status exists = write_png(dir / "a.png", img);
  EXPECT_FALSE(exists);
  EXPECT_NE(exists.what.find("refusing to replace"), std::string::npos) << exists.what;
  const core::Status replaced =
      write_png(dir / "a.png", img, PngSpeed::kFast, core::Replace::kAllowed);
  EXPECT_TRUE(replaced) << replaced.what;
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_FALSE(e.path().filename().string().ends_with(".tmp")) << e.path();
  std::ofstream(dir / "junk.png") << "not a png";
  const core::Result<Image> junk = read_png(dir / "junk.png");
  EXPECT_FALSE(junk);
  EXPECT_EQ(junk.error(), "read_png " + (dir / "junk.png").string() + ": not a PNG file");
  const core::Status empty = write_png(dir / "c.png", Image{});
  EXPECT_FALSE(empty);
  EXPECT_EQ(empty.what, "write_png " + (dir / "c.png").string() +
                            ": image is empty or its buffer does not match its size");
}

TEST(Image, CompareCountsPixelsOverTolerance) {
  Image a(4, 1, {100, 100, 100, 255}), b = a;
  b.set(0, 0, {110, 100, 100, 255});
  b.set(1, 0, {100, 100, 180, 255});
  const ImageDiff d = compare_images(a, b, 20);
  EXPECT_DOUBLE_EQ(d.fraction_over, 0.25);
  EXPECT_EQ(d.max_abs, 80);
  EXPECT_DOUBLE_EQ(d.mean_abs, 90.0 / 12.0);
}

TEST(TextOverlay, GlyphPixelsMatchTheFontBits) {
  Image img(40, 20, {0, 0, 0, 255});
  draw_text(img, 2, 3, "H", 2, {255, 255, 255, 255});
  int lit = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x) lit += img.at(x, y).r == 255;
  int bits = 0;
  for (int c = 0; c < kGlyphW; ++c)
    for (int r = 0; r < kGlyphH; ++r) bits += (glyph_columns('H')[c] >> r) & 1;
  EXPECT_EQ(lit, bits * 4);  // scale 2: 4 pixels a bit
  // 'H' has full left and right columns: pixel (2, 3) lit, and its crossbar at row 3.
  EXPECT_EQ(img.at(2, 3).r, 255);
  EXPECT_EQ(img.at(2 + 2 * 2, 3 + 2 * 3).r, 255);
  EXPECT_EQ(img.at(2 + 2 * 2, 3).r, 0);
  // Unprintable characters draw as '?'.
  EXPECT_EQ(glyph_columns('\x01'), glyph_columns('?'));
  EXPECT_EQ(text_width_px("abc", 3), 3 * kCellW * 3);
}

TEST(TextOverlay, BlockIsClippedAtTheImageEdge) {
  Image img(20, 10, {0, 0, 0, 255});
  const int h = draw_text_block(img, {"a long line that does not fit"}, 1, {255, 255, 255, 255},
                                {50, 50, 50, 255}, 2);
  EXPECT_EQ(h, kCellH + 4);
  EXPECT_EQ(img.at(19, 3).r, 50);  // box drawn up to the edge, nothing written outside
}

}  // namespace
}  // namespace ofn::render
