// guidance/solves.csv (see solve_log.h).
#include "guidance/intoptoa/solve_log.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "core/atomic_file.h"
#include "core/config.h"

namespace ofn::intoptoa {
namespace {

// Rounded to the printed millimetre, with -0 made +0 (no "-0.000" for a value just below 0).
double mm(double v) {
  return std::round(v * 1e3) / 1e3 + 0.0;
}

}  // namespace

SolveLogParams parse_solve_log_params(core::Section& s) {
  SolveLogParams p;
  p.enabled =
      s.boolean("enabled", p.enabled, "write guidance/solves.csv (the command trajectories)");
  p.interval = s.number(
      "interval", p.interval, core::Dim::kTime, core::Range::non_negative(),
      "at most one logged solve per interval (the first at or after k * interval; 0: all)");
  p.spacing = s.number("spacing", p.spacing, core::Dim::kTime, core::Range::positive(),
                       "time between the samples of a logged trajectory");
  return p;
}

SolveLog::SolveLog(const std::filesystem::path& dir, const SolveLogParams& params,
                   const std::function<void(const std::string&)>& claim)
    : params_(params) {
  core::ensure_writable_dir(dir);
  if (claim) claim("solves.csv");
  out_.emplace(dir / "solves.csv");
  out_->write("solve,t_solve_s,x_m,y_m,z_m,t_s,t_active_s,status\n");
}

void SolveLog::record(const Trajectory& traj, int solve_index, std::string_view status,
                      double t_active_s) {
  if (!traj.valid() || !out_) return;
  const double t0 = traj.t_start();
  if (params_.interval > 0.0) {
    if (t0 < next_ - 1e-9) return;
    // The next instant on the lattice k * interval after t0 (as perception's schedules).
    next_ = (std::floor(t0 / params_.interval + 1e-9) + 1.0) * params_.interval;
  }
  const double T = traj.duration();
  const long long n = static_cast<long long>(std::floor(T / params_.spacing + 1e-9));
  char head[96], buf[192];
  std::snprintf(head, sizeof head, "%d,%.3f,", solve_index, t0);
  std::snprintf(buf, sizeof buf, "%.3f,", t_active_s);
  const std::string tail = std::string(buf) + std::string(status) + "\n";
  auto row = [&](double t) {
    const Eigen::Vector3d p = traj.sample(t).p_W;
    std::snprintf(buf, sizeof buf, "%.3f,%.3f,%.3f,%.3f,", mm(p.x()), mm(p.y()), mm(p.z()), t);
    out_->write(head);
    out_->write(buf);
    out_->write(tail);
  };
  for (long long k = 0; k <= n; ++k) row(t0 + static_cast<double>(k) * params_.spacing);
  if (static_cast<double>(n) * params_.spacing < T - 1e-6) row(t0 + T);
  ++written_;
}

void SolveLog::finish() {
  if (!out_) return;
  out_->commit();
  out_.reset();
}

}  // namespace ofn::intoptoa
