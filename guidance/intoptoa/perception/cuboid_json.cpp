// Cuboid database JSON reader and writer (see cuboid_json.h).
#include "guidance/intoptoa/perception/cuboid_json.h"
#include "core/read_file.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/config.h"

namespace ofn::perception {

namespace {

using nlohmann::json;

constexpr std::size_t kMaxCuboidFileBytes = 64u << 20;

[[noreturn]] void fail(const std::string& origin, const std::string& key, const std::string& what) {
  throw core::ConfigError(core::SourceLoc{origin, 0, 0}, key, what);
}

double number(const json& o, const char* k, const std::string& origin, const std::string& path,
              bool required, double def) {
  const auto it = o.find(k);
  if (it == o.end()) {
    if (required) fail(origin, path + "." + k, "required number missing");
    return def;
  }
  if (!it->is_number() || !std::isfinite(it->get<double>())) {
    fail(origin, path + "." + k, "expected a finite number, got " + it->dump());
  }
  return it->get<double>();
}

Eigen::Vector2d pair(const json& o, const char* k, const std::string& origin,
                     const std::string& path, bool non_negative) {
  const auto it = o.find(k);
  if (it == o.end()) fail(origin, path + "." + k, "required [number, number] missing");
  if (!it->is_array() || it->size() != 2 || !(*it)[0].is_number() || !(*it)[1].is_number()) {
    fail(origin, path + "." + k, "expected [number, number], got " + it->dump());
  }
  const Eigen::Vector2d v((*it)[0].get<double>(), (*it)[1].get<double>());
  if (!v.allFinite() || (non_negative && (v.x() < 0.0 || v.y() < 0.0))) {
    fail(origin, path + "." + k,
         std::string("expected finite") + (non_negative ? " non-negative" : "") + " numbers, got " +
             it->dump());
  }
  return v;
}

bool flag(const json& o, const char* k, const std::string& origin, const std::string& path) {
  const auto it = o.find(k);
  if (it == o.end()) return false;
  if (!it->is_boolean()) fail(origin, path + "." + k, "expected true or false, got " + it->dump());
  return it->get<bool>();
}

}  // namespace

std::string cuboids_to_json(const std::vector<Cuboid>& cuboids) {
  // nlohmann writes every value (numbers in their shortest round-trip form); the file keeps one
  // cuboid per line so that two databases diff line by line. nlohmann would write a non-finite
  // number as null, which cuboids_from_json refuses: a non-finite cuboid is refused here first.
  std::string out = "{\"format\": \"ofnsim-cuboids\", \"version\": 1, \"cuboids\": [";
  for (std::size_t k = 0; k < cuboids.size(); ++k) {
    const Cuboid& c = cuboids[k];
    if (!c.center_W.allFinite() || !c.half_size.allFinite() || !std::isfinite(c.yaw) ||
        !std::isfinite(c.z_min) || !std::isfinite(c.z_max))
      throw core::OutputError("cuboid " + std::to_string(k) +
                              " has a non-finite centre, size, yaw or height; not written");
    nlohmann::ordered_json o = nlohmann::ordered_json::object();
    if (c.id >= 0) o["id"] = c.id;  // ids < 0: not from a database
    o["center_m"] = {c.center_W.x(), c.center_W.y()};
    o["half_size_m"] = {c.half_size.x(), c.half_size.y()};
    o["yaw_rad"] = c.yaw;
    o["z_min_m"] = c.z_min;
    o["z_max_m"] = c.z_max;
    o["extends_up"] = c.extends_up;
    o["extends_lateral"] = c.extends_lateral;
    o["observations"] = c.observations;
    o["source"] = c.source;
    out += k ? ",\n  " : "\n  ";
    out += o.dump();
  }
  out += cuboids.empty() ? "]}\n" : "\n]}\n";
  return out;
}

std::vector<Cuboid> cuboids_from_json(std::string_view text, const std::string& origin,
                                      const std::string& source_name) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    // Line and column of the byte where parsing stopped.
    int line = 1, col = 1;
    for (std::size_t k = 0; k + 1 < e.byte && k < text.size(); ++k) {
      if (text[k] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    throw core::ConfigError(core::SourceLoc{origin, line, col}, "",
                            std::string("expected valid JSON: ") + e.what());
  }
  if (!doc.is_object()) fail(origin, "", "expected a JSON object with \"cuboids\"");
  for (const auto& [k, v] : doc.items()) {
    if (k != "format" && k != "version" && k != "cuboids") {
      fail(origin, k, "unknown key; known keys: format, version, cuboids");
    }
  }
  if (doc.contains("format") && doc["format"] != "ofnsim-cuboids") {
    fail(origin, "format", "expected \"ofnsim-cuboids\", got " + doc["format"].dump());
  }
  if (doc.contains("version") && doc["version"] != 1) {
    fail(origin, "version", "expected 1, got " + doc["version"].dump());
  }
  const auto it = doc.find("cuboids");
  if (it == doc.end() || !it->is_array()) fail(origin, "cuboids", "expected an array");
  std::vector<Cuboid> out;
  out.reserve(it->size());
  for (std::size_t k = 0; k < it->size(); ++k) {
    const json& o = (*it)[k];
    const std::string path = "cuboids[" + std::to_string(k) + "]";
    if (!o.is_object()) fail(origin, path, "expected an object");
    static const char* kKnown[] = {"id",           "center_m", "half_size_m", "yaw_rad",
                                   "z_min_m",      "z_max_m",  "extends_up",  "extends_lateral",
                                   "observations", "source"};
    for (const auto& [key, v] : o.items()) {
      bool known = false;
      for (const char* q : kKnown) known = known || key == q;
      if (!known) {
        fail(origin, path + "." + key,
             "unknown key; known keys: id, center_m, half_size_m, yaw_rad, z_min_m, z_max_m, "
             "extends_up, extends_lateral, observations, source");
      }
    }
    Cuboid c;
    c.id = static_cast<int>(k);
    if (o.contains("id")) {
      if (!o["id"].is_number_integer() || o["id"].get<long long>() < 0 ||
          o["id"].get<long long>() > 1000000000) {
        fail(origin, path + ".id", "expected a non-negative integer, got " + o["id"].dump());
      }
      c.id = o["id"].get<int>();
    }
    c.center_W = pair(o, "center_m", origin, path, false);
    c.half_size = pair(o, "half_size_m", origin, path, true);
    c.yaw = number(o, "yaw_rad", origin, path, false, 0.0);
    c.z_min = number(o, "z_min_m", origin, path, false, 0.0);
    c.z_max = number(o, "z_max_m", origin, path, true, 0.0);
    if (c.z_max < c.z_min) fail(origin, path + ".z_max_m", "expected z_max_m >= z_min_m");
    c.extends_up = flag(o, "extends_up", origin, path);
    c.extends_lateral = flag(o, "extends_lateral", origin, path);
    if (o.contains("observations")) {
      if (!o["observations"].is_number_integer() || o["observations"].get<long long>() < 1 ||
          o["observations"].get<long long>() > 1000000000) {
        fail(origin, path + ".observations", "expected a positive integer");
      }
      c.observations = o["observations"].get<int>();
    }
    c.source = source_name;
    if (o.contains("source")) {
      if (!o["source"].is_string()) fail(origin, path + ".source", "expected a string");
      c.source = o["source"].get<std::string>();
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<Cuboid> load_cuboids_file(const std::filesystem::path& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) fail(path.string(), "", "expected a readable cuboid file: " + ec.message());
  if (size > kMaxCuboidFileBytes) fail(path.string(), "", "expected a file of at most 64 MiB");
  const core::Result<std::string> text = core::read_regular_file(path, kMaxCuboidFileBytes);
  if (!text) fail(path.string(), "", "expected a readable cuboid file: " + text.error());
  return cuboids_from_json(*text, path.string(), "file");
}

void save_cuboids_file(const std::filesystem::path& path, const std::vector<Cuboid>& cuboids,
                       bool replace) {
  core::write_file_atomic(path, cuboids_to_json(cuboids),
                          replace ? core::Replace::kAllowed : core::Replace::kNever);
}

}  // namespace ofn::perception
