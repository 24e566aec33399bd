// Offline time-optimal baseline: guesses, solves, the independent check (baseline_solver.h).
#include "guidance/baseline/baseline_solver.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "guidance/intoptoa/perception/global_path.h"

namespace ofn::baseline {

namespace {

using core::Dim;
using core::Range;

constexpr double kTallExtra = 1000.0;  // [m] "tall" variant: top raised by this
constexpr double kWideExtra = 1000.0;  // [m] "wide" variant: widened across the leg by this

perception::Cuboid to_cuboid(const Obstacle& o, double leg_angle, int id) {
  perception::Cuboid c;
  c.id = id;
  c.center_W = o.center_W;
  c.z_min = o.z_min;
  c.z_max = o.z_max;
  c.source = "scene";
  if (o.footprint == Obstacle::Footprint::kDisc) {
    c.half_size = Eigen::Vector2d(o.radius, o.radius);
    c.yaw = leg_angle;
  } else {
    c.half_size = o.half_size;
    c.yaw = o.yaw;
  }
  return c;
}

// The cuboid's footprint bounding rectangle in the leg frame, widened across the leg.
perception::Cuboid widened(const perception::Cuboid& c, double leg_angle) {
  Eigen::Vector2d corners[4];
  perception::footprint_corners(c, corners);
  const Eigen::Vector2d e(std::cos(leg_angle), std::sin(leg_angle)), n(-e.y(), e.x());
  double s0 = 1e300, s1 = -1e300, n0 = 1e300, n1 = -1e300;
  for (const auto& p : corners) {
    s0 = std::min(s0, p.dot(e));
    s1 = std::max(s1, p.dot(e));
    n0 = std::min(n0, p.dot(n));
    n1 = std::max(n1, p.dot(n));
  }
  perception::Cuboid w = c;
  w.yaw = leg_angle;
  w.center_W = 0.5 * (s0 + s1) * e + 0.5 * (n0 + n1) * n;
  w.half_size = Eigen::Vector2d(0.5 * (s1 - s0), 0.5 * (n1 - n0) + kWideExtra);
  return w;
}

double segment_point_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                              const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double L2 = ab.squaredNorm();
  const double t = L2 > 0.0 ? std::clamp((p - a).dot(ab) / L2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Horizontal distance from the leg segment to the obstacle's footprint (0 if they meet; a
// conservative estimate by the footprint's bounding circle).
double leg_distance(const Obstacle& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double r = o.footprint == Obstacle::Footprint::kDisc ? o.radius : o.half_size.norm();
  return std::max(0.0, segment_point_distance(a.head<2>(), b.head<2>(), o.center_W) - r);
}

double polyline_length(const std::vector<Eigen::Vector3d>& p) {
  double L = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) L += (p[i] - p[i - 1]).norm();
  return L;
}

Eigen::Vector3d polyline_at(const std::vector<Eigen::Vector3d>& p, double s) {
  for (std::size_t i = 1; i < p.size(); ++i) {
    const double d = (p[i] - p[i - 1]).norm();
    if (s <= d || i + 1 == p.size())
      return d > 0.0 ? p[i - 1] + std::clamp(s / d, 0.0, 1.0) * (p[i] - p[i - 1]) : p[i];
    s -= d;
  }
  return p.back();
}

std::string fmt(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

BaselineSettings::BaselineSettings() {
  solver.tol = 1e-8;
  solver.acceptable_tol = 1e-6;
  solver.acceptable_iter = 10;
  solver.constr_viol_tol = 1e-6;
  solver.max_iter = 600;
  solver.mu_strategy = "adaptive";
  solver.mu_init = 0.1;
  solver.bound_push = 0.01;
}

BaselineSettings parse_baseline_settings(core::Section& s) {
  BaselineSettings b;
  Limits& L = b.limits;
  L.speed_horizontal = s.number("speed_horizontal", L.speed_horizontal, Dim::kSpeed,
                                Range::positive(), "horizontal speed limit [m/s] (10 ft/s)");
  L.speed_vertical = s.number("speed_vertical", L.speed_vertical, Dim::kSpeed, Range::positive(),
                              "vertical speed limit [m/s] (5 ft/s)");
  L.accel = s.number("accel", L.accel, Dim::kAccel, Range::positive(),
                     "limit on the norm of the acceleration [m/s^2] (1.64 ft/s^2)");
  ProblemSettings& P = b.problem;
  P.spline.order =
      static_cast<int>(s.integer("spline_order", P.spline.order, 3, 8, "B-spline order k"));
  P.spline.smoothness = static_cast<int>(
      s.integer("spline_smoothness", P.spline.smoothness, 1, 7, "smoothness s (C^(s-1))"));
  P.spline.intervals = static_cast<int>(
      s.integer("spline_intervals", P.spline.intervals, 4, 2000, "intervals l per leg"));
  if (!s.schema_mode() && P.spline.smoothness >= P.spline.order)
    s.fail("spline_smoothness", "expected smoothness < spline_order");
  P.limit_subdivisions = static_cast<int>(
      s.integer("limit_subdivisions", P.limit_subdivisions, 1, 16, "limit points per interval"));
  P.clearance_points = static_cast<int>(
      s.integer("clearance_points", P.clearance_points, 1, 64, "clearance points per interval"));
  P.clearance_margin = s.number("clearance_margin", P.clearance_margin, Dim::kLength,
                                Range::non_negative(), "added to both clearances in the rows [m]");
  P.sharpness = s.number("sharpness", P.sharpness, Dim::kNone, Range::closed(1.0, 1e4),
                         "k of the log-sum-exp smooth maximum");
  P.min_height = s.number("min_height", P.min_height, Dim::kLength, Range::any(),
                          "lower bound of every z coefficient [m]");
  b.solver.tol = s.number("tol", b.solver.tol, Dim::kNone, Range::positive(), "Ipopt tol");
  b.solver.max_iter =
      static_cast<int>(s.integer("max_iter", b.solver.max_iter, 1, 100000, "Ipopt max_iter"));
  b.solver.mu_strategy =
      s.choice("mu_strategy", b.solver.mu_strategy, {"monotone", "adaptive"}, "Ipopt mu_strategy");
  b.check.step = s.number("check_step", b.check.step, Dim::kTime, Range::positive(),
                          "sampling step of the independent check [s]");
  b.check.clearance_tolerance =
      s.number("check_clearance_tolerance", b.check.clearance_tolerance, Dim::kLength,
               Range::non_negative(), "clearance box entry allowed by the check [m]");
  b.check.limit_tolerance =
      s.number("check_limit_tolerance", b.check.limit_tolerance, Dim::kFraction,
               Range::non_negative(), "relative limit excess allowed by the check");
  b.corridor = s.number("corridor", b.corridor, Dim::kLength, Range::positive(),
                        "obstacles within this of a leg are modelled [m]");
  b.max_combination_obstacles =
      static_cast<int>(s.integer("max_combination_obstacles", b.max_combination_obstacles, 0, 6,
                                 "tall/wide guess combinations up to this many obstacles"));
  if (const core::ConfigNode* g = s.raw("guesses",
                                        "only these guesses (straight, path_shortest, "
                                        "path_fastest, around, over, mixed_TW, ...)")) {
    const auto bad = [&] { s.fail("guesses", "expected a list of guess names"); };
    if (g->is_scalar()) {
      b.guesses.push_back(g->text());
    } else if (g->is_sequence()) {
      for (const auto& it : g->items()) {
        if (!it.is_scalar()) bad();
        b.guesses.push_back(it.text());
      }
    } else if (!g->is_null()) {
      bad();
    }
  }
  b.active_set_measure =
      s.number("active_set_measure", b.active_set_measure, Dim::kNone, Range::non_negative(),
               "clearance rows of pairs below this measure (1 = the box); 0: every row");
  b.active_set_min_rows = static_cast<int>(
      s.integer("active_set_min_rows", b.active_set_min_rows, 0, 100000000,
                "legs with fewer clearance rows than this are solved with every row"));
  b.active_set_rounds = static_cast<int>(s.integer("active_set_rounds", b.active_set_rounds, 1, 100,
                                                   "active-set solves before all rows"));
  b.active_set_resolve_below =
      s.number("active_set_resolve_below", b.active_set_resolve_below, Dim::kNone,
               Range::non_negative(), "repeat a round only if a left-out pair is below this");
  b.active_set_warm_mu =
      s.number("active_set_warm_mu", b.active_set_warm_mu, Dim::kNone, Range::non_negative(),
               "repeated rounds start from the last solution with this mu_init; 0: from the guess");
  b.active_set_mumps_pivtol = s.number(
      "active_set_mumps_pivtol", b.active_set_mumps_pivtol, Dim::kNone, Range::closed(0.0, 1.0),
      "MUMPS pivot tolerance of the solves over the active set (Ipopt's default 1e-6)");
  b.output_step = s.number("output_step", b.output_step, Dim::kTime, Range::positive(),
                           "sampling step of trajectory.csv [s]");
  s.finish();
  return b;
}

double BaselineTrajectory::duration() const {
  double T = 0.0;
  for (const auto& l : legs) T += l.duration;
  return T;
}

TrajState BaselineTrajectory::sample(double t) const {
  TrajState s;
  if (legs.empty()) return s;
  t = std::max(t, 0.0);
  std::size_t i = 0;
  while (i + 1 < legs.size() && t > legs[i].duration) {
    t -= legs[i].duration;
    ++i;
  }
  const LegTrajectory& l = legs[i];
  const intoptoa::BSpline basis(l.spec);
  const double T = l.duration;
  const double tau = std::clamp(t / T, 0.0, 1.0);
  const std::vector<double>* c[3] = {&l.cx, &l.cy, &l.cz};
  for (int a = 0; a < 3; ++a) {
    s.p[a] = basis.eval(c[a]->data(), tau, 0);
    s.v[a] = basis.eval(c[a]->data(), tau, 1) / T;
    s.a[a] = basis.eval(c[a]->data(), tau, 2) / (T * T);
  }
  s.leg = static_cast<int>(i);
  return s;
}

std::vector<Obstacle> obstacles_from_scene(const scenes::SceneDesc& scene,
                                           const scenes::SceneWorld& world) {
  std::vector<Obstacle> out;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const scenes::SceneObject& so = scene.objects[i];
    if (so.class_index >= 0 && so.class_index < static_cast<int>(scene.ground_class.size()) &&
        scene.ground_class[so.class_index])
      continue;
    Obstacle o;
    o.name = so.name;
    const Eigen::Matrix3d Rm = so.q_W.toRotationMatrix();
    const bool upright = std::abs(Rm(2, 2) - 1.0) < 1e-9;
    const double ground = world.ground_height(so.p_W.x(), so.p_W.y());
    if (so.shape == scenes::ShapeKind::kBox && upright) {
      o.center_W = so.p_W.head<2>();
      o.half_size = so.half_extents.head<2>();
      o.yaw = std::atan2(Rm(1, 0), Rm(0, 0));
      o.z_min = so.p_W.z() - so.half_extents.z();
      o.z_max = so.p_W.z() + so.half_extents.z();
    } else if ((so.shape == scenes::ShapeKind::kCylinder && upright) ||
               so.shape == scenes::ShapeKind::kSphere) {
      o.footprint = Obstacle::Footprint::kDisc;
      o.center_W = so.p_W.head<2>();
      o.radius = so.radius;
      const double hh = so.shape == scenes::ShapeKind::kSphere ? so.radius : so.half_height;
      o.z_min = so.p_W.z() - hh;
      o.z_max = so.p_W.z() + hh;
    } else {
      const scenes::BodyBounds bb = world.body_bounds(static_cast<int>(i));
      o.center_W = 0.5 * (bb.min_W + bb.max_W).head<2>();
      o.half_size = 0.5 * (bb.max_W - bb.min_W).head<2>();
      o.z_min = bb.min_W.z();
      o.z_max = bb.max_W.z();
    }
    o.grounded = o.z_min <= ground + 1e-6;
    out.push_back(o);
  }
  return out;
}

std::vector<Guess> make_guesses(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
                                const std::vector<Obstacle>& obstacles,
                                const BaselineSettings& settings, double ground_height) {
  std::vector<Guess> out;
  const auto add = [&](std::string name, std::vector<Eigen::Vector3d> path) {
    if (path.size() < 2) return;
    for (const Guess& g : out) {
      if (g.path_W.size() != path.size()) continue;
      bool same = true;
      for (std::size_t i = 0; i < path.size() && same; ++i)
        same = (g.path_W[i] - path[i]).norm() < 1e-6;
      if (same) return;
    }
    out.push_back({std::move(name), std::move(path)});
  };
  // The straight line, unless it runs through an obstacle (then Ipopt spends its iterations
  // getting out of the solid; the global paths below cover that case).
  const auto hits = [&](const Obstacle& o) {
    const int n = std::max(2, static_cast<int>(std::ceil((goal_W - start_W).norm() / 0.25)));
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector3d p = start_W + (goal_W - start_W) * (static_cast<double>(i) / n);
      if (p.z() >= o.z_min && p.z() <= o.z_max && footprint_distance(o, p.head<2>(), nullptr) < 0)
        return true;
    }
    return false;
  };
  if (std::none_of(obstacles.begin(), obstacles.end(), hits)) add("straight", {start_W, goal_W});
  if (obstacles.empty()) return out;

  const Eigen::Vector3d d = goal_W - start_W;
  const double leg_angle = std::atan2(d.y(), d.x());
  perception::GlobalPathParams gp;
  gp.clearance_horizontal =
      settings.limits.clearance_horizontal + settings.problem.clearance_margin;
  gp.clearance_vertical = settings.limits.clearance_vertical + settings.problem.clearance_margin;
  gp.speed = settings.limits.speed_horizontal;
  gp.climb_rate_max = settings.limits.speed_vertical;
  gp.accel_max = settings.limits.accel;
  gp.ground_height = ground_height;
  gp.min_node_height = std::max(2.0, settings.problem.min_height);
  std::vector<perception::Cuboid> base;
  for (std::size_t i = 0; i < obstacles.size(); ++i)
    base.push_back(to_cuboid(obstacles[i], leg_angle, static_cast<int>(i)));
  const auto plan = [&](const std::vector<perception::Cuboid>& cs, perception::PathObjective obj) {
    perception::GlobalPathParams p = gp;
    p.objective = obj;
    const perception::GlobalPath path =
        perception::plan_global_path(start_W, goal_W, leg_angle, cs, p);
    if (path.status == perception::PathStatus::kOk ||
        path.status == perception::PathStatus::kAccelLimited)
      return path.waypoints_W;
    return std::vector<Eigen::Vector3d>{};
  };
  add("path_shortest", plan(base, perception::PathObjective::kShortest));
  add("path_fastest", plan(base, perception::PathObjective::kFastest));
  const auto variant = [&](unsigned mask_tall, unsigned mask_wide) {
    std::vector<perception::Cuboid> cs = base;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      if (mask_tall >> i & 1u) cs[i].z_max += kTallExtra;
      if (mask_wide >> i & 1u) cs[i] = widened(cs[i], leg_angle);
    }
    return cs;
  };
  const unsigned all = obstacles.size() >= 31 ? ~0u : (1u << obstacles.size()) - 1u;
  add("around", plan(variant(all, 0), perception::PathObjective::kShortest));
  add("over", plan(variant(0, all), perception::PathObjective::kFastest));
  const int n = static_cast<int>(obstacles.size());
  if (n >= 2 && n <= settings.max_combination_obstacles) {
    for (unsigned m = 1; m + 1 < (1u << n); ++m) {
      std::string name = "mixed_";
      for (int i = 0; i < n; ++i) name += (m >> i & 1u) ? 'T' : 'W';
      add(name, plan(variant(m, all & ~m), perception::PathObjective::kFastest));
    }
  }
  return out;
}

std::vector<double> guess_variables(const BaselineProblem& prob,
                                    const std::vector<Eigen::Vector3d>& path_W) {
  const Limits& L = prob.limits();
  const double len = polyline_length(path_W);
  const double T0 = len / L.speed_horizontal + L.speed_horizontal / L.accel;
  const int p = prob.num_coefficients();
  const int ns = 4 * p;
  std::vector<double> t(ns), y[3];
  for (int a = 0; a < 3; ++a) y[a].resize(ns);
  for (int j = 0; j < ns; ++j) {
    const double tau = static_cast<double>(j) / (ns - 1);
    t[j] = tau;
    const double s = len * (tau - std::sin(2 * std::numbers::pi * tau) / (2 * std::numbers::pi));
    const Eigen::Vector3d q = polyline_at(path_W, s);
    for (int a = 0; a < 3; ++a) y[a][j] = q[a];
  }
  std::vector<double> c[3];
  for (int a = 0; a < 3; ++a) c[a] = intoptoa::fit_bspline(prob.basis(), t, y[a], 1e-6);
  for (double& z : c[2]) z = std::max(z, prob.settings().min_height + 0.1);
  return prob.pack(c[0], c[1], c[2], T0);
}

namespace {

// One guess's solve over the active set of clearance rows (BaselineSettings::active_set_*): the
// rows of the (obstacle, point) pairs below the measure at the guess; after each solve the
// pairs that came below it at its end are added and the problem is solved again, until no
// left-out pair is below active_set_resolve_below. Every left-out row then holds with a margin,
// so the point satisfies the full problem's KKT conditions. A repeated round starts from the
// previous round's solution with the barrier parameter at active_set_warm_mu (`warm`; most of
// its rows are already satisfied there); if that solve fails, or without `warm`, it starts from
// the guess. A cold restart from the guess with more rows ran into max_iter at 0.3 s an
// iteration on a 40-tree forest (Ipopt's Hessian regularisation reached 1e13 and MUMPS's fronts
// went dense), and a warm start with the default barrier parameter (0.1) stalled. Statistics go
// to `at`; the caller checks x against `full` (every row).
intoptoa::SolveResult solve_active_set(const BaselineProblem& full, intoptoa::IpoptSolver& cold,
                                       intoptoa::IpoptSolver* warm, const std::vector<double>& x0,
                                       const BaselineSettings& settings, Attempt& at) {
  at.iterations = 0;
  at.cpu_s = 0.0;
  at.rounds = 0;
  at.warm_failed = 0;
  const auto account = [&](const intoptoa::SolveResult& r, int rows) {
    at.iterations += r.iterations;
    at.cpu_s += r.cpu_time_s;
    ++at.rounds;
    at.clearance_rows = rows;
  };
  const int nobs = static_cast<int>(full.obstacles().size());
  const int npts = full.num_clearance_points();
  if (!(settings.active_set_measure > 0.0) ||
      full.num_clearance_rows() < settings.active_set_min_rows) {
    intoptoa::SolveResult r = cold.solve(full, x0);
    account(r, full.num_clearance_rows());
    return r;
  }
  std::vector<std::uint8_t> active(static_cast<std::size_t>(nobs) * npts, 0);
  // Marks the left-out pairs below the measure at x; returns how many, and in *lowest the lowest
  // measure among them.
  const auto mark = [&](const std::vector<double>& x, double* lowest) {
    int added = 0;
    *lowest = std::numeric_limits<double>::infinity();
    const std::vector<Eigen::Vector3d> pts = full.clearance_points_W(x.data());
    for (int o = 0; o < nobs; ++o)
      for (int i = 0; i < npts; ++i) {
        std::uint8_t& a = active[static_cast<std::size_t>(o) * npts + i];
        if (a) continue;
        const double m = full.point_measure(o, pts[i]);
        if (m < settings.active_set_measure) {
          a = 1;
          ++added;
          *lowest = std::min(*lowest, m);
        }
      }
    return added;
  };
  // One round: warm from the previous round's solution if it was usable, else (or if the warm
  // solve fails) from the guess.
  intoptoa::SolveResult r;
  const auto solve_round = [&](const BaselineProblem& prob) {
    if (warm && r.usable()) {
      const std::vector<double> from = r.x;
      r = warm->solve(prob, from);
      account(r, prob.num_clearance_rows());
      if (r.usable()) return;
      ++at.warm_failed;  // reported in the attempt; the round is solved from the guess
    }
    r = cold.solve(prob, x0);
    account(r, prob.num_clearance_rows());
  };
  double lowest = 0.0;
  mark(x0, &lowest);
  for (int round = 0; round < settings.active_set_rounds; ++round) {
    const BaselineProblem prob(full.start(), full.goal(), full.obstacles(), full.limits(),
                               full.settings(), &active);
    solve_round(prob);
    if (r.x.empty() || mark(r.x, &lowest) == 0) return r;
    // A left-out row that is violated is always added and solved again.
    if (r.usable() &&
        lowest >= std::max(settings.active_set_resolve_below, full.clearance_threshold()))
      return r;
  }
  // Not settled in the rounds: every row.
  solve_round(full);
  return r;
}

}  // namespace

BaselineResult solve_baseline(const scenes::SceneDesc& scene, const BaselineSettings& settings) {
  BaselineResult res;
  if (!scene.benchmark) {
    res.message = "the scene has no benchmark section (start, goal)";
    return res;
  }
  const scenes::BenchmarkMission& m = *scene.benchmark;
  Limits limits = settings.limits;
  limits.clearance_horizontal = m.clearance_horizontal;
  limits.clearance_vertical = m.clearance_vertical;
  const scenes::SceneWorld world(scene);
  const std::vector<Obstacle> all = obstacles_from_scene(scene, world);
  res.obstacles = all;
  intoptoa::IpoptSolver solver(settings.solver);
  // The solvers of the legs over the active set, per pass: [0] from the guess (the pass's
  // options), [1] the repeated rounds (mu_init active_set_warm_mu, mumps_pivtol
  // active_set_mumps_pivtol). Made when first needed.
  std::unique_ptr<intoptoa::IpoptSolver> as_solver[2][2];
  std::unique_ptr<intoptoa::IpoptSolver> fallback;  // monotone mu, made when first needed
  std::vector<Eigen::Vector3d> points{m.start_W};
  for (const auto& w : m.waypoints()) points.push_back(w);
  res.ok = true;
  for (std::size_t leg = 0; leg + 1 < points.size(); ++leg) {
    const Eigen::Vector3d a = points[leg], b = points[leg + 1];
    std::vector<Obstacle> obs;
    const double reach = settings.corridor + limits.clearance_horizontal;
    for (const Obstacle& o : all)
      if (leg_distance(o, a, b) <= reach) obs.push_back(o);
    const BaselineProblem prob(a, b, obs, limits, settings.problem);
    const bool uses_active_set = settings.active_set_measure > 0.0 &&
                                 prob.num_clearance_rows() >= settings.active_set_min_rows;
    const double ground = world.ground_height(a.x(), a.y());
    const std::vector<Guess> guesses = make_guesses(a, b, obs, settings, ground);
    int best = -1;
    // Ipopt's path on this non-convex problem turns on the last bits of its derivatives (a
    // 1e-7 m change of the clearance margin moves case 6 between two local optima, and a
    // rounding-level change of the limit rows' derivatives made case 1's return leg fail under
    // the adaptive barrier update). A leg that no guess solves is solved again from every
    // guess under the monotone update (pass 1); legs that pass 0 solves are unchanged.
    for (int pass = 0; pass < 2 && best < 0; ++pass) {
      if (pass == 1 && settings.solver.mu_strategy != "adaptive") break;
      if (pass == 1 && !fallback) {
        intoptoa::SolverOptions o = settings.solver;
        o.mu_strategy = "monotone";
        fallback = std::make_unique<intoptoa::IpoptSolver>(o);
      }
      intoptoa::IpoptSolver& with = pass == 0 ? solver : *fallback;
      const std::string suffix = pass == 0 ? "" : "/monotone";
      for (const Guess& g : guesses) {
        if (!settings.guesses.empty() && std::find(settings.guesses.begin(), settings.guesses.end(),
                                                   g.name) == settings.guesses.end())
          continue;
        Attempt at;
        at.leg = static_cast<int>(leg);
        at.guess = g.name + suffix;
        const std::vector<double> x0 = guess_variables(prob, g.path_W);
        intoptoa::IpoptSolver* cold = &with;
        intoptoa::IpoptSolver* warm = nullptr;
        if (uses_active_set) {
          auto& ss = as_solver[pass];
          if (!ss[0]) {
            intoptoa::SolverOptions o = with.options();
            ss[0] = std::make_unique<intoptoa::IpoptSolver>(o);
            o.extra.emplace_back("mumps_pivtol", fmt(settings.active_set_mumps_pivtol));
            o.mu_init = settings.active_set_warm_mu;
            if (settings.active_set_warm_mu > 0.0)
              ss[1] = std::make_unique<intoptoa::IpoptSolver>(o);
          }
          cold = ss[0].get();
          warm = ss[1].get();
        }
        const intoptoa::SolveResult r = solve_active_set(prob, *cold, warm, x0, settings, at);
        at.status = intoptoa::to_string(r.status);
        res.cpu_s += at.cpu_s;
        if (!r.x.empty()) {
          at.time_s = r.x[prob.t_index()];
          at.violation = prob.max_violation(r.x.data());
        } else {
          at.violation = std::numeric_limits<double>::infinity();
        }
        at.feasible = r.usable() && at.violation <= std::max(settings.solver.constr_viol_tol, 1e-6);
        res.attempts.push_back(at);
        if (at.feasible) {
          const int idx = static_cast<int>(res.attempts.size()) - 1;
          if (best < 0 || at.time_s < res.attempts[best].time_s - 1e-9) {
            best = idx;
            LegTrajectory lt;
            lt.spec = settings.problem.spline;
            const int p = prob.num_coefficients();
            lt.cx.assign(r.x.begin(), r.x.begin() + p);
            lt.cy.assign(r.x.begin() + p, r.x.begin() + 2 * p);
            lt.cz.assign(r.x.begin() + 2 * p, r.x.begin() + 3 * p);
            lt.duration = r.x[prob.t_index()];
            if (res.trajectory.legs.size() > leg)
              res.trajectory.legs[leg] = lt;
            else
              res.trajectory.legs.push_back(lt);
          }
        }
      }
    }
    if (best < 0) {
      res.ok = false;
      res.message = "leg " + std::to_string(leg) + ": no guess gave a feasible solve";
      return res;
    }
    res.attempts[best].kept = true;
    res.leg_guess.push_back(res.attempts[best].guess);
  }
  res.time_s = res.trajectory.duration();
  res.check = check_trajectory(world, res.trajectory, m.start_W, m.waypoints().back(), limits,
                               settings.check);
  return res;
}

CheckReport check_trajectory(const scenes::SceneWorld& world, const BaselineTrajectory& traj,
                             const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W,
                             const Limits& limits, const CheckOptions& opt) {
  CheckReport c;
  const double T = traj.duration();
  if (traj.legs.empty() || !(T > 0.0)) {
    c.failures.push_back("empty trajectory");
    return c;
  }
  const long n = static_cast<long>(std::ceil(T / opt.step - 1e-9));
  const double Rt = limits.clearance_horizontal - opt.clearance_tolerance;
  const double Vt = limits.clearance_vertical - opt.clearance_tolerance;
  c.min_distance = std::numeric_limits<double>::infinity();
  for (long i = 0; i <= n; ++i) {
    const double t = std::min(i * opt.step, T);
    const TrajState s = traj.sample(t);
    c.max_speed_horizontal = std::max(c.max_speed_horizontal, s.v.head<2>().norm());
    c.max_speed_vertical = std::max(c.max_speed_vertical, std::abs(s.v.z()));
    c.max_accel = std::max(c.max_accel, s.a.norm());
    if (world.inside_clearance_box(s.p, limits.clearance_horizontal, limits.clearance_vertical)) {
      c.time_in_box_s += opt.step;
      if (world.inside_clearance_box(s.p, Rt, Vt)) c.time_in_tolerance_box_s += opt.step;
    }
    if (i % 10 == 0 || i == n) {
      const scenes::Clearance cl = world.clearance(s.p, 1000.0);
      if (cl.found) c.min_distance = std::min(c.min_distance, cl.distance);
    }
    ++c.samples;
  }
  c.endpoint_error = (traj.sample(0).p - start_W).norm() + (traj.sample(T).p - goal_W).norm();
  const double tol = 1.0 + opt.limit_tolerance;
  if (c.max_speed_horizontal > limits.speed_horizontal * tol)
    c.failures.push_back("horizontal speed " + fmt(c.max_speed_horizontal) + " m/s > " +
                         fmt(limits.speed_horizontal));
  if (c.max_speed_vertical > limits.speed_vertical * tol)
    c.failures.push_back("vertical speed " + fmt(c.max_speed_vertical) + " m/s > " +
                         fmt(limits.speed_vertical));
  if (c.max_accel > limits.accel * tol)
    c.failures.push_back("acceleration " + fmt(c.max_accel) + " m/s^2 > " + fmt(limits.accel));
  if (c.time_in_tolerance_box_s > 0.0)
    c.failures.push_back("inside the clearance box (less " + fmt(opt.clearance_tolerance) +
                         " m) for " + fmt(c.time_in_tolerance_box_s) + " s");
  const TrajState s0 = traj.sample(0), s1 = traj.sample(T);
  if (c.endpoint_error > 1e-6 || s0.v.norm() > 1e-6 || s1.v.norm() > 1e-6)
    c.failures.push_back("not rest to rest from the start to the goal");
  c.passed = c.failures.empty();
  return c;
}

std::string trajectory_csv(const BaselineTrajectory& traj, double step) {
  std::string out =
      "t_s,leg,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,speed_horizontal_mps,"
      "accel_mps2\n";
  const double T = traj.duration();
  const long n = static_cast<long>(std::ceil(T / step - 1e-9));
  for (long i = 0; i <= n; ++i) {
    const double t = std::min(i * step, T);
    const TrajState s = traj.sample(t);
    out += fmt(t) + "," + std::to_string(s.leg);
    for (const Eigen::Vector3d* v : {&s.p, &s.v, &s.a})
      for (int a = 0; a < 3; ++a) out += "," + fmt((*v)[a]);
    out += "," + fmt(s.v.head<2>().norm()) + "," + fmt(s.a.norm()) + "\n";
  }
  return out;
}

}  // namespace ofn::baseline
