#include "sim/render/frame.h"
#include "core/text.h"

#include <array>
#include <utility>

namespace ofn::render {
namespace {

const std::array<std::pair<const char*, std::uint32_t>, 12> kLayerNames = {{
    {"scene", kLayerScene},
    {"terrain", kLayerTerrain},
    {"ground", kLayerGround},
    {"vehicle", kLayerVehicle},
    {"trajectory", kLayerTrajectory},
    {"commands", kLayerCommands},
    {"lidar", kLayerLidar},
    {"grid", kLayerGrid},
    {"cuboids", kLayerCuboids},
    {"path", kLayerGlobalPath},
    {"waypoints", kLayerWaypoints},
    {"text", kLayerText},
}};

using ofn::core::trim;

}  // namespace

std::optional<std::uint32_t> parse_layers(std::string_view list, std::uint32_t base) {
  std::uint32_t set = base;
  std::size_t pos = 0;
  while (pos <= list.size()) {
    const std::size_t comma = list.find(',', pos);
    std::string_view item = trim(
        list.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos));
    pos = comma == std::string_view::npos ? list.size() + 1 : comma + 1;
    if (item.empty()) continue;
    bool remove = false;
    if (item.front() == '-') {
      remove = true;
      item.remove_prefix(1);
    } else if (item.front() == '+') {
      item.remove_prefix(1);
    }
    std::uint32_t bits = 0;
    if (item == "all") {
      bits = kLayerAll;
    } else if (item == "none") {
      if (remove) return std::nullopt;
      set = 0;
      continue;
    } else {
      for (const auto& [name, bit] : kLayerNames)
        if (item == name) bits = bit;
      if (bits == 0) return std::nullopt;
    }
    set = remove ? (set & ~bits) : (set | bits);
  }
  return set;
}

std::vector<std::string> layer_names() {
  std::vector<std::string> out;
  for (const auto& [name, bit] : kLayerNames) out.emplace_back(name);
  return out;
}

Rgba class_color(std::string_view name) {
  struct Entry {
    const char* name;
    Rgba c;
  };
  static constexpr Entry kTable[] = {
      {"building", {176, 164, 150, 255}}, {"house", {186, 150, 120, 255}},
      {"wall", {150, 140, 170, 255}},     {"tree", {70, 130, 60, 255}},
      {"pole", {120, 120, 120, 255}},     {"tower", {140, 110, 110, 255}},
      {"terrain", {140, 160, 110, 255}},  {"ground", {160, 170, 140, 255}},
      {"obstacle", {170, 120, 100, 255}}, {"cube", {170, 120, 100, 255}},
      {"box", {170, 120, 100, 255}},      {"sphere", {120, 140, 190, 255}},
      {"cylinder", {150, 150, 110, 255}}, {"vehicle", {230, 170, 40, 255}},
      {"wire", {60, 60, 60, 255}},        {"tree_trunk", {110, 80, 50, 255}},
      {"tree_crown", {70, 130, 60, 255}}, {"road", {110, 110, 105, 255}},
      {"rock", {140, 130, 120, 255}},     {"generic", {170, 120, 100, 255}},
      {"water", {90, 130, 190, 255}},
  };
  for (const auto& e : kTable)
    if (name == e.name) return e.c;
  // FNV-1a of the name, mapped to muted colours.
  std::uint32_t h = 2166136261u;
  for (char ch : name) {
    h ^= static_cast<unsigned char>(ch);
    h *= 16777619u;
  }
  return {static_cast<std::uint8_t>(90 + (h & 0x7F)),
          static_cast<std::uint8_t>(90 + ((h >> 8) & 0x7F)),
          static_cast<std::uint8_t>(90 + ((h >> 16) & 0x7F)), 255};
}

}  // namespace ofn::render
