// Off-screen OpenGL renderer on OSMesa (GL 3.3 core profile; on Debian's Mesa this is llvmpipe,
// software, no display and no GPU needed). Draws a Frame seen by a Camera into an Image.
//
// One Renderer owns one OSMesa context and makes it current on the calling thread for each call;
// use a Renderer from one thread at a time.
#pragma once

#include <memory>
#include <string>

#include "core/error.h"
#include "sim/render/camera.h"
#include "sim/render/frame.h"
#include "sim/render/image.h"
#include "sim/render/mesh.h"

namespace ofn::render {

/// Largest image side accepted [px].
inline constexpr int kMaxImageSide = 8192;

/// Direction towards the sun in the world frame (unit; from the south-west, high): faces seen by
/// the iso view are lit. A surface with unit normal n is shaded by
/// 0.30 + 0.15 * (0.5 + 0.5 * n.z) + 0.60 * max(n . kLightDirW, 0).
inline const Eigen::Vector3f kLightDirW = Eigen::Vector3f(-0.35f, -0.55f, 0.76f).normalized();

/// Statistics of the last render call.
struct RenderStats {
  std::size_t triangles = 0;
  std::size_t line_vertices = 0;
  std::size_t points = 0;
};

class Renderer {
 public:
  /// Creates a renderer for `width` x `height` images (1..kMaxImageSide) with `msaa_samples`
  /// multisampling (0 = none; 4 is smooth and about 1.3x slower on llvmpipe). Fails
  /// ("renderer: ...") if the size is out of range, or the OSMesa context, shaders or
  /// framebuffer cannot be made.
  static core::Result<std::unique_ptr<Renderer>> create(int width, int height,
                                                        int msaa_samples = 4);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  /// The GL_RENDERER and GL_VERSION strings of the context (e.g. "llvmpipe (LLVM 15...)").
  const std::string& gl_info() const { return gl_info_; }

  /// Uploads a static mesh and returns its id (valid until clear_meshes). An empty mesh or one
  /// whose normals, colours or indices do not match its positions gives -1.
  MeshId add_mesh(const Mesh& mesh);
  /// Frees every mesh added with add_mesh (the built-in vehicle model stays).
  void clear_meshes();

  /// Draws `frame` as seen by `camera` into `out` (width x height RGB). Text is drawn into the
  /// image after the GL pass. Fails ("render: ...") on a GL error or a bad mesh id.
  core::Status render(const Frame& frame, const Camera& camera, Image* out);

  const RenderStats& last_stats() const { return stats_; }

 private:
  struct Impl;
  Renderer(int w, int h);
  int width_ = 0;
  int height_ = 0;
  std::string gl_info_;
  RenderStats stats_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ofn::render
