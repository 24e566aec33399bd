#include "sensors/lidar.h"

#include "core/csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "scenes/scene.h"

namespace ofn::sensors {

namespace {

using core::Dim;
using core::Range;

constexpr double kDeg = std::numbers::pi / 180.0;

// Reads a list of class names with a per-class value or none.
std::vector<ClassRef> read_classes(core::Section& s, std::string_view key, std::string_view doc) {
  std::vector<ClassRef> out;
  const core::ConfigNode* n = s.raw(key, doc);
  if (s.schema_mode() || !n || n->is_null()) return out;
  const std::string full = s.path().empty() ? std::string(key) : s.path() + "." + std::string(key);
  if (!n->is_sequence()) s.fail(key, "expected a list of class names");
  for (std::size_t i = 0; i < n->items().size(); ++i) {
    const core::ConfigNode& c = n->items()[i];
    if (!c.is_scalar() || c.text().empty())
      throw core::ConfigError(c.loc(), full + "." + std::to_string(i), "expected a class name");
    out.push_back({c.text(), c.loc(), full + "." + std::to_string(i), 0.0});
  }
  return out;
}

// Reads a map {class: range}.
std::vector<ClassRef> read_class_ranges(core::Section& s, std::string_view key,
                                        std::string_view doc) {
  std::vector<ClassRef> out;
  const core::ConfigNode* n = s.raw(key, doc);
  if (s.schema_mode() || !n || n->is_null()) return out;
  const std::string full = s.path().empty() ? std::string(key) : s.path() + "." + std::string(key);
  if (!n->is_map()) s.fail(key, "expected a map {class: range}, e.g. {tree_crown: 100 ft}");
  core::Section m(n, full, s.loc_of(key));
  for (const auto& [cls, v] : n->entries()) {
    const double r = m.number(cls, 0.0, Dim::kLength, Range::positive(), "");
    out.push_back({cls, v.loc(), full + "." + cls, r});
  }
  return out;
}

}  // namespace

int LidarParams::steps() const {
  return static_cast<int>(std::floor(fov / resolution + 1e-9)) + 1;
}

Eigen::Quaterniond LidarMount::attitude() const {
  return scenes::rotation_from_ypr(yaw_deg * kDeg, pitch_deg * kDeg, roll_deg * kDeg);
}

LidarMount parse_lidar_mount(core::Section& m, const LidarMount& d) {
  LidarMount out;
  out.position =
      m.vec3("position", d.position, Dim::kLength, "sensor origin in the body frame [m]");
  out.yaw_deg = m.number("yaw_deg", d.yaw_deg, Dim::kNone, Range::closed(-360, 360), "[deg]");
  out.pitch_deg = m.number("pitch_deg", d.pitch_deg, Dim::kNone, Range::closed(-360, 360),
                           "[deg]; + turns the boresight down (about body y, left)");
  out.roll_deg = m.number("roll_deg", d.roll_deg, Dim::kNone, Range::closed(-360, 360),
                          "[deg]; 90 makes the scan plane horizontal");
  m.finish();
  return out;
}

namespace {
// Ranges shared by the file keys and their run-time keys. A delay of up to a minute; ranges up
// to 10 km (the longest airborne LIDARs reach a few km); range noise up to 100 m.
const Range kLatencyRange = Range::closed(0.0, 60.0);
const Range kRangeRange = {0.0, 1e4, true, false};
const Range kNoiseRange = Range::closed(0.0, 100.0);
}  // namespace

LidarParams parse_lidar(core::Section& s, const LidarMount& mount) {
  LidarParams p;
  p.rate_hz = s.number("rate", p.rate_hz, Dim::kFrequency, Range::closed(0.1, 1000),
                       "scans per second [Hz] (LD-MRS: 12.5)");
  p.fov = s.number("fov", p.fov, Dim::kAngle, Range::closed(0.0, 2 * std::numbers::pi),
                   "field of view in the scan plane (e.g. '110 deg'; 0: one beam step)");
  p.center_angle = s.number("center_angle", 0.0, Dim::kAngle, Range::closed(-3.15, 3.15),
                            "scan angle at the middle of the field of view (+ up)");
  p.resolution =
      s.number("resolution", p.resolution, Dim::kAngle, Range{0.0, std::numbers::pi, true, false},
               "angle between beam steps (e.g. '0.5 deg')");
  p.layers = static_cast<int>(s.integer("layers", 1, 1, 16, "number of layers (LD-MRS: 4)"));
  p.layer_spacing = s.number("layer_spacing", p.layer_spacing, Dim::kAngle, Range::closed(0.0, 0.5),
                             "elevation between layers");
  p.min_range = s.number("min_range", p.min_range, Dim::kLength, Range::non_negative(),
                         "nearer hits give no return [m]");
  p.max_range = s.number("max_range", p.max_range, Dim::kLength, kRangeRange,
                         "maximum range [m] (thesis nominal 200 ft)");
  const auto sweep = s.number_opt("sweep_fraction", Dim::kFraction, Range{0.0, 1.0, true, false},
                                  "part of the scan period the beams take (default fov/360 deg, "
                                  "a rotating mirror)");
  p.sweep_fraction = sweep ? *sweep : std::min(1.0, p.fov / (2 * std::numbers::pi));
  p.phase = s.number("phase", 0.0, Dim::kTime, Range::non_negative(), "first scan start [s]");
  p.latency = s.number("latency", 0.0, Dim::kTime, kLatencyRange,
                       "delivery delay after a scan's last beam [s] (thesis case 3: 0.2 s)");
  {
    core::Section m = s.section("mount", "mount pose on the body (over the vehicle file's)");
    const LidarMount lm = parse_lidar_mount(m, mount);
    p.p_BS = lm.position;
    p.q_BS = lm.attitude();
  }
  {
    core::Section f = s.section("faults", "fault and imperfection models, all off by default");
    LidarFaults& q = p.faults;
    q.range_noise_sigma = f.number("range_noise_sigma", 0.0, Dim::kLength, kNoiseRange,
                                   "Gaussian range noise, standard deviation [m]");
    q.dropout_probability = f.number("dropout_probability", 0.0, Dim::kFraction, Range::unit(),
                                     "probability that a return is lost");
    q.class_max_range = read_class_ranges(
        f, "class_max_range", "{class: range}: hits beyond range give no return (trees ~100 ft)");
    q.sparse_classes =
        read_classes(f, "sparse_classes", "classes whose top is sparse, e.g. [tree_crown]");
    q.sparse_top_depth = f.number("sparse_top_depth", 0.0, Dim::kLength, Range::non_negative(),
                                  "depth below a sparse body's top where hits are missed [m]");
    q.sparse_miss_probability =
        f.number("sparse_miss_probability", 1.0, Dim::kFraction, Range::unit(),
                 "probability a hit in the sparse top is missed");
    q.pollen_probability = f.number("pollen_probability", 0.0, Dim::kFraction, Range::unit(),
                                    "per beam, probability of a near-field false return");
    q.pollen_max_range = f.number("pollen_max_range", 3.0, Dim::kLength, kRangeRange,
                                  "false pollen returns lie in [min_range, this] [m]");
    q.sun_probability = f.number("sun_probability", 0.0, Dim::kFraction, Range::unit(),
                                 "per beam inside the sun cone, probability of a false return");
    const double az = f.number("sun_azimuth", 0.0, Dim::kAngle, Range::any(),
                               "direction to the sun: azimuth from world x toward y");
    const double el = f.number("sun_elevation", 0.5236, Dim::kAngle, Range::closed(-1.5708, 1.5708),
                               "elevation above the horizon");
    q.sun_cone_half_angle =
        f.number("sun_cone_half_angle", 2.0 * kDeg, Dim::kAngle, Range::closed(0.0, 1.5708),
                 "beams this close to the sun direction are affected");
    q.sun_enabled = q.sun_probability > 0.0;
    q.sun_direction_W = core::direction_from_azimuth_elevation(az, el);
    q.glossy_classes = read_classes(f, "glossy_classes", "classes with a glossy finish");
    q.glossy_max_incidence = f.number("glossy_max_incidence", q.glossy_max_incidence, Dim::kAngle,
                                      Range::closed(0.0, 1.5708),
                                      "glossy hits beyond this incidence from the normal are "
                                      "missed (e.g. '70 deg')");
    q.glossy_miss_probability =
        f.number("glossy_miss_probability", 1.0, Dim::kFraction, Range::unit(),
                 "probability a shallow glossy hit is missed");
    f.finish();
  }
  s.finish();
  if (!s.schema_mode()) {
    if (!(p.min_range < p.max_range)) s.fail("min_range", "expected min_range < max_range");
    if (p.steps() > 100000) s.fail("resolution", "at most 100000 beam steps per scan");
  }
  return p;
}

namespace {
LidarParams with_unit_mount(LidarParams p) {
  p.q_BS.normalize();
  return p;
}
}  // namespace

Lidar::Lidar(const LidarParams& params, const std::vector<std::string>& classes, std::uint64_t seed)
    : p_(with_unit_mount(params)),
      rt_{params.latency,
          params.max_range,
          params.faults.range_noise_sigma,
          params.faults.dropout_probability,
          params.faults.pollen_probability,
          params.faults.pollen_max_range},
      steps_(params.steps()),
      class_flags_(classes.size()),
      rng_noise_(seed, "lidar.range_noise"),
      rng_dropout_(seed, "lidar.dropout"),
      rng_sparse_(seed, "lidar.sparse_crown"),
      rng_pollen_(seed, "lidar.pollen"),
      rng_sun_(seed, "lidar.sun"),
      rng_glossy_(seed, "lidar.glossy") {
  const auto lookup = [&](const ClassRef& c) -> ClassFlags& {
    for (std::size_t i = 0; i < classes.size(); ++i)
      if (classes[i] == c.name) return class_flags_[i];
    std::string known;
    for (const auto& k : classes) known += (known.empty() ? "" : ", ") + k;
    throw core::ConfigError(
        c.loc, c.key,
        "expected a class of the scene (" + known + "), got " + core::quote_value(c.name));
  };
  for (const auto& c : p_.faults.class_max_range) lookup(c).max_range = c.value;
  for (const auto& c : p_.faults.sparse_classes) lookup(c).sparse = true;
  for (const auto& c : p_.faults.glossy_classes) lookup(c).glossy = true;
  sparse_on_ = !p_.faults.sparse_classes.empty() && p_.faults.sparse_top_depth > 0.0 &&
               p_.faults.sparse_miss_probability > 0.0;
  glossy_on_ = !p_.faults.glossy_classes.empty() && p_.faults.glossy_miss_probability > 0.0;
  dirs_S_.resize(static_cast<std::size_t>(steps_) * static_cast<std::size_t>(p_.layers));
  for (int j = 0; j < steps_; ++j)
    for (int l = 0; l < p_.layers; ++l)
      dirs_S_[static_cast<std::size_t>(j * p_.layers + l)] = beam_direction_S(j, l);
  current_.returns.reserve(dirs_S_.size());
}

double Lidar::beam_angle(int step) const {
  return p_.center_angle - 0.5 * p_.fov + step * p_.resolution;
}

double Lidar::layer_elevation(int layer) const {
  return (layer - 0.5 * (p_.layers - 1)) * p_.layer_spacing;
}

Eigen::Vector3d Lidar::beam_direction_S(int step, int layer) const {
  const double a = beam_angle(step), e = layer_elevation(layer);
  return Eigen::Vector3d(std::cos(e) * std::cos(a), std::sin(e), std::cos(e) * std::sin(a));
}

double Lidar::beam_time(std::int64_t scan, int step) const {
  const double period = 1.0 / p_.rate_hz;
  return p_.phase + static_cast<double>(scan) * period +
         static_cast<double>(step) * (p_.sweep_fraction * period / steps_);
}

void Lidar::cast_beam(double t, const Pose& pose, int step, const scenes::SceneWorld& world) {
  const LidarFaults& f = p_.faults;
  const Eigen::Matrix3d R_WS = (pose.q_WB * p_.q_BS).toRotationMatrix();
  const Eigen::Vector3d o = pose.p_W + pose.q_WB * p_.p_BS;
  for (int l = 0; l < p_.layers; ++l) {
    const Eigen::Vector3d d = R_WS * dirs_S_[static_cast<std::size_t>(step * p_.layers + l)];
    core::LidarReturn r;
    r.t_s = t;
    r.angle = beam_angle(step);
    r.layer = l;
    r.origin_W = o;
    r.range = rt_.max_range;
    const scenes::RayHit h = world.ray_cast(o, o + rt_.max_range * d);
    // Each enabled fault draws the same count of numbers from its own stream on every beam,
    // whatever the scene or the other faults do; a disabled fault draws nothing.
    const double u_drop = rt_.dropout_probability > 0.0 ? rng_dropout_.uniform() : 1.0;
    const double u_sparse = sparse_on_ ? rng_sparse_.uniform() : 1.0;
    const double u_glossy = glossy_on_ ? rng_glossy_.uniform() : 1.0;
    const double n_noise = rt_.range_noise_sigma > 0.0 ? rng_noise_.normal() : 0.0;
    double u_pollen = 1.0, u_pollen_r = 0.0, u_sun = 1.0, u_sun_r = 0.0;
    if (rt_.pollen_probability > 0.0) {
      u_pollen = rng_pollen_.uniform();
      u_pollen_r = rng_pollen_.uniform();
    }
    if (f.sun_enabled) {
      u_sun = rng_sun_.uniform();
      u_sun_r = rng_sun_.uniform();
    }
    bool hit = h.hit && h.distance >= p_.min_range;
    double range = h.distance;
    if (hit && h.object_class >= 0 &&
        static_cast<std::size_t>(h.object_class) < class_flags_.size()) {
      const ClassFlags& cf = class_flags_[static_cast<std::size_t>(h.object_class)];
      if (cf.max_range >= 0.0 && range > cf.max_range) hit = false;
      if (hit && cf.sparse && u_sparse < f.sparse_miss_probability &&
          h.point_W.z() > world.body_bounds(h.object).max_W.z() - f.sparse_top_depth)
        hit = false;
      if (hit && cf.glossy && u_glossy < f.glossy_miss_probability) {
        const double cos_inc = std::clamp(-h.normal_W.dot(d), -1.0, 1.0);
        if (std::acos(cos_inc) > f.glossy_max_incidence) hit = false;
      }
    }
    if (hit && u_drop < rt_.dropout_probability) hit = false;
    int cls = hit ? h.object_class : -1;
    if (hit && rt_.range_noise_sigma > 0.0)
      range = std::clamp(range + rt_.range_noise_sigma * n_noise, p_.min_range, rt_.max_range);
    // False returns: pollen near the sensor, the sun along its line of sight.
    const double reach = hit ? range : rt_.max_range;
    if (u_pollen < rt_.pollen_probability) {
      const double rp = p_.min_range + u_pollen_r * (rt_.pollen_max_range - p_.min_range);
      if (rp < reach) {
        hit = true;
        range = rp;
        cls = -1;
      }
    }
    if (f.sun_enabled && d.dot(f.sun_direction_W) >= std::cos(f.sun_cone_half_angle) &&
        u_sun < f.sun_probability) {
      const double rs = p_.min_range + u_sun_r * ((hit ? range : rt_.max_range) - p_.min_range);
      hit = true;
      range = rs;
      cls = -1;
    }
    r.hit = hit;
    r.object_class = cls;
    if (hit) {
      r.range = range;
      r.point_W = o + range * d;
    } else {
      r.point_W = o + rt_.max_range * d;  // beam end, so consumers know the direction
    }
    current_.returns.push_back(r);
  }
}

void Lidar::finish_scan() {
  current_.sequence = sequence_++;
  current_.t_end_s = beam_time(scan_, steps_ - 1);
  const double deliver = std::max(current_.t_end_s + rt_.latency, last_deliver_);
  last_deliver_ = deliver;
  Pending pend;
  pend.deliver_t = deliver;
  pend.scan = std::move(current_);
  queue_.push_back(std::move(pend));
  // Reuse a delivered buffer if there is one.
  if (!pool_.empty()) {
    current_ = std::move(pool_.back());
    pool_.pop_back();
  } else {
    current_ = core::LidarScan{};
  }
  current_.returns.clear();
  current_.returns.reserve(dirs_S_.size());
}

core::Status Lidar::advance(double t0, const Pose& pose0, double t1, const Pose& pose1,
                            const scenes::SceneWorld& world) {
  if (!(std::isfinite(t0) && std::isfinite(t1)) || t1 < t0)
    return core::failure("lidar: bad time interval");
  if (!pose0.p_W.allFinite() || !pose1.p_W.allFinite() || !pose0.q_WB.coeffs().allFinite() ||
      !pose1.q_WB.coeffs().allFinite())
    return core::failure("lidar: non-finite pose");
  if (!started_) {
    // First call: start with the first scan that begins at or after t0.
    const double period = 1.0 / p_.rate_hz;
    scan_ = std::max<std::int64_t>(
        0, static_cast<std::int64_t>(std::ceil((t0 - p_.phase) / period - 1e-9)));
    step_ = 0;
    started_ = true;
  }
  const Eigen::Quaterniond q0 = pose0.q_WB.normalized(), q1 = pose1.q_WB.normalized();
  const double span = t1 - t0;
  for (;;) {
    const double tb = beam_time(scan_, step_);
    if (!(tb < t1)) break;
    if (step_ == 0) {
      current_.t_start_s = tb;
      current_.returns.clear();
    }
    const double s = span > 0.0 ? std::clamp((tb - t0) / span, 0.0, 1.0) : 0.0;
    Pose pose;
    pose.p_W = (1.0 - s) * pose0.p_W + s * pose1.p_W;
    pose.q_WB = q0.slerp(s, q1);
    cast_beam(tb, pose, step_, world);
    if (++step_ == steps_) {
      finish_scan();
      ++scan_;
      step_ = 0;
    }
  }
  return core::Status::good();
}

bool Lidar::poll(double t, core::LidarScan& out) {
  if (queue_.empty() || queue_.front().deliver_t > t) return false;
  std::swap(out, queue_.front().scan);
  pool_.push_back(std::move(queue_.front().scan));
  queue_.pop_front();
  return true;
}

const std::vector<core::RuntimeKey>& lidar_runtime_keys() {
  // The ranges of the file keys they stand for (parse_lidar); max_range_m and
  // pollen_max_range_m must also stay above min_range (checked in set_runtime).
  static const std::vector<core::RuntimeKey> k = {
      {"latency_s", kLatencyRange, "s", "delivery delay, as sensors.lidar.latency"},
      {"range_noise_sigma_m", kNoiseRange, "m", "as sensors.lidar.faults.range_noise_sigma"},
      {"dropout_probability", Range::unit(), "", "as sensors.lidar.faults.dropout_probability"},
      {"max_range_m", kRangeRange, "m", "as sensors.lidar.max_range"},
      {"pollen_probability", Range::unit(), "", "as sensors.lidar.faults.pollen_probability"},
      {"pollen_max_range_m", kRangeRange, "m", "as sensors.lidar.faults.pollen_max_range"},
  };
  return k;
}

core::Status Lidar::set_runtime(std::string_view key, double value) {
  if (const std::string want = core::check_runtime_value(lidar_runtime_keys(), key, value);
      !want.empty())
    return core::failure("lidar: run-time key " + std::string(key) + ": expected " + want);
  if ((key == "max_range_m" || key == "pollen_max_range_m") && !(value > p_.min_range))
    return core::failure("lidar: run-time key " + std::string(key) +
                         ": expected a range above min_range (" + std::to_string(p_.min_range) +
                         " m)");
  if (key == "latency_s") {
    rt_.latency = value;
  } else if (key == "range_noise_sigma_m") {
    rt_.range_noise_sigma = value;
  } else if (key == "dropout_probability") {
    rt_.dropout_probability = value;
  } else if (key == "max_range_m") {
    rt_.max_range = value;
  } else if (key == "pollen_probability") {
    rt_.pollen_probability = value;  // a burst of false returns near the sensor
  } else if (key == "pollen_max_range_m") {
    rt_.pollen_max_range = value;
  }
  return core::Status::good();
}

const char* lidar_hits_csv_header() {
  return "scan,t_s,angle_rad,layer,range_m,x_m,y_m,z_m,class_index\n";
}

void append_hits_csv(const core::LidarScan& scan, std::string& out) {
  for (const core::LidarReturn& r : scan.returns) {
    if (!r.hit) continue;
    const double row[] = {static_cast<double>(scan.sequence),
                          r.t_s,
                          r.angle,
                          static_cast<double>(r.layer),
                          r.range,
                          r.point_W.x(),
                          r.point_W.y(),
                          r.point_W.z(),
                          static_cast<double>(r.object_class)};
    core::append_csv_row(out, row);
  }
}

}  // namespace ofn::sensors
