#include "scenes/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ofn::scenes::geom {

namespace {

// Normal for a segment that starts inside a solid: against the direction of travel.
Eigen::Vector3d inside_normal(const Eigen::Vector3d& d) {
  const double n = d.norm();
  return n > 0.0 ? Eigen::Vector3d(-d / n) : Eigen::Vector3d::UnitZ();
}

// Roots of a t^2 + b t + c = 0 in ascending order (numerically stable form); false if none.
bool solve_quadratic(double a, double b, double c, double& t0, double& t1) {
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0 || a == 0.0) return false;
  const double sq = std::sqrt(disc);
  const double q = -0.5 * (b + std::copysign(sq, b));
  t0 = q / a;
  t1 = q != 0.0 ? c / q : t0;
  if (t0 > t1) std::swap(t0, t1);
  return true;
}

double cross2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double point_segment_distance_2d(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                 const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  double s = l2 > 0.0 ? (p - a).dot(ab) / l2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  return (a + s * ab - p).norm();
}

}  // namespace

SegmentHit segment_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                       const Eigen::Vector3d& h) {
  SegmentHit r;
  double t_enter = -std::numeric_limits<double>::infinity();
  double t_exit = std::numeric_limits<double>::infinity();
  int axis = -1;
  double sign = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < -h[i] || o[i] > h[i]) return r;
      continue;
    }
    const double inv = 1.0 / d[i];
    double ta = (-h[i] - o[i]) * inv;
    double tb = (h[i] - o[i]) * inv;
    // The face entered first is -h if moving in +i, +h otherwise.
    const double face_sign = d[i] > 0.0 ? -1.0 : 1.0;
    if (ta > tb) std::swap(ta, tb);
    if (ta > t_enter) {
      t_enter = ta;
      axis = i;
      sign = face_sign;
    }
    t_exit = std::min(t_exit, tb);
    if (t_enter > t_exit) return r;
  }
  if (t_exit < 0.0 || t_enter > 1.0) return r;
  r.hit = true;
  if (t_enter < 0.0 || axis < 0) {
    r.t = 0.0;
    r.normal = inside_normal(d);
    return r;
  }
  r.t = t_enter;
  r.normal = Eigen::Vector3d::Zero();
  r.normal[axis] = sign;
  return r;
}

SegmentHit segment_sphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double rad) {
  SegmentHit r;
  const double c = o.squaredNorm() - rad * rad;
  if (c <= 0.0) {
    r.hit = true;
    r.t = 0.0;
    r.normal = inside_normal(d);
    return r;
  }
  double t0, t1;
  if (!solve_quadratic(d.squaredNorm(), 2.0 * o.dot(d), c, t0, t1)) return r;
  if (t0 < 0.0 || t0 > 1.0) return r;
  r.hit = true;
  r.t = t0;
  r.normal = (o + t0 * d) / rad;
  r.normal.normalize();
  return r;
}

SegmentHit segment_cylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double rad,
                            double hh) {
  SegmentHit r;
  const double r2 = rad * rad;
  if (o.x() * o.x() + o.y() * o.y() <= r2 && std::abs(o.z()) <= hh) {
    r.hit = true;
    r.t = 0.0;
    r.normal = inside_normal(d);
    return r;
  }
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  // Side surface.
  const double a = d.x() * d.x() + d.y() * d.y();
  double t0, t1;
  if (a > 0.0 && solve_quadratic(a, 2.0 * (o.x() * d.x() + o.y() * d.y()),
                                 o.x() * o.x() + o.y() * o.y() - r2, t0, t1)) {
    if (t0 >= 0.0 && t0 <= 1.0) {
      const double z = o.z() + t0 * d.z();
      if (std::abs(z) <= hh) {
        best = t0;
        n = Eigen::Vector3d(o.x() + t0 * d.x(), o.y() + t0 * d.y(), 0.0).normalized();
      }
    }
  }
  // Caps: the one facing the ray.
  if (d.z() != 0.0) {
    const double zc = d.z() > 0.0 ? -hh : hh;
    const double t = (zc - o.z()) / d.z();
    if (t >= 0.0 && t <= 1.0 && t < best) {
      const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
      if (x * x + y * y <= r2) {
        best = t;
        n = Eigen::Vector3d(0.0, 0.0, d.z() > 0.0 ? -1.0 : 1.0);
      }
    }
  }
  if (!std::isfinite(best)) return r;
  r.hit = true;
  r.t = best;
  r.normal = n;
  return r;
}

SegmentHit segment_triangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                            const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c) {
  // Möller–Trumbore.
  SegmentHit r;
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d pv = d.cross(e2);
  const double det = e1.dot(pv);
  const double scale = e1.norm() * e2.norm() * d.norm();
  if (!(std::abs(det) > 1e-14 * scale)) return r;
  const double inv = 1.0 / det;
  const Eigen::Vector3d tv = o - a;
  const double u = tv.dot(pv) * inv;
  constexpr double kEdge = 1e-12;
  if (u < -kEdge || u > 1.0 + kEdge) return r;
  const Eigen::Vector3d qv = tv.cross(e1);
  const double v = d.dot(qv) * inv;
  if (v < -kEdge || u + v > 1.0 + kEdge) return r;
  const double t = e2.dot(qv) * inv;
  if (t < 0.0 || t > 1.0) return r;
  r.hit = true;
  r.t = t;
  Eigen::Vector3d n = e1.cross(e2).normalized();
  if (n.dot(d) > 0.0) n = -n;
  r.normal = n;
  return r;
}

Eigen::Vector3d closest_on_box(const Eigen::Vector3d& q, const Eigen::Vector3d& h) {
  return q.cwiseMax(-h).cwiseMin(h);
}

Eigen::Vector3d closest_on_sphere(const Eigen::Vector3d& q, double r) {
  const double n = q.norm();
  if (n <= r) return q;
  return q * (r / n);
}

Eigen::Vector3d closest_on_cylinder(const Eigen::Vector3d& q, double r, double hh) {
  Eigen::Vector3d c = q;
  const double rho = std::hypot(q.x(), q.y());
  if (rho > r) {
    c.x() *= r / rho;
    c.y() *= r / rho;
  }
  c.z() = std::clamp(q.z(), -hh, hh);
  return c;
}

Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double distance_to_hull_2d(const Eigen::Vector2d& p, Eigen::Vector2d* pts, std::size_t n) {
  if (n == 0) return -1.0;
  // Andrew's monotone chain; the hull is written to the front of pts.
  std::sort(pts, pts + n, [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (n == 1) return (pts[0] - p).norm();
  std::array<Eigen::Vector2d, 2 * kMaxSlabPoints + 2> hull;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (k >= 2 && cross2(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = n - 1, lo = k + 1; i-- > 0;) {
    while (k >= lo && cross2(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  const std::size_t m = k - 1;  // last point repeats the first
  if (m < 3) {
    // Degenerate (a segment or a point): distance to the segment(s).
    double best = (hull[0] - p).norm();
    for (std::size_t i = 0; i + 1 < k; ++i)
      best = std::min(best, point_segment_distance_2d(p, hull[i], hull[i + 1]));
    return best;
  }
  bool inside = true;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m; ++i) {
    if (cross2(hull[i], hull[i + 1], p) < 0.0) inside = false;
    best = std::min(best, point_segment_distance_2d(p, hull[i], hull[i + 1]));
  }
  return inside ? 0.0 : best;
}

double slab_horizontal_distance(const Eigen::Vector2d& p, double z_lo, double z_hi,
                                const Eigen::Vector3d* v, std::size_t nv,
                                const std::array<int, 2>* e, std::size_t ne) {
  std::array<Eigen::Vector2d, kMaxSlabPoints> pts;
  std::size_t n = 0;
  const auto add = [&](const Eigen::Vector3d& q) {
    if (n < pts.size()) pts[n++] = q.head<2>();
  };
  for (std::size_t i = 0; i < nv; ++i)
    if (v[i].z() >= z_lo && v[i].z() <= z_hi) add(v[i]);
  for (std::size_t i = 0; i < ne; ++i) {
    const Eigen::Vector3d& a = v[e[i][0]];
    const Eigen::Vector3d& b = v[e[i][1]];
    for (const double zp : {z_lo, z_hi}) {
      if ((a.z() - zp) * (b.z() - zp) < 0.0) {
        const double s = (zp - a.z()) / (b.z() - a.z());
        add(a + s * (b - a));
      }
    }
  }
  return distance_to_hull_2d(p, pts.data(), n);
}

}  // namespace ofn::scenes::geom
