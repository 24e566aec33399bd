#include "sim/scenario.h"

#include <algorithm>
#include <cmath>

namespace ofn::sim {

using core::ConfigError;
using core::ConfigNode;
using core::Dim;
using core::Range;

const std::vector<std::string>& scenario_keys() {
  static const std::vector<std::string> k = {
      "scene", "vehicle", "sensors", "guidance", "mission", "events", "run", "description", "name"};
  return k;
}

std::optional<double> parse_any_quantity(std::string_view text) {
  for (Dim d : {Dim::kNone, Dim::kLength, Dim::kSpeed, Dim::kAccel, Dim::kTime, Dim::kAngle,
                Dim::kAngRate, Dim::kMass, Dim::kForce, Dim::kPower, Dim::kFrequency,
                Dim::kFraction, Dim::kInertia, Dim::kArea, Dim::kDensity})
    if (auto v = core::parse_quantity(text, d)) return v;
  return std::nullopt;
}

namespace {

// Period in ticks of a rate in Hz; must be a whole number of base steps.
core::Tick rate_divisor(core::Section& s, const char* key, double def_hz, double h,
                        const char* doc) {
  // From once in 1000 s to 100 kHz (the shortest base step is 10 us); a whole number of ticks
  // is checked below.
  const double hz = s.number(key, def_hz, Dim::kFrequency, Range::closed(1e-3, 1e5), doc);
  if (s.schema_mode()) return 1;
  const double ticks = 1.0 / (hz * h);
  const double r = std::round(ticks);
  if (r < 1.0 || std::abs(ticks - r) > 1e-6 * r)
    s.fail(key, "rate " + std::to_string(hz) + " Hz is not a whole number of base steps (h = " +
                    std::to_string(h) + " s gives " + std::to_string(ticks) +
                    " ticks); expected a rate whose period is a multiple of h, at most 1/h");
  return static_cast<core::Tick>(r);
}

bool looks_like_scene(const ConfigNode& root) {
  if (!root.is_map() || root.find("scene")) return false;
  for (const char* k : {"objects", "ground", "terrain", "benchmark", "course", "classes"})
    if (root.find(k)) return true;
  return false;
}

}  // namespace

RunParams parse_run(core::Section& s) {
  RunParams r;
  r.h = s.number("base_step", r.h, Dim::kTime, Range{1e-5, 0.01, false, false},
                 "base step h of the kernel (at most 0.01 s)");
  r.duration = s.number("duration", r.duration, Dim::kTime, Range{0.0, 86400.0, true, false},
                        "maximum simulated time; the run ends with status timeout after it");
  const double ticks = r.duration / r.h;
  if (!s.schema_mode() && std::abs(ticks - std::round(ticks)) > 1e-6 * std::max(1.0, ticks))
    s.fail("duration", "expected a whole number of base steps");
  r.n_ticks = static_cast<core::Tick>(std::llround(ticks));
  if (!s.schema_mode() && r.n_ticks > 100'000'000)
    s.fail("duration", "run longer than the limit of 1e8 ticks");
  r.seed = static_cast<std::uint64_t>(
      s.integer("seed", 1, 0, 9'007'199'254'740'991LL, "seed of every random process"));
  core::Section rates = s.section("rates", "module rates [Hz]; each a whole number of ticks");
  r.rates.control = rate_divisor(rates, "control", 100.0, r.h, "controller update rate");
  r.rates.guidance = rate_divisor(rates, "guidance", 10.0, r.h, "guidance step rate");
  r.rates.nav = rate_divisor(rates, "nav", 100.0, r.h, "navigation sensor rate");
  r.rates.log = rate_divisor(rates, "log", 10.0, r.h, "timeseries.csv row rate");
  rates.finish();
  r.stop_on_arrival =
      s.boolean("stop_on_arrival", r.stop_on_arrival, "end the run when the mission arrives");
  r.stop_on_collision =
      s.boolean("stop_on_collision", r.stop_on_collision, "end the run at the first collision");
  r.realtime = s.boolean("realtime", r.realtime, "pace the run to the wall clock");
  r.record_wall_time = s.boolean("record_wall_time", r.record_wall_time,
                                 "write wall_time_s and realtime_factor (false: null, so that "
                                 "summary.json is byte-identical across runs)");
  core::Section clr = s.section("clearance", "the benchmark's clearance box around the vehicle");
  r.clearance_horizontal = clr.number("horizontal", r.clearance_horizontal, Dim::kLength,
                                      Range::positive(), "radius of the clearance box");
  r.clearance_vertical = clr.number("vertical", r.clearance_vertical, Dim::kLength,
                                    Range::positive(), "half-height of the clearance box");
  r.clearance_query_range =
      clr.number("query_range", r.clearance_query_range, Dim::kLength, Range::positive(),
                 "farthest obstacle distance measured for min_clearance_m");
  clr.finish();
  core::Section log = s.section("log", "what is logged besides timeseries.csv");
  r.log_lidar = log.boolean("lidar", r.log_lidar, "write lidar_hits.csv");
  log.finish();
  s.finish();
  return r;
}

std::vector<TimedEvent> parse_events(core::Section& root, double h) {
  std::vector<TimedEvent> out;
  for (core::Section& e : root.sections("events", "timed events: [{t: 30 s, set: {KEY: VALUE}}]")) {
    const double t = e.number_req("t", Dim::kTime, Range::non_negative(), "time of the event");
    const double ticks = t / h;
    if (!e.schema_mode() && std::abs(ticks - std::round(ticks)) > 1e-6 * std::max(1.0, ticks))
      e.fail("t",
             "event time is not a whole number of base steps (h = " + std::to_string(h) + " s)");
    const ConfigNode* set = e.raw("set", "keys to set: {vehicle.available_power_fraction: 0.55}");
    e.known("note");
    e.finish();
    if (e.schema_mode()) break;
    if (!set || !set->is_map() || set->entries().empty())
      e.fail("set", "expected a map of KEY: VALUE pairs, e.g. {vehicle.available_power: 8000 W}");
    for (const auto& [k, v] : set->entries()) {
      TimedEvent ev;
      ev.tick = static_cast<core::Tick>(std::llround(ticks));
      ev.t_s = t;
      ev.target = k;
      ev.loc = v.loc();
      for (const char* m : {"sensors.lidar", "sensors.nav", "vehicle", "guidance"}) {
        const std::string prefix = std::string(m) + ".";
        if (k.rfind(prefix, 0) == 0) {
          ev.module = m;
          ev.key = k.substr(prefix.size());
          break;
        }
      }
      if (ev.module.empty() || ev.key.empty())
        throw ConfigError(v.loc(), e.path() + ".set." + k,
                          "expected a key below vehicle., sensors.lidar., sensors.nav. or "
                          "guidance.");
      const auto val = v.is_scalar() ? parse_any_quantity(v.text()) : std::nullopt;
      if (!val)
        throw ConfigError(v.loc(), e.path() + ".set." + k,
                          "expected a number (optionally with a unit), got '" +
                              (v.is_scalar() ? v.text() : std::string("a collection")) + "'");
      ev.value = *val;
      out.push_back(ev);
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const TimedEvent& a, const TimedEvent& b) { return a.tick < b.tick; });
  return out;
}

namespace {

Scenario scenario_from(ConfigNode loaded, const std::filesystem::path& file,
                       const std::vector<std::string>& sets, std::optional<std::uint64_t> seed,
                       bool realtime) {
  Scenario sc;
  sc.file = file;
  if (!loaded.is_map())
    throw ConfigError({file.string(), 1, 1}, "", "expected a scenario (a map of keys)");
  if (looks_like_scene(loaded)) {
    // A scene file (or a file that extends one): its scene keys become the `scene` section,
    // scenario keys (run, mission, sensors, ...) stay where they are; the scene's own mission
    // is flown with every other section at its defaults.
    ConfigNode wrapped = ConfigNode::map(loaded.loc());
    ConfigNode scene = ConfigNode::map(loaded.loc());
    for (auto& [k, v] : loaded.entries()) {
      const auto& keys = scenario_keys();
      if (std::find(keys.begin(), keys.end(), k) != keys.end() && k != "name" && k != "description")
        wrapped.set(k, std::move(v));
      else
        scene.set(k, std::move(v));
    }
    wrapped.set("scene", std::move(scene));
    loaded = std::move(wrapped);
  }
  sc.root = std::move(loaded);
  // `--set scene=PATH` (or an inline map) replaces the scene before it is inlined; the other
  // overrides apply after, so that --set scene.X=... edits the scene that is flown.
  auto sets_scene = [](const std::string& a) {
    const auto eq = a.find('=');
    return eq != std::string::npos && a.substr(0, eq) == "scene";
  };
  for (const auto& a : sets)
    if (sets_scene(a)) core::apply_override(sc.root, a);
  // A scene given as a file path is inlined, so that --set scene.X works and the resolved
  // scenario holds the whole scene.
  if (ConfigNode* scene = sc.root.find("scene"); scene && scene->is_scalar()) {
    core::Section root(&sc.root, "");
    const auto path = root.file_path("scene", true, "");
    ConfigNode s = core::load_yaml_file(path);
    // Assigning s a node inside itself is safe (ConfigNode's assignment takes the source out
    // first; fuzz_scenario found this call's use after free: `scene: base.yaml`).
    if (const ConfigNode* inner = s.find("scene"); inner && inner->is_map()) s = *inner;
    *scene = std::move(s);
  }
  for (const auto& a : sets)
    if (!sets_scene(a)) core::apply_override(sc.root, a);
  if (seed) core::apply_override(sc.root, "run.seed=" + std::to_string(*seed));
  if (realtime) core::apply_override(sc.root, "run.realtime=true");
  // `vehicle.file: PATH` (relative to the file that names it) is the vehicle's parameter file:
  // it is loaded as the base of the section and the section's own keys (overrides included)
  // merge over it. It is inlined like the scene, so the resolved scenario holds every value.
  if (ConfigNode* veh = sc.root.find("vehicle"); veh && veh->is_map() && veh->find("file")) {
    core::Section vs(veh, "vehicle");
    const auto path = vs.file_path("file", true, "the vehicle's parameter file");
    ConfigNode base = core::load_yaml_file(path);
    if (const ConfigNode* inner = base.find("vehicle"); inner && inner->is_map()) base = *inner;
    if (!base.is_map())
      throw ConfigError(base.loc(), "vehicle.file",
                        "expected a vehicle file (a map of parameters) in " + path.string());
    ConfigNode own = *veh;
    own.erase("file");
    base.merge_from(own);
    *veh = std::move(base);
  }

  const core::DefaultsScope defaults(sc.defaults.get());
  core::Section root(&sc.root, "");
  for (const auto& k : scenario_keys()) root.known(k);
  root.finish();
  core::Section run = root.section("run", "");
  sc.run = parse_run(run);
  sc.events = parse_events(root, sc.run.h);
  for (const auto& ev : sc.events)
    if (ev.tick >= sc.run.n_ticks)
      throw ConfigError(
          ev.loc, "events",
          "event at t = " + std::to_string(ev.t_s) + " s is after the end of the run");
  return sc;
}

}  // namespace

Scenario load_scenario(const std::filesystem::path& file, const std::vector<std::string>& sets,
                       std::optional<std::uint64_t> seed, bool realtime) {
  return scenario_from(core::load_yaml_file(file), file, sets, seed, realtime);
}

Scenario load_scenario_text(std::string_view text, const std::string& name,
                            const std::vector<std::string>& sets, std::optional<std::uint64_t> seed,
                            bool realtime) {
  return scenario_from(core::load_yaml_text(text, name, std::filesystem::current_path()), name,
                       sets, seed, realtime);
}

}  // namespace ofn::sim
