#include "sim/run_recorder.h"

#include <algorithm>
#include <cmath>

#include "core/csv.h"
#include "sensors/lidar.h"

namespace ofn::sim {

namespace {

// A temporary file of core::AtomicFile (".NAME.XXXXXXXX.tmp"), not an output.
bool is_temporary(const std::filesystem::path& p) {
  const std::string n = p.filename().string();
  return n.size() > 5 && n.front() == '.' && n.ends_with(".tmp");
}

// Regular files under `dir` (recursively, symlinks not followed), sorted; none if it is missing.
std::vector<std::filesystem::path> regular_files_under(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec))
    if (it->is_regular_file(ec) && !it->is_symlink(ec) && !is_temporary(it->path()))
      files.push_back(it->path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

void Sample::set_attitude() {
  const Eigen::Matrix3d R = x->q_WB.toRotationMatrix();
  roll = std::atan2(R(2, 1), R(2, 2));
  pitch = -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
  yaw = std::atan2(R(1, 0), R(0, 0));
}

const std::vector<Column>& kernel_columns() {
  // clang-format off
  static const std::vector<Column> cols = {
      {"t_s", "s", [](const Sample& s) { return s.t_s; }},
      {"x_m", "m", [](const Sample& s) { return s.x->p_W.x(); }},
      {"y_m", "m", [](const Sample& s) { return s.x->p_W.y(); }},
      {"z_m", "m", [](const Sample& s) { return s.x->p_W.z(); }},
      {"vx_mps", "m/s", [](const Sample& s) { return s.x->v_W.x(); }},
      {"vy_mps", "m/s", [](const Sample& s) { return s.x->v_W.y(); }},
      {"vz_mps", "m/s", [](const Sample& s) { return s.x->v_W.z(); }},
      {"ax_mps2", "m/s^2", [](const Sample& s) { return s.x->a_W.x(); }},
      {"ay_mps2", "m/s^2", [](const Sample& s) { return s.x->a_W.y(); }},
      {"az_mps2", "m/s^2", [](const Sample& s) { return s.x->a_W.z(); }},
      {"qw", "1", [](const Sample& s) { return s.x->q_WB.w(); }},
      {"qx", "1", [](const Sample& s) { return s.x->q_WB.x(); }},
      {"qy", "1", [](const Sample& s) { return s.x->q_WB.y(); }},
      {"qz", "1", [](const Sample& s) { return s.x->q_WB.z(); }},
      {"roll_rad", "rad", [](const Sample& s) { return s.roll; }},
      {"pitch_rad", "rad", [](const Sample& s) { return s.pitch; }},
      {"yaw_rad", "rad", [](const Sample& s) { return s.yaw; }},
      {"speed_mps", "m/s", [](const Sample& s) { return s.x->v_W.norm(); }},
      {"hspeed_mps", "m/s", [](const Sample& s) { return s.x->v_W.head<2>().norm(); }},
      {"climb_rate_mps", "m/s", [](const Sample& s) { return s.x->v_W.z(); }},
      {"accel_mps2", "m/s^2", [](const Sample& s) { return s.x->a_W.norm(); }},
      {"cmd_valid", "1", [](const Sample& s) { return s.command->valid ? 1.0 : 0.0; }},
      {"cmd_x_m", "m", [](const Sample& s) { return s.command->p_W.x(); }},
      {"cmd_y_m", "m", [](const Sample& s) { return s.command->p_W.y(); }},
      {"cmd_z_m", "m", [](const Sample& s) { return s.command->p_W.z(); }},
      {"cmd_vx_mps", "m/s", [](const Sample& s) { return s.command->v_W.x(); }},
      {"cmd_vy_mps", "m/s", [](const Sample& s) { return s.command->v_W.y(); }},
      {"cmd_vz_mps", "m/s", [](const Sample& s) { return s.command->v_W.z(); }},
      {"cmd_yaw_rad", "rad", [](const Sample& s) { return s.command->yaw; }},
      {"clearance_m", "m", [](const Sample& s) { return s.clearance_m; }},
      {"clearance_h_m", "m",
       [](const Sample& s) { return s.clearance.found ? s.clearance.horizontal : s.clearance_m; }},
      {"clearance_v_m", "m",
       [](const Sample& s) { return s.clearance.found ? s.clearance.vertical : s.clearance_m; }},
      {"in_clearance_box", "1", [](const Sample& s) { return s.in_clearance_box ? 1.0 : 0.0; }},
      {"ground_height_m", "m", [](const Sample& s) { return s.ground_height_m; }},
  };
  // clang-format on
  return cols;
}

RunRecorder::RunRecorder(const std::filesystem::path& dir, bool force_out,
                         const std::string& resolved_yaml)
    : out_(core::OutputDir::open(
          dir, "run",
          force_out ? core::OutputDir::Foreign::kAllow : core::OutputDir::Foreign::kRefuse)),
      guidance_dir_(dir / "guidance") {
  // Outputs of an earlier run in this folder (as its manifest lists them, the plug-in's files
  // under guidance/ included) must not outlive a failed or killed new run, nor be drawn by
  // `ofnsim render` for a run with another plug-in.
  out_.remove_previous();
  std::error_code ec;
  guidance_existed_ = std::filesystem::exists(guidance_dir_, ec);
  guidance_before_ = regular_files_under(guidance_dir_);
  out_.write("scenario.resolved.yaml", resolved_yaml);
}

bool RunRecorder::claim_guidance_file(const std::string& rel) {
  // OutputDir::claim refuses an unsafe name (or a folder's). The folder is listed too if this
  // run made it, so that the next run can remove it once it is empty.
  if (!guidance_existed_) out_.record_dir("guidance");
  return out_.claim("guidance/" + rel);
}

void RunRecorder::begin_timeseries(const std::vector<std::string>& vehicle_columns,
                                   const std::vector<std::string>& guidance_columns) {
  timeseries_.emplace(out_.create("timeseries.csv"));
  std::string header;
  auto add = [&](const std::string& c) { header += (header.empty() ? "" : ",") + c; };
  for (const Column& c : kernel_columns()) add(c.name);
  for (const auto& c : vehicle_columns) add(c);
  for (const auto& c : guidance_columns) add("guidance_" + c);
  header += "\n";
  timeseries_->write(header);
}

void RunRecorder::log_row(const Sample& s, const std::vector<double>& extra) {
  row_.clear();
  bool first = true;
  for (const Column& c : kernel_columns()) {
    if (!first) row_ += ',';
    first = false;
    core::append_number(row_, c.value(s));
  }
  for (double v : extra) {
    row_ += ',';
    core::append_number(row_, v);
  }
  row_ += '\n';
  timeseries_->write(row_);
}

void RunRecorder::begin_lidar_log() {
  lidar_.emplace(out_.create("lidar_hits.csv"));
  lidar_->write(sensors::lidar_hits_csv_header());
}

void RunRecorder::log_scan(const core::LidarScan& scan) {
  if (!lidar_) return;
  row_.clear();
  sensors::append_hits_csv(scan, row_);
  lidar_->write(row_);
}

void RunRecorder::finish(const std::vector<std::string>& event_lines,
                         const nlohmann::json& summary) {
  if (timeseries_) timeseries_->commit();
  if (lidar_) lidar_->commit();
  std::string events;
  for (const auto& l : event_lines) events += l + "\n";
  out_.write("events.jsonl", events);
  // The plug-in's files: those under guidance/ now that were not there before the run.
  std::error_code ec;
  if (std::filesystem::is_directory(guidance_dir_, ec)) {
    if (!guidance_existed_) out_.record_dir("guidance");
    for (const auto& f : regular_files_under(guidance_dir_))
      if (!std::binary_search(guidance_before_.begin(), guidance_before_.end(), f))
        out_.record(std::filesystem::relative(f, out_.path()).generic_string(), false);
    out_.flush();
  }
  // A plug-in's error message need not be UTF-8: bad bytes become U+FFFD (fuzz_plugin_json).
  out_.write("summary.json",
             summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

}  // namespace ofn::sim
