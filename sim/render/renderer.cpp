#include "sim/render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "sim/render/gl_api.h"
#include "sim/render/text_overlay.h"

namespace ofn::render {
namespace {

// Meshes: directional sun plus hemisphere ambient; optional vertex colours; optional metric grid
// lines drawn in the fragment shader (for the ground plane).
constexpr const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in vec4 a_col;
uniform mat4 u_vp;
uniform mat4 u_model;
uniform mat3 u_nrm_mat;
out vec3 v_nrm;
out vec3 v_world;
out vec4 v_col;
void main() {
  vec4 w = u_model * vec4(a_pos, 1.0);
  v_world = w.xyz;
  v_nrm = u_nrm_mat * a_nrm;
  v_col = a_col;
  gl_Position = u_vp * w;
}
)";

constexpr const char* kMeshFs = R"(#version 330 core
in vec3 v_nrm;
in vec3 v_world;
in vec4 v_col;
uniform vec4 u_color;
uniform int u_use_vcol;
uniform vec3 u_light;
uniform float u_grid;
out vec4 o_color;
void main() {
  vec3 n = normalize(v_nrm);
  if (!gl_FrontFacing) n = -n;
  vec4 base = (u_use_vcol != 0) ? v_col : u_color;
  float diff = max(dot(n, u_light), 0.0);
  float hemi = 0.5 + 0.5 * n.z;
  vec3 c = base.rgb * (0.30 + 0.15 * hemi + 0.60 * diff);
  if (u_grid > 0.0) {
    vec2 g = v_world.xy / u_grid;
    vec2 d = abs(fract(g - 0.5) - 0.5) / max(fwidth(g), vec2(1e-6));
    float line = clamp(min(d.x, d.y), 0.0, 1.0);
    c = mix(c * 0.78, c, line);
  }
  o_color = vec4(min(c, vec3(1.0)), base.a);
}
)";

// Lines: each segment becomes a screen-aligned quad of u_width pixels, clipped against the near
// plane before the perspective divide so that segments passing behind the camera stay right.
constexpr const char* kLineVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in float a_s;
uniform mat4 u_vp;
out float v_s;
void main() {
  v_s = a_s;
  gl_Position = u_vp * vec4(a_pos, 1.0);
}
)";

constexpr const char* kLineGs = R"(#version 330 core
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
in float v_s[];
out float g_s;
uniform vec2 u_viewport;
uniform float u_width;
void main() {
  vec4 p0 = gl_in[0].gl_Position;
  vec4 p1 = gl_in[1].gl_Position;
  float s0 = v_s[0];
  float s1 = v_s[1];
  float d0 = p0.z + p0.w;
  float d1 = p1.z + p1.w;
  if (d0 < 0.0 && d1 < 0.0) return;
  if (d0 < 0.0) {
    float t = d0 / (d0 - d1);
    p0 = mix(p0, p1, t);
    s0 = mix(s0, s1, t);
  } else if (d1 < 0.0) {
    float t = d0 / (d0 - d1);
    p1 = mix(p0, p1, t);
    s1 = mix(s0, s1, t);
  }
  p0.w = max(p0.w, 1e-6);
  p1.w = max(p1.w, 1e-6);
  vec2 a = p0.xy / p0.w;
  vec2 b = p1.xy / p1.w;
  vec2 dir = (b - a) * u_viewport;
  float len = length(dir);
  dir = (len > 1e-6) ? dir / len : vec2(1.0, 0.0);
  vec2 off_n = vec2(-dir.y, dir.x) * u_width / u_viewport;
  vec2 off_t = dir * 0.5 * u_width / u_viewport;
  gl_Position = vec4((a - off_t + off_n) * p0.w, p0.z, p0.w); g_s = s0; EmitVertex();
  gl_Position = vec4((a - off_t - off_n) * p0.w, p0.z, p0.w); g_s = s0; EmitVertex();
  gl_Position = vec4((b + off_t + off_n) * p1.w, p1.z, p1.w); g_s = s1; EmitVertex();
  gl_Position = vec4((b + off_t - off_n) * p1.w, p1.z, p1.w); g_s = s1; EmitVertex();
  EndPrimitive();
}
)";

constexpr const char* kLineFs = R"(#version 330 core
in float g_s;
uniform vec4 u_color;
uniform float u_dash;
out vec4 o_color;
void main() {
  if (u_dash > 0.0 && fract(g_s / u_dash) > 0.55) discard;
  o_color = u_color;
}
)";

constexpr const char* kPointVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec4 a_col;
uniform mat4 u_vp;
uniform float u_size;
out vec4 v_col;
void main() {
  v_col = a_col;
  gl_Position = u_vp * vec4(a_pos, 1.0);
  gl_PointSize = u_size;
}
)";

constexpr const char* kPointFs = R"(#version 330 core
in vec4 v_col;
out vec4 o_color;
void main() {
  if (length(gl_PointCoord - vec2(0.5)) > 0.5) discard;
  o_color = v_col;
}
)";

// The compiled shader, or what failed: the compiler's log.
core::Result<GLuint> compile(GLenum type, const char* src) {
  GLuint s = gl::fns().glCreateShader(type);
  gl::fns().glShaderSource(s, 1, &src, nullptr);
  gl::fns().glCompileShader(s);
  GLint ok = 0;
  gl::fns().glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char buf[2048];
    GLsizei n = 0;
    gl::fns().glGetShaderInfoLog(s, sizeof(buf), &n, buf);
    gl::fns().glDeleteShader(s);
    return core::failure(std::string(buf, static_cast<std::size_t>(n)));
  }
  return s;
}

// The linked program, or what failed ("shader compilation failed: LOG", "shader link failed: LOG").
core::Result<GLuint> link(const char* vs, const char* gs, const char* fs) {
  auto not_compiled = [](const core::Result<GLuint>& shader) {
    return core::failure("shader compilation failed: " + shader.error());
  };
  const core::Result<GLuint> vertex = compile(GL_VERTEX_SHADER, vs);
  if (!vertex) return not_compiled(vertex);
  const GLuint v = *vertex;
  GLuint g = 0;
  if (gs) {
    const core::Result<GLuint> geometry = compile(GL_GEOMETRY_SHADER, gs);
    if (!geometry) {
      gl::fns().glDeleteShader(v);
      return not_compiled(geometry);
    }
    g = *geometry;
  }
  const core::Result<GLuint> fragment = compile(GL_FRAGMENT_SHADER, fs);
  if (!fragment) {
    gl::fns().glDeleteShader(v);
    if (g) gl::fns().glDeleteShader(g);
    return not_compiled(fragment);
  }
  const GLuint f = *fragment;
  GLuint p = gl::fns().glCreateProgram();
  gl::fns().glAttachShader(p, v);
  if (g) gl::fns().glAttachShader(p, g);
  gl::fns().glAttachShader(p, f);
  gl::fns().glLinkProgram(p);
  gl::fns().glDeleteShader(v);
  if (g) gl::fns().glDeleteShader(g);
  gl::fns().glDeleteShader(f);
  GLint ok = 0;
  gl::fns().glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char buf[2048];
    GLsizei n = 0;
    gl::fns().glGetProgramInfoLog(p, sizeof(buf), &n, buf);
    gl::fns().glDeleteProgram(p);
    return core::failure("shader link failed: " + std::string(buf, static_cast<std::size_t>(n)));
  }
  return p;
}

const char* gl_error_name(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default:
      return "GL error";
  }
}

// Vertex layout of meshes in GPU buffers.
struct MeshVertex {
  float p[3];
  float n[3];
  std::uint8_t c[4];
};

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei count = 0;
  bool vcol = false;
};

bool mesh_consistent(const Mesh& m) {
  if (m.positions.empty() || m.indices.empty() || m.indices.size() % 3 != 0) return false;
  if (m.normals.size() != m.positions.size()) return false;
  if (!m.colors.empty() && m.colors.size() != m.positions.size()) return false;
  for (auto i : m.indices)
    if (i >= m.positions.size()) return false;
  return true;
}

void fill_vertices(const Mesh& m, std::vector<MeshVertex>* out) {
  out->resize(m.positions.size());
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    MeshVertex& v = (*out)[i];
    std::memcpy(v.p, m.positions[i].data(), sizeof(v.p));
    std::memcpy(v.n, m.normals[i].data(), sizeof(v.n));
    const Rgba c = m.colors.empty() ? Rgba{255, 255, 255, 255} : m.colors[i];
    v.c[0] = c.r;
    v.c[1] = c.g;
    v.c[2] = c.b;
    v.c[3] = c.a;
  }
}

void set_mesh_attribs() {
  gl::fns().glEnableVertexAttribArray(0);
  gl::fns().glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex), nullptr);
  gl::fns().glEnableVertexAttribArray(1);
  gl::fns().glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                                  reinterpret_cast<void*>(offsetof(MeshVertex, n)));
  gl::fns().glEnableVertexAttribArray(2);
  gl::fns().glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(MeshVertex),
                                  reinterpret_cast<void*>(offsetof(MeshVertex, c)));
}

GpuMesh upload(const Mesh& m, std::vector<MeshVertex>* scratch) {
  GpuMesh g;
  fill_vertices(m, scratch);
  gl::fns().glGenVertexArrays(1, &g.vao);
  gl::fns().glBindVertexArray(g.vao);
  gl::fns().glGenBuffers(1, &g.vbo);
  gl::fns().glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  gl::fns().glBufferData(GL_ARRAY_BUFFER,
                         static_cast<GLsizeiptr>(scratch->size() * sizeof(MeshVertex)),
                         scratch->data(), GL_STATIC_DRAW);
  gl::fns().glGenBuffers(1, &g.ebo);
  gl::fns().glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
  gl::fns().glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                         static_cast<GLsizeiptr>(m.indices.size() * sizeof(std::uint32_t)),
                         m.indices.data(), GL_STATIC_DRAW);
  set_mesh_attribs();
  gl::fns().glBindVertexArray(0);
  g.count = static_cast<GLsizei>(m.indices.size());
  g.vcol = !m.colors.empty();
  return g;
}

void free_mesh(GpuMesh& g) {
  if (g.vao) gl::fns().glDeleteVertexArrays(1, &g.vao);
  if (g.vbo) gl::fns().glDeleteBuffers(1, &g.vbo);
  if (g.ebo) gl::fns().glDeleteBuffers(1, &g.ebo);
  g = GpuMesh{};
}

Eigen::Vector4f to_vec4(Rgba c) {
  return Eigen::Vector4f(c.r / 255.0f, c.g / 255.0f, c.b / 255.0f, c.a / 255.0f);
}

}  // namespace

struct Renderer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> color_buffer;  // OSMesa's default framebuffer (RGBA)
  int samples = 0;
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0;
  GLuint mesh_prog = 0, line_prog = 0, point_prog = 0;
  // Uniform locations.
  GLint m_vp = -1, m_model = -1, m_nrm = -1, m_color = -1, m_vcol = -1, m_light = -1, m_grid = -1;
  GLint l_vp = -1, l_viewport = -1, l_width = -1, l_color = -1, l_dash = -1;
  GLint p_vp = -1, p_size = -1;
  std::vector<GpuMesh> meshes;  // by MeshId
  GpuMesh heli_body, heli_rotor, ground_quad;
  // Per-frame streaming buffers.
  GLuint line_vao = 0, line_vbo = 0, point_vao = 0, point_vbo = 0;
  GLuint surf_vao = 0, surf_vbo = 0, surf_ebo = 0;
  std::vector<MeshVertex> scratch;
  std::vector<float> line_data;
  struct PointVertex {
    float p[3];
    std::uint8_t c[4];
  };
  std::vector<PointVertex> point_data;
  std::vector<std::uint8_t> readback;

  // The steps of Renderer::render, in order.
  void begin_frame(const Frame& frame, const Eigen::Matrix4f& vp, int w, int h) const;
  void draw_mesh(const GpuMesh& g, const Eigen::Matrix4f& model, Rgba color, float grid,
                 RenderStats* stats) const;
  void draw_opaque(const Frame& frame, const Eigen::Matrix4f* heli_model, RenderStats* stats) const;
  void draw_lines(const Frame& frame, const Eigen::Matrix4f& vp, int w, int h, RenderStats* stats);
  void draw_points(const Frame& frame, const Eigen::Matrix4f& vp, RenderStats* stats);
  void draw_translucent(const Frame& frame, const Eigen::Matrix4f* heli_model, RenderStats* stats);
  GLenum read_back(int w, int h);
  bool make_current(int w, int h) {
    return gl::fns().OSMesaMakeCurrent(ctx, color_buffer.data(), GL_UNSIGNED_BYTE, w, h) == GL_TRUE;
  }

  ~Impl() {
    if (!ctx) return;
    for (auto& m : meshes) free_mesh(m);
    free_mesh(heli_body);
    free_mesh(heli_rotor);
    free_mesh(ground_quad);
    GLuint bufs[] = {line_vbo, point_vbo, surf_vbo, surf_ebo};
    gl::fns().glDeleteBuffers(4, bufs);
    GLuint vaos[] = {line_vao, point_vao, surf_vao};
    gl::fns().glDeleteVertexArrays(3, vaos);
    if (msaa_fbo) gl::fns().glDeleteFramebuffers(1, &msaa_fbo);
    GLuint rbs[] = {msaa_color, msaa_depth};
    gl::fns().glDeleteRenderbuffers(2, rbs);
    if (mesh_prog) gl::fns().glDeleteProgram(mesh_prog);
    if (line_prog) gl::fns().glDeleteProgram(line_prog);
    if (point_prog) gl::fns().glDeleteProgram(point_prog);
    gl::fns().OSMesaDestroyContext(ctx);
  }
};

Renderer::Renderer(int w, int h) : width_(w), height_(h), impl_(std::make_unique<Impl>()) {}

Renderer::~Renderer() {
  if (impl_ && impl_->ctx) impl_->make_current(width_, height_);
}

core::Result<std::unique_ptr<Renderer>> Renderer::create(int width, int height, int msaa_samples) {
  auto fail = [](const std::string& m) { return core::failure("renderer: " + m); };
  if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide)
    return fail("image size " + std::to_string(width) + "x" + std::to_string(height) +
                " out of range (1.." + std::to_string(kMaxImageSide) + " each side)");
  if (msaa_samples < 0 || msaa_samples > 16)
    return fail("msaa_samples " + std::to_string(msaa_samples) + " out of range (0..16)");
  if (const core::Status loaded = gl::load(); !loaded) return fail(loaded.what);
  std::unique_ptr<Renderer> r(new Renderer(width, height));
  Impl& I = *r->impl_;
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  I.ctx = gl::fns().OSMesaCreateContextAttribs(attribs, nullptr);
  if (!I.ctx)
    return fail(
        "OSMesaCreateContextAttribs failed (no GL 3.3 core profile from libOSMesa; is Mesa's "
        "libosmesa6 installed?)");
  I.color_buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
  if (!I.make_current(width, height)) return fail("OSMesaMakeCurrent failed");
  const auto* renderer_str = reinterpret_cast<const char*>(gl::fns().glGetString(GL_RENDERER));
  const auto* version_str = reinterpret_cast<const char*>(gl::fns().glGetString(GL_VERSION));
  if (!renderer_str || !version_str) return fail("glGetString returned NULL");
  r->gl_info_ = std::string(renderer_str) + "; " + version_str;

  const core::Result<GLuint> mesh_prog = link(kMeshVs, nullptr, kMeshFs);
  if (!mesh_prog) return fail("mesh " + mesh_prog.error());
  I.mesh_prog = *mesh_prog;
  const core::Result<GLuint> line_prog = link(kLineVs, kLineGs, kLineFs);
  if (!line_prog) return fail("line " + line_prog.error());
  I.line_prog = *line_prog;
  const core::Result<GLuint> point_prog = link(kPointVs, nullptr, kPointFs);
  if (!point_prog) return fail("point " + point_prog.error());
  I.point_prog = *point_prog;
  I.m_vp = gl::fns().glGetUniformLocation(I.mesh_prog, "u_vp");
  I.m_model = gl::fns().glGetUniformLocation(I.mesh_prog, "u_model");
  I.m_nrm = gl::fns().glGetUniformLocation(I.mesh_prog, "u_nrm_mat");
  I.m_color = gl::fns().glGetUniformLocation(I.mesh_prog, "u_color");
  I.m_vcol = gl::fns().glGetUniformLocation(I.mesh_prog, "u_use_vcol");
  I.m_light = gl::fns().glGetUniformLocation(I.mesh_prog, "u_light");
  I.m_grid = gl::fns().glGetUniformLocation(I.mesh_prog, "u_grid");
  I.l_vp = gl::fns().glGetUniformLocation(I.line_prog, "u_vp");
  I.l_viewport = gl::fns().glGetUniformLocation(I.line_prog, "u_viewport");
  I.l_width = gl::fns().glGetUniformLocation(I.line_prog, "u_width");
  I.l_color = gl::fns().glGetUniformLocation(I.line_prog, "u_color");
  I.l_dash = gl::fns().glGetUniformLocation(I.line_prog, "u_dash");
  I.p_vp = gl::fns().glGetUniformLocation(I.point_prog, "u_vp");
  I.p_size = gl::fns().glGetUniformLocation(I.point_prog, "u_size");

  // Multisampled target, resolved into OSMesa's buffer after drawing.
  if (msaa_samples > 0) {
    GLint max_samples = 0;
    gl::fns().glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    I.samples = std::min(msaa_samples, static_cast<int>(max_samples));
  }
  if (I.samples > 0) {
    gl::fns().glGenFramebuffers(1, &I.msaa_fbo);
    gl::fns().glBindFramebuffer(GL_FRAMEBUFFER, I.msaa_fbo);
    gl::fns().glGenRenderbuffers(1, &I.msaa_color);
    gl::fns().glBindRenderbuffer(GL_RENDERBUFFER, I.msaa_color);
    gl::fns().glRenderbufferStorageMultisample(GL_RENDERBUFFER, I.samples, GL_RGBA8, width, height);
    gl::fns().glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                        I.msaa_color);
    gl::fns().glGenRenderbuffers(1, &I.msaa_depth);
    gl::fns().glBindRenderbuffer(GL_RENDERBUFFER, I.msaa_depth);
    gl::fns().glRenderbufferStorageMultisample(GL_RENDERBUFFER, I.samples, GL_DEPTH_COMPONENT24,
                                               width, height);
    gl::fns().glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                        I.msaa_depth);
    if (gl::fns().glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return fail("multisampled framebuffer incomplete (try msaa_samples = 0)");
    gl::fns().glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }

  // Streaming buffers.
  gl::fns().glGenVertexArrays(1, &I.line_vao);
  gl::fns().glBindVertexArray(I.line_vao);
  gl::fns().glGenBuffers(1, &I.line_vbo);
  gl::fns().glBindBuffer(GL_ARRAY_BUFFER, I.line_vbo);
  gl::fns().glEnableVertexAttribArray(0);
  gl::fns().glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
  gl::fns().glEnableVertexAttribArray(1);
  gl::fns().glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, 4 * sizeof(float),
                                  reinterpret_cast<void*>(3 * sizeof(float)));
  gl::fns().glGenVertexArrays(1, &I.point_vao);
  gl::fns().glBindVertexArray(I.point_vao);
  gl::fns().glGenBuffers(1, &I.point_vbo);
  gl::fns().glBindBuffer(GL_ARRAY_BUFFER, I.point_vbo);
  gl::fns().glEnableVertexAttribArray(0);
  gl::fns().glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Impl::PointVertex), nullptr);
  gl::fns().glEnableVertexAttribArray(1);
  gl::fns().glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Impl::PointVertex),
                                  reinterpret_cast<void*>(offsetof(Impl::PointVertex, c)));
  gl::fns().glGenVertexArrays(1, &I.surf_vao);
  gl::fns().glBindVertexArray(I.surf_vao);
  gl::fns().glGenBuffers(1, &I.surf_vbo);
  gl::fns().glBindBuffer(GL_ARRAY_BUFFER, I.surf_vbo);
  gl::fns().glGenBuffers(1, &I.surf_ebo);
  gl::fns().glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, I.surf_ebo);
  set_mesh_attribs();
  gl::fns().glBindVertexArray(0);

  // Built-in meshes: helicopter and a unit ground quad (scaled per frame).
  const HelicopterModel heli = make_helicopter();
  I.heli_body = upload(heli.body, &I.scratch);
  I.heli_rotor = upload(heli.rotor, &I.scratch);
  Mesh quad;
  quad.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  quad.normals.assign(4, Eigen::Vector3f::UnitZ());
  quad.indices = {0, 1, 2, 0, 2, 3};
  I.ground_quad = upload(quad, &I.scratch);

  const GLenum e = gl::fns().glGetError();
  if (e != GL_NO_ERROR) return fail(std::string("GL setup error ") + gl_error_name(e));
  return r;
}

MeshId Renderer::add_mesh(const Mesh& mesh) {
  if (!mesh_consistent(mesh)) return -1;
  impl_->make_current(width_, height_);
  impl_->meshes.push_back(upload(mesh, &impl_->scratch));
  return static_cast<MeshId>(impl_->meshes.size() - 1);
}

void Renderer::clear_meshes() {
  impl_->make_current(width_, height_);
  for (auto& m : impl_->meshes) free_mesh(m);
  impl_->meshes.clear();
}

namespace {

bool shown(const Frame& frame, std::uint32_t layer) {
  return (frame.layers & layer) != 0;
}

// The vehicle's model matrix (body and rotor meshes).
Eigen::Matrix4f vehicle_model(const VehicleDraw& v) {
  Eigen::Affine3d T = Eigen::Affine3d::Identity();
  T.translate(v.p_W).rotate(v.q_WB.normalized());
  T.scale(v.scale);
  return T.matrix().cast<float>();
}

// GL rows are bottom-up; the image is top-down.
void copy_rows(const std::vector<std::uint8_t>& rgba, int w, int h, Image* out) {
  if (out->width != w || out->height != h) *out = Image(w, h);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = rgba.data() + static_cast<std::size_t>(h - 1 - y) * w * 4;
    std::uint8_t* dst = out->rgb.data() + static_cast<std::size_t>(y) * w * 3;
    for (int x = 0; x < w; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
}

}  // namespace

// Clears the frame, sets the opaque state and the mesh program's per-frame uniforms.
void Renderer::Impl::begin_frame(const Frame& frame, const Eigen::Matrix4f& vp, int w,
                                 int h) const {
  const Eigen::Vector3f light = kLightDirW;
  gl::fns().glBindFramebuffer(GL_FRAMEBUFFER, samples > 0 ? msaa_fbo : 0);
  gl::fns().glViewport(0, 0, w, h);
  const Eigen::Vector4f bg = to_vec4(frame.background);
  gl::fns().glClearColor(bg.x(), bg.y(), bg.z(), 1.0f);
  gl::fns().glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl::fns().glEnable(GL_DEPTH_TEST);
  gl::fns().glDepthFunc(GL_LEQUAL);
  gl::fns().glDisable(GL_CULL_FACE);
  gl::fns().glDisable(GL_BLEND);
  gl::fns().glDepthMask(GL_TRUE);

  gl::fns().glUseProgram(mesh_prog);
  gl::fns().glUniformMatrix4fv(m_vp, 1, GL_FALSE, vp.data());
  gl::fns().glUniform3fv(m_light, 1, light.data());
}

void Renderer::Impl::draw_mesh(const GpuMesh& g, const Eigen::Matrix4f& model, Rgba color,
                               float grid, RenderStats* stats) const {
  const Eigen::Matrix3f nrm = model.block<3, 3>(0, 0).inverse().transpose();
  gl::fns().glUniformMatrix4fv(m_model, 1, GL_FALSE, model.data());
  gl::fns().glUniformMatrix3fv(m_nrm, 1, GL_FALSE, nrm.data());
  gl::fns().glUniform4fv(m_color, 1, to_vec4(color).data());
  gl::fns().glUniform1i(m_vcol, g.vcol ? 1 : 0);
  gl::fns().glUniform1f(m_grid, grid);
  gl::fns().glBindVertexArray(g.vao);
  gl::fns().glDrawElements(GL_TRIANGLES, g.count, GL_UNSIGNED_INT, nullptr);
  stats->triangles += static_cast<std::size_t>(g.count / 3);
}

// Opaque pass: ground, static meshes, vehicle body (when `heli_model` is given).
void Renderer::Impl::draw_opaque(const Frame& frame, const Eigen::Matrix4f* heli_model,
                                 RenderStats* stats) const {
  if (frame.ground && shown(frame, kLayerGround)) {
    const GroundPlane& gp = *frame.ground;
    Eigen::Matrix4f model = Eigen::Matrix4f::Identity();
    model(0, 0) = model(1, 1) = gp.half_size;
    model(0, 3) = gp.center.x();
    model(1, 3) = gp.center.y();
    model(2, 3) = gp.z;
    // Pull the ground slightly back in depth so that lines and objects on it win.
    gl::fns().glEnable(GL_POLYGON_OFFSET_FILL);
    gl::fns().glPolygonOffset(1.0f, 2.0f);
    draw_mesh(ground_quad, model, gp.color, gp.grid_m, stats);
    gl::fns().glDisable(GL_POLYGON_OFFSET_FILL);
  }
  for (const auto& d : frame.meshes)
    if (shown(frame, d.layer) && d.color.a == 255)
      draw_mesh(meshes[d.mesh], d.model, d.color, 0.0f, stats);
  if (heli_model) draw_mesh(heli_body, *heli_model, frame.vehicle->color, 0.0f, stats);
}

// Lines: all strips in one streamed buffer (x, y, z and the arc length for dashes).
void Renderer::Impl::draw_lines(const Frame& frame, const Eigen::Matrix4f& vp, int w, int h,
                                RenderStats* stats) {
  gl::fns().glUseProgram(line_prog);
  gl::fns().glUniformMatrix4fv(l_vp, 1, GL_FALSE, vp.data());
  gl::fns().glUniform2f(l_viewport, static_cast<float>(w), static_cast<float>(h));
  line_data.clear();
  for (const auto& l : frame.lines) {
    if (!shown(frame, l.layer)) continue;
    float s = 0.0f;
    for (std::size_t i = 0; i < l.points.size(); ++i) {
      if (i > 0 && !l.segments) s += (l.points[i] - l.points[i - 1]).norm();
      if (l.segments) s = (i % 2) ? (l.points[i] - l.points[i - 1]).norm() : 0.0f;
      line_data.insert(line_data.end(), {l.points[i].x(), l.points[i].y(), l.points[i].z(), s});
    }
  }
  if (line_data.empty()) return;
  gl::fns().glBindVertexArray(line_vao);
  gl::fns().glBindBuffer(GL_ARRAY_BUFFER, line_vbo);
  gl::fns().glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(line_data.size() * sizeof(float)),
                         line_data.data(), GL_STREAM_DRAW);
  GLint first = 0;
  for (const auto& l : frame.lines) {
    if (!shown(frame, l.layer)) continue;
    const auto n = static_cast<GLsizei>(l.points.size());
    if (n >= 2) {
      gl::fns().glUniform1f(l_width, l.width_px);
      gl::fns().glUniform1f(l_dash, l.dash_m);
      gl::fns().glUniform4fv(l_color, 1, to_vec4(l.color).data());
      const bool blend = l.color.a < 255;
      // Translucent lines write no depth, so an opaque line drawn along them later (the
      // flown part over the faint whole track) is not broken by depth ties.
      if (blend) {
        gl::fns().glEnable(GL_BLEND);
        gl::fns().glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        gl::fns().glDepthMask(GL_FALSE);
      }
      gl::fns().glDrawArrays(l.segments ? GL_LINES : GL_LINE_STRIP, first, n);
      if (blend) {
        gl::fns().glDisable(GL_BLEND);
        gl::fns().glDepthMask(GL_TRUE);
      }
    }
    first += n;
    stats->line_vertices += static_cast<std::size_t>(n);
  }
}

// Points: all clouds in one streamed buffer.
void Renderer::Impl::draw_points(const Frame& frame, const Eigen::Matrix4f& vp,
                                 RenderStats* stats) {
  gl::fns().glUseProgram(point_prog);
  gl::fns().glEnable(GL_PROGRAM_POINT_SIZE);
  gl::fns().glUniformMatrix4fv(p_vp, 1, GL_FALSE, vp.data());
  point_data.clear();
  for (const auto& pc : frame.points) {
    if (!shown(frame, pc.layer)) continue;
    for (std::size_t i = 0; i < pc.points.size(); ++i) {
      const Rgba c = pc.colors.size() == pc.points.size() ? pc.colors[i] : pc.color;
      point_data.push_back(
          {{pc.points[i].x(), pc.points[i].y(), pc.points[i].z()}, {c.r, c.g, c.b, c.a}});
    }
  }
  if (point_data.empty()) return;
  gl::fns().glBindVertexArray(point_vao);
  gl::fns().glBindBuffer(GL_ARRAY_BUFFER, point_vbo);
  gl::fns().glBufferData(GL_ARRAY_BUFFER,
                         static_cast<GLsizeiptr>(point_data.size() * sizeof(PointVertex)),
                         point_data.data(), GL_STREAM_DRAW);
  GLint first = 0;
  for (const auto& pc : frame.points) {
    if (!shown(frame, pc.layer)) continue;
    const auto n = static_cast<GLsizei>(pc.points.size());
    gl::fns().glUniform1f(p_size, pc.size_px);
    gl::fns().glDrawArrays(GL_POINTS, first, n);
    first += n;
    stats->points += static_cast<std::size_t>(n);
  }
}

// Translucent pass: translucent static meshes, per-frame surfaces, rotor discs; no depth writes.
void Renderer::Impl::draw_translucent(const Frame& frame, const Eigen::Matrix4f* heli_model,
                                      RenderStats* stats) {
  gl::fns().glEnable(GL_BLEND);
  gl::fns().glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  gl::fns().glDepthMask(GL_FALSE);
  gl::fns().glUseProgram(mesh_prog);
  for (const auto& d : frame.meshes)
    if (shown(frame, d.layer) && d.color.a < 255)
      draw_mesh(meshes[d.mesh], d.model, d.color, 0.0f, stats);
  for (const auto& s : frame.surfaces) {
    if (!shown(frame, s.layer) || !mesh_consistent(s.mesh)) continue;
    fill_vertices(s.mesh, &scratch);
    gl::fns().glBindVertexArray(surf_vao);
    gl::fns().glBindBuffer(GL_ARRAY_BUFFER, surf_vbo);
    gl::fns().glBufferData(GL_ARRAY_BUFFER,
                           static_cast<GLsizeiptr>(scratch.size() * sizeof(MeshVertex)),
                           scratch.data(), GL_STREAM_DRAW);
    gl::fns().glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, surf_ebo);
    gl::fns().glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                           static_cast<GLsizeiptr>(s.mesh.indices.size() * sizeof(std::uint32_t)),
                           s.mesh.indices.data(), GL_STREAM_DRAW);
    GpuMesh g;
    g.vao = surf_vao;
    g.count = static_cast<GLsizei>(s.mesh.indices.size());
    g.vcol = !s.mesh.colors.empty();
    draw_mesh(g, Eigen::Matrix4f::Identity(), s.color, 0.0f, stats);
  }
  if (heli_model) {
    Rgba rotor{60, 60, 60, 110};
    draw_mesh(heli_rotor, *heli_model, rotor, 0.0f, stats);
  }
  gl::fns().glDepthMask(GL_TRUE);
  gl::fns().glDisable(GL_BLEND);
  gl::fns().glBindVertexArray(0);
}

// Resolves the multisampled buffer and reads the pixels into `readback`; the GL error state.
GLenum Renderer::Impl::read_back(int w, int h) {
  if (samples > 0) {
    gl::fns().glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo);
    gl::fns().glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    gl::fns().glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl::fns().glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  readback.resize(static_cast<std::size_t>(w) * h * 4);
  gl::fns().glPixelStorei(GL_PACK_ALIGNMENT, 1);
  gl::fns().glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, readback.data());
  return gl::fns().glGetError();
}

core::Status Renderer::render(const Frame& frame, const Camera& camera, Image* out) {
  Impl& I = *impl_;
  auto fail = [](const std::string& m) { return core::failure("render: " + m); };
  if (!I.make_current(width_, height_)) return fail("OSMesaMakeCurrent failed");
  while (gl::fns().glGetError() != GL_NO_ERROR) {
  }
  stats_ = RenderStats{};

  const double aspect = double(width_) / double(height_);
  const Eigen::Matrix4f vp = (camera.projection(aspect) * camera.view()).cast<float>();
  I.begin_frame(frame, vp, width_, height_);
  for (const auto& d : frame.meshes)
    if (d.mesh < 0 || d.mesh >= static_cast<MeshId>(I.meshes.size()))
      return fail("mesh id " + std::to_string(d.mesh) + " was not added to this renderer");

  const bool show_vehicle = frame.vehicle && shown(frame, kLayerVehicle);
  const Eigen::Matrix4f heli_model =
      show_vehicle ? vehicle_model(*frame.vehicle) : Eigen::Matrix4f::Identity();
  const Eigen::Matrix4f* heli = show_vehicle ? &heli_model : nullptr;
  I.draw_opaque(frame, heli, &stats_);
  I.draw_lines(frame, vp, width_, height_, &stats_);
  I.draw_points(frame, vp, &stats_);
  I.draw_translucent(frame, heli, &stats_);
  const GLenum e = I.read_back(width_, height_);
  if (e != GL_NO_ERROR) return fail(std::string("GL error ") + gl_error_name(e));

  copy_rows(I.readback, width_, height_, out);
  if (shown(frame, kLayerText) && !frame.text.empty()) {
    const int scale = frame.text_scale > 0 ? frame.text_scale : std::max(1, height_ / 240);
    draw_text_block(*out, frame.text, scale, Rgba{255, 255, 255, 255}, Rgba{0, 0, 0, 150},
                    std::max(4, height_ / 90));
  }
  return {};
}

}  // namespace ofn::render
