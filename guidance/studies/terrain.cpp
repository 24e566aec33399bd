#include "guidance/studies/terrain.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ofn::studies {

double TerrainProfile::height(double x) const {
  double h = ground;
  for (const TerrainFeature& f : features) {
    if (x < f.x0 || x > f.x1) continue;
    if (f.type == "bump") {
      const double s = std::sin(M_PI * (x - f.x0) / (f.x1 - f.x0));
      h = std::max(h, ground + f.height * s * s);
    } else {
      h = std::max(h, ground + f.height);
    }
  }
  return h;
}

namespace {

struct ContourMap {
  double x_lo, bin;
  std::vector<double> h;  // NaN: not seen
  int index(double x) const { return static_cast<int>(std::floor((x - x_lo) / bin)); }
  void hit(double x, double z) {
    const int i = index(x);
    if (i < 0 || i >= static_cast<int>(h.size())) return;
    if (std::isnan(h[i]) || z > h[i]) h[i] = z;
  }
};

void scan(ContourMap& map, const TerrainProfile& terrain, const TfSensor& s, double x, double z) {
  const double step = 0.25 * map.bin;
  for (int b = 0; b < s.beams; ++b) {
    const double th = -s.fov_down + (s.fov_up + s.fov_down) * b / std::max(1, s.beams - 1);
    const double c = std::cos(th), sn = std::sin(th);
    for (double r = step; r <= s.range; r += step) {
      const double px = x + r * c, pz = z + r * sn;
      if (pz <= terrain.height(px)) {
        // The top beam hitting means the sensor is saturated: the obstacle may be taller.
        map.hit(px, b == s.beams - 1 ? pz + s.saturation_margin : pz);
        break;
      }
    }
  }
}

}  // namespace

std::array<double, kQ> TfHorizon::at(double t) const {
  const double tau = t_f > 0.0 ? std::clamp(t / t_f, 0.0, 1.0) : 0.0;
  return ocp->quantities(result.x.data(), 0, tau);
}

TfHorizon solve_terrain_horizon(const std::array<double, 9>& state, const MonotoneCubic& contour,
                                const TfHorizonParams& p, intoptoa::IpoptSolver& solver) {
  PhaseSpec spec;
  spec.spline = p.disc.spline;
  spec.nodes = p.disc.nodes;
  spec.time_weight = 0.0;
  spec.t_max = p.t_max;
  auto ocp = std::make_shared<MultiPhaseOcp>(std::vector<PhaseSpec>{spec});
  ocp->fix_output(0, 1, 0.0);  // vertical plane: y = 0
  for (int i = 0; i < 9; ++i) {
    if (i % 3 == 1) continue;
    ocp->add_row(
        0, 0, [i](const Q& q) { return q[i]; }, state[i], state[i]);
  }
  const Limits& lim = p.lim;
  ocp->add_path_rows(
      0, [](const Q& q) { return q[kU]; }, 0.0, lim.u_max);
  ocp->add_path_rows(
      0, [](const Q& q) { return q[kW]; }, lim.w_min, lim.w_max);
  const auto am = lim.accel_max;
  ocp->add_path_rows(
      0,
      [am](const Q& q) {
        return sq(q[kAx] * Hq(1.0 / am[0])) + sq(q[kAy] * Hq(1.0 / am[1])) +
               sq(q[kAz] * Hq(1.0 / am[2]));
      },
      -1e20, 1.0);
  const MonotoneCubic* zo = &contour;
  auto clear = [zo](const Q& q) {
    const Eval1d e = (*zo)(q[kX].v);
    return q[kZ] - compose(q[kX], e.f, e.df, e.d2f);
  };
  ocp->add_path_rows(0, clear, p.clearance, 1e20);  // Eq. 82
  ocp->add_path_rows(
      0, [](const Q& q) { return q[kZ]; }, p.z_min, 1e20);  // Eq. 82
  // Eq. 81: x_f <= x_0 + R (free, bounded below by horizon_min), or = x_0 + R.
  const double x_hi = state[kX] + p.range;
  const double x_lo = p.x_f_free ? state[kX] + std::min(p.horizon_min, p.range) : x_hi;
  ocp->add_row(
      0, -1, [](const Q& q) { return q[kX]; }, x_lo, x_hi);
  for (int d = 0; d < 3; d += 2) {
    ocp->add_row(
        0, -1, [d](const Q& q) { return q[kAx + d]; }, 0.0, 0.0);
  }
  // Eq. 79: integral of (z - z_o) dt, trapezoidal.
  const int N = spec.nodes;
  for (int j = 0; j < N; ++j) {
    const double mu = (j == 0 || j == N - 1 ? 0.5 : 1.0) / (N - 1);
    ocp->add_cost(
        0, j, [clear](const Q& q) { return q[kT] * clear(q); }, mu);
  }
  // Start point: along the contour at clearance, at the command speed, to the range.
  const double z0 = state[kZ], x0 = state[kX];
  const double Tg = p.range / std::max(p.speed_guess, 0.5);
  auto path = [&](int, double tau) {
    const double x = x0 + p.range * tau;
    const double zc = contour(x).f + 1.2 * p.clearance;
    const double blend = std::min(1.0, tau * 5.0);
    return std::array<double, 3>{x, 0.0, z0 + (std::max(zc, p.z_min) - z0) * blend};
  };
  const auto xg = ocp->guess(path, {Tg});
  TfHorizon h;
  h.result = solver.solve(*ocp, xg);
  h.ocp = ocp;
  if (!h.result.x.empty()) {
    h.t_f = h.result.x[ocp->t_index(0)];
    h.x_f = ocp->quantities(h.result.x.data(), 0, 1.0)[kX];
  }
  return h;
}

TfResult run_terrain_following(const TerrainProfile& terrain, const TfSensor& sensor,
                               const TfParams& p, const intoptoa::SolverOptions& opt) {
  TfResult res;
  ContourMap map{-20.0 * p.bin, p.bin, {}};
  map.h.assign(
      static_cast<std::size_t>((p.course_end + sensor.range + 40 * p.bin - map.x_lo) / p.bin) + 1,
      std::numeric_limits<double>::quiet_NaN());
  // The ground up to the start is known.
  for (int i = 0; i <= map.index(0.0); ++i) {
    map.h[i] = terrain.height(map.x_lo + (i + 0.5) * p.bin);
  }
  std::array<double, 9> state{0.0, 0.0, p.start_z, p.speed_cmd, 0, 0, 0, 0, 0};
  intoptoa::IpoptSolver solver(opt);
  std::vector<double> plan_x;  // active plan variables
  MultiPhaseOcp* plan_ocp = nullptr;
  std::vector<std::shared_ptr<MultiPhaseOcp>> keep;
  std::vector<double> x_f_rel;  // x_f - x of each solve
  std::vector<std::unique_ptr<MonotoneCubic>> contours;
  double t = 0.0, plan_t0 = 0.0;
  int solves = 0, failures = 0, iters = 0, plan_index = 0;
  std::vector<double> ms;
  double max_climb = 0, max_descent = 0, min_clear = 1e9, sum_h = 0, sum_h2 = 0, min_u = 1e9;
  int n_h = 0, collisions = 0;
  const double x_start = state[kX];
  while (state[kX] < p.course_end && t < p.t_max) {
    scan(map, terrain, sensor, state[kX], state[kZ]);
    // Contour over the horizon: seen bins, unseen ones hold the last value.
    std::vector<double> cx, cz;
    double last = terrain.height(state[kX]);
    const int i0 = map.index(state[kX]) - 2, i1 = map.index(state[kX] + sensor.range) + 2;
    for (int i = i0; i <= i1; ++i) {
      const double v = (i >= 0 && i < static_cast<int>(map.h.size())) ? map.h[i] : last;
      if (!std::isnan(v)) last = v;
      cx.push_back(map.x_lo + (i + 0.5) * p.bin);
      cz.push_back(last);
    }
    // Each bin takes the highest of itself and its neighbours, so a wall is not moved half a
    // bin into the interpolation ramp between bin centres.
    std::vector<double> dil(cz.size());
    for (std::size_t i = 0; i < cz.size(); ++i) {
      dil[i] = std::max({cz[i], cz[i > 0 ? i - 1 : i], cz[i + 1 < cz.size() ? i + 1 : i]});
    }
    contours.push_back(std::make_unique<MonotoneCubic>(cx, dil));
    const MonotoneCubic* zo = contours.back().get();
    TfHorizonParams hp;
    hp.clearance = p.clearance;
    hp.z_min = p.z_min;
    hp.range = sensor.range;
    hp.x_f_free = p.x_f_free;
    hp.horizon_min = p.horizon_min;
    hp.speed_guess = p.speed_cmd;
    hp.t_max = p.t_max;
    hp.lim = p.lim;
    hp.disc = p.disc;
    const TfHorizon hz = solve_terrain_horizon(state, *zo, hp, solver);
    const intoptoa::SolveResult& r = hz.result;
    auto ocp = hz.ocp;
    ++solves;
    iters += r.iterations;
    ms.push_back(1e3 * r.cpu_time_s);
    if (r.usable()) {
      x_f_rel.push_back(hz.x_f - state[kX]);
      plan_x = r.x;
      plan_ocp = ocp.get();
      keep.push_back(ocp);
      plan_t0 = t;
      const double T = plan_x[plan_ocp->t_index(0)];
      if (plan_index % 5 == 0) {
        for (int j = 0; j <= 60; ++j) {
          const auto q = plan_ocp->quantities(plan_x.data(), 0, j / 60.0);
          res.plans.push_back({static_cast<double>(plan_index), t + j / 60.0 * T, q[kX], q[kZ]});
        }
      }
      ++plan_index;
    } else {
      ++failures;
      if (plan_ocp == nullptr) break;  // nothing to fly
    }
    // Fly the active plan until the next replan.
    const double T = plan_x[plan_ocp->t_index(0)];
    const int sub = 10;
    for (int s = 1; s <= sub; ++s) {
      const double tt = t + p.replan_period * s / sub;
      const double tau = std::min(1.0, (tt - plan_t0) / T);
      const auto q = plan_ocp->quantities(plan_x.data(), 0, tau);
      for (int i = 0; i < 9; ++i) state[i] = q[i];
      state[kY] = state[kV] = state[kAy] = 0.0;
      const double hz = terrain.height(q[kX]);
      const double above = q[kZ] - hz;
      const double seen = (*zo)(q[kX]).f;
      res.series.push_back({tt, q[kX], q[kZ], q[kU], q[kW], q[kAx], q[kAz], hz, seen});
      max_climb = std::max(max_climb, q[kW]);
      max_descent = std::max(max_descent, -q[kW]);
      min_clear = std::min(min_clear, above);
      min_u = std::min(min_u, q[kU]);
      if (above < 0) ++collisions;
      sum_h += above;
      sum_h2 += above * above;
      ++n_h;
    }
    t += p.replan_period;
    // Keep only the active problem and contour alive.
    if (keep.size() > 2) keep.erase(keep.begin(), keep.end() - 2);
    if (contours.size() > 3) contours.erase(contours.begin(), contours.end() - 3);
  }
  std::sort(ms.begin(), ms.end());
  const double mean_h = n_h ? sum_h / n_h : 0.0;
  res.summary = {{"arrived", state[kX] >= p.course_end},
                 {"time_s", t},
                 {"distance_m", state[kX] - x_start},
                 {"mean_height_above_terrain_m", mean_h},
                 {"rms_height_above_terrain_m", n_h ? std::sqrt(sum_h2 / n_h) : 0.0},
                 {"min_height_above_terrain_m", min_clear},
                 {"max_climb_rate_mps", max_climb},
                 {"max_descent_rate_mps", max_descent},
                 {"min_horizontal_speed_mps", min_u},
                 {"collision_samples", collisions},
                 {"solves", solves},
                 {"failures", failures},
                 {"mean_iterations", solves ? static_cast<double>(iters) / solves : 0.0},
                 {"median_solve_ms", ms.empty() ? 0.0 : ms[ms.size() / 2]},
                 {"max_solve_ms", ms.empty() ? 0.0 : ms.back()}};
  std::sort(x_f_rel.begin(), x_f_rel.end());
  res.summary["x_f_free"] = p.x_f_free;
  res.summary["horizon_min_m"] = p.horizon_min;
  res.summary["horizon_range_m"] = sensor.range;
  res.summary["x_f_rel_min_m"] = x_f_rel.empty() ? 0.0 : x_f_rel.front();
  res.summary["x_f_rel_median_m"] = x_f_rel.empty() ? 0.0 : x_f_rel[x_f_rel.size() / 2];
  res.summary["x_f_rel_max_m"] = x_f_rel.empty() ? 0.0 : x_f_rel.back();
  return res;
}

}  // namespace ofn::studies
