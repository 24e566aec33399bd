// Units: quantities with dimensions ("33 ft", "18 hp") and their SI values (config.h).
#include "core/config.h"
#include "core/text.h"

#include "core/read_file.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

namespace ofn::core {

// ---------------------------------------------------------------------------------------------
// Units

namespace {

struct UnitDef {
  const char* name;
  double factor;
};

const std::vector<UnitDef>& units_for(Dim d) {
  static const std::vector<UnitDef> none{};
  static const std::vector<UnitDef> length{{"m", 1.0},     {"ft", 0.3048}, {"in", 0.0254},
                                           {"km", 1000.0}, {"cm", 0.01},   {"mm", 0.001}};
  static const std::vector<UnitDef> speed{
      {"m/s", 1.0}, {"ft/s", 0.3048}, {"kn", 0.514444}, {"km/h", 1.0 / 3.6}, {"mph", 0.44704}};
  static const std::vector<UnitDef> accel{
      {"m/s^2", 1.0}, {"m/s2", 1.0}, {"ft/s^2", 0.3048}, {"ft/s2", 0.3048}, {"g", 9.80665}};
  static const std::vector<UnitDef> time{{"s", 1.0}, {"ms", 1e-3}, {"min", 60.0}, {"h", 3600.0}};
  static const std::vector<UnitDef> angle{{"rad", 1.0}, {"deg", std::numbers::pi / 180.0}};
  static const std::vector<UnitDef> angrate{
      {"rad/s", 1.0}, {"deg/s", std::numbers::pi / 180.0}, {"rpm", 2.0 * std::numbers::pi / 60.0}};
  static const std::vector<UnitDef> mass{{"kg", 1.0}, {"lb", 0.45359237}, {"slug", 14.5939029}};
  static const std::vector<UnitDef> force{{"N", 1.0}, {"lbf", 4.4482216152605}};
  static const std::vector<UnitDef> power{{"W", 1.0},
                                          {"kW", 1000.0},
                                          {"hp", 745.69987158227},
                                          {"lbf*ft/s", 1.3558179483314},
                                          {"ft*lbf/s", 1.3558179483314}};
  static const std::vector<UnitDef> freq{{"Hz", 1.0}};
  static const std::vector<UnitDef> fraction{{"%", 0.01}};
  static const std::vector<UnitDef> inertia{{"kg*m^2", 1.0}, {"slug*ft^2", 1.3558179483314}};
  static const std::vector<UnitDef> area{{"m^2", 1.0}, {"ft^2", 0.09290304}};
  static const std::vector<UnitDef> density{{"kg/m^3", 1.0}, {"slug/ft^3", 515.378818}};
  switch (d) {
    case Dim::kNone:
      return none;
    case Dim::kLength:
      return length;
    case Dim::kSpeed:
      return speed;
    case Dim::kAccel:
      return accel;
    case Dim::kTime:
      return time;
    case Dim::kAngle:
      return angle;
    case Dim::kAngRate:
      return angrate;
    case Dim::kMass:
      return mass;
    case Dim::kForce:
      return force;
    case Dim::kPower:
      return power;
    case Dim::kFrequency:
      return freq;
    case Dim::kFraction:
      return fraction;
    case Dim::kInertia:
      return inertia;
    case Dim::kArea:
      return area;
    case Dim::kDensity:
      return density;
  }
  return none;
}

std::optional<double> parse_plain_number(std::string_view t, std::size_t* used) {
  // from_chars does not accept a leading '+'; allow it.
  std::size_t off = 0;
  if (!t.empty() && t.front() == '+') off = 1;
  double v = 0.0;
  const auto r = std::from_chars(t.data() + off, t.data() + t.size(), v);
  if (r.ec != std::errc()) return std::nullopt;
  *used = static_cast<std::size_t>(r.ptr - t.data());
  return v;
}

}  // namespace

std::string unit_list(Dim d) {
  std::string s;
  for (const auto& u : units_for(d)) s += (s.empty() ? "" : ", ") + std::string(u.name);
  return s;
}

const char* dim_si_unit(Dim d) {
  switch (d) {
    case Dim::kNone:
      return "";
    case Dim::kLength:
      return "m";
    case Dim::kSpeed:
      return "m/s";
    case Dim::kAccel:
      return "m/s^2";
    case Dim::kTime:
      return "s";
    case Dim::kAngle:
      return "rad";
    case Dim::kAngRate:
      return "rad/s";
    case Dim::kMass:
      return "kg";
    case Dim::kForce:
      return "N";
    case Dim::kPower:
      return "W";
    case Dim::kFrequency:
      return "Hz";
    case Dim::kFraction:
      return "1";
    case Dim::kInertia:
      return "kg*m^2";
    case Dim::kArea:
      return "m^2";
    case Dim::kDensity:
      return "kg/m^3";
  }
  return "";
}

std::optional<double> parse_quantity(std::string_view text, Dim d) {
  const std::string_view t = trim(text);
  if (t.empty()) return std::nullopt;
  std::size_t used = 0;
  const auto v = parse_plain_number(t, &used);
  if (!v) return std::nullopt;
  const std::string_view unit = trim(t.substr(used));
  if (unit.empty()) return *v;
  for (const auto& u : units_for(d))
    if (unit == u.name) return *v * u.factor;
  return std::nullopt;
}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string check_runtime_value(const std::vector<RuntimeKey>& keys, std::string_view key,
                                double value) {
  for (const RuntimeKey& k : keys) {
    if (k.name != key) continue;
    if (std::isfinite(value) && k.range.contains(value)) return "";
    return "a value " + k.range.str() + (k.unit.empty() ? "" : " " + std::string(k.unit)) + " (" +
           std::string(k.doc) + ")";
  }
  std::string list;
  for (const RuntimeKey& k : keys)
    list += (list.empty() ? "" : ", ") + std::string(k.name) + " " + k.range.str() +
            (k.unit.empty() ? "" : " " + std::string(k.unit));
  return "one of the run-time keys: " + list;
}

std::string Range::str() const {
  auto num = [](double x) {
    std::ostringstream s;
    s << x;
    return s.str();
  };
  const bool no_lo = lo <= -1e299;
  const bool no_hi = hi >= 1e299;
  if (no_lo && no_hi) return "any finite value";
  if (no_hi) return std::string(lo_open ? "> " : ">= ") + num(lo);
  if (no_lo) return std::string(hi_open ? "< " : "<= ") + num(hi);
  return std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
}

}  // namespace ofn::core
