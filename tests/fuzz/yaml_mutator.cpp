// A structure-aware libFuzzer mutator for the YAML targets (scenario, scene, sweep_spec): the
// input is parsed with yaml-cpp and, if it parses, its tree is mutated and emitted again, so
// most mutants are YAML that reaches the loaders' key and value checks instead of failing in
// the YAML parser. Linked only into the libFuzzer executables (fuzz_<target>, OFN_FUZZ); the
// replay drivers have no mutator.
//
// Tree mutations: a scalar replaced by an interesting value (huge, tiny, negative, NaN, inf,
// empty, null, unit strings such as "3 ft") or its number scaled or given a unit; a node
// replaced by a deeply nested sequence or map; a map key dropped, duplicated (force_insert: the
// same key twice) or renamed (to another key of the document or a known key); a sequence item
// dropped or duplicated; a subtree grafted elsewhere (a copy: never into itself); flow/block
// style flipped. Leading '#' lines (the scenario target's "#set KEY=VALUE" overrides, YAML
// comments) are kept in front of the emitted text. One mutation in four, and every input that
// does not parse, goes to libFuzzer's own byte mutations (LLVMFuzzerMutate, with the
// dictionary). LLVMFuzzerCustomCrossOver grafts a subtree of the second input into the first.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace {

constexpr const char* kInteresting[] = {"0",
                                        "-0",
                                        "1",
                                        "-1",
                                        "2",
                                        "0.5",
                                        "-0.5",
                                        "1e308",
                                        "-1e308",
                                        "1e309",
                                        "1e-320",
                                        ".nan",
                                        "nan",
                                        ".inf",
                                        "-.inf",
                                        "inf",
                                        "1e18",
                                        "-1e18",
                                        "9223372036854775808",
                                        "4294967296",
                                        "100000",
                                        "100001",
                                        "",
                                        "~",
                                        "null",
                                        "true",
                                        "false",
                                        "3 ft",
                                        "-3 ft",
                                        "10 m/s",
                                        "5 ft/s",
                                        "1 kg",
                                        "2 Hz",
                                        "0.5 s",
                                        "20 min",
                                        "90 deg",
                                        "1 rad/s",
                                        "1 m/s^2",
                                        "1e9 m",
                                        "nan m",
                                        "inf s",
                                        "3 furlongs",
                                        "1 m m",
                                        "m",
                                        "10 %",
                                        "0x10",
                                        "1_000",
                                        "0o17",
                                        "'quoted'",
                                        "a: b",
                                        "- x",
                                        "[",
                                        "{",
                                        "\"",
                                        "#",
                                        "&a",
                                        "*a",
                                        "!!binary",
                                        "builtin:waypoints",
                                        "box",
                                        "sphere",
                                        "cylinder",
                                        "mesh",
                                        "base.yaml",
                                        "scenes/benchmark/case1.yaml",
                                        "/dev/zero",
                                        "../..",
                                        "s.yaml",
                                        "x=1",
                                        "a.b=2",
                                        "a..b=1",
                                        ".a=1",
                                        "a=[1, 2]"};

constexpr const char* kKeys[] = {
    "scene",   "mission", "run",      "guidance",    "vehicle",  "sensors",    "events",
    "extends", "include", "name",     "description", "objects",  "shape",      "center",
    "size",    "radius",  "height",   "ground",      "terrain",  "classes",    "class",
    "mesh",    "file",    "start",    "waypoints",   "duration", "rates",      "seed",
    "t",       "set",     "plugin",   "base",        "combine",  "parameters", "samples",
    "key",     "values",  "range",    "stop",        "step",     "count",      "unit",
    "uniform", "normal",  "integer",  "choice",      "lidar",    "nav",        "model",
    "yaw",     "scale",   "position", "benchmark",   "course",   "png",        "resolution"};

struct Slot {
  YAML::Node node;
  YAML::Node parent;  // undefined for the root
  YAML::Node key;     // the key, if parent is a map
  std::size_t index = 0;
};

void collect(const YAML::Node& n, const YAML::Node& parent, const YAML::Node& key,
             std::size_t index, std::vector<Slot>& out, int depth) {
  if (out.size() > 4096 || depth > 64) return;
  out.push_back({n, parent, key, index});
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it)
      collect(it->second, n, it->first, 0, out, depth + 1);
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) collect(n[i], n, YAML::Node(), i, out, depth + 1);
  }
}

// Replaces the node in `s` by `v` in its parent (or returns false for the root).
bool replace(const Slot& s, const YAML::Node& v) {
  if (!s.parent.IsDefined()) return false;
  if (s.parent.IsMap()) {
    YAML::Node p = s.parent;
    p[s.key] = v;
  } else {
    YAML::Node p = s.parent;
    p[s.index] = v;
  }
  return true;
}

YAML::Node nested(std::mt19937& rng) {
  const int depth = 1 + static_cast<int>(rng() % 48);
  const bool as_map = rng() % 2;
  YAML::Node n(kInteresting[rng() % std::size(kInteresting)]);
  for (int i = 0; i < depth; ++i) {
    YAML::Node outer;
    if (as_map)
      outer[kKeys[rng() % std::size(kKeys)]] = n;
    else
      outer.push_back(n);
    n = outer;
  }
  return n;
}

std::string scalar_mutant(const std::string& text, std::mt19937& rng) {
  switch (rng() % 4) {
    case 0: {  // a number scaled, negated or given another unit
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (end == text.c_str()) break;
      static constexpr double kFactor[] = {-1.0, 10.0, 0.1, 1e6, 1e-6, 1e300, 0.0};
      static constexpr const char* kUnit[] = {"", " m", " ft", " s", " deg", " m/s", " kg", " x"};
      return std::to_string(v * kFactor[rng() % std::size(kFactor)]) +
             kUnit[rng() % std::size(kUnit)];
    }
    case 1:
      return text + text;
    default:
      break;
  }
  return kInteresting[rng() % std::size(kInteresting)];
}

// One tree mutation of `root`; false if none applied.
bool mutate_tree(YAML::Node& root, std::mt19937& rng, const YAML::Node* donor) {
  std::vector<Slot> slots;
  collect(root, YAML::Node(), YAML::Node(), 0, slots, 0);
  if (slots.empty()) return false;
  const Slot& s = slots[rng() % slots.size()];
  switch (rng() % (donor ? 1 : 9)) {
    case 0: {  // graft a copy of a subtree (of the donor, or of this document)
      std::vector<Slot> from;
      if (donor)
        collect(*donor, YAML::Node(), YAML::Node(), 0, from, 0);
      else
        from = slots;
      if (from.empty()) return false;
      const YAML::Node copy = YAML::Clone(from[rng() % from.size()].node);
      if (s.node.IsMap() && rng() % 2) {
        const Slot& k = from[rng() % from.size()];
        YAML::Node target = s.node;
        target[k.key.IsScalar() ? k.key.Scalar() : kKeys[rng() % std::size(kKeys)]] = copy;
        return true;
      }
      if (s.node.IsSequence() && rng() % 2) {
        YAML::Node target = s.node;
        target.push_back(copy);
        return true;
      }
      return replace(s, copy);
    }
    case 1:
    case 2:  // an interesting scalar
      if (s.node.IsScalar()) return replace(s, YAML::Node(scalar_mutant(s.node.Scalar(), rng)));
      return replace(s, YAML::Node(kInteresting[rng() % std::size(kInteresting)]));
    case 3:  // deep nesting
      return replace(s, nested(rng));
    case 4:  // drop a key or an item
      if (s.parent.IsMap()) {
        YAML::Node p = s.parent;
        return p.remove(s.key);
      }
      if (s.parent.IsSequence()) {
        YAML::Node p = s.parent;
        return p.remove(s.index);
      }
      return false;
    case 5:  // duplicate a key (the same key twice) or an item
      if (s.parent.IsMap()) {
        YAML::Node p = s.parent;
        p.force_insert(YAML::Clone(s.key), YAML::Clone(s.node));
        return true;
      }
      if (s.parent.IsSequence()) {
        YAML::Node p = s.parent;
        p.push_back(YAML::Clone(s.node));
        return true;
      }
      return false;
    case 6: {  // rename a key: another key of the document, or a known key
      if (!s.parent.IsMap()) return false;
      std::string name = kKeys[rng() % std::size(kKeys)];
      if (rng() % 2) {
        const Slot& o = slots[rng() % slots.size()];
        if (o.key.IsScalar()) name = o.key.Scalar();
      }
      YAML::Node p = s.parent;
      const YAML::Node v = YAML::Clone(s.node);
      p.remove(s.key);
      p.force_insert(name, v);
      return true;
    }
    case 7: {  // swap two values
      const Slot& o = slots[rng() % slots.size()];
      if (&o == &s) return false;
      const YAML::Node a = YAML::Clone(s.node), b = YAML::Clone(o.node);
      // The second slot may lie inside the first: replace the outer one last.
      replace(o, a);
      return replace(s, b);
    }
    default: {  // flow <-> block
      YAML::Node n = s.node;
      n.SetStyle(n.Style() == YAML::EmitterStyle::Flow ? YAML::EmitterStyle::Block
                                                       : YAML::EmitterStyle::Flow);
      return true;
    }
  }
}

// Splits the leading '#' lines (kept verbatim) from the YAML text.
std::pair<std::string_view, std::string_view> split_prefix(std::string_view text) {
  std::size_t pos = 0;
  while (pos < text.size() && text[pos] == '#') {
    const std::size_t end = text.find('\n', pos);
    pos = end == std::string_view::npos ? text.size() : end + 1;
  }
  return {text.substr(0, pos), text.substr(pos)};
}

bool load(std::string_view text, YAML::Node& out) {
  try {
    out = YAML::Load(std::string(text));
    return out.IsDefined() && !out.IsNull();
  } catch (...) {
    return false;
  }
}

std::size_t emit(std::string_view prefix, const YAML::Node& root, std::uint8_t* data,
                 std::size_t max_size) {
  try {
    YAML::Emitter e;
    e << root;
    if (!e.good()) return 0;
    std::string text(prefix);
    text += e.c_str();
    text += '\n';
    if (text.size() > max_size) return 0;
    std::memcpy(data, text.data(), text.size());
    return text.size();
  } catch (...) {
    return 0;
  }
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size,
                                               std::size_t max_size, unsigned int seed) {
  std::mt19937 rng(seed);
  if (rng() % 4 == 0) return LLVMFuzzerMutate(data, size, max_size);
  const auto [prefix, body] =
      split_prefix(std::string_view(reinterpret_cast<const char*>(data), size));
  YAML::Node root;
  if (!load(body, root)) return LLVMFuzzerMutate(data, size, max_size);
  try {
    const int n = 1 + static_cast<int>(rng() % 3);
    bool any = false;
    for (int i = 0; i < n; ++i) any = mutate_tree(root, rng, nullptr) || any;
    if (!any) return LLVMFuzzerMutate(data, size, max_size);
  } catch (...) {
    return LLVMFuzzerMutate(data, size, max_size);
  }
  const std::string keep(prefix);
  const std::size_t out = emit(keep, root, data, max_size);
  return out ? out : LLVMFuzzerMutate(data, size, max_size);
}

extern "C" std::size_t LLVMFuzzerCustomCrossOver(const std::uint8_t* data1, std::size_t size1,
                                                 const std::uint8_t* data2, std::size_t size2,
                                                 std::uint8_t* out, std::size_t max_out_size,
                                                 unsigned int seed) {
  std::mt19937 rng(seed);
  const auto [prefix, body1] =
      split_prefix(std::string_view(reinterpret_cast<const char*>(data1), size1));
  const auto body2 = split_prefix(std::string_view(reinterpret_cast<const char*>(data2), size2));
  YAML::Node a, b;
  if (load(body1, a) && load(body2.second, b)) {
    try {
      if (mutate_tree(a, rng, &b)) {
        const std::string keep(prefix);
        if (const std::size_t n = emit(keep, a, out, max_out_size)) return n;
      }
    } catch (...) {
    }
  }
  // Not YAML: the first input's head and the second's tail, cut at line boundaries.
  const std::string_view t1(reinterpret_cast<const char*>(data1), size1);
  const std::string_view t2(reinterpret_cast<const char*>(data2), size2);
  std::size_t cut1 = size1 ? rng() % (size1 + 1) : 0, cut2 = size2 ? rng() % (size2 + 1) : 0;
  if (const std::size_t nl = t1.rfind('\n', cut1); nl != std::string_view::npos) cut1 = nl + 1;
  if (const std::size_t nl = t2.find('\n', cut2); nl != std::string_view::npos) cut2 = nl + 1;
  const std::size_t n = std::min(max_out_size, cut1 + (size2 - cut2));
  std::string joined(t1.substr(0, cut1));
  joined += t2.substr(cut2);
  std::memcpy(out, joined.data(), n);
  return n;
}
