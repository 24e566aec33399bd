// 2D scanning LIDAR (Sick LD-MRS like) ray-cast against a scene's collision world, with seeded
// fault models and a latency queue (thesis §3.1, §3.3.3, §6.5, §7.3.3).
//
// Frames: W world (z up); B body (x forward, y left, z up); S sensor, mounted on the body at
// p_BS with attitude q_BS. A beam at scan angle `a` in layer elevation `e` points along
//   d_S = (cos e cos a, sin e, cos e sin a),
// so with the default mount (S = B) the scan plane is the body's vertical x-z plane (a > 0
// looks up) and the layers fan out sideways (e > 0 toward body +y, left), as on the thesis's
// vertically mounted LD-MRS. Roll the mount 90 deg for a horizontal scanner.
//
// Timing: scan k starts at t = phase + k / rate; its beam steps j = 0..n-1 (angles from
// `center - fov/2` upward in steps of `resolution`) fire at t_k + j * sweep / n, where
// sweep = sweep_fraction / rate; all layers of a step fire together. Each beam is cast from the
// pose interpolated at its own time (position linear, attitude slerp), so motion during a scan
// is modelled. A completed scan is delivered `latency` after its last beam.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.h"
#include "core/numeric.h"
#include "core/rng.h"
#include "core/types.h"
#include "scenes/scene_world.h"

namespace ofn::sensors {

/// A rigid pose: position [m] and attitude (body to world).
struct Pose {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
};

/// A class named in the sensor configuration, with where it was written (for errors raised
/// when the class is looked up in the scene's table).
struct ClassRef {
  std::string name;
  core::SourceLoc loc;
  std::string key;
  double value = 0.0;  ///< per-class parameter (detection range [m])
};

/// Fault and imperfection models; each is off by default and draws from its own stream
/// core::Rng(seed, "lidar.<fault>").
struct LidarFaults {
  double range_noise_sigma = 0.0;    ///< Gaussian range noise, standard deviation [m]
  double dropout_probability = 0.0;  ///< a return is lost with this probability
  /// Class-dependent detection range: hits on these classes beyond `value` [m] give no return
  /// (trees seen only from ~100 ft, thesis §3.3.3).
  std::vector<ClassRef> class_max_range;
  /// Sparse crown: hits within `sparse_top_depth` [m] of the top of a body of these classes are
  /// missed with `sparse_miss_probability` (the top of a tree missed, thesis §6.5).
  std::vector<ClassRef> sparse_classes;
  double sparse_top_depth = 0.0;
  double sparse_miss_probability = 1.0;
  /// Near-field "pollen" returns: with this probability per beam a false return appears at a
  /// range uniform in [min_range, pollen_max_range] (if nearer than the true return).
  double pollen_probability = 0.0;
  double pollen_max_range = 3.0;
  /// Sun: beams within `sun_cone_half_angle` [rad] of the direction to the sun get, with
  /// `sun_probability`, a false return uniform in [min_range, true range or max range]
  /// (false hits along the line of sight to the sun, thesis Fig. 94).
  bool sun_enabled = false;
  Eigen::Vector3d sun_direction_W = Eigen::Vector3d::UnitZ();  ///< unit, toward the sun
  double sun_cone_half_angle = 0.0;
  double sun_probability = 0.0;
  /// Glossy surfaces: hits on these classes at an incidence angle (between the beam and the
  /// surface normal) above `glossy_max_incidence` [rad] are missed with
  /// `glossy_miss_probability` (specular reflection away from the sensor).
  std::vector<ClassRef> glossy_classes;
  double glossy_max_incidence = 1.2217;  // 70 deg
  double glossy_miss_probability = 1.0;
};

/// LIDAR parameters (constant for a run; latency and a few others may change by timed event).
struct LidarParams {
  double rate_hz = 12.5;                        ///< scans per second
  double fov = 110.0 * 0.01745329251994329577;  ///< field of view in the scan plane [rad]
  double center_angle = 0.0;  ///< scan angle at the middle of the field of view [rad]
  double resolution = 0.5 * 0.01745329251994329577;     ///< angle between beam steps [rad]
  int layers = 1;                                       ///< number of layers
  double layer_spacing = 0.8 * 0.01745329251994329577;  ///< elevation between layers [rad]
  double min_range = 0.5;                               ///< [m] nearer hits give no return
  double max_range = 200.0 * 0.3048;                    ///< [m] (the thesis's nominal 200 ft)
  double sweep_fraction = 110.0 / 360.0;                ///< part of the scan period the beams take
  double phase = 0.0;                                   ///< time of the first scan start [s]
  double latency = 0.0;                            ///< delivery delay after a scan's last beam [s]
  Eigen::Vector3d p_BS = Eigen::Vector3d::Zero();  ///< mount position in the body frame [m]
  Eigen::Quaterniond q_BS = Eigen::Quaterniond::Identity();  ///< mount attitude
  LidarFaults faults;
  /// Beam steps per scan: floor(fov / resolution) + 1.
  int steps() const;
};

/// A mount pose as written in a configuration: position of the sensor origin in the body frame
/// [m] and the mount attitude as yaw, pitch, roll in degrees (Rz·Ry·Rx). All zero: S = B.
struct LidarMount {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
  /// q_BS of this mount.
  Eigen::Quaterniond attitude() const;
};

/// Reads a mount map {position, yaw_deg, pitch_deg, roll_deg} and calls m.finish(). A key that
/// is absent keeps its value in `defaults`, so a second map overrides a first one key by key
/// (the kernel reads the vehicle file's `lidar_mount`, then the scenario's `sensors.lidar.mount`).
LidarMount parse_lidar_mount(core::Section& m, const LidarMount& defaults = {});

/// Reads LidarParams from a section (keys documented in docs/sensors.md; calls s.finish()).
/// The section's `mount` map is read over `mount` (see parse_lidar_mount).
LidarParams parse_lidar(core::Section& s, const LidarMount& mount = {});

/// The scanner's state: beam schedule, current scan, latency queue, fault generators.
class Lidar {
 public:
  /// `classes` is the scene's class table (SceneWorld::classes()); class names in the faults
  /// are resolved against it (unknown name: core::ConfigError at the key that named it).
  Lidar(const LidarParams& params, const std::vector<std::string>& classes, std::uint64_t seed);

  /// Casts every beam whose time lies in [t0, t1) (and any earlier beam not yet cast) from the
  /// pose interpolated between pose0 at t0 and pose1 at t1. Completed scans enter the latency
  /// queue. Fails (without casting) on non-finite poses or t1 < t0.
  core::Status advance(double t0, const Pose& pose0, double t1, const Pose& pose1,
                       const scenes::SceneWorld& world);

  /// Returns true and moves the oldest delivered scan into `out` if its delivery time is <= t.
  /// Scans are delivered in order; call repeatedly to drain.
  bool poll(double t, core::LidarScan& out);

  /// Changes a parameter during the run: "latency_s" (applies to scans completed from now on;
  /// delivery stays in order), "range_noise_sigma_m", "dropout_probability", "max_range_m",
  /// "pollen_probability", "pollen_max_range_m".
  /// Applies a timed event's value to a run-time key (lidar_runtime_keys(): the same ranges as
  /// the file keys); fails, changing nothing, on an unknown key or a value out of range.
  core::Status set_runtime(std::string_view key, double value);

  /// The parameters as loaded (constant: run-time keys change runtime(), not these).
  const LidarParams& params() const { return p_; }
  /// What timed events change (lidar_runtime_keys()), initialised from the parameters.
  struct Runtime {
    double latency = 0.0;              ///< [s]
    double max_range = 0.0;            ///< [m]
    double range_noise_sigma = 0.0;    ///< [m]
    double dropout_probability = 0.0;  ///< [-]
    double pollen_probability = 0.0;   ///< [-]
    double pollen_max_range = 0.0;     ///< [m]
  };
  const Runtime& runtime() const { return rt_; }
  /// Beam direction in the sensor frame for step j and layer l, and the scan angle of step j.
  Eigen::Vector3d beam_direction_S(int step, int layer) const;
  double beam_angle(int step) const;
  double layer_elevation(int layer) const;
  /// Time of beam step j of scan k [s].
  double beam_time(std::int64_t scan, int step) const;

 private:
  struct ClassFlags {
    double max_range = -1.0;  // < 0: none
    bool sparse = false;
    bool glossy = false;
  };
  struct Pending {
    double deliver_t = 0.0;
    core::LidarScan scan;
  };
  void cast_beam(double t, const Pose& pose, int step, const scenes::SceneWorld& world);
  void finish_scan();

  const LidarParams p_;
  Runtime rt_;
  int steps_ = 0;
  std::vector<ClassFlags> class_flags_;
  std::vector<Eigen::Vector3d> dirs_S_;  // [step * layers + layer]
  core::Rng rng_noise_, rng_dropout_, rng_sparse_, rng_pollen_, rng_sun_, rng_glossy_;
  bool sparse_on_ = false;
  bool glossy_on_ = false;
  bool started_ = false;
  std::int64_t scan_ = 0;
  int step_ = 0;
  std::uint64_t sequence_ = 0;
  core::LidarScan current_;
  std::deque<Pending> queue_;
  std::vector<core::LidarScan> pool_;
  double last_deliver_ = -1e300;
};

/// The LIDAR log, lidar_hits.csv (one writer, for the kernel and the tests): its header, and one
/// row per hit of `scan`: scan sequence, t_s, angle_rad, layer, range_m, hit point x_m, y_m, z_m
/// in W, and class_index (the scene class of the object hit). Numbers are written by
/// core::append_number (shortest exact text). Beams with no return are not logged.
const char* lidar_hits_csv_header();
void append_hits_csv(const core::LidarScan& scan, std::string& out);

/// The LIDAR's run-time keys (events `sensors.lidar.KEY`), with units and ranges.
const std::vector<core::RuntimeKey>& lidar_runtime_keys();

}  // namespace ofn::sensors
