// run_study_file: reads a study scenario (docs/studies.md), runs it, writes result.json and CSVs.
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/config.h"
#include "core/output_dir.h"
#include "guidance/studies/reference.h"
#include "guidance/studies/runner.h"
#include "guidance/studies/studies.h"
#include "guidance/studies/terrain.h"

namespace ofn::studies {
namespace {

using core::Dim;
using core::Range;
using core::Section;
using nlohmann::json;

constexpr double kG = 9.80665;

Limits parse_limits(Section& s, Limits d) {
  const auto am = s.numbers("accel_max", {d.accel_max[0], d.accel_max[1], d.accel_max[2]},
                            Dim::kAccel, Range::positive(), 3, 3,
                            "Eq. 75 semi-axes of the acceleration ellipsoid (a_x, a_y, a_z)");
  d.accel_max = {am[0], am[1], am[2]};
  d.u_max = s.number("u_max", d.u_max, Dim::kSpeed, Range::non_negative(), "u in [0, u_max]");
  d.v_min = s.number("v_min", d.v_min, Dim::kSpeed, Range::any(), "lateral speed bound");
  d.v_max = s.number("v_max", d.v_max, Dim::kSpeed, Range::any(), "lateral speed bound");
  d.w_min = s.number("w_min", d.w_min, Dim::kSpeed, Range::any(), "descent bound (w < 0 down)");
  d.w_max = s.number("w_max", d.w_max, Dim::kSpeed, Range::positive(), "climb-rate limit w_U");
  d.speed_max = s.number("speed_max", d.speed_max, Dim::kSpeed, Range::non_negative(),
                         "total speed bound V_tU (0: none)");
  d.lag_tau = s.number("lag_tau", d.lag_tau, Dim::kTime, Range::non_negative(),
                       "Eq. 71 acceleration time constant");
  d.limit_command_accel = s.boolean("limit_command_accel", d.limit_command_accel,
                                    "also bound a_c = a + tau da/dt by Eq. 75");
  s.finish();
  return d;
}

Discretisation parse_disc(Section& s, Discretisation d) {
  const std::string tr =
      s.choice("transcription", to_string(d.transcription), {"phases", "thesis_basis"},
               "phases: free-duration phases joined in p, v (acceleration may jump); "
               "thesis_basis: one C^(s-1) B-spline per segment");
  d.transcription = tr == "phases" ? Transcription::kPhases : Transcription::kThesisBasis;
  d.spline.order = static_cast<int>(s.integer("spline_order", d.spline.order, 5, 12, "k"));
  d.spline.smoothness =
      static_cast<int>(s.integer("spline_smoothness", d.spline.smoothness, 0, 11, "s"));
  d.spline.intervals =
      static_cast<int>(s.integer("spline_intervals", d.spline.intervals, 1, 200, "l"));
  d.nodes = static_cast<int>(s.integer("nodes", d.nodes, 2, 2000, "collocation nodes"));
  if (d.spline.smoothness >= d.spline.order) s.fail("spline_smoothness", "< spline_order");
  d.phases = static_cast<int>(s.integer("phases", d.phases, 0, 40,
                                        "phases per segment (0: 3, or 9 with a lagged command)"));
  d.phase_spline.order =
      static_cast<int>(s.integer("phase_spline_order", d.phase_spline.order, 5, 12, "k"));
  d.phase_spline.smoothness =
      static_cast<int>(s.integer("phase_spline_smoothness", d.phase_spline.smoothness, 0, 11, "s"));
  d.phase_spline.intervals = static_cast<int>(
      s.integer("phase_spline_intervals", d.phase_spline.intervals, 0, 200, "l (0: auto)"));
  if (d.phase_spline.smoothness >= d.phase_spline.order)
    s.fail("phase_spline_smoothness", "< phase_spline_order");
  d.phase_nodes = static_cast<int>(
      s.integer("phase_nodes", d.phase_nodes, 0, 2000, "nodes per phase (0: 40 / phases)"));
  if (d.phase_nodes == 1) s.fail("phase_nodes", "0 (auto) or >= 2");
  d.phase_t_min = s.number("phase_t_min", d.phase_t_min, Dim::kTime, Range::positive(),
                           "lower bound of a phase's duration");
  s.finish();
  return d;
}

intoptoa::SolverOptions parse_solver(Section& s) {
  intoptoa::SolverOptions o = chapter3_solver_options();
  o.tol = s.number("tol", o.tol, Dim::kNone, Range::positive(), "Ipopt tol");
  o.acceptable_tol =
      s.number("acceptable_tol", o.acceptable_tol, Dim::kNone, Range::positive(),
               "Ipopt acceptable_tol (with acceptable_iter; the violation stays constr_viol_tol)");
  o.acceptable_iter = static_cast<int>(
      s.integer("acceptable_iter", o.acceptable_iter, 0, 1000, "Ipopt acceptable_iter"));
  o.max_iter = static_cast<int>(s.integer("max_iter", o.max_iter, 1, 100000, "Ipopt max_iter"));
  o.mu_strategy = s.choice("mu_strategy", "adaptive", {"monotone", "adaptive"}, "Ipopt");
  o.console = s.boolean("console", false, "debugging: Ipopt prints its iterations");
  o.print_level = static_cast<int>(s.integer("print_level", 0, 0, 12, "Ipopt print_level"));
  o.derivative_test = s.choice("derivative_test", "none", {"none", "first-order", "second-order"},
                               "debugging: Ipopt's derivative checker");
  s.finish();
  return o;
}

struct Common {
  Limits lim;
  Discretisation disc;
  intoptoa::SolverOptions opt;
};

Common parse_common(Section& root) {
  Common c;
  Section l = root.section("limits", "path limits (Eq. 75-76)");
  c.lim = parse_limits(l, Limits{});
  Section d = root.section("discretisation", "B-spline and collocation");
  c.disc = parse_disc(d, Discretisation{});
  Section o = root.section("solver", "Ipopt options");
  c.opt = parse_solver(o);
  return c;
}

// Writes `file` atomically and lists it in its folder's manifest as the studies' (an earlier
// study run's file of that name is replaced; a file ofnsim did not write is not).
void write_output(const std::filesystem::path& file, std::string_view data) {
  core::OutputDir::open(file.parent_path(), "studies", core::OutputDir::Foreign::kAllow)
      .write(file.filename().string(), data);
}

void write_csv(const std::filesystem::path& file, const Solution& s) {
  std::ostringstream o;
  o.precision(9);
  o << "t_s,x_m,y_m,z_m,u_mps,v_mps,w_mps,ax_mps2,ay_mps2,az_mps2\n";
  for (const auto& r : s.samples) {
    for (int i = 0; i < 10; ++i) o << r[i] << (i == 9 ? '\n' : ',');
  }
  write_output(file, o.str());
}

// Solve times are the machine's: null when timing is off (byte-identical result.json).
bool g_record_timing = true;
json timing_ms(double cpu_s) {
  return g_record_timing ? json(1e3 * cpu_s) : json();
}

json solution_json(const Solution& s) {
  return {{"ok", s.ok},
          {"status", s.status},
          {"iterations", s.iterations},
          {"attempts", s.attempts},
          {"t_f_s", s.t_f},
          {"phase_t_s", s.phase_t},
          {"constraint_violation", s.max_violation},
          {"nodes", s.nodes},
          {"hull_points", s.hull_points},
          {"variables", s.variables},
          {"solve_ms", timing_ms(s.cpu_s)},
          {"x0_m", s.samples.empty() ? 0.0 : s.samples.front()[1]}};
}

// One row of a convergence table: a transcription at one resolution against a reference.
json check_row(const Solution& s, const Discretisation& d, const Limits& lim, double ref) {
  json r = {{"transcription", to_string(d.transcription)},
            {"ok", s.ok},
            {"status", s.status},
            {"t_f_s", s.t_f},
            {"error", s.t_f / ref - 1.0},
            {"nodes", s.nodes},
            {"hull_points", s.hull_points},
            {"variables", s.variables},
            {"iterations", s.iterations},
            {"attempts", s.attempts},
            {"solve_ms", timing_ms(s.cpu_s)}};
  if (d.transcription == Transcription::kThesisBasis) {
    r["intervals"] = d.spline.intervals;
  } else {
    r["phases"] = phases_per_segment(d, lim);
    r["intervals"] = phase_spline(d, lim).intervals;
  }
  return r;
}

void put_thesis(Section& s, json& j) {
  if (auto t = s.number_opt("thesis_t_f", Dim::kTime, Range::positive(), "the thesis's t_f")) {
    j["thesis_t_f_s"] = *t;
  }
  const std::string note = s.string("note", "", "free text for the report");
  if (!note.empty()) j["note"] = note;
}

FreeStart parse_start(Section& s) {
  FreeStart f;
  f.x_min = s.number("x_min", -1e4, Dim::kLength, Range::any(), "lowest avoidance start x");
  f.x_max = s.number("x_max", 1e4, Dim::kLength, Range::any(), "highest avoidance start x");
  f.x_free = s.boolean("x_free", true, "free initial x (Eq. 72); false: x = x_min");
  f.y = s.number("y", 0.0, Dim::kLength, Range::any(), "initial y");
  f.z = s.number("z", 0.0, Dim::kLength, Range::any(), "initial height (not in the thesis)");
  f.speed = s.number("speed", 0.0, Dim::kSpeed, Range::non_negative(), "initial u = u_cmd");
  s.finish();
  return f;
}

// ---- time_optimal (Eq. 68-76, Fig. 11, Fig. 12)
// Fig. 11: the time-optimal avoidance over (vertical) or around (horizontal) the obstacle to the
// safe waypoint of Eq. 74, each in both transcriptions; the faster feasible one is chosen.
struct Directions {
  json dirs;
  double best = 1e300;
  std::string chosen;
};
Directions solve_directions(const Common& c, const std::filesystem::path& out,
                            const std::string& name, const FreeStart& start, const Limits& lim,
                            const std::string& dir, double xs, double ys_side, double z_over) {
  Directions r;
  for (const std::string d : {"vertical", "horizontal"}) {
    if (dir != "auto" && dir != d) continue;
    Limits l2 = lim;
    EndCondition e;
    e.x = xs;
    if (d == "vertical") {
      l2.v_min = l2.v_max = 0.0;
      e.y = start.y;
      e.z = z_over;
    } else {
      l2.w_min = l2.w_max = 0.0;
      l2.v_min = -std::abs(lim.v_max);
      l2.v_max = std::abs(lim.v_max);
      e.y = ys_side;
      e.z = start.z;
    }
    const Solution s = solve_time_optimal(start, {e}, {}, l2, c.disc, c.opt);
    write_csv(out / (name + "_" + d + ".csv"), s);
    r.dirs[d] = solution_json(s);
    r.dirs[d]["transcription"] = to_string(c.disc.transcription);
    r.dirs[d]["safe_waypoint_m"] = {e.x, e.y, e.z};
    // The other transcription, reported beside (the thesis basis or the phases).
    Discretisation other = c.disc;
    other.transcription = c.disc.transcription == Transcription::kPhases
                              ? Transcription::kThesisBasis
                              : Transcription::kPhases;
    const Solution so = solve_time_optimal(start, {e}, {}, l2, other, c.opt);
    r.dirs[d]["other"] = solution_json(so);
    r.dirs[d]["other"]["transcription"] = to_string(other.transcription);
    if (s.ok && s.t_f < r.best) {
      r.best = s.t_f;
      r.chosen = d;
    }
  }
  return r;
}

// Vertical avoidance, checked against references built without B-splines: the zero-lag closed
// form (bang-coast-bang) and, with the lagged command, the shooting reference cross-checked by
// a fine trapezoidal collocation (guidance/studies/reference.h).
void add_reference_checks(json& j, const Common& c, const std::filesystem::path& out,
                          const std::string& name, const FreeStart& start, const Limits& lim,
                          double xs, double z_over, const std::vector<double>& thesis_l,
                          const std::vector<double>& phase_l, const std::vector<double>& ref_n) {
  Limits l0 = lim;
  l0.v_min = l0.v_max = 0.0;
  l0.speed_max = 0.0;
  const double dz = z_over - start.z;
  EndCondition e{xs, start.y, z_over, nullptr, true};
  auto rows_for = [&](const Limits& lm, double ref, const std::string& csv) {
    json rows = json::array();
    for (double li : thesis_l) {
      Discretisation d2 = c.disc;
      d2.transcription = Transcription::kThesisBasis;
      d2.spline.intervals = static_cast<int>(li);
      d2.nodes = std::max(c.disc.nodes, static_cast<int>(8 * li));
      rows.push_back(check_row(solve_time_optimal(start, {e}, {}, lm, d2, c.opt), d2, lm, ref));
    }
    for (double li : phase_l) {
      Discretisation d2 = c.disc;
      d2.transcription = Transcription::kPhases;
      d2.phase_spline.intervals = static_cast<int>(li);
      const Solution s2 = solve_time_optimal(start, {e}, {}, lm, d2, c.opt);
      rows.push_back(check_row(s2, d2, lm, ref));
      if (li == phase_l.front()) write_csv(out / (name + csv), s2);
    }
    return rows;
  };
  l0.lag_tau = 0.0;
  l0.limit_command_accel = false;
  const double tc = bang_coast_bang_time(dz, lim.accel_max[2], lim.accel_max[2], lim.w_max);
  j["closed_form"] = {{"dz_m", dz}, {"t_f_s", tc}, {"nlp", rows_for(l0, tc, "_zero_lag.csv")}};
  if (lim.lag_tau > 0.0 && lim.limit_command_accel) {
    const ClimbProblem cp{dz, lim.accel_max[2], lim.w_max, lim.lag_tau};
    const ShootingResult sh = lag_climb_shooting(cp);
    json lag = {{"dz_m", dz},
                {"tau_s", lim.lag_tau},
                {"shooting_ok", sh.ok},
                {"shooting_detail", sh.detail},
                {"t_f_s", sh.t_f},
                {"arcs_s", sh.arcs},
                {"end_residual", sh.end_residual}};
    json cross = json::array();
    intoptoa::SolverOptions fine = c.opt;
    fine.tol = 1e-10;
    fine.acceptable_tol = 1e-8;
    fine.constr_viol_tol = 1e-9;
    tie_acceptable_violation(fine);
    for (double n : ref_n) {
      const CollocationResult cr = climb_collocation(cp, static_cast<int>(n), fine);
      cross.push_back({{"intervals", cr.intervals},
                       {"ok", cr.ok},
                       {"status", cr.status},
                       {"t_f_s", cr.t_f},
                       {"difference", sh.ok ? cr.t_f / sh.t_f - 1.0 : 0.0},
                       {"solve_ms", timing_ms(cr.cpu_s)}});
    }
    lag["collocation"] = cross;
    Limits ll = lim;
    ll.v_min = ll.v_max = 0.0;
    ll.speed_max = 0.0;
    if (sh.ok) lag["nlp"] = rows_for(ll, sh.t_f, "_lag_check.csv");
    j["lag_reference"] = lag;
  }
}

json run_time_optimal(Section& root, const Common& c, const std::filesystem::path& out) {
  json cases = json::array();
  for (Section& cs : root.sections("cases", "one obstacle each")) {
    json j;
    const std::string name = cs.string_req("name", "case name (file stem)");
    j["name"] = name;
    Section ss = cs.section("start", "level start");
    const FreeStart start = parse_start(ss);
    Section os = cs.section("obstacle", "cuboid");
    const double x_min = os.number_req("x_min", Dim::kLength, Range::any(), "front face");
    const double y_lo = os.number("y_min", -15.24, Dim::kLength, Range::any(), "side");
    const double y_hi = os.number("y_max", 15.24, Dim::kLength, Range::any(), "side");
    const double h = os.number_req("height", Dim::kLength, Range::positive(), "top");
    os.known("x_max");
    os.finish();
    const double clr =
        cs.number("clearance", 6.096, Dim::kLength, Range::non_negative(), "Delta r_s of Eq. 74");
    const double x_back = cs.number("x_back", clr, Dim::kLength, Range::non_negative(),
                                    "x_safe = x_min - x_back (Eq. 74 uses the clearance)");
    Section ls = cs.section("limits", "overrides");
    const Limits lim = parse_limits(ls, c.lim);
    const std::string dir =
        cs.choice("directions", "auto", {"auto", "vertical", "horizontal"}, "Fig. 11 choice");
    const auto thesis_l = cs.numbers("check_thesis_intervals", {}, Dim::kNone, Range::positive(), 0,
                                     20, "checks: thesis-basis spline intervals (nodes 8 l)");
    const auto phase_l = cs.numbers("check_phase_intervals", {}, Dim::kNone, Range::positive(), 0,
                                    20, "checks: spline intervals per phase of the phases");
    const auto ref_n = cs.numbers("reference_intervals", {}, Dim::kNone, Range::closed(2, 1e5), 0,
                                  10, "lag check: trapezoidal cross-check intervals");
    put_thesis(cs, j);
    cs.finish();
    const double xs = x_min - x_back;
    // Eq. 74
    const double ys_side =
        std::abs(y_lo - start.y) <= std::abs(y_hi - start.y) ? y_lo - clr : y_hi + clr;
    const Directions d = solve_directions(c, out, name, start, lim, dir, xs, ys_side, h + clr);
    j["directions"] = d.dirs;
    j["chosen"] = d.chosen;
    j["t_f_s"] = d.best;
    if (!thesis_l.empty() || !phase_l.empty())
      add_reference_checks(j, c, out, name, start, lim, xs, h + clr, thesis_l, phase_l, ref_n);
    cases.push_back(j);
  }
  return {{"cases", cases}};
}

// ---- multi_obstacle (Eq. 77, Fig. 14-15)
json run_multi_obstacle(Section& root, const Common& c, const std::filesystem::path& out) {
  Section ss = root.section("start", "level start");
  FreeStart start = parse_start(ss);
  Section ts = root.section("target", "safe waypoint over the main obstacle");
  const double tx = ts.number_req("x", Dim::kLength, Range::any(), "x");
  const double tz = ts.number_req("z", Dim::kLength, Range::any(), "height incl. clearance");
  ts.finish();
  const double p = root.number("p", 8.0, Dim::kNone, Range::closed(2.0, 64.0), "p of Eq. 77");
  const double ha = root.number("obstacle_half_length", 7.62, Dim::kLength, Range::positive(),
                                "a of Eq. 77 (not in the thesis)");
  const double hb =
      root.number("obstacle_half_width", 30.48, Dim::kLength, Range::positive(), "b of Eq. 77");
  const double oc_default =
      root.number("obstacle_clearance", 0.0, Dim::kLength, Range::non_negative(),
                  "clearance added to the half length a, half width b and height c (Eq. 77)");
  json cases = json::array();
  for (Section& cs : root.sections("cases", "middle obstacles")) {
    json j;
    const std::string name = cs.string_req("name", "case name");
    j["name"] = name;
    const double oc = cs.number("obstacle_clearance", oc_default, Dim::kLength,
                                Range::non_negative(), "this case's clearance (Eq. 77)");
    j["obstacle_clearance_m"] = oc;
    std::vector<PNormObstacle> obs;
    for (Section& o : cs.sections("obstacles", "p-norm obstacles")) {
      PNormObstacle po;
      po.x = o.number_req("x", Dim::kLength, Range::any(), "centre x");
      po.y = o.number("y", 0.0, Dim::kLength, Range::any(), "centre y");
      po.c = o.number_req("height", Dim::kLength, Range::positive(), "height") + oc;
      po.a = o.number("half_length", ha, Dim::kLength, Range::positive(), "a") + oc;
      po.b = o.number("half_width", hb, Dim::kLength, Range::positive(), "b") + oc;
      o.finish();
      obs.push_back(po);
    }
    put_thesis(cs, j);
    cs.finish();
    // The level cruise before the avoidance must stay outside every obstacle.
    FreeStart s2 = start;
    for (const PNormObstacle& o : obs) {
      if (start.z < o.c) {
        const double ext = o.a * std::pow(1.0 - std::pow(start.z / o.c, p), 1.0 / p);
        s2.x_max = std::min(s2.x_max, o.x - ext);
      }
    }
    s2.x_max = std::min(s2.x_max, tx);
    EndCondition e{tx, start.y, tz, nullptr, true};
    const Solution s = solve_time_optimal(s2, {e}, obs, c.lim, c.disc, c.opt, p);
    write_csv(out / (name + ".csv"), s);
    j.update(solution_json(s));
    j["transcription"] = to_string(c.disc.transcription);
    Discretisation other = c.disc;
    other.transcription = c.disc.transcription == Transcription::kPhases
                              ? Transcription::kThesisBasis
                              : Transcription::kPhases;
    const Solution so = solve_time_optimal(s2, {e}, obs, c.lim, other, c.opt, p);
    j["other"] = solution_json(so);
    j["other"]["transcription"] = to_string(other.transcription);

    // Fine-grid check of Eq. 77 between the nodes.
    double worst = 1e9;
    for (const auto& r : s.samples) {
      for (const PNormObstacle& o : obs)
        worst = std::min(worst, pnorm_value(o, p, r[1], r[2], r[3]));
    }
    j["min_pnorm_fine"] = obs.empty() ? 0.0 : worst;
    j["x0_max_m"] = s2.x_max;
    json oj = json::array();
    for (const auto& o : obs) oj.push_back({o.x, o.a, o.c});
    j["obstacles_x_a_c_m"] = oj;
    cases.push_back(j);
  }
  return {{"cases", cases}, {"target_m", {tx, tz}}};
}

// ---- manifold (Eq. 78, Fig. 17-18)
json run_manifold(Section& root, const Common& c, const std::filesystem::path& out) {
  Section ss = root.section("start", "level start");
  const FreeStart start = parse_start(ss);
  std::vector<ManifoldLayer> layers;
  json lj = json::array();
  for (Section& l : root.sections("layers", "manifold layers")) {
    ManifoldLayer m;
    m.x = l.number_req("x", Dim::kLength, Range::any(), "layer x");
    const auto y = l.numbers("y", {}, Dim::kLength, Range::any(), 2, 1000, "points: y");
    const auto z = l.numbers("z", {}, Dim::kLength, Range::any(), 2, 1000, "points: height");
    if (y.size() != z.size()) l.fail("z", "as many heights as y values");
    for (std::size_t i = 1; i < y.size(); ++i) {
      if (!(y[i] > y[i - 1])) l.fail("y", "strictly increasing values");
    }
    l.finish();
    m.shape = CubicSpline(y, z);
    layers.push_back(m);
    lj.push_back({{"x_m", m.x}, {"y_m", y}, {"z_m", z}});
  }
  json runs = json::array();
  for (Section& rs : root.sections("runs", "manifold runs")) {
    json j;
    const std::string name = rs.string_req("name", "run name");
    j["name"] = name;
    const double y0 = rs.number("start_y", 0.0, Dim::kLength, Range::any(), "initial y");
    const auto idx = rs.numbers("layers", {0}, Dim::kNone, Range::non_negative(), 1, 20,
                                "layer indices in order");
    const std::string mode =
        rs.choice("mode", "simultaneous", {"simultaneous", "sequential"}, "detection");
    put_thesis(rs, j);
    for (double i : idx) {
      if (i >= static_cast<double>(layers.size())) rs.fail("layers", "indices of `layers`");
    }
    rs.finish();
    j["mode"] = mode;
    FreeStart s = start;
    s.y = y0;
    std::vector<EndCondition> ends;
    for (double i : idx) {
      EndCondition e;
      e.layer = &layers[static_cast<std::size_t>(i)];
      e.x = e.layer->x;
      e.level = false;
      ends.push_back(e);
    }
    ends.back().level = true;
    Solution total;
    if (mode == "simultaneous") {
      total = solve_time_optimal(s, ends, {}, c.lim, c.disc, c.opt);
    } else {
      // Each layer is detected at the end of the previous one: solve to it alone (level end),
      // then start the next from that state.
      total.ok = true;
      std::array<double, 9> st{};
      double t0 = 0.0;
      for (std::size_t k = 0; k < ends.size(); ++k) {
        EndCondition e = ends[k];
        e.level = true;
        const Solution sk =
            k == 0 ? solve_time_optimal(s, {e}, {}, c.lim, c.disc, c.opt)
                   : solve_time_optimal(s, {e}, {}, c.lim, c.disc, c.opt, 8.0, 0.0, &st);
        total.ok = total.ok && sk.ok;
        total.status = sk.status;
        total.iterations += sk.iterations;
        total.phase_t.push_back(sk.t_f);
        total.max_violation = std::max(total.max_violation, sk.max_violation);
        for (auto r : sk.samples) {
          r[0] += t0;
          total.samples.push_back(r);
        }
        t0 += sk.t_f;
        if (sk.samples.empty()) break;
        for (int i = 0; i < 9; ++i) st[i] = sk.samples.back()[1 + i];
      }
      total.t_f = t0;
    }
    write_csv(out / (name + ".csv"), total);
    j.update(solution_json(total));
    json cross = json::array();
    for (const auto& e : ends) {
      // where the trajectory crosses each layer
      for (const auto& r : total.samples) {
        if (r[1] >= e.x - 1e-6) {
          cross.push_back({{"y_m", r[2]}, {"z_m", r[3]}, {"M_m", e.layer->shape(r[2]).f}});
          break;
        }
      }
    }
    j["crossings"] = cross;
    runs.push_back(j);
  }
  return {{"runs", runs}, {"layers", lj}};
}

// ---- terrain_following (Eq. 79-82, Fig. 31-34)
TfSensor parse_sensor(Section& s, TfSensor d) {
  d.range = s.number("range", d.range, Dim::kLength, Range::positive(), "R_sensor");
  d.fov_up = s.number("fov_up", d.fov_up, Dim::kAngle, Range::closed(-1.5, 1.5), "top beam");
  d.fov_down = s.number("fov_down", d.fov_down, Dim::kAngle, Range::closed(-1.5, 1.5),
                        "lowest beam below the horizontal");
  d.beams = static_cast<int>(s.integer("beams", d.beams, 2, 5000, "beams per scan"));
  d.saturation_margin = s.number("saturation_margin", d.saturation_margin, Dim::kLength,
                                 Range::non_negative(), "added to a top-beam return");
  s.finish();
  return d;
}

json run_terrain(Section& root, const Common& c, const std::filesystem::path& out) {
  TerrainProfile terrain;
  Section ts = root.section("terrain", "profile");
  terrain.ground = ts.number("ground", 0.0, Dim::kLength, Range::any(), "ground height");
  for (Section& f : ts.sections("features", "bumps and blocks")) {
    TerrainFeature tf;
    tf.type = f.choice("type", "block", {"block", "bump"}, "shape");
    tf.x0 = f.number_req("x0", Dim::kLength, Range::any(), "start");
    tf.x1 = f.number_req("x1", Dim::kLength, Range::any(), "end");
    tf.height = f.number_req("height", Dim::kLength, Range::positive(), "height");
    if (tf.x1 <= tf.x0) f.fail("x1", "> x0");
    f.finish();
    terrain.features.push_back(tf);
  }
  ts.finish();
  Section ss = root.section("sensor", "range sensor in the x-z plane");
  const TfSensor sensor = parse_sensor(ss, TfSensor{});
  TfParams base;
  base.lim = c.lim;
  base.disc = c.disc;
  base.clearance =
      root.number("clearance", base.clearance, Dim::kLength, Range::non_negative(), "r_s");
  base.z_min = root.number("z_min", base.z_min, Dim::kLength, Range::any(), "z_min of Eq. 82");
  base.start_z = root.number("start_z", base.start_z, Dim::kLength, Range::any(), "start height");
  base.course_end = root.number_req("course_end", Dim::kLength, Range::positive(), "stop x");
  base.replan_period = root.number("replan_period", base.replan_period, Dim::kTime,
                                   Range::positive(), "receding-horizon period");
  base.bin = root.number("bin", base.bin, Dim::kLength, Range::positive(), "contour bin");
  base.x_f_free =
      root.choice("terminal_x", "free", {"free", "range"},
                  "Eq. 81: x_f free in [x + horizon_min, x + R], or x_f = x + R") == "free";
  const auto hmin = root.number_opt("horizon_min", Dim::kLength, Range::non_negative(),
                                    "lower bound of x_f - x (free x_f); default R / 2");
  json runs = json::array();
  for (Section& rs : root.sections("runs", "one speed each")) {
    json j;
    const std::string name = rs.string_req("name", "run name");
    j["name"] = name;
    TfParams p = base;
    p.speed_cmd = rs.number_req("speed", Dim::kSpeed, Range::positive(), "u_cmd");
    p.lim.u_max = p.speed_cmd;
    Section rsen = rs.section("sensor", "overrides");
    const TfSensor sen = parse_sensor(rsen, sensor);
    p.x_f_free = rs.choice("terminal_x", p.x_f_free ? "free" : "range", {"free", "range"},
                           "this run's Eq. 81 terminal x") == "free";
    const auto rhmin = rs.number_opt("horizon_min", Dim::kLength, Range::non_negative(),
                                     "this run's lower bound of x_f - x");
    put_thesis(rs, j);
    rs.finish();
    p.horizon_min = rhmin ? *rhmin : hmin ? *hmin : 0.5 * sen.range;
    const TfResult r = run_terrain_following(terrain, sen, p, c.opt);
    j.update(r.summary);
    if (!g_record_timing) j["median_solve_ms"] = j["max_solve_ms"] = nullptr;
    j["speed_mps"] = p.speed_cmd;
    j["sensor_fov_up_rad"] = sen.fov_up;
    std::ostringstream o;
    o.precision(8);
    o << "t_s,x_m,z_m,u_mps,w_mps,ax_mps2,az_mps2,terrain_m,contour_m\n";
    for (const auto& s : r.series) {
      for (int i = 0; i < 9; ++i) o << s[i] << (i == 8 ? '\n' : ',');
    }
    write_output(out / (name + ".csv"), o.str());
    std::ostringstream pl;
    pl.precision(8);
    pl << "plan,t_s,x_m,z_m\n";
    for (const auto& s : r.plans) pl << s[0] << ',' << s[1] << ',' << s[2] << ',' << s[3] << '\n';
    write_output(out / (name + "_plans.csv"), pl.str());
    runs.push_back(j);
  }
  std::ostringstream o;
  o << "x_m,terrain_m\n";
  for (double x = -10; x <= base.course_end + sensor.range; x += 0.5) {
    o << x << ',' << terrain.height(x) << '\n';
  }
  write_output(out / "terrain.csv", o.str());
  return {{"runs", runs}};
}

}  // namespace

json run_study_file(const std::filesystem::path& file, const std::filesystem::path& out_dir,
                    bool record_timing) {
  g_record_timing = record_timing;
  const core::ConfigNode node = core::load_yaml_file(file);
  Section root(&node, "");
  const std::string type =
      root.choice("study", "", {"time_optimal", "multi_obstacle", "manifold", "terrain_following"},
                  "which study");
  json j;
  j["study"] = type;
  j["file"] = file.filename().string();
  j["title"] = root.string("title", "", "title for the report");
  j["assumptions"] = root.string("assumptions", "", "what the thesis does not state");
  Common c = parse_common(root);
  std::filesystem::create_directories(out_dir);
  if (type == "time_optimal") j.update(run_time_optimal(root, c, out_dir));
  if (type == "multi_obstacle") j.update(run_multi_obstacle(root, c, out_dir));
  if (type == "manifold") j.update(run_manifold(root, c, out_dir));
  if (type == "terrain_following") j.update(run_terrain(root, c, out_dir));
  root.finish();
  (void)kG;
  write_output(out_dir / "result.json", j.dump(2) + "\n");
  return j;
}

}  // namespace ofn::studies
