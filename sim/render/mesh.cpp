#include "sim/render/mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ofn::render {

void Mesh::append(const Mesh& other, const Eigen::Affine3f& T) {
  const auto base = static_cast<std::uint32_t>(positions.size());
  const Eigen::Matrix3f R = T.linear().inverse().transpose();
  for (std::size_t i = 0; i < other.positions.size(); ++i) {
    positions.push_back(T * other.positions[i]);
    normals.push_back((R * other.normals[i]).normalized());
  }
  // Vertex colours stay one per vertex: pad with grey whichever side has none.
  if (!other.colors.empty() || !colors.empty()) {
    const Rgba grey{200, 200, 200, 255};
    colors.resize(base, grey);
    if (!other.colors.empty())
      colors.insert(colors.end(), other.colors.begin(), other.colors.end());
    colors.resize(positions.size(), grey);
  }
  for (auto i : other.indices) indices.push_back(base + i);
}

void Mesh::bounds(Eigen::Vector3f* lo, Eigen::Vector3f* hi) const {
  *lo = Eigen::Vector3f::Constant(1e30f);
  *hi = Eigen::Vector3f::Constant(-1e30f);
  for (const auto& p : positions) {
    *lo = lo->cwiseMin(p);
    *hi = hi->cwiseMax(p);
  }
}

namespace {

// Appends a quad a-b-c-d (counter-clockwise seen from the side `n` points to) with normal n.
void add_quad(Mesh& m, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
              const Eigen::Vector3f& d, const Eigen::Vector3f& n) {
  const auto i = static_cast<std::uint32_t>(m.positions.size());
  for (const auto* p : {&a, &b, &c, &d}) {
    m.positions.push_back(*p);
    m.normals.push_back(n);
  }
  m.indices.insert(m.indices.end(), {i, i + 1, i + 2, i, i + 2, i + 3});
}

constexpr float kPi = std::numbers::pi_v<float>;

}  // namespace

Mesh make_box(const Eigen::Vector3f& h) {
  Mesh m;
  using V = Eigen::Vector3f;
  // +x, -x, +y, -y, +z, -z faces.
  add_quad(m, {h.x(), -h.y(), -h.z()}, {h.x(), h.y(), -h.z()}, {h.x(), h.y(), h.z()},
           {h.x(), -h.y(), h.z()}, V::UnitX());
  add_quad(m, {-h.x(), h.y(), -h.z()}, {-h.x(), -h.y(), -h.z()}, {-h.x(), -h.y(), h.z()},
           {-h.x(), h.y(), h.z()}, -V::UnitX());
  add_quad(m, {h.x(), h.y(), -h.z()}, {-h.x(), h.y(), -h.z()}, {-h.x(), h.y(), h.z()},
           {h.x(), h.y(), h.z()}, V::UnitY());
  add_quad(m, {-h.x(), -h.y(), -h.z()}, {h.x(), -h.y(), -h.z()}, {h.x(), -h.y(), h.z()},
           {-h.x(), -h.y(), h.z()}, -V::UnitY());
  add_quad(m, {-h.x(), -h.y(), h.z()}, {h.x(), -h.y(), h.z()}, {h.x(), h.y(), h.z()},
           {-h.x(), h.y(), h.z()}, V::UnitZ());
  add_quad(m, {-h.x(), h.y(), -h.z()}, {h.x(), h.y(), -h.z()}, {h.x(), -h.y(), -h.z()},
           {-h.x(), -h.y(), -h.z()}, -V::UnitZ());
  return m;
}

Mesh make_prism(const std::vector<Eigen::Vector2f>& outline, float z0, float z1) {
  Mesh m;
  const std::size_t n = outline.size();
  if (n < 3) return m;
  Eigen::Vector2f c = Eigen::Vector2f::Zero();
  for (const auto& p : outline) c += p;
  c /= static_cast<float>(n);
  // Sides: one flat quad per edge.
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2f a = outline[i], b = outline[(i + 1) % n];
    const Eigen::Vector2f e = b - a;
    const Eigen::Vector3f nrm = Eigen::Vector3f(e.y(), -e.x(), 0.0f).normalized();
    add_quad(m, {a.x(), a.y(), z0}, {b.x(), b.y(), z0}, {b.x(), b.y(), z1}, {a.x(), a.y(), z1},
             nrm);
  }
  // Caps: fans about the centroid.
  for (int cap = 0; cap < 2; ++cap) {
    const float z = cap ? z1 : z0;
    const Eigen::Vector3f nrm(0.0f, 0.0f, cap ? 1.0f : -1.0f);
    const auto ic = static_cast<std::uint32_t>(m.positions.size());
    m.positions.emplace_back(c.x(), c.y(), z);
    m.normals.push_back(nrm);
    for (const auto& p : outline) {
      m.positions.emplace_back(p.x(), p.y(), z);
      m.normals.push_back(nrm);
    }
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t a = ic + 1 + i, b = ic + 1 + (i + 1) % static_cast<std::uint32_t>(n);
      if (cap)
        m.indices.insert(m.indices.end(), {ic, a, b});
      else
        m.indices.insert(m.indices.end(), {ic, b, a});
    }
  }
  return m;
}

Mesh make_cylinder(float radius, float height, int segments) {
  segments = std::max(segments, 3);
  Mesh m;
  const float h = 0.5f * height;
  // Side with smooth normals: two rings.
  for (int i = 0; i <= segments; ++i) {
    const float a = 2.0f * kPi * static_cast<float>(i % segments) / static_cast<float>(segments);
    const Eigen::Vector3f n(std::cos(a), std::sin(a), 0.0f);
    m.positions.emplace_back(radius * n.x(), radius * n.y(), -h);
    m.normals.push_back(n);
    m.positions.emplace_back(radius * n.x(), radius * n.y(), h);
    m.normals.push_back(n);
  }
  for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(segments); ++i) {
    const std::uint32_t b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * i + 2, t1 = 2 * i + 3;
    m.indices.insert(m.indices.end(), {b0, b1, t1, b0, t1, t0});
  }
  // Caps.
  for (int cap = 0; cap < 2; ++cap) {
    const float z = cap ? h : -h;
    const Eigen::Vector3f nrm(0.0f, 0.0f, cap ? 1.0f : -1.0f);
    const auto ic = static_cast<std::uint32_t>(m.positions.size());
    m.positions.emplace_back(0.0f, 0.0f, z);
    m.normals.push_back(nrm);
    for (int i = 0; i < segments; ++i) {
      const float a = 2.0f * kPi * static_cast<float>(i) / static_cast<float>(segments);
      m.positions.emplace_back(radius * std::cos(a), radius * std::sin(a), z);
      m.normals.push_back(nrm);
    }
    const auto s = static_cast<std::uint32_t>(segments);
    for (std::uint32_t i = 0; i < s; ++i) {
      const std::uint32_t a = ic + 1 + i, b = ic + 1 + (i + 1) % s;
      if (cap)
        m.indices.insert(m.indices.end(), {ic, a, b});
      else
        m.indices.insert(m.indices.end(), {ic, b, a});
    }
  }
  return m;
}

Mesh make_sphere(float radius, int stacks, int slices) {
  stacks = std::max(stacks, 2);
  slices = std::max(slices, 3);
  Mesh m;
  for (int i = 0; i <= stacks; ++i) {
    const float th = kPi * static_cast<float>(i) / static_cast<float>(stacks);  // from +z
    for (int j = 0; j <= slices; ++j) {
      const float ph = 2.0f * kPi * static_cast<float>(j % slices) / static_cast<float>(slices);
      const Eigen::Vector3f n(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph),
                              std::cos(th));
      m.positions.push_back(radius * n);
      m.normals.push_back(n);
    }
  }
  const auto row = static_cast<std::uint32_t>(slices + 1);
  for (std::uint32_t i = 0; i < static_cast<std::uint32_t>(stacks); ++i) {
    for (std::uint32_t j = 0; j < static_cast<std::uint32_t>(slices); ++j) {
      const std::uint32_t a = i * row + j, b = a + row, c = b + 1, d = a + 1;
      if (i != 0) m.indices.insert(m.indices.end(), {a, b, d});
      if (i + 1 != static_cast<std::uint32_t>(stacks)) m.indices.insert(m.indices.end(), {d, b, c});
    }
  }
  return m;
}

Mesh make_height_field(const std::vector<float>& heights, int nx, int ny, float x0, float y0,
                       float dx, float dy, bool colour_by_height) {
  Mesh m;
  if (nx < 2 || ny < 2 || heights.size() != static_cast<std::size_t>(nx) * ny) return m;
  auto h = [&](int ix, int iy) {
    ix = std::clamp(ix, 0, nx - 1);
    iy = std::clamp(iy, 0, ny - 1);
    return heights[static_cast<std::size_t>(iy) * nx + ix];
  };
  const auto [mn, mx] = std::minmax_element(heights.begin(), heights.end());
  const float lo = *mn, span = std::max(*mx - *mn, 1e-3f);
  m.positions.reserve(heights.size());
  m.normals.reserve(heights.size());
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const float z = h(ix, iy);
      m.positions.emplace_back(x0 + ix * dx, y0 + iy * dy, z);
      // Central differences (one-sided at the edges).
      const float gx = (h(ix + 1, iy) - h(ix - 1, iy)) /
                       (dx * static_cast<float>(std::min(ix + 1, nx - 1) - std::max(ix - 1, 0)));
      const float gy = (h(ix, iy + 1) - h(ix, iy - 1)) /
                       (dy * static_cast<float>(std::min(iy + 1, ny - 1) - std::max(iy - 1, 0)));
      m.normals.push_back(Eigen::Vector3f(-gx, -gy, 1.0f).normalized());
      if (colour_by_height) {
        // Ramp: green lowland, ochre, grey-brown, pale high ground.
        const float u = (z - lo) / span;
        const Eigen::Vector3f c0(0.36f, 0.55f, 0.30f), c1(0.62f, 0.58f, 0.38f),
            c2(0.55f, 0.48f, 0.42f), c3(0.85f, 0.85f, 0.82f);
        Eigen::Vector3f c = u < 0.4f   ? c0 + (c1 - c0) * (u / 0.4f)
                            : u < 0.8f ? c1 + (c2 - c1) * ((u - 0.4f) / 0.4f)
                                       : c2 + (c3 - c2) * ((u - 0.8f) / 0.2f);
        m.colors.push_back({static_cast<std::uint8_t>(255.0f * c.x()),
                            static_cast<std::uint8_t>(255.0f * c.y()),
                            static_cast<std::uint8_t>(255.0f * c.z()), 255});
      }
    }
  }
  for (int iy = 0; iy + 1 < ny; ++iy) {
    for (int ix = 0; ix + 1 < nx; ++ix) {
      const auto a = static_cast<std::uint32_t>(iy * nx + ix);
      const auto b = a + 1, c = a + static_cast<std::uint32_t>(nx) + 1,
                 d = a + static_cast<std::uint32_t>(nx);
      m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
    }
  }
  return m;
}

HelicopterModel make_helicopter() {
  HelicopterModel hm;
  using A = Eigen::Affine3f;
  using V = Eigen::Vector3f;
  // Fuselage: a stretched sphere 2.0 x 0.75 x 0.95 m, raised above the c.g. a little.
  A fus = A::Identity();
  fus.translate(V(0.15f, 0.0f, 0.05f)).scale(V(1.0f, 0.375f, 0.475f));
  hm.body.append(make_sphere(1.0f, 10, 20), fus);
  // Tail boom: a cylinder along -x from the fuselage to 3.4 m behind the nose.
  A boom = A::Identity();
  boom.translate(V(-1.45f, 0.0f, 0.2f)).rotate(Eigen::AngleAxisf(kPi / 2, V::UnitY()));
  hm.body.append(make_cylinder(0.09f, 1.9f, 12), boom);
  // Vertical fin at the end of the boom.
  A fin = A::Identity();
  fin.translate(V(-2.3f, 0.0f, 0.35f));
  hm.body.append(make_box(V(0.18f, 0.02f, 0.3f)), fin);
  // Mast and skids.
  A mast = A::Identity();
  mast.translate(V(0.1f, 0.0f, 0.6f));
  hm.body.append(make_cylinder(0.05f, 0.3f, 8), mast);
  for (float side : {-1.0f, 1.0f}) {
    A skid = A::Identity();
    skid.translate(V(0.1f, 0.45f * side, -0.65f));
    hm.body.append(make_box(V(0.9f, 0.03f, 0.03f)), skid);
    for (float x : {-0.35f, 0.55f}) {
      A strut = A::Identity();
      strut.translate(V(x, 0.33f * side, -0.45f));
      hm.body.append(make_box(V(0.03f, 0.12f, 0.2f)), strut);
    }
  }
  // Main rotor disc (radius 1.55 m) and tail rotor disc in the x-z plane.
  A rotor = A::Identity();
  rotor.translate(V(0.1f, 0.0f, 0.76f));
  hm.rotor.append(make_cylinder(1.55f, 0.03f, 40), rotor);
  A tail = A::Identity();
  tail.translate(V(-2.35f, 0.06f, 0.45f)).rotate(Eigen::AngleAxisf(kPi / 2, V::UnitX()));
  hm.rotor.append(make_cylinder(0.27f, 0.02f, 16), tail);
  return hm;
}

double mesh_volume(const Mesh& m) {
  double v = 0.0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const Eigen::Vector3d a = m.positions[m.indices[t]].cast<double>();
    const Eigen::Vector3d b = m.positions[m.indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = m.positions[m.indices[t + 2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

}  // namespace ofn::render
