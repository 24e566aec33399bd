#include "sim/app/baseline_cmd.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/output_dir.h"
#include "core/version.h"
#include "guidance/baseline/baseline_solver.h"
#include "sim/app/app.h"

namespace ofn::app {

namespace {

constexpr double kFt = 0.3048;

nlohmann::json vec(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

}  // namespace

CLI::App* add_baseline_subcommand(CLI::App& app, BaselineOptions& opt) {
  auto* sub = app.add_subcommand(
      "baseline",
      "Offline time-optimal baseline of a benchmark scene (full knowledge, benchmark limits and "
      "clearance box), checked on a 1 ms grid; exit 1 if no feasible solution or the check "
      "fails");
  sub->add_option("SCENE", opt.scene, "scene file with a benchmark section")->required();
  sub->add_option("--out", opt.out_dir,
                  "output folder: baseline.json (result, attempts, check), trajectory.csv");
  sub->add_option("--set", opt.sets,
                  "override a scene key (objects.0.size=[50ft,50ft,50ft]) or a solver setting "
                  "(baseline.spline_intervals=100; see docs/benchmark.md)")
      ->type_name("KEY=VALUE");
  sub->add_flag("--quiet,-q", opt.quiet, "print only the time");
  return sub;
}

namespace {

// The scene of a baseline run, with the `--set` overrides applied (`baseline.*` keys go to the
// settings); throws core::ConfigError on a bad file or key.
scenes::SceneDesc load_baseline_scene(const BaselineOptions& opt,
                                      baseline::BaselineSettings& settings_out) {
  core::ConfigNode root = core::load_yaml_file(opt.scene);
  if (!root.is_map())
    throw core::ConfigError(core::SourceLoc{opt.scene, 0, 0}, "", "expected a scene file");
  core::ConfigNode settings_root = core::parse_yaml("{}", "--set");
  for (const std::string& s : opt.sets) {
    if (s.rfind("baseline.", 0) == 0)
      core::apply_override(settings_root, s);
    else
      core::apply_override(root, s);
  }
  core::Section bs(settings_root.find("baseline"), "baseline");
  settings_out = baseline::parse_baseline_settings(bs);
  scenes::SceneDesc scene;
  if (root.find("scene")) {
    core::Section rs(&root, "");
    scene = scenes::read_scene(rs, "scene");
    rs.accept_all();
  } else {
    // A runnable scene file: its scenario keys are not scene keys.
    for (const char* k : {"vehicle", "sensors", "guidance", "mission", "events", "run"})
      root.erase(k);
    core::Section rs(&root, "");
    scene = scenes::parse_scene(rs);
    scene.source = opt.scene;
  }
  if (!scene.benchmark)
    throw core::ConfigError(core::SourceLoc{opt.scene, 0, 0}, "benchmark",
                            "expected a benchmark section (start, goal) for the baseline");
  return scene;
}

// The kept legs, every attempt and the obstacles the solves saw.
void add_solves_json(nlohmann::json& j, const baseline::BaselineResult& r) {
  j["legs"] = nlohmann::json::array();
  for (std::size_t i = 0; i < r.trajectory.legs.size(); ++i)
    j["legs"].push_back({{"time_s", r.trajectory.legs[i].duration},
                         {"guess", i < r.leg_guess.size() ? r.leg_guess[i] : ""}});
  j["attempts"] = nlohmann::json::array();
  for (const auto& a : r.attempts)
    j["attempts"].push_back({{"leg", a.leg},
                             {"guess", a.guess},
                             {"status", a.status},
                             {"iterations", a.iterations},
                             {"time_s", a.time_s},
                             {"violation", a.violation},
                             {"feasible", a.feasible},
                             {"kept", a.kept},
                             {"rounds", a.rounds},
                             {"clearance_rows", a.clearance_rows},
                             {"warm_failed", a.warm_failed},
                             {"cpu_s", a.cpu_s}});
  j["obstacles"] = nlohmann::json::array();
  for (const auto& o : r.obstacles)
    j["obstacles"].push_back(
        {{"name", o.name},
         {"footprint", o.footprint == baseline::Obstacle::Footprint::kDisc ? "disc" : "rectangle"},
         {"center_m", {o.center_W.x(), o.center_W.y()}},
         {"half_size_m", {o.half_size.x(), o.half_size.y()}},
         {"yaw_rad", o.yaw},
         {"radius_m", o.radius},
         {"z_min_m", o.z_min},
         {"z_max_m", o.z_max}});
}

void add_check_json(nlohmann::json& j, const baseline::BaselineSettings& settings,
                    const baseline::CheckReport& c) {
  j["check"] = {{"passed", c.passed},
                {"step_s", settings.check.step},
                {"clearance_tolerance_m", settings.check.clearance_tolerance},
                {"limit_tolerance", settings.check.limit_tolerance},
                {"samples", c.samples},
                {"max_speed_horizontal_mps", c.max_speed_horizontal},
                {"max_speed_vertical_mps", c.max_speed_vertical},
                {"max_accel_mps2", c.max_accel},
                {"time_in_box_s", c.time_in_box_s},
                {"time_in_tolerance_box_s", c.time_in_tolerance_box_s},
                {"min_distance_m", c.min_distance},
                {"failures", c.failures}};
}

// baseline.json: the problem, the settings, the solves and the check.
nlohmann::json baseline_json(const BaselineOptions& opt, const scenes::SceneDesc& scene,
                             const baseline::BaselineSettings& settings,
                             const baseline::BaselineResult& r, double wall) {
  const scenes::BenchmarkMission& m = *scene.benchmark;
  nlohmann::json j;
  j["version"] = core::kVersion;
  j["scene"] = scene.name;
  j["scene_file"] = opt.scene;
  j["overrides"] = opt.sets;
  j["ok"] = r.ok;
  j["message"] = r.message;
  j["time_s"] = r.ok ? nlohmann::json(r.time_s) : nlohmann::json();
  j["published_baseline_s"] =
      m.published_baseline_s ? nlohmann::json(*m.published_baseline_s) : nlohmann::json();
  j["ratio_to_published"] = r.ok && m.published_baseline_s
                                ? nlohmann::json(r.time_s / *m.published_baseline_s)
                                : nlohmann::json();
  j["recorded_offline_baseline_s"] =
      m.offline_baseline_s ? nlohmann::json(*m.offline_baseline_s) : nlohmann::json();
  j["start_m"] = vec(m.start_W);
  j["waypoints_m"] = nlohmann::json::array();
  for (const auto& w : m.waypoints()) j["waypoints_m"].push_back(vec(w));
  j["limits"] = {{"speed_horizontal_mps", settings.limits.speed_horizontal},
                 {"speed_vertical_mps", settings.limits.speed_vertical},
                 {"accel_mps2", settings.limits.accel},
                 {"clearance_horizontal_m", m.clearance_horizontal},
                 {"clearance_vertical_m", m.clearance_vertical}};
  const auto& P = settings.problem;
  j["settings"] = {{"spline_order", P.spline.order},
                   {"spline_smoothness", P.spline.smoothness},
                   {"spline_intervals", P.spline.intervals},
                   {"limit_subdivisions", P.limit_subdivisions},
                   {"clearance_points", P.clearance_points},
                   {"clearance_margin_m", P.clearance_margin},
                   {"sharpness", P.sharpness},
                   {"tol", settings.solver.tol},
                   {"max_iter", settings.solver.max_iter},
                   {"mu_strategy", settings.solver.mu_strategy}};
  add_solves_json(j, r);
  add_check_json(j, settings, r.check);
  j["solver_cpu_s"] = r.cpu_s;
  j["wall_time_s"] = wall;
  return j;
}

// The attempts (unless quiet), the result and the check on the console; the exit status.
int print_baseline(const BaselineOptions& opt, const scenes::SceneDesc& scene,
                   const baseline::BaselineSettings& settings, const baseline::BaselineResult& r,
                   double wall) {
  const scenes::BenchmarkMission& m = *scene.benchmark;
  const auto& c = r.check;
  if (!opt.quiet) {
    for (const auto& a : r.attempts)
      std::printf("  leg %d  %-16s %-15s %4d it %2d rd %6d rows  T = %8.3f s  viol %.1e%s\n", a.leg,
                  a.guess.c_str(), a.status.c_str(), a.iterations, a.rounds, a.clearance_rows,
                  a.time_s, a.violation, a.kept ? "  kept" : "");
  }
  if (!r.ok) {
    std::fprintf(stderr, "ofnsim: baseline: %s\n", r.message.c_str());
    return kExitInternal;
  }
  if (m.published_baseline_s)
    std::printf(
        "%s: baseline %.3f s (published %.1f s, %+.2f %%), solver CPU %.2f s, wall %.2f s\n",
        scene.name.c_str(), r.time_s, *m.published_baseline_s,
        100.0 * (r.time_s / *m.published_baseline_s - 1.0), r.cpu_s, wall);
  else
    std::printf("%s: baseline %.3f s, solver CPU %.2f s, wall %.2f s\n", scene.name.c_str(),
                r.time_s, r.cpu_s, wall);
  std::printf(
      "check (%g s grid): %s; max speed %.3f ft/s horizontal, %.3f ft/s vertical, accel "
      "%.4f ft/s^2, %.3f s inside the clearance box (%.3f s beyond %.2f m tolerance)\n",
      settings.check.step, c.passed ? "passed" : "FAILED", c.max_speed_horizontal / kFt,
      c.max_speed_vertical / kFt, c.max_accel / kFt, c.time_in_box_s, c.time_in_tolerance_box_s,
      settings.check.clearance_tolerance);
  for (const auto& f : c.failures) std::fprintf(stderr, "ofnsim: baseline check: %s\n", f.c_str());
  return c.passed ? kExitOk : kExitInternal;
}

}  // namespace

int run_baseline(const BaselineOptions& opt) {
  baseline::BaselineSettings settings;
  const scenes::SceneDesc scene = load_baseline_scene(opt, settings);
  const auto w0 = std::chrono::steady_clock::now();
  const baseline::BaselineResult r = baseline::solve_baseline(scene, settings);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const nlohmann::json j = baseline_json(opt, scene, settings, r, wall);
  if (!opt.out_dir.empty()) {
    // New, empty, or an earlier baseline's folder (whose files are replaced); never another's.
    core::OutputDir dir =
        core::OutputDir::open(opt.out_dir, "baseline", core::OutputDir::Foreign::kRefuse);
    dir.remove_previous();
    if (r.ok)
      dir.write("trajectory.csv", baseline::trajectory_csv(r.trajectory, settings.output_step));
    dir.write("baseline.json", j.dump(2) + "\n");
  }
  return print_baseline(opt, scene, settings, r, wall);
}

}  // namespace ofn::app
