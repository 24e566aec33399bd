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

namespace {

// The leg from the start to the goal: its frame (s along, y across, from the start) and the
// nominal height of a side node.
struct Leg {
  Leg(const Eigen::Vector3d& start, const Eigen::Vector3d& goal, double leg_angle,
      const GlobalPathParams& p)
      : start_W(start),
        goal_W(goal),
        u(std::cos(leg_angle), std::sin(leg_angle)),
        n(-u.y(), u.x()),
        s_goal(along(goal)),
        z_floor(p.ground_height + p.min_node_height) {}
  Eigen::Vector3d start_W, goal_W;
  Eigen::Vector2d u, n;
  double s_goal;
  double z_floor;
  double along(const Eigen::Vector3d& q) const { return (q - start_W).head<2>().dot(u); }
  double cross_of(const Eigen::Vector3d& q) const { return (q - start_W).head<2>().dot(n); }
  double z_nominal(double s) const {
    const double f = s_goal > 0.0 ? std::clamp(s / s_goal, 0.0, 1.0) : 0.0;
    return std::max(z_floor, start_W.z() + f * (goal_W.z() - start_W.z()));
  }
};

// The cuboids grown by grow_h / grow_v for the checks (laterally extended ones further across
// the leg).
std::vector<CheckBox> check_boxes(const std::vector<Cuboid>& cuboids, double grow_h, double grow_v,
                                  const GlobalPathParams& p, const Leg& leg) {
  std::vector<CheckBox> boxes;
  boxes.reserve(cuboids.size());
  for (const Cuboid& c : cuboids) {
    boxes.push_back(make_box(c, grow_h, grow_v, c.extends_lateral ? p.lateral_extension : 0.0,
                             leg.u, p.clearance_vertical));
  }
  return boxes;
}

// Step 1: nodes around and on top of every cuboid, only those strictly between the start and
// the goal along the leg (only they can be on a forward path).
std::vector<PathNode> candidate_nodes(const std::vector<Cuboid>& cuboids, const Leg& leg,
                                      const GlobalPathParams& p) {
  const double ch = p.clearance_horizontal, cv = p.clearance_vertical;
  std::vector<PathNode> cand;
  cand.reserve(cuboids.size() * 8);
  for (std::size_t k = 0; k < cuboids.size(); ++k) {
    const Cuboid& c = cuboids[k];
    const Eigen::Vector2d ex(std::cos(c.yaw), std::sin(c.yaw)), ey(-ex.y(), ex.x());
    const double ax = c.half_size.x() + ch, ay = c.half_size.y() + ch;
    const bool x_along = std::abs(ex.dot(leg.u)) >= std::abs(ey.dot(leg.u));
    auto add = [&](double lx, double ly, NodeKind kind, double z) {
      PathNode nd;
      const Eigen::Vector2d xy = c.center_W + lx * ex + ly * ey;
      nd.p_W = {xy.x(), xy.y(), z};
      nd.kind = kind;
      nd.cuboid = static_cast<int>(k);
      nd.s = leg.along(nd.p_W);
      if (kind == NodeKind::kSide) nd.p_W.z() = leg.z_nominal(nd.s);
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
  const double s_goal = leg.s_goal;
  std::erase_if(cand, [&](const PathNode& nd) { return !(nd.s > 1e-6 && nd.s < s_goal - 1e-6); });
  return cand;
}

// Steps 2-3: sort by distance from the start, keep one node of every close group.
std::vector<PathNode> merge_close(std::vector<PathNode> cand, const Leg& leg,
                                  const GlobalPathParams& p, int* merged) {
  const Eigen::Vector3d& start_W = leg.start_W;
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
      ++*merged;
    } else {
      kept.push_back(nd);
    }
  }
  return kept;
}

// Step 4: raise nodes that are inside other cuboids over them (drop if the top is unseen); the
// nodes that remain go to g.nodes.
void lift_nodes(std::vector<PathNode> kept, const std::vector<CheckBox>& boxes, PathGraph* g) {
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
      ++g->nodes_dropped;
      continue;
    }
    g->nodes.push_back(kept[k]);
  }
}

// Step 5: start, goal, and the order along the leg.
void add_start_goal(const Leg& leg, PathGraph* g) {
  PathNode ns, ng;
  ns.p_W = leg.start_W;
  ns.kind = NodeKind::kStart;
  ns.s = 0.0;
  ng.p_W = leg.goal_W;
  ng.kind = NodeKind::kGoal;
  ng.s = leg.s_goal;
  std::stable_sort(g->nodes.begin(), g->nodes.end(),
                   [](const PathNode& a, const PathNode& b) { return a.s < b.s; });
  g->nodes.insert(g->nodes.begin(), ns);
  g->nodes.push_back(ng);
  g->start = 0;
  g->goal = static_cast<int>(g->nodes.size()) - 1;
}

// A box's bounds in the leg frame (s along, y across, relative to the start).
struct LegBounds {
  double s_lo, s_hi, y_lo, y_hi, z_lo, z_hi;
};

// What the edges are checked against.
struct Obstacles {
  std::vector<CheckBox> boxes;
  // A box the start or the goal lies in (the vehicle is already within the clearance) is
  // replaced, for that node's own edges, by the bare cuboid: those edges may not cross the
  // obstacle itself but may leave the clearance zone.
  std::vector<CheckBox> bare;
  std::vector<char> start_in, goal_in;
  // Broad phase: each box's bounds in the leg frame, box indices sorted by s_lo. A segment only
  // needs the exact test against boxes whose s range it spans and whose y and z ranges it
  // crosses there (exact for leg-aligned boxes).
  std::vector<LegBounds> lb;
  std::vector<int> order;
};

Obstacles make_obstacles(std::vector<CheckBox> boxes, const std::vector<Cuboid>& cuboids,
                         const Leg& leg, const GlobalPathParams& p) {
  Obstacles ob;
  ob.boxes = std::move(boxes);
  ob.bare = check_boxes(cuboids, 0.0, 0.0, p, leg);
  const std::size_t nb = ob.boxes.size();
  ob.start_in.resize(nb);
  ob.goal_in.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    ob.start_in[b] = inside(ob.boxes[b], leg.start_W);
    ob.goal_in[b] = inside(ob.boxes[b], leg.goal_W);
  }
  const Eigen::Vector2d &u = leg.u, &n = leg.n;
  ob.lb.resize(nb);
  for (std::size_t k = 0; k < nb; ++k) {
    const CheckBox& b = ob.boxes[k];
    const Eigen::Vector2d c = b.c - leg.start_W.head<2>();
    const double rs = std::abs(b.ex.dot(u)) * b.hx + std::abs(b.ey.dot(u)) * b.hy;
    const double ry = std::abs(b.ex.dot(n)) * b.hx + std::abs(b.ey.dot(n)) * b.hy;
    ob.lb[k] = {c.dot(u) - rs, c.dot(u) + rs, c.dot(n) - ry, c.dot(n) + ry, b.z_lo, b.z_hi};
  }
  ob.order.resize(nb);
  std::iota(ob.order.begin(), ob.order.end(), 0);
  std::stable_sort(ob.order.begin(), ob.order.end(), [&](int a, int b) {
    return ob.lb[static_cast<std::size_t>(a)].s_lo < ob.lb[static_cast<std::size_t>(b)].s_lo;
  });
  return ob;
}

// A candidate edge a -> b, with its lateral and vertical rise in the leg frame.
struct Segment {
  const PathNode& a;
  const PathNode& b;
  bool from_start, to_goal;
  double ya, dy, dz, inv_ds;
};

// (a) Line-cuboid intersection of the segment with box k.
bool blocks(const Obstacles& ob, const Segment& sg, int k) {
  const PathNode &a = sg.a, &b = sg.b;
  const std::size_t kk = static_cast<std::size_t>(k);
  if ((sg.from_start && ob.start_in[kk]) || (sg.to_goal && ob.goal_in[kk])) {
    return segment_hits(ob.bare[kk], a.p_W, b.p_W);
  }
  const LegBounds& q = ob.lb[kk];
  const double s1 = std::max(a.s, q.s_lo), s2 = std::min(b.s, q.s_hi);
  if (!(s1 < s2)) return false;
  const double f1 = (s1 - a.s) * sg.inv_ds, f2 = (s2 - a.s) * sg.inv_ds;
  const double y1 = sg.ya + f1 * sg.dy, y2 = sg.ya + f2 * sg.dy;
  if (std::max(y1, y2) <= q.y_lo || std::min(y1, y2) >= q.y_hi) return false;
  const double z1 = a.p_W.z() + f1 * sg.dz, z2 = a.p_W.z() + f2 * sg.dz;
  if (std::max(z1, z2) <= q.z_lo || std::min(z1, z2) >= q.z_hi) return false;
  return segment_hits(ob.boxes[kk], a.p_W, b.p_W);
}

// Whether any of `near_boxes` (in s_lo order) blocks the segment; the box that blocked the
// previous pair from this node (`*last_hit`) is tried first (neighbouring targets are usually
// blocked by the same cuboid).
bool blocked(const Obstacles& ob, const Segment& sg, const std::vector<int>& near_boxes,
             int* last_hit) {
  bool hit = *last_hit >= 0 && blocks(ob, sg, *last_hit);
  for (std::size_t m = 0; m < near_boxes.size() && !hit; ++m) {
    const int k = near_boxes[m];
    if (ob.lb[static_cast<std::size_t>(k)].s_lo >= sg.b.s) break;
    if (k == *last_hit) continue;
    if (blocks(ob, sg, k)) {
      hit = true;
      *last_hit = k;
    }
  }
  return hit;
}

// Step 6: costs of feasible forward pairs.
void add_edges(const Obstacles& ob, const Leg& leg, const GlobalPathParams& p, bool accel_soft,
               PathGraph* g) {
  std::vector<int> near_boxes;
  near_boxes.reserve(ob.boxes.size());
  const double a_lim = p.accel_max * p.accel_margin;
  const int nn = static_cast<int>(g->nodes.size());
  g->edge_begin.assign(static_cast<std::size_t>(nn) + 1, 0);
  for (int i = 0; i < nn; ++i) {
    g->edge_begin[static_cast<std::size_t>(i)] = static_cast<int>(g->edge_to.size());
    const PathNode& a = g->nodes[static_cast<std::size_t>(i)];
    if (i == g->goal) continue;
    const double ya = leg.cross_of(a.p_W);
    // Boxes that end ahead of this node, in s_lo order.
    near_boxes.clear();
    for (int k : ob.order) {
      if (ob.lb[static_cast<std::size_t>(k)].s_hi > a.s) near_boxes.push_back(k);
    }
    int last_hit = -1;
    for (int j = i + 1; j < nn; ++j) {
      const PathNode& b = g->nodes[static_cast<std::size_t>(j)];
      const double ds = b.s - a.s;
      if (!(ds > 1e-9)) continue;
      // (b) Eq. 93, laterally and vertically.
      const double yb = leg.cross_of(b.p_W);
      const double dy = yb - ya;
      const double dz = b.p_W.z() - a.p_W.z();
      const bool too_hard = cubic_peak_accel(ds, dy, p.speed) > a_lim ||
                            (p.check_vertical_accel && cubic_peak_accel(ds, dz, p.speed) > a_lim);
      if (too_hard) {
        ++g->rejected_accel;
        if (!accel_soft) continue;
      }
      const Segment sg{a, b, i == g->start, j == g->goal, ya, dy, dz, 1.0 / ds};
      if (blocked(ob, sg, near_boxes, &last_hit)) {
        ++g->rejected_intersection;
        continue;
      }
      g->edge_to.push_back(j);
      g->edge_cost.push_back((p.objective == PathObjective::kShortest
                                  ? (b.p_W - a.p_W).norm()
                                  : edge_time(a.p_W, b.p_W, p)) +
                             (too_hard ? p.accel_penalty : 0.0));
      g->edge_accel_violation.push_back(too_hard ? 1 : 0);
    }
  }
  g->edge_begin[static_cast<std::size_t>(nn)] = static_cast<int>(g->edge_to.size());
}

}  // namespace

PathGraph build_path_graph(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
                           double leg_angle, const std::vector<Cuboid>& cuboids,
                           const GlobalPathParams& p, bool accel_soft) {
  PathGraph g;
  const Leg leg(start_W, goal_W, leg_angle, p);
  // Feasibility boxes.
  std::vector<CheckBox> boxes = check_boxes(cuboids, p.check_fraction * p.clearance_horizontal,
                                            p.check_fraction * p.clearance_vertical, p, leg);
  std::vector<PathNode> kept =
      merge_close(candidate_nodes(cuboids, leg, p), leg, p, &g.nodes_merged);
  lift_nodes(std::move(kept), boxes, &g);
  add_start_goal(leg, &g);
  const Obstacles ob = make_obstacles(std::move(boxes), cuboids, leg, p);
  add_edges(ob, leg, p, accel_soft, &g);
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
