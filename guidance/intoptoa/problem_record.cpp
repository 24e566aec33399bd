#include "guidance/intoptoa/problem_record.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/config.h"
#include "guidance/intoptoa/perception/obstacle_grid.h"

namespace ofn::intoptoa {
namespace {

using nlohmann::json;

constexpr const char* kFormat = "ofnsim-horizon-problem";
constexpr int kVersion = 1;

json vec3(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}

Eigen::Vector3d vec3(const json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

const char* cost_name(CostKind c) {
  return c == CostKind::kTime ? "time" : "tracking";
}

json params_json(const HorizonParams& p) {
  return {{"spline_order", p.spline.order},
          {"spline_smoothness", p.spline.smoothness},
          {"spline_intervals", p.spline.intervals},
          {"grading", p.spline.grading},
          {"collocation_points", p.collocation_points},
          {"cost", cost_name(p.cost)},
          {"cost_scale", vec3(p.cost_scale)},
          {"clearance", p.clearance},
          {"u_min", p.u_min},
          {"u_max", p.u_max},
          {"v_min", p.v_min},
          {"v_max", p.v_max},
          {"w_min", p.w_min},
          {"w_max", p.w_max},
          {"speed_min", p.speed_min},
          {"speed_max", p.speed_max},
          {"speed_max_horizontal", p.speed_max_horizontal},
          {"accel_max", vec3(p.accel_max)},
          {"lag_tau", vec3(p.lag_tau)},
          {"limit_command_accel", p.limit_command_accel},
          {"terminal_accel_zero", p.terminal_accel_zero},
          {"terminal_z_fixed", p.terminal_z_fixed},
          {"terminal_z_at_goal", p.terminal_z_at_goal},
          {"clearance_recovery_rate", p.clearance_recovery_rate},
          {"clearance_recovery_level", p.clearance_recovery_level},
          {"clearance_recovery_onset", p.clearance_recovery_onset},
          {"t_f_min", p.t_f_min},
          {"t_f_max", p.t_f_max},
          {"height_hessian_step", p.height_hessian_step},
          {"clearance_subdivisions", p.clearance_subdivisions}};
}

HorizonParams params_from(const json& j) {
  HorizonParams p;
  p.spline.order = j.at("spline_order").get<int>();
  p.spline.smoothness = j.at("spline_smoothness").get<int>();
  p.spline.intervals = j.at("spline_intervals").get<int>();
  p.spline.grading = j.value("grading", 1.0);  // recorded before 2026-12-24: uniform
  p.collocation_points = j.at("collocation_points").get<int>();
  p.cost = j.at("cost").get<std::string>() == "time" ? CostKind::kTime : CostKind::kTracking;
  p.cost_scale = vec3(j.at("cost_scale"));
  p.clearance = j.at("clearance").get<double>();
  p.u_min = j.at("u_min").get<double>();
  p.u_max = j.at("u_max").get<double>();
  p.v_min = j.at("v_min").get<double>();
  p.v_max = j.at("v_max").get<double>();
  p.w_min = j.at("w_min").get<double>();
  p.w_max = j.at("w_max").get<double>();
  p.speed_min = j.at("speed_min").get<double>();
  p.speed_max = j.at("speed_max").get<double>();
  p.speed_max_horizontal = j.at("speed_max_horizontal").get<double>();
  p.accel_max = vec3(j.at("accel_max"));
  p.lag_tau = vec3(j.at("lag_tau"));
  p.limit_command_accel = j.at("limit_command_accel").get<bool>();
  p.terminal_accel_zero = j.at("terminal_accel_zero").get<bool>();
  p.terminal_z_fixed = j.at("terminal_z_fixed").get<bool>();
  p.terminal_z_at_goal = j.value("terminal_z_at_goal", false);  // recorded before 2026-12-24: off
  p.clearance_recovery_rate = j.value("clearance_recovery_rate", 0.0);
  p.clearance_recovery_level = j.value("clearance_recovery_level", false);  // before 2026-12-25
  p.clearance_recovery_onset = j.value("clearance_recovery_onset", false);
  p.t_f_min = j.at("t_f_min").get<double>();
  p.t_f_max = j.at("t_f_max").get<double>();
  p.height_hessian_step = j.at("height_hessian_step").get<double>();
  // Recorded before issue 19: clearance at the nodes only.
  p.clearance_subdivisions = j.value("clearance_subdivisions", 0);
  return p;
}

json input_json(const HorizonInput& in) {
  return {{"frame_origin_W", vec3(in.frame.origin_W)},
          {"frame_heading", in.frame.heading},
          {"p0_G", vec3(in.p0_G)},
          {"v0_G", vec3(in.v0_G)},
          {"a0_G", vec3(in.a0_G)},
          {"target_G", vec3(in.target_G)},
          {"target_velocity_G", vec3(in.target_velocity_G)},
          {"x_final_G", in.x_final_G},
          {"z_final_G", in.z_final_G},
          {"terminal_rest", in.terminal_rest},
          {"y_final_G", in.y_final_G},
          {"w_max", in.w_max},
          {"speed_min", in.speed_min},
          {"speed_min_node", in.speed_min_node}};
}

HorizonInput input_from(const json& j) {
  HorizonInput in;
  in.frame.origin_W = vec3(j.at("frame_origin_W"));
  in.frame.heading = j.at("frame_heading").get<double>();
  in.p0_G = vec3(j.at("p0_G"));
  in.v0_G = vec3(j.at("v0_G"));
  in.a0_G = vec3(j.at("a0_G"));
  in.target_G = vec3(j.at("target_G"));
  in.target_velocity_G = vec3(j.at("target_velocity_G"));
  in.x_final_G = j.at("x_final_G").get<double>();
  in.z_final_G = j.at("z_final_G").get<double>();
  in.terminal_rest = j.at("terminal_rest").get<bool>();
  in.y_final_G = j.at("y_final_G").get<double>();
  in.w_max = j.at("w_max").get<double>();
  in.speed_min = j.value("speed_min", -1.0);  // recorded before issue 19: none
  in.speed_min_node = j.value("speed_min_node", 1);
  return in;
}

json map_json(const HeightMap* map) {
  if (map == nullptr) return nullptr;
  const auto* grid = dynamic_cast<const perception::ObstacleGrid*>(map);
  if (grid == nullptr)
    throw core::ConfigError(core::in_code("recorded problem"), "map",
                            "expected the obstacle grid (only it can be recorded)");
  const double ground = grid->params().ground_height;
  json heights = json::array();
  const std::vector<double>& f = grid->filtered_data();
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (f[k] != ground) heights.push_back(json::array({k, f[k]}));
  }
  return {{"type", "grid"},
          {"cells", grid->cells()},
          {"cell_size", grid->cell_size()},
          {"ground", ground},
          {"leg_angle", grid->leg_angle()},
          {"origin_i", grid->origin_i()},
          {"origin_j", grid->origin_j()},
          {"heights", heights}};
}

std::shared_ptr<const HeightMap> map_from(const json& j) {
  if (j.is_null()) return nullptr;
  if (j.at("type").get<std::string>() != "grid")
    throw core::ConfigError({}, "map.type", "expected \"grid\" (the only recorded map)");
  perception::GridParams gp;
  gp.cells = j.at("cells").get<int>();
  gp.cell_size = j.at("cell_size").get<double>();
  gp.ground_height = j.at("ground").get<double>();
  auto grid = std::make_shared<perception::ObstacleGrid>(gp);
  std::vector<double> f(static_cast<std::size_t>(gp.cells) * gp.cells, gp.ground_height);
  for (const json& e : j.at("heights")) {
    const std::size_t k = e.at(0).get<std::size_t>();
    if (k >= f.size())
      throw core::ConfigError({}, "map.heights", "expected cell indices below cells^2");
    f[k] = e.at(1).get<double>();
  }
  grid->restore_filtered(j.at("leg_angle").get<double>(), j.at("origin_i").get<int>(),
                         j.at("origin_j").get<int>(), f);
  return grid;
}

}  // namespace

bool recordable_map(const HeightMap* map) {
  return map == nullptr || dynamic_cast<const perception::ObstacleGrid*>(map) != nullptr;
}

std::string problem_to_json(const std::string& name, const std::string& guess,
                            const HorizonParams& params, const HorizonInput& input,
                            const std::vector<double>& x0, const sqp::SqpWarmStart* warm) {
  json j = {{"format", kFormat},
            {"version", kVersion},
            {"name", name},
            {"guess", guess},
            {"params", params_json(params)},
            {"input", input_json(input)},
            {"map", map_json(input.map)},
            {"x0", x0}};
  if (warm && (!warm->lambda.empty() || !warm->active.empty())) {
    json act = json::array();
    for (const sqp::ActiveConstraint& a : warm->active) act.push_back({a.index, a.upper});
    j["warm"] = {{"lambda", warm->lambda}, {"active", act}};
  } else {
    j["warm"] = nullptr;
  }
  return j.dump() + "\n";
}

RecordedProblem load_problem(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw core::ConfigError(core::SourceLoc{file.string()}, "", "cannot read the file");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    const json j = json::parse(ss.str());
    if (j.at("format").get<std::string>() != kFormat || j.at("version").get<int>() != kVersion) {
      throw core::ConfigError({}, "format", "expected an ofnsim horizon problem (version 1)");
    }
    RecordedProblem p;
    p.name = file.stem().string();
    p.guess = j.at("guess").get<std::string>();
    p.params = params_from(j.at("params"));
    p.input = input_from(j.at("input"));
    p.map = map_from(j.at("map"));
    p.input.map = p.map.get();
    p.x0 = j.at("x0").get<std::vector<double>>();
    if (!j.at("warm").is_null()) {
      p.has_warm = true;
      p.warm.lambda = j.at("warm").at("lambda").get<std::vector<double>>();
      for (const json& a : j.at("warm").at("active")) {
        p.warm.active.push_back({a.at(0).get<int>(), a.at(1).get<bool>()});
      }
    }
    return p;
  } catch (const core::ConfigError& e) {
    throw core::ConfigError(core::SourceLoc{file.string()}, e.key(), e.detail());
  } catch (const std::exception& e) {
    throw core::ConfigError(core::SourceLoc{file.string()}, "", e.what());
  }
}

std::vector<std::filesystem::path> list_problems(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".json") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

ProblemRecorder::ProblemRecorder(std::filesystem::path dir, std::string tag)
    : dir_(std::move(dir)), tag_(std::move(tag)) {
  core::ensure_writable_dir(dir_);
}

bool ProblemRecorder::record(int solve_index, bool retry, const std::string& guess,
                             const HorizonParams& params, const HorizonInput& input,
                             const std::vector<double>& x0, const sqp::SqpWarmStart* warm) {
  if (!recordable_map(input.map)) {
    ++skipped_;
    return false;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "_s%05d%s", solve_index, retry ? "r" : "");
  const std::string name = tag_ + buf;
  const std::filesystem::path file = dir_ / (name + ".json");
  std::error_code ec;
  if (std::filesystem::exists(file, ec)) {
    ++skipped_;
    return false;
  }
  core::write_file_atomic(file, problem_to_json(name, guess, params, input, x0, warm));
  ++written_;
  return true;
}

}  // namespace ofn::intoptoa
