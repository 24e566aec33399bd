// Navigation sensor: what the controller and the guidance see of the vehicle state. Perfect by
// default (the output equals the truth); optional white noise, constant biases and latency.
//
// Frames: as core::VehicleState (W world z up, B body x forward y left z up). Noise on the
// attitude is a small rotation about body axes, q = q_WB * exp(delta/2); heading bias rotates
// about world z.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <string_view>

#include "core/config.h"
#include "core/numeric.h"
#include "core/rng.h"
#include "core/types.h"

namespace ofn::sensors {

/// Navigation sensor parameters (SI). Each noise draws from core::Rng(seed, "nav.<quantity>").
struct NavParams {
  double position_noise_sigma = 0.0;                        ///< per axis [m]
  double velocity_noise_sigma = 0.0;                        ///< per axis [m/s]
  double acceleration_noise_sigma = 0.0;                    ///< per axis [m/s^2]
  double attitude_noise_sigma = 0.0;                        ///< per body axis [rad]
  double rate_noise_sigma = 0.0;                            ///< per body axis [rad/s]
  Eigen::Vector3d position_bias = Eigen::Vector3d::Zero();  ///< [m], world frame
  Eigen::Vector3d velocity_bias = Eigen::Vector3d::Zero();  ///< [m/s], world frame
  double heading_bias = 0.0;                                ///< about world z [rad]
  double latency = 0.0;  ///< the output is the truth of `latency` seconds ago [s]
  /// True if every option is off (the output is the truth).
  bool perfect() const;
};

/// Reads NavParams from a section (calls s.finish()).
NavParams parse_nav(core::Section& s);

/// The navigation sensor's state: a history of true states for the latency, noise generators.
class NavSensor {
 public:
  NavSensor(const NavParams& params, std::uint64_t seed);

  /// Records the truth at time t and returns the measurement: the truth of the newest sample
  /// at or before t - latency (the oldest sample while the history is shorter than the
  /// latency), plus biases and noise. `t_s` of the result is that sample's time. Call with
  /// non-decreasing t.
  core::NavState measure(double t, const core::VehicleState& truth);

  /// Runtime change: "latency_s", "position_noise_sigma_m", "velocity_noise_sigma_mps".
  core::Status set_runtime(std::string_view key, double value);

  /// The parameters as loaded (constant: run-time keys change runtime(), not these).
  const NavParams& params() const { return p_; }
  /// What timed events change, initialised from the parameters.
  struct Runtime {
    double latency = 0.0;               ///< [s]
    double position_noise_sigma = 0.0;  ///< [m]
    double velocity_noise_sigma = 0.0;  ///< [m/s]
  };
  const Runtime& runtime() const { return rt_; }

 private:
  struct Sample {
    double t;
    core::VehicleState x;
  };
  // True if the output is the truth with the parameters and the run-time values in force.
  bool perfect_now() const;
  const NavParams p_;
  Runtime rt_;
  std::deque<Sample> history_;
  core::Rng rng_p_, rng_v_, rng_a_, rng_q_, rng_w_;
};

/// The navigation sensor's run-time keys (events `sensors.nav.KEY`), with units and ranges.
const std::vector<core::RuntimeKey>& nav_runtime_keys();

}  // namespace ofn::sensors
