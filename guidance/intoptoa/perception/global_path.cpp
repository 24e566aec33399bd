// Global path: node construction, feasibility checks, dynamic programming (thesis §5.5).
#include "guidance/intoptoa/perception/global_path.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>

namespace ofn::perception {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A cuboid grown for the feasibility checks, with its world bounding box.
struct CheckBox {
  Eigen::Vector2d c, ex, ey;
  double hx = 0, hy = 0, z_lo = 0, z_hi = 0;
  double z_top = 0;  // actual top + vertical clearance (height a node is raised to)
  bool unbounded_up = false;
  double bx0 = 0, bx1 = 0, by0 = 0, by1 = 0;  // world AABB of the footprint
};

CheckBox make_box(const Cuboid& cub, double grow_h, double grow_v, double extend_cross,
                  const Eigen::Vector2d& leg_dir, double clear_v) {
  CheckBox b;
  b.c = cub.center_W;
  b.ex = {std::cos(cub.yaw), std::sin(cub.yaw)};
  b.ey = {-b.ex.y(), b.ex.x()};
  b.hx = cub.half_size.x() + grow_h;
  b.hy = cub.half_size.y() + grow_h;
  // A cuboid that may be wider than seen grows along its axis most across the leg.
  if (extend_cross > 0.0) {
    if (std::abs(b.ex.dot(leg_dir)) < std::abs(b.ey.dot(leg_dir))) {
      b.hx += extend_cross;
    } else {
      b.hy += extend_cross;
    }
  }
  b.z_lo = cub.z_min;
  b.unbounded_up = cub.extends_up;
  b.z_hi = b.unbounded_up ? kInf : cub.z_max + grow_v;
  b.z_top = cub.z_max + clear_v;
  const double rx = std::abs(b.ex.x()) * b.hx + std::abs(b.ey.x()) * b.hy;
  const double ry = std::abs(b.ex.y()) * b.hx + std::abs(b.ey.y()) * b.hy;
  b.bx0 = b.c.x() - rx;
  b.bx1 = b.c.x() + rx;
  b.by0 = b.c.y() - ry;
  b.by1 = b.c.y() + ry;
  return b;
}

bool inside_footprint(const CheckBox& b, const Eigen::Vector3d& p) {
  const Eigen::Vector2d d = p.head<2>() - b.c;
  return std::abs(d.dot(b.ex)) < b.hx && std::abs(d.dot(b.ey)) < b.hy;
}

bool inside(const CheckBox& b, const Eigen::Vector3d& p) {
  return inside_footprint(b, p) && p.z() > b.z_lo && p.z() < b.z_hi;
}

// Slab test of the segment a-b against the open box.
bool segment_hits(const CheckBox& b, const Eigen::Vector3d& a, const Eigen::Vector3d& e) {
  if (std::max(a.x(), e.x()) <= b.bx0 || std::min(a.x(), e.x()) >= b.bx1 ||
      std::max(a.y(), e.y()) <= b.by0 || std::min(a.y(), e.y()) >= b.by1 ||
      std::max(a.z(), e.z()) <= b.z_lo || std::min(a.z(), e.z()) >= b.z_hi) {
    return false;
  }
  const Eigen::Vector2d da = a.head<2>() - b.c, de = e.head<2>() - b.c;
  const double p0[3] = {da.dot(b.ex), da.dot(b.ey), a.z()};
  const double p1[3] = {de.dot(b.ex), de.dot(b.ey), e.z()};
  const double lo[3] = {-b.hx, -b.hy, b.z_lo};
  const double hi[3] = {b.hx, b.hy, b.z_hi};
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double d = p1[k] - p0[k];
    if (std::abs(d) < 1e-12) {
      if (p0[k] <= lo[k] || p0[k] >= hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - p0[k]) / d, tb = (hi[k] - p0[k]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 >= t1) return false;
  }
  return t1 - t0 > 1e-9;
}

double edge_time(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const GlobalPathParams& p) {
  const double h = (b - a).head<2>().norm();
  const double dz = std::abs(b.z() - a.z());
  double t = h / p.speed;
  if (p.climb_rate_max > 0.0) t = std::max(t, dz / p.climb_rate_max);
  return t;
}

}  // namespace

const char* path_status_name(PathStatus s) {
  switch (s) {
    case PathStatus::kOk:
      return "ok";
    case PathStatus::kNoPath:
      return "no_path";
    case PathStatus::kBadInput:
      return "bad_input";
    case PathStatus::kAccelLimited:
      return "accel_limited";
  }
  return "?";
}

Eigen::Vector4d cubic_coefficients(double y0, double yN, double yp0, double ypN, double tf) {
  const double dy = yN - y0;
  return {y0, yp0, (3.0 * dy - (2.0 * yp0 + ypN) * tf) / (tf * tf),
          (-2.0 * dy + (yp0 + ypN) * tf) / (tf * tf * tf)};
}

double cubic_peak_accel(double dx, double dy, double speed) {
  if (!(dx > 0.0)) return kInf;
  return 6.0 * std::abs(dy) * speed * speed / (dx * dx);
}

bool segment_hits_cuboid(const Cuboid& c, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                         double grow_h, double grow_v, bool unbounded_up) {
  Cuboid cc = c;
  cc.extends_up = unbounded_up;
  const CheckBox box = make_box(cc, grow_h, grow_v, 0.0, Eigen::Vector2d::UnitX(), 0.0);
  return segment_hits(box, a_W, b_W);
}

PathGraph build_path_graph(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
                           double leg_angle, const std::vector<Cuboid>& cuboids,
                           const GlobalPathParams& p, bool accel_soft) {
  PathGraph g;
  const Eigen::Vector2d u(std::cos(leg_angle), std::sin(leg_angle));
  const Eigen::Vector2d n(-u.y(), u.x());
  auto along = [&](const Eigen::Vector3d& q) { return (q - start_W).head<2>().dot(u); };
  auto cross_of = [&](const Eigen::Vector3d& q) { return (q - start_W).head<2>().dot(n); };
  const double s_goal = along(goal_W);
  const double ch = p.clearance_horizontal, cv = p.clearance_vertical;
  const double z_floor = p.ground_height + p.min_node_height;
  auto z_nominal = [&](double s) {
    const double f = s_goal > 0.0 ? std::clamp(s / s_goal, 0.0, 1.0) : 0.0;
    return std::max(z_floor, start_W.z() + f * (goal_W.z() - start_W.z()));
  };

  // Feasibility boxes.
  std::vector<CheckBox> boxes;
  boxes.reserve(cuboids.size());
  for (const Cuboid& c : cuboids) {
    boxes.push_back(make_box(c, p.check_fraction * ch, p.check_fraction * cv,
                             c.extends_lateral ? p.lateral_extension : 0.0, u, cv));
  }

  // Step 1: nodes around and on top of every cuboid.
  std::vector<PathNode> cand;
  cand.reserve(cuboids.size() * 8);
  for (std::size_t k = 0; k < cuboids.size(); ++k) {
    const Cuboid& c = cuboids[k];
    const Eigen::Vector2d ex(std::cos(c.yaw), std::sin(c.yaw)), ey(-ex.y(), ex.x());
    const double ax = c.half_size.x() + ch, ay = c.half_size.y() + ch;
    const bool x_along = std::abs(ex.dot(u)) >= std::abs(ey.dot(u));
    auto add = [&](double lx, double ly, NodeKind kind, double z) {
      PathNode nd;
      const Eigen::Vector2d xy = c.center_W + lx * ex + ly * ey;
      nd.p_W = {xy.x(), xy.y(), z};
      nd.kind = kind;
      nd.cuboid = static_cast<int>(k);
      nd.s = along(nd.p_W);
      if (kind == NodeKind::kSide) nd.p_W.z() = z_nominal(nd.s);
      cand.push_back(nd);
    };
    if (!c.extends_lateral) {
      for (int sx : {-1, 1})
        for (int sy : {-1, 1}) add(sx * ax, sy * ay, NodeKind::kSide, 0.0);
    }
    if (!c.extends_up) {
      const double zt = c.z_max + cv;
      if (!c.extends_lateral || x_along) {
        add(-ax, 0.0, NodeKind::kTop, zt);
        add(ax, 0.0, NodeKind::kTop, zt);
      }
      if (!c.extends_lateral || !x_along) {
        add(0.0, -ay, NodeKind::kTop, zt);
        add(0.0, ay, NodeKind::kTop, zt);
      }
    }
  }
  // Only nodes strictly between the start and the goal along the leg can be on a forward path.
  std::erase_if(cand, [&](const PathNode& nd) { return !(nd.s > 1e-6 && nd.s < s_goal - 1e-6); });

  // Steps 2-3: sort by distance from the start, keep one node of every close group.
  std::stable_sort(cand.begin(), cand.end(), [&](const PathNode& a, const PathNode& b) {
    return (a.p_W - start_W).squaredNorm() < (b.p_W - start_W).squaredNorm();
  });
  std::vector<PathNode> kept;
  kept.reserve(cand.size());
  const double md2 = p.merge_distance * p.merge_distance;
  for (const PathNode& nd : cand) {
    bool close = false;
    for (const PathNode& k : kept) {
      if ((k.p_W - nd.p_W).squaredNorm() < md2) {
        close = true;
        break;
      }
    }
    if (close) {
      ++g.nodes_merged;
    } else {
      kept.push_back(nd);
    }
  }

  // Step 4: raise nodes that are inside other cuboids over them (drop if the top is unseen).
  std::vector<char> drop(kept.size(), 0);
  for (std::size_t k = 0; k < kept.size(); ++k) {
    for (int pass = 0; pass < 16; ++pass) {
      bool moved = false;
      for (const CheckBox& b : boxes) {
        if (!inside(b, kept[k].p_W)) continue;
        if (b.unbounded_up) {
          drop[k] = 1;
          break;
        }
        kept[k].p_W.z() = b.z_top;
        moved = true;
      }
      if (drop[k] || !moved) break;
    }
  }
  for (std::size_t k = 0; k < kept.size(); ++k) {
    bool still_inside = false;
    for (const CheckBox& b : boxes) still_inside = still_inside || inside(b, kept[k].p_W);
    if (drop[k] || still_inside) {
      ++g.nodes_dropped;
      continue;
    }
    g.nodes.push_back(kept[k]);
  }

  // Step 5: start, goal, and the order along the leg.
  PathNode ns, ng;
  ns.p_W = start_W;
  ns.kind = NodeKind::kStart;
  ns.s = 0.0;
  ng.p_W = goal_W;
  ng.kind = NodeKind::kGoal;
  ng.s = s_goal;
  std::stable_sort(g.nodes.begin(), g.nodes.end(),
                   [](const PathNode& a, const PathNode& b) { return a.s < b.s; });
  g.nodes.insert(g.nodes.begin(), ns);
  g.nodes.push_back(ng);
  g.start = 0;
  g.goal = static_cast<int>(g.nodes.size()) - 1;

  // A box the start or the goal lies in (the vehicle is already within the clearance) is
  // replaced, for that node's own edges, by the bare cuboid: those edges may not cross the
  // obstacle itself but may leave the clearance zone.
  std::vector<CheckBox> bare;
  bare.reserve(cuboids.size());
  for (const Cuboid& c : cuboids) {
    bare.push_back(make_box(c, 0.0, 0.0, c.extends_lateral ? p.lateral_extension : 0.0, u, cv));
  }
  std::vector<char> start_in(boxes.size()), goal_in(boxes.size());
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    start_in[b] = inside(boxes[b], start_W);
    goal_in[b] = inside(boxes[b], goal_W);
  }

  // Broad phase: each box's bounds in the leg frame (s along, y across, relative to the start),
  // box indices sorted by s_lo. A segment only needs the exact test against boxes whose s range
  // it spans and whose y and z ranges it crosses there (exact for leg-aligned boxes).
  struct LegBounds {
    double s_lo, s_hi, y_lo, y_hi, z_lo, z_hi;
  };
  std::vector<LegBounds> lb(boxes.size());
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const CheckBox& b = boxes[k];
    const Eigen::Vector2d c = b.c - start_W.head<2>();
    const double rs = std::abs(b.ex.dot(u)) * b.hx + std::abs(b.ey.dot(u)) * b.hy;
    const double ry = std::abs(b.ex.dot(n)) * b.hx + std::abs(b.ey.dot(n)) * b.hy;
    lb[k] = {c.dot(u) - rs, c.dot(u) + rs, c.dot(n) - ry, c.dot(n) + ry, b.z_lo, b.z_hi};
  }
  std::vector<int> order(boxes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return lb[static_cast<std::size_t>(a)].s_lo < lb[static_cast<std::size_t>(b)].s_lo;
  });
  std::vector<int> near_boxes;
  near_boxes.reserve(boxes.size());

  // Step 6: costs of feasible forward pairs.
  const double a_lim = p.accel_max * p.accel_margin;
  const int nn = static_cast<int>(g.nodes.size());
  g.edge_begin.assign(static_cast<std::size_t>(nn) + 1, 0);
  for (int i = 0; i < nn; ++i) {
    g.edge_begin[static_cast<std::size_t>(i)] = static_cast<int>(g.edge_to.size());
    const PathNode& a = g.nodes[static_cast<std::size_t>(i)];
    if (i == g.goal) continue;
    const double ya = cross_of(a.p_W);
    // Boxes that end ahead of this node, in s_lo order.
    near_boxes.clear();
    for (int k : order) {
      if (lb[static_cast<std::size_t>(k)].s_hi > a.s) near_boxes.push_back(k);
    }
    int last_hit = -1;
    for (int j = i + 1; j < nn; ++j) {
      const PathNode& b = g.nodes[static_cast<std::size_t>(j)];
      const double ds = b.s - a.s;
      if (!(ds > 1e-9)) continue;
      // (b) Eq. 93, laterally and vertically.
      const double yb = cross_of(b.p_W);
      const double dy = yb - ya;
      const double dz = b.p_W.z() - a.p_W.z();
      const bool too_hard = cubic_peak_accel(ds, dy, p.speed) > a_lim ||
                            (p.check_vertical_accel && cubic_peak_accel(ds, dz, p.speed) > a_lim);
      if (too_hard) {
        ++g.rejected_accel;
        if (!accel_soft) continue;
      }
      const double inv_ds = 1.0 / ds;
      // (a) line-cuboid intersection; the box that blocked the previous pair from this node is
      // tried first (neighbouring targets are usually blocked by the same cuboid).
      auto blocks = [&](int k) {
        const std::size_t kk = static_cast<std::size_t>(k);
        if ((i == g.start && start_in[kk]) || (j == g.goal && goal_in[kk])) {
          return segment_hits(bare[kk], a.p_W, b.p_W);
        }
        const LegBounds& q = lb[kk];
        const double s1 = std::max(a.s, q.s_lo), s2 = std::min(b.s, q.s_hi);
        if (!(s1 < s2)) return false;
        const double f1 = (s1 - a.s) * inv_ds, f2 = (s2 - a.s) * inv_ds;
        const double y1 = ya + f1 * dy, y2 = ya + f2 * dy;
        if (std::max(y1, y2) <= q.y_lo || std::min(y1, y2) >= q.y_hi) return false;
        const double z1 = a.p_W.z() + f1 * dz, z2 = a.p_W.z() + f2 * dz;
        if (std::max(z1, z2) <= q.z_lo || std::min(z1, z2) >= q.z_hi) return false;
        return segment_hits(boxes[kk], a.p_W, b.p_W);
      };
      bool hit = last_hit >= 0 && blocks(last_hit);
      for (std::size_t m = 0; m < near_boxes.size() && !hit; ++m) {
        const int k = near_boxes[m];
        if (lb[static_cast<std::size_t>(k)].s_lo >= b.s) break;
        if (k == last_hit) continue;
        if (blocks(k)) {
          hit = true;
          last_hit = k;
        }
      }
      if (hit) {
        ++g.rejected_intersection;
        continue;
      }
      g.edge_to.push_back(j);
      g.edge_cost.push_back((p.objective == PathObjective::kShortest ? (b.p_W - a.p_W).norm()
                                                                     : edge_time(a.p_W, b.p_W, p)) +
                            (too_hard ? p.accel_penalty : 0.0));
      g.edge_accel_violation.push_back(too_hard ? 1 : 0);
    }
  }
  g.edge_begin[static_cast<std::size_t>(nn)] = static_cast<int>(g.edge_to.size());
  return g;
}

NodeSequence solve_dp(const PathGraph& g) {
  const int nn = static_cast<int>(g.nodes.size());
  std::vector<double> f(static_cast<std::size_t>(nn), kInf);
  std::vector<int> next(static_cast<std::size_t>(nn), -1);
  f[static_cast<std::size_t>(g.goal)] = 0.0;
  // Eq. 94, backwards: f(n_k) = min over successors l of c_kl + f(n_l). Edges only point to
  // higher indices, so every successor is final when n_k is reached.
  for (int k = nn - 1; k >= 0; --k) {
    if (k == g.goal) continue;
    for (int e = g.edge_begin[static_cast<std::size_t>(k)];
         e < g.edge_begin[static_cast<std::size_t>(k) + 1]; ++e) {
      const int l = g.edge_to[static_cast<std::size_t>(e)];
      const double c = g.edge_cost[static_cast<std::size_t>(e)] + f[static_cast<std::size_t>(l)];
      if (c < f[static_cast<std::size_t>(k)]) {
        f[static_cast<std::size_t>(k)] = c;
        next[static_cast<std::size_t>(k)] = l;
      }
    }
  }
  NodeSequence out;
  if (!std::isfinite(f[static_cast<std::size_t>(g.start)])) return out;
  out.cost = f[static_cast<std::size_t>(g.start)];
  for (int k = g.start; k >= 0; k = next[static_cast<std::size_t>(k)]) {
    out.nodes.push_back(k);
    if (k == g.goal) break;
  }
  return out;
}

NodeSequence solve_dijkstra(const PathGraph& g) {
  const std::size_t nn = g.nodes.size();
  std::vector<double> dist(nn, kInf);
  std::vector<int> prev(nn, -1);
  std::vector<char> done(nn, 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
  dist[static_cast<std::size_t>(g.start)] = 0.0;
  pq.push({0.0, g.start});
  while (!pq.empty()) {
    const auto [d, k] = pq.top();
    pq.pop();
    if (done[static_cast<std::size_t>(k)]) continue;
    done[static_cast<std::size_t>(k)] = 1;
    if (k == g.goal) break;
    for (int e = g.edge_begin[static_cast<std::size_t>(k)];
         e < g.edge_begin[static_cast<std::size_t>(k) + 1]; ++e) {
      const int l = g.edge_to[static_cast<std::size_t>(e)];
      const double c = d + g.edge_cost[static_cast<std::size_t>(e)];
      if (c < dist[static_cast<std::size_t>(l)]) {
        dist[static_cast<std::size_t>(l)] = c;
        prev[static_cast<std::size_t>(l)] = k;
        pq.push({c, l});
      }
    }
  }
  NodeSequence out;
  if (!std::isfinite(dist[static_cast<std::size_t>(g.goal)])) return out;
  out.cost = dist[static_cast<std::size_t>(g.goal)];
  for (int k = g.goal; k >= 0; k = prev[static_cast<std::size_t>(k)]) out.nodes.push_back(k);
  std::reverse(out.nodes.begin(), out.nodes.end());
  return out;
}

GlobalPath plan_global_path(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
                            double leg_angle, const std::vector<Cuboid>& cuboids,
                            const GlobalPathParams& p, double t0_s) {
  GlobalPath out;
  if (!start_W.allFinite() || !goal_W.allFinite() || !std::isfinite(leg_angle) ||
      !(p.speed > 0.0) || !(p.output_spacing > 0.0)) {
    out.status = PathStatus::kBadInput;
    return out;
  }
  PathGraph g = build_path_graph(start_W, goal_W, leg_angle, cuboids, p);
  NodeSequence seq = solve_dp(g);
  bool soft = false;
  // Nothing passes Eq. 93: the least-violating path (thesis: infeasible edges get a big cost).
  if (seq.nodes.empty() && p.accel_fallback && g.rejected_accel > 0) {
    g = build_path_graph(start_W, goal_W, leg_angle, cuboids, p, true);
    seq = solve_dp(g);
    soft = true;
  }
  out.nodes = static_cast<int>(g.nodes.size());
  out.edges = static_cast<int>(g.edge_to.size());
  out.rejected_intersection = g.rejected_intersection;
  out.rejected_accel = g.rejected_accel;
  if (seq.nodes.empty()) {
    out.status = PathStatus::kNoPath;
    return out;
  }
  out.cost = seq.cost;
  if (soft) {
    for (std::size_t k = 0; k + 1 < seq.nodes.size(); ++k) {
      const int a = seq.nodes[k], b = seq.nodes[k + 1];
      for (int e = g.edge_begin[static_cast<std::size_t>(a)];
           e < g.edge_begin[static_cast<std::size_t>(a) + 1]; ++e) {
        if (g.edge_to[static_cast<std::size_t>(e)] == b) {
          out.accel_violations += g.edge_accel_violation[static_cast<std::size_t>(e)];
        }
      }
    }
  }
  out.status = out.accel_violations > 0 ? PathStatus::kAccelLimited : PathStatus::kOk;
  for (int k : seq.nodes) out.waypoints_W.push_back(g.nodes[static_cast<std::size_t>(k)].p_W);
  // Step 8: resample the polyline; time runs at `speed` horizontally, limited by the climb rate.
  double t = t0_s;
  for (std::size_t k = 0; k + 1 < out.waypoints_W.size(); ++k) {
    const Eigen::Vector3d& a = out.waypoints_W[k];
    const Eigen::Vector3d& b = out.waypoints_W[k + 1];
    const double len = (b - a).norm();
    const int pieces = std::max(1, static_cast<int>(std::ceil(len / p.output_spacing)));
    const double dt = edge_time(a, b, p);
    for (int m = 0; m < pieces; ++m) {
      const double f = static_cast<double>(m) / pieces;
      out.samples.push_back({t + f * dt, a + f * (b - a)});
    }
    t += dt;
  }
  out.samples.push_back({t, out.waypoints_W.back()});
  return out;
}

Eigen::Vector3d sample_path(const GlobalPath& path, double t_s) {
  const auto& s = path.samples;
  if (t_s <= s.front().t_s) return s.front().p_W;
  if (t_s >= s.back().t_s) return s.back().p_W;
  const auto it = std::upper_bound(s.begin(), s.end(), t_s,
                                   [](double t, const PathSample& x) { return t < x.t_s; });
  const PathSample& b = *it;
  const PathSample& a = *(it - 1);
  const double dt = b.t_s - a.t_s;
  const double f = dt > 0.0 ? (t_s - a.t_s) / dt : 0.0;
  return a.p_W + f * (b.p_W - a.p_W);
}

}  // namespace ofn::perception
