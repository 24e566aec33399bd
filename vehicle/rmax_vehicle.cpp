#include "vehicle/rmax_vehicle.h"

#include <algorithm>
#include <cmath>

#include "vehicle/trim.h"

namespace ofn::vehicle {

using core::Dim;
using core::Range;

void apply_cg_offset(RmaxParams& p, const Eigen::Vector3d& d) {
  p.r_hub_B -= d;
  p.r_tail_B -= d;
  p.r_stab_B -= d;
  p.r_fin_B -= d;
  for (auto& s : p.skid_points_B) s -= d;
}

RmaxVehicleConfig parse_rmax_vehicle(core::Section& s) {
  RmaxVehicleConfig c;
  {
    auto cs = s.section("controller", "adaptive flight controller (docs/controller.md)");
    c.controller = parse_controller_params(cs);
    cs.finish();
  }
  const std::string design = s.choice("design_params", "nominal", {"nominal", "vehicle"},
                                      "parameters the controller's inversion is identified from");
  c.actuator_delay = s.number("actuator_delay", 0.0, Dim::kTime, Range::closed(0.0, 1.0),
                              "extra transport delay between controller and actuators");
  c.cg_offset = s.vec3("cg_offset", Eigen::Vector3d::Zero(), Dim::kLength,
                       "c.g. displacement (body frame) of the flown vehicle");
  c.flown = parse_rmax_params(s);  // calls s.finish()
  c.design = design == "vehicle" ? c.flown : RmaxParams{};
  apply_cg_offset(c.flown, c.cg_offset);
  return c;
}

RmaxVehicle::RmaxVehicle(const RmaxVehicleConfig& cfg, std::uint64_t seed)
    : cfg_(cfg), model_(cfg.flown, seed), ctrl_(cfg.controller, design_inversion(cfg.design)) {
  delay_.resize(512);
  model_.set_available_power_W(cfg_.flown.initial_available_power());
  model_.set_steady_wind(cfg_.flown.wind_W);
}

core::NavState RmaxVehicle::truth_nav() const {
  const core::VehicleState x = model_.state();
  core::NavState n;
  n.t_s = t_;
  n.p_W = x.p_W;
  n.v_W = x.v_W;
  n.a_W = x.a_W;
  n.q_WB = x.q_WB;
  n.w_B = x.w_B;
  return n;
}

core::Status RmaxVehicle::reset(const InitialCondition& ic) {
  const InversionModel& m = ctrl_.model();
  const double power = model_.available_power_W();
  if (ic.on_ground) {
    RmaxControls c = m.trim;
    c.collective = cfg_.flown.actuators[0].min;
    model_.reset_on_ground(ic.p_W.head<2>(), ic.yaw, ic.p_W.z(), c);
  } else {
    const TrimResult t = trim_rmax(cfg_.flown, TrimRequest{});
    if (!t.converged) return core::failure("rmax: the flown vehicle does not trim in hover");
    RmaxStateVector x = place_trim(t, ic.p_W, ic.yaw);
    x.segment<3>(rmax_state::kV) = ic.v_W;
    model_.set_state_vector(x);
    model_.set_controls(t.controls);
  }
  model_.set_available_power_W(power);
  t_ = 0.0;
  head_ = count_ = 0;
  applied_ = model_.controls();
  const core::NavState nav = truth_nav();
  ctrl_.reset(nav, model_.actuator_positions(), ic.on_ground, ic.on_ground ? ic.p_W.z() : -1e9);
  if (!model_.state().p_W.allFinite()) return core::failure("rmax: non-finite reset state");
  return core::Status::good();
}

core::Status RmaxVehicle::control(double t_s, const core::CommandSample& cmd,
                                  const core::NavState& nav) {
  const bool wow = model_.outputs().contacts > 0;
  RmaxControls c;
  core::NavState nav_in = nav;
  if (debug_nan_controller_) nav_in.v_W.x() = std::nan("");  // injected fault: a NaN input
  // What a real RMAX senses about its engine: the rotor speed (tachometer) and whether the
  // governor's throttle is at its maximum. The true available power goes to the controller only
  // with power_source oracle; otherwise it gets NaN, which any read would turn into a failed
  // step (the controller's guard), so no estimated path can depend on it.
  PowerSensing sensed;
  sensed.rotor_speed_rad_s = model_.state().rotor_speed_rad_s;
  sensed.throttle_saturated =
      model_.outputs().governor_saturated && model_.outputs().power_command_W > 0.0;
  const bool oracle = cfg_.controller.power_source == ControllerParams::PowerSource::kOracle;
  const double oracle_power = oracle ? model_.available_power_W() : std::nan("");
  core::Status st = ctrl_.update(t_s, cmd, nav_in, wow, sensed, oracle_power, c);
  if (!st.ok) return st;
  if (cfg_.actuator_delay <= 0.0) {
    applied_ = c;
    model_.set_controls(c);
  } else {
    if (count_ == delay_.size()) return core::failure("rmax: actuator delay line full");
    delay_[(head_ + count_) % delay_.size()] = {t_s, c};
    ++count_;
  }
  return core::Status::good();
}

core::Status RmaxVehicle::integrate(double h) {
  if (cfg_.actuator_delay > 0.0) {
    // Apply the newest command issued at least `actuator_delay` ago.
    bool changed = false;
    while (count_ > 0 && delay_[head_].first <= t_ - cfg_.actuator_delay + 1e-9) {
      applied_ = delay_[head_].second;
      head_ = (head_ + 1) % delay_.size();
      --count_;
      changed = true;
    }
    if (changed) model_.set_controls(applied_);
  }
  core::Status st = model_.integrate(h);
  if (st.ok) t_ += h;
  return st;
}

std::vector<std::string> RmaxVehicle::runtime_keys() const {
  return {"available_power_fraction",
          "available_power",
          "takeoff",
          "land",
          "hover",
          "track",
          "nn_enabled",
          "ground_height",
          "debug_nan_dynamics",
          "debug_nan_controller"};
}

core::Status RmaxVehicle::check_runtime(const std::string& key, double value) const {
  using core::Status;
  const auto keys = runtime_keys();
  if (std::find(keys.begin(), keys.end(), key) == keys.end())
    return core::failure("expected a run-time key");
  if (!std::isfinite(value)) return core::failure("expected a finite number");
  // The same range as the scenario's engine.available_power_fraction.
  if (key == "available_power_fraction" && !(value >= 0.0 && value <= 2.0))
    return core::failure("expected a fraction of rated power in [0, 2]");
  if (key == "available_power" && !(value >= 0.0)) return core::failure("expected a power >= 0 W");
  return Status::good();
}

core::Status RmaxVehicle::set_runtime(const std::string& key, double value) {
  if (core::Status st = check_runtime(key, value); !st.ok) return st;
  if (key == "available_power_fraction") {
    model_.set_available_power_fraction(value);
  } else if (key == "available_power") {
    model_.set_available_power_W(value);
  } else if (key == "takeoff") {
    ctrl_.request_takeoff();
  } else if (key == "land") {
    ctrl_.request_landing();
  } else if (key == "hover") {
    ctrl_.request_hover();
  } else if (key == "track") {
    ctrl_.request_track();
  } else if (key == "nn_enabled") {
    ctrl_.set_nn_enabled(value != 0.0);
  } else if (key == "ground_height") {
    model_.set_ground_height(value);
    ctrl_.set_ground_height(value);
  } else if (key == "debug_nan_dynamics") {
    // Injected fault: a NaN wind enters the rotor and fuselage aerodynamics.
    if (value != 0.0) model_.set_steady_wind({std::nan(""), 0.0, 0.0});
  } else if (key == "debug_nan_controller") {
    debug_nan_controller_ = value != 0.0;
  }
  return core::Status::good();
}

std::vector<std::string> RmaxVehicle::log_columns() const {
  std::vector<std::string> c = rmax_log_columns();
  for (auto& s : AdaptiveController::log_columns()) c.push_back(s);
  return c;
}

void RmaxVehicle::log_values(std::vector<double>& out) const {
  rmax_log_values(model_, out);
  ctrl_.append_log_values(out);
}

}  // namespace ofn::vehicle
