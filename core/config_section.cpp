// core::Section, the typed reader every module parses its parameters with, and the schema and
// defaults it records (config.h).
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
// Schema

void SchemaRecorder::add(SchemaEntry e) {
  auto it = index_.find(e.key);
  if (it != index_.end()) return;
  index_[e.key] = entries_.size();
  entries_.push_back(std::move(e));
}

std::string SchemaRecorder::markdown() const {
  std::string s = "| key | type | default | description |\n|---|---|---|---|\n";
  for (const auto& e : entries_)
    s += "| `" + e.key + "` | " + e.type + " | " + (e.def.empty() ? "" : "`" + e.def + "`") +
         " | " + e.doc + " |\n";
  return s;
}

// ---------------------------------------------------------------------------------------------
// Section

namespace {
std::string fmt_num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}
// A number as the resolved scenario writes it: shortest exact form, with its SI unit.
ConfigNode quantity_node(double v, Dim d) {
  char buf[40];
  if (v == 0.0) v = 0.0;  // no "-0"
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string t(buf, r.ptr);
  if (d != Dim::kNone && d != Dim::kFraction) t += std::string(" ") + dim_si_unit(d);
  return ConfigNode::scalar(t, {});
}

thread_local DefaultsRecorder* t_defaults = nullptr;

std::string type_name(const char* base, Dim d) {
  const char* u = dim_si_unit(d);
  if (*u) return std::string(base) + " [" + u + "]";
  return base;
}
std::string got(const ConfigNode& n) {
  if (n.is_scalar()) return "got " + quote_value(n.text());
  if (n.is_map()) return "got a map";
  if (n.is_sequence()) return "got a list";
  return "got nothing (null)";
}
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

Section::Section(const ConfigNode* node, std::string path, SourceLoc parent_loc)
    : node_(node),
      path_(std::move(path)),
      loc_(node && !node->is_null() ? node->loc() : std::move(parent_loc)),
      known_(std::make_shared<std::vector<std::string>>()) {
  if (node_ && !node_->is_map() && !node_->is_null())
    throw ConfigError(node_->loc(), path_, "expected a map of keys, " + got(*node_));
}

Section Section::schema(SchemaRecorder* rec, std::string path) {
  Section s(nullptr, std::move(path));
  s.rec_ = rec;
  return s;
}

void Section::note_default(std::string_view key, ConfigNode value) const {
  if (!rec_ && t_defaults) t_defaults->add(child_path(key), std::move(value));
}

void DefaultsRecorder::add(const std::string& path, ConfigNode value) {
  if (seen_.insert(path).second) entries_.emplace_back(path, std::move(value));
}

void DefaultsRecorder::apply_to(ConfigNode& root) const {
  for (const auto& [path, value] : entries_) {
    ConfigNode* n = &root;
    std::size_t start = 0;
    bool ok = true;
    while (ok) {
      const std::size_t dot = path.find('.', start);
      const std::string part = path.substr(start, dot == std::string::npos ? dot : dot - start);
      const bool last = dot == std::string::npos;
      if (n->is_null()) *n = ConfigNode::map({});
      if (n->is_sequence()) {
        // A list item: the component is its index.
        char* end = nullptr;
        const unsigned long i = std::strtoul(part.c_str(), &end, 10);
        if (part.empty() || *end != '\0' || i >= n->items().size() || last) {
          ok = false;
          break;
        }
        n = &n->items()[i];
      } else if (n->is_map()) {
        ConfigNode* child = n->find(part);
        if (last) {
          if (!child) n->set(part, value);
          break;
        }
        if (!child) child = &n->set(part, ConfigNode::map({}));
        n = child;
      } else {
        ok = false;  // a scalar where the path goes on: not this tree's shape
      }
      start = dot + 1;
    }
  }
}

DefaultsScope::DefaultsScope(DefaultsRecorder* rec) : prev_(t_defaults) {
  t_defaults = rec;
}

DefaultsScope::~DefaultsScope() {
  t_defaults = prev_;
}

std::string Section::child_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

const ConfigNode* Section::get(std::string_view key) const {
  known_->emplace_back(key);
  if (!node_ || !node_->is_map()) return nullptr;
  const ConfigNode* n = node_->find(key);
  if (n && n->is_null()) return nullptr;
  return n;
}

bool Section::has(std::string_view key) const {
  if (rec_) return true;
  if (!node_ || !node_->is_map()) return false;
  const ConfigNode* n = node_->find(key);
  return n && !n->is_null();
}

SourceLoc Section::loc_of(std::string_view key) const {
  if (node_ && node_->is_map())
    if (const ConfigNode* n = node_->find(key)) return n->loc();
  return loc_;
}

void Section::fail(std::string_view key, const std::string& expected) const {
  throw ConfigError(loc_of(key), child_path(key), expected);
}

void Section::record(std::string_view key, std::string type, std::string def,
                     std::string_view doc) {
  if (rec_) rec_->add({child_path(key), std::move(type), std::move(def), std::string(doc)});
}

Range physical_bound(Dim d) {
  switch (d) {
    case Dim::kLength:
      return Range::closed(-1e6, 1e6);  // 1000 km: beyond any scene
    case Dim::kSpeed:
      return Range::closed(-1e3, 1e3);  // three times the speed of sound
    case Dim::kAccel:
      return Range::closed(-1e4, 1e4);  // 1000 g
    case Dim::kTime:
      return Range::closed(-1e7, 1e7);  // four months
    case Dim::kAngle:
      return Range::closed(-1e3, 1e3);  // 160 turns
    case Dim::kAngRate:
      return Range::closed(-1e4, 1e4);
    case Dim::kMass:
      return Range::closed(-1e5, 1e5);  // 100 t
    case Dim::kForce:
      return Range::closed(-1e7, 1e7);
    case Dim::kPower:
      return Range::closed(-1e8, 1e8);  // 100 MW
    case Dim::kFrequency:
      return Range::closed(-1e6, 1e6);
    case Dim::kInertia:
      return Range::closed(-1e7, 1e7);
    case Dim::kArea:
      return Range::closed(-1e6, 1e6);
    case Dim::kDensity:
      return Range::closed(-1e5, 1e5);
    case Dim::kNone:
    case Dim::kFraction:
      break;
  }
  return Range::any();
}

double Section::to_number(const ConfigNode& n, std::string_view key, Dim dim, Range r) const {
  // A key's own range, within the physical bound of its dimension: no absurd value (a wind of
  // 1e6 m/s, a rate of 1e-300 Hz) reaches a model as a number it would overflow on.
  const Range b = physical_bound(dim);
  if (r.lo < b.lo) r.lo = b.lo, r.lo_open = false;
  if (r.hi > b.hi) r.hi = b.hi, r.hi_open = false;
  const std::string units = unit_list(dim);
  const std::string expect =
      std::string("expected a number") +
      (dim == Dim::kNone ? ""
                         : " in " + std::string(dim_si_unit(dim)) +
                               (units.empty() ? "" : " (or with a unit: " + units + ")")) +
      ", " + r.str();
  if (!n.is_scalar()) throw ConfigError(n.loc(), child_path(key), expect + ", " + got(n));
  const auto v = parse_quantity(n.text(), dim);
  if (!v) throw ConfigError(n.loc(), child_path(key), expect + ", " + got(n));
  if (!r.contains(*v))
    throw ConfigError(n.loc(), child_path(key),
                      "value " + fmt_num(*v) + (dim == Dim::kNone ? "" : " ") + dim_si_unit(dim) +
                          " out of range: expected " + r.str());
  return *v;
}

double Section::number(std::string_view key, double def, Dim dim, Range r, std::string_view doc) {
  record(key, type_name("number", dim), fmt_num(def), doc);
  const ConfigNode* n = get(key);
  if (!n) {
    note_default(key, quantity_node(def, dim));
    return def;
  }
  return to_number(*n, key, dim, r);
}

double Section::number_req(std::string_view key, Dim dim, Range r, std::string_view doc) {
  record(key, type_name("number", dim), "required", doc);
  const ConfigNode* n = get(key);
  if (rec_) return r.contains(1.0) ? 1.0 : (r.lo > -1e299 ? r.lo + 1.0 : r.hi - 1.0);
  if (!n) fail(key, "required key is missing: expected a number, " + r.str());
  return to_number(*n, key, dim, r);
}

std::optional<double> Section::number_opt(std::string_view key, Dim dim, Range r,
                                          std::string_view doc) {
  record(key, type_name("number", dim), "", doc);
  const ConfigNode* n = get(key);
  if (!n || rec_) return std::nullopt;
  return to_number(*n, key, dim, r);
}

long long Section::integer(std::string_view key, long long def, long long lo, long long hi,
                           std::string_view doc) {
  record(key, "integer", std::to_string(def), doc);
  const ConfigNode* n = get(key);
  if (!n) {
    note_default(key, ConfigNode::scalar(std::to_string(def), {}));
    return def;
  }
  const std::string expect =
      "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!n->is_scalar()) throw ConfigError(n->loc(), child_path(key), expect + ", " + got(*n));
  const std::string_view t = trim(n->text());
  long long v = 0;
  std::size_t off = (!t.empty() && t.front() == '+') ? 1 : 0;
  const auto r = std::from_chars(t.data() + off, t.data() + t.size(), v);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size())
    throw ConfigError(n->loc(), child_path(key), expect + ", " + got(*n));
  if (v < lo || v > hi)
    throw ConfigError(n->loc(), child_path(key),
                      "value " + std::to_string(v) + " out of range: " + expect);
  return v;
}

bool Section::boolean(std::string_view key, bool def, std::string_view doc) {
  record(key, "bool", def ? "true" : "false", doc);
  const ConfigNode* n = get(key);
  if (!n) {
    note_default(key, ConfigNode::scalar(def ? "true" : "false", {}));
    return def;
  }
  // YAML's spellings: true/True/TRUE (and the YAML 1.1 yes/no, on/off in the same cases).
  auto is_one_of = [](const std::string& t, std::initializer_list<const char*> words) {
    for (const char* w : words) {
      std::string cap = w, up = w;
      cap[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(cap[0])));
      for (char& c : up) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      if (t == w || t == cap || t == up) return true;
    }
    return false;
  };
  if (n->is_scalar()) {
    const std::string& t = n->text();
    const bool yes = is_one_of(t, {"true", "yes", "on"}), no = is_one_of(t, {"false", "no", "off"});
    if (!n->quoted()) {
      if (yes) return true;
      if (no) return false;
    } else if (yes || no) {
      throw ConfigError(n->loc(), child_path(key),
                        "expected true or false, got the quoted text " + quote_value(t) +
                            " (a string): write it without quotes");
    }
  }
  throw ConfigError(n->loc(), child_path(key), "expected true or false, " + got(*n));
}

namespace {
// Text values (names, paths) are written into CSV, JSON, shell scripts and messages: no control
// characters.
const std::string& checked_text(const ConfigNode& n, const std::string& path) {
  for (const char c : n.text())
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
      throw ConfigError(n.loc(), path,
                        "expected text without control characters (newline, tab, ...), got " +
                            quote_value(n.text()));
  return n.text();
}
}  // namespace

std::string Section::string(std::string_view key, std::string def, std::string_view doc) {
  record(key, "string", def, doc);
  const ConfigNode* n = get(key);
  if (!n) {
    note_default(key, ConfigNode::scalar(def, {}, true));
    return def;
  }
  if (!n->is_scalar())
    throw ConfigError(n->loc(), child_path(key), "expected a string, " + got(*n));
  return checked_text(*n, child_path(key));
}

std::string Section::string_req(std::string_view key, std::string_view doc) {
  record(key, "string", "required", doc);
  const ConfigNode* n = get(key);
  if (rec_) return "";
  if (!n) fail(key, "required key is missing: expected a string");
  if (!n->is_scalar())
    throw ConfigError(n->loc(), child_path(key), "expected a string, " + got(*n));
  return checked_text(*n, child_path(key));
}

std::string Section::choice(std::string_view key, std::string def,
                            const std::vector<std::string>& choices, std::string_view doc) {
  std::string alts;
  for (const auto& c : choices) alts += (alts.empty() ? "" : " | ") + c;
  record(key, "one of " + alts, def, doc);
  const ConfigNode* n = get(key);
  if (!n) {
    note_default(key, ConfigNode::scalar(def, {}));
    return def;
  }
  if (n->is_scalar())
    for (const auto& c : choices)
      if (n->text() == c) return c;
  throw ConfigError(n->loc(), child_path(key), "expected one of " + alts + ", " + got(*n));
}

Eigen::Vector3d Section::vec3(std::string_view key, const Eigen::Vector3d& def, Dim dim,
                              std::string_view doc) {
  record(key, type_name("vec3", dim),
         "[" + fmt_num(def.x()) + ", " + fmt_num(def.y()) + ", " + fmt_num(def.z()) + "]", doc);
  const ConfigNode* n = get(key);
  if (!n) {
    ConfigNode v = ConfigNode::sequence({});
    for (int i = 0; i < 3; ++i) v.push_back(quantity_node(def[i], dim));
    note_default(key, std::move(v));
    return def;
  }
  if (!n->is_sequence() || n->items().size() != 3)
    throw ConfigError(n->loc(), child_path(key),
                      std::string("expected a list of 3 numbers [x, y, z]") +
                          (dim == Dim::kNone ? "" : " in " + std::string(dim_si_unit(dim))) + ", " +
                          got(*n));
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i)
    v[i] = to_number(n->items()[static_cast<std::size_t>(i)],
                     std::string(key) + "." + std::to_string(i), dim, Range::any());
  return v;
}

Eigen::Vector3d Section::vec3_req(std::string_view key, Dim dim, std::string_view doc) {
  if (!rec_ && !has(key)) {
    known_->emplace_back(key);
    fail(key, "required key is missing: expected a list of 3 numbers [x, y, z]");
  }
  return vec3(key, Eigen::Vector3d::Zero(), dim, doc);
}

std::vector<double> Section::numbers(std::string_view key, const std::vector<double>& def, Dim dim,
                                     Range r, std::size_t min_n, std::size_t max_n,
                                     std::string_view doc) {
  std::string d = "[";
  for (std::size_t i = 0; i < def.size(); ++i) d += (i ? ", " : "") + fmt_num(def[i]);
  record(key, type_name("list of numbers", dim), d + "]", doc);
  const ConfigNode* n = get(key);
  if (!n) {
    // An empty default means "not given" (e.g. an optional quaternion): nothing to write.
    if (!def.empty()) {
      ConfigNode v = ConfigNode::sequence({});
      for (const double x : def) v.push_back(quantity_node(x, dim));
      note_default(key, std::move(v));
    }
    return def;
  }
  const std::string expect =
      "expected a list of " + std::to_string(min_n) + " to " + std::to_string(max_n) + " numbers";
  if (!n->is_sequence()) throw ConfigError(n->loc(), child_path(key), expect + ", " + got(*n));
  if (n->items().size() < min_n || n->items().size() > max_n)
    throw ConfigError(n->loc(), child_path(key),
                      expect + ", got " + std::to_string(n->items().size()));
  std::vector<double> out;
  out.reserve(n->items().size());
  for (std::size_t i = 0; i < n->items().size(); ++i)
    out.push_back(to_number(n->items()[i], std::string(key) + "." + std::to_string(i), dim, r));
  return out;
}

std::vector<Eigen::Vector3d> Section::vec3_list(std::string_view key, Dim dim, std::size_t min_n,
                                                std::string_view doc) {
  record(key, type_name("list of [x, y, z]", dim), min_n > 0 ? "required" : "[]", doc);
  const ConfigNode* n = get(key);
  if (rec_) return {};
  if (!n) {
    if (min_n == 0) return {};
    fail(key, "required key is missing: expected a list of [x, y, z] points");
  }
  if (!n->is_sequence())
    throw ConfigError(n->loc(), child_path(key), "expected a list of [x, y, z] points, " + got(*n));
  if (n->items().size() < min_n)
    throw ConfigError(n->loc(), child_path(key),
                      "expected at least " + std::to_string(min_n) + " points, got " +
                          std::to_string(n->items().size()));
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < n->items().size(); ++i) {
    const ConfigNode& p = n->items()[i];
    const std::string sub = std::string(key) + "." + std::to_string(i);
    if (!p.is_sequence() || p.items().size() != 3)
      throw ConfigError(p.loc(), child_path(sub), "expected [x, y, z], " + got(p));
    Eigen::Vector3d v;
    for (int j = 0; j < 3; ++j)
      v[j] = to_number(p.items()[static_cast<std::size_t>(j)], sub + "." + std::to_string(j), dim,
                       Range::any());
    out.push_back(v);
  }
  return out;
}

std::filesystem::path Section::file_path(std::string_view key, bool required,
                                         std::string_view doc) {
  record(key, "file path", required ? "required" : "", doc);
  const ConfigNode* n = get(key);
  if (rec_) return {};
  if (!n) {
    if (required) fail(key, "required key is missing: expected a file path");
    return {};
  }
  if (!n->is_scalar() || n->text().empty())
    throw ConfigError(n->loc(), child_path(key), "expected a file path, " + got(*n));
  std::filesystem::path p = n->text();
  if (p.is_relative()) {
    const std::filesystem::path base = n->loc().line > 0 && !n->loc().file.empty()
                                           ? std::filesystem::path(n->loc().file).parent_path()
                                           : std::filesystem::current_path();
    p = base / p;
  }
  std::error_code ec;
  std::filesystem::path abs = std::filesystem::absolute(p, ec).lexically_normal();
  if (ec) abs = p;
  if (!std::filesystem::exists(abs, ec))
    throw ConfigError(n->loc(), child_path(key), "file not found: " + abs.string());
  n->set_resolved_path(abs.string());
  return abs;
}

Section Section::section(std::string_view key, std::string_view doc) {
  record(key, "section", "", doc);
  const ConfigNode* n = get(key);
  if (rec_) return schema(rec_, child_path(key));
  if (n && !n->is_map())
    throw ConfigError(n->loc(), child_path(key), "expected a map of keys, " + got(*n));
  return Section(n, child_path(key), loc_of(key));
}

std::vector<Section> Section::sections(std::string_view key, std::string_view doc) {
  record(key, "list of sections", "[]", doc);
  const ConfigNode* n = get(key);
  std::vector<Section> out;
  if (rec_) {
    out.push_back(schema(rec_, child_path(key) + ".N"));
    return out;
  }
  if (!n) return out;
  if (!n->is_sequence())
    throw ConfigError(n->loc(), child_path(key), "expected a list of maps, " + got(*n));
  for (std::size_t i = 0; i < n->items().size(); ++i)
    out.emplace_back(&n->items()[i], child_path(key) + "." + std::to_string(i), n->loc());
  return out;
}

const ConfigNode* Section::raw(std::string_view key, std::string_view doc) {
  record(key, "any", "", doc);
  return get(key);
}

void Section::known(std::string_view key) {
  known_->emplace_back(key);
}

void Section::accept_all() {
  if (!node_ || !node_->is_map()) return;
  for (const auto& e : node_->entries()) known_->push_back(e.first);
}

void Section::finish() const {
  if (rec_ || !node_ || !node_->is_map()) return;
  for (const auto& [k, v] : node_->entries()) {
    if (std::find(known_->begin(), known_->end(), k) != known_->end()) continue;
    std::string msg = "unknown key";
    std::string best;
    std::size_t best_d = 1000;
    std::set<std::string> uniq(known_->begin(), known_->end());
    for (const auto& kk : uniq) {
      const std::size_t d = edit_distance(k, kk);
      if (d < best_d) {
        best_d = d;
        best = kk;
      }
    }
    if (!best.empty() && best_d <= std::max<std::size_t>(2, k.size() / 3))
      msg += " (did you mean '" + best + "'?)";
    std::string list;
    for (const auto& kk : uniq) list += (list.empty() ? "" : ", ") + kk;
    if (!list.empty()) msg += "; known keys here: " + list;
    const SourceLoc l = v.is_null() ? node_->loc() : v.loc();
    throw ConfigError(l, child_path(k), msg);
  }
}

}  // namespace ofn::core
