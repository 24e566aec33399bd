// Configuration tree with source locations, file includes, command-line overrides, and a typed
// reader that validates every key (type, unit, range, unknown keys) and can print its own schema.
//
// Every module parses its `XxxParams` from a `Section` once, at load. A bad value throws
// `ConfigError` naming the file, line, column, key and what was expected; nothing else throws.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace YAML {
class Emitter;
}

namespace ofn::core {

/// Where a configuration value came from: a file and a 1-based line and column, or an origin
/// such as "--set" with line 0.
struct SourceLoc {
  std::string file;
  int line = 0;
  int column = 0;
  std::string str() const;  ///< "file:line:column" or "file".
};

/// The origin of parameters given in code rather than read from a file (a library's XxxParams,
/// checked when the library is constructed): in_code("HorizonParams") makes the ConfigError read
/// "HorizonParams: key 'spline.order': expected ...".
inline SourceLoc in_code(std::string params) {
  return SourceLoc{std::move(params), 0, 0};
}

/// A value quoted for a message: 'text', at most `max_bytes` of it (cut on a UTF-8 boundary, then
/// "... (N bytes)"), with control characters escaped (\n, \t, \xNN).
std::string quote_value(std::string_view text, std::size_t max_bytes = 80);

/// Bad input. `what()` is the full message: "FILE:LINE:COL: key 'a.b': expected ..., got ...".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(SourceLoc loc, std::string key, std::string message);
  const SourceLoc& loc() const { return loc_; }
  const std::string& key() const { return key_; }
  const std::string& detail() const { return detail_; }

 private:
  SourceLoc loc_;
  std::string key_;
  std::string detail_;
};

/// A YAML-like tree: null, scalar (kept as its text), sequence or map (keys kept in file order).
class ConfigNode {
 public:
  enum class Kind { kNull, kScalar, kSequence, kMap };

  ConfigNode() = default;
  ConfigNode(const ConfigNode&) = default;
  ConfigNode(ConfigNode&&) noexcept = default;
  /// Assignment is safe from a node inside this one (`n = *n.find("k")`, copy or move): the
  /// source is taken out first. The member-wise default freed the source's storage while it
  /// was read (heap use after free, found twice by fuzz_scenario: docs/reliability.md).
  ConfigNode& operator=(const ConfigNode& other);
  ConfigNode& operator=(ConfigNode&& other) noexcept;
  ~ConfigNode() = default;
  static ConfigNode scalar(std::string text, SourceLoc loc, bool quoted = false);
  static ConfigNode map(SourceLoc loc);
  static ConfigNode sequence(SourceLoc loc);

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::kNull; }
  bool is_scalar() const { return kind_ == Kind::kScalar; }
  bool is_map() const { return kind_ == Kind::kMap; }
  bool is_sequence() const { return kind_ == Kind::kSequence; }
  bool quoted() const { return quoted_; }
  const std::string& text() const { return text_; }
  const SourceLoc& loc() const { return loc_; }
  void set_loc(SourceLoc loc) { loc_ = std::move(loc); }

  /// Map access. `find` returns nullptr if absent; `set` replaces or appends.
  const ConfigNode* find(std::string_view key) const;
  ConfigNode* find(std::string_view key);
  ConfigNode& set(const std::string& key, ConfigNode value);
  bool erase(std::string_view key);
  const std::vector<std::pair<std::string, ConfigNode>>& entries() const { return entries_; }
  std::vector<std::pair<std::string, ConfigNode>>& entries() { return entries_; }

  /// Sequence access.
  const std::vector<ConfigNode>& items() const { return items_; }
  std::vector<ConfigNode>& items() { return items_; }
  void push_back(ConfigNode n) { items_.push_back(std::move(n)); }

  /// Deep merge: maps merge key by key, anything else in `over` replaces.
  void merge_from(const ConfigNode& over);

  /// Block-style YAML text of the tree, written by yaml-cpp's emitter (resolved scenarios are
  /// written with this); sequences of scalars in flow style. Scalars that a Section read as file
  /// paths are written as the absolute path they resolved to.
  std::string to_yaml() const;
  /// Set by Section::file_path(): the absolute path this scalar resolved to.
  void set_resolved_path(std::string p) const { resolved_path_ = std::move(p); }

 private:
  void emit(YAML::Emitter& e, bool flow) const;
  void take(ConfigNode&& from) noexcept;  // member-wise move from a node outside this one
  Kind kind_ = Kind::kNull;
  bool quoted_ = false;
  std::string text_;
  SourceLoc loc_;
  mutable std::string resolved_path_;
  std::vector<std::pair<std::string, ConfigNode>> entries_;
  std::vector<ConfigNode> items_;
};

/// Limits on what is read from files (documented in docs/limits.md).
inline constexpr std::size_t kMaxConfigFileBytes = 16u << 20;  ///< one YAML file
inline constexpr int kMaxIncludeDepth = 16;                    ///< nested `extends`/`include`
inline constexpr int kMaxNodeDepth = 64;                       ///< nesting of maps/sequences

/// Parses YAML text. `file` is used for locations only. Throws ConfigError on syntax errors.
ConfigNode parse_yaml(std::string_view text, const std::string& file);

/// Loads a YAML file and resolves composition: in any map, `extends: PATH` or `include: PATH`
/// (or a list of paths) loads the named files first, in order, and merges the rest of the map
/// over them (`vehicle: {include: ../vehicle/data/rmax.yaml, mass: 90}`). Paths are relative to
/// the including file. Cycles, missing files and excessive depth throw ConfigError.
ConfigNode load_yaml_file(const std::filesystem::path& path);

/// Parses YAML text (e.g. a scenario given as a Python dict, as JSON) named `name` in
/// locations, and resolves composition as load_yaml_file does, with relative `extends` /
/// `include` paths taken from `base_dir`. Throws ConfigError.
ConfigNode load_yaml_text(std::string_view text, const std::string& name,
                          const std::filesystem::path& base_dir);

/// Applies one `KEY=VALUE` override (dotted key; `a.b.2.c` indexes sequences; VALUE is parsed as
/// YAML, so `--set mission.waypoints=[[0,0,10],[100,0,10]]` works). Creates missing map keys.
void apply_override(ConfigNode& root, std::string_view assignment);

/// Physical dimension of a number. Numbers are SI by default; a dimension lets a value be given
/// with a unit suffix ("33 ft", "10 ft/s", "1.64 ft/s^2", "18 hp", "40 deg") and converts it.
enum class Dim {
  kNone,
  kLength,     ///< m (ft, in, km)
  kSpeed,      ///< m/s (ft/s, kn, km/h)
  kAccel,      ///< m/s^2 (ft/s^2, g)
  kTime,       ///< s (ms, min)
  kAngle,      ///< rad (deg)
  kAngRate,    ///< rad/s (deg/s, rpm)
  kMass,       ///< kg (lb)
  kForce,      ///< N (lbf)
  kPower,      ///< W (kW, hp, lbf*ft/s)
  kFrequency,  ///< Hz
  kFraction,   ///< 1 (%)
  kInertia,    ///< kg*m^2 (slug*ft^2)
  kArea,       ///< m^2 (ft^2)
  kDensity,    ///< kg/m^3 (slug/ft^3)
};
const char* dim_si_unit(Dim d);
/// The unit names accepted for a quantity of dimension `d`, comma-separated.
std::string unit_list(Dim d);

/// Parses "1.5", "33 ft", "25%" for dimension `d`; returns nullopt if malformed or wrong unit.
std::optional<double> parse_quantity(std::string_view text, Dim d);

/// Inclusive/exclusive numeric range used by validation.
struct Range {
  double lo = -1e300;
  double hi = 1e300;
  bool lo_open = false;
  bool hi_open = false;
  static Range any() { return {}; }
  static Range positive() { return {0.0, 1e300, true, false}; }
  static Range non_negative() { return {0.0, 1e300, false, false}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range unit() { return {0.0, 1.0, false, false}; }
  bool contains(double v) const;
  std::string str() const;
};

/// A key that timed events may set during a run (`events: [{t, set: {module.key: value}}]`):
/// its name, SI unit, range and meaning. A module keeps a table of them and checks a value with
/// check_runtime_value, using the same Range as the file key it stands for, so an event cannot
/// set what the scenario file could not.
struct RuntimeKey {
  std::string_view name;
  Range range;
  std::string_view unit;  ///< SI unit of the value ("s", "m", "" for dimensionless)
  std::string_view doc;
};

/// "" if `key` is in `keys` and `value` is finite and in its range; else what was expected
/// (for an unknown key, the list of the module's run-time keys with their ranges).
std::string check_runtime_value(const std::vector<RuntimeKey>& keys, std::string_view key,
                                double value);

/// The physical bound of a dimension (|length| <= 1000 km, |speed| <= 1000 m/s, |time| <= 1e7 s,
/// ...; none for dimensionless numbers). Every number read from a file lies within its key's
/// range and this bound.
Range physical_bound(Dim d);

/// One documented key, as recorded by a Section in schema mode.
struct SchemaEntry {
  std::string key;   ///< dotted path
  std::string type;  ///< "number [m]", "integer", "string", "bool", "vec3 [m]", "section", ...
  std::string def;   ///< default, "required", or ""
  std::string doc;
};

/// Collects schema entries (shared by all Sections of one read).
class SchemaRecorder {
 public:
  void add(SchemaEntry e);
  const std::vector<SchemaEntry>& entries() const { return entries_; }
  std::string markdown() const;

 private:
  std::vector<SchemaEntry> entries_;
  std::map<std::string, std::size_t> index_;
};

/// The defaults that Sections return for absent keys, recorded while a DefaultsScope is active on
/// this thread, so that a resolved scenario holds every effective value (not only the keys the
/// files gave). Numbers are written in SI with their unit ("3.048 m/s"), in their shortest exact
/// form, so the resolved file reads back to the same values.
class DefaultsRecorder {
 public:
  /// Records `value` for the dotted `path` (a numeric component indexes a list).
  void add(const std::string& path, ConfigNode value);
  /// Writes every recorded default into `root` where the key is absent (maps are created as
  /// needed; a path that does not fit the tree is skipped).
  void apply_to(ConfigNode& root) const;
  bool empty() const { return entries_.empty(); }

 private:
  std::vector<std::pair<std::string, ConfigNode>> entries_;
  std::set<std::string> seen_;
};

/// Makes `rec` the recorder of this thread for its lifetime (nesting restores the outer one).
class DefaultsScope {
 public:
  explicit DefaultsScope(DefaultsRecorder* rec);
  ~DefaultsScope();
  DefaultsScope(const DefaultsScope&) = delete;
  DefaultsScope& operator=(const DefaultsScope&) = delete;

 private:
  DefaultsRecorder* prev_;
};

/// Typed, validating view of one map in the tree. Every getter marks its key as known;
/// `finish()` rejects any key that no getter asked for ("unknown key ..., known keys: ...").
/// In schema mode (`Section::schema(recorder)`) getters return their defaults, optional
/// sub-sections are entered as if present, and every key is recorded with its documentation.
class Section {
 public:
  /// A view of `node` (must be a map or null) at dotted `path` ("" for the root).
  Section(const ConfigNode* node, std::string path, SourceLoc parent_loc = {});
  /// A schema-mode section writing into `rec`.
  static Section schema(SchemaRecorder* rec, std::string path = "");

  const std::string& path() const { return path_; }
  bool schema_mode() const { return rec_ != nullptr; }
  /// True if the key is present (in schema mode: always true, so optional parts are documented).
  bool has(std::string_view key) const;
  /// Location of a key's value (or of this section if absent), for messages.
  SourceLoc loc_of(std::string_view key) const;
  /// Throws ConfigError about `key` with `expected` (used for cross-field checks).
  [[noreturn]] void fail(std::string_view key, const std::string& expected) const;

  double number(std::string_view key, double def, Dim dim, Range r, std::string_view doc);
  double number_req(std::string_view key, Dim dim, Range r, std::string_view doc);
  std::optional<double> number_opt(std::string_view key, Dim dim, Range r, std::string_view doc);
  long long integer(std::string_view key, long long def, long long lo, long long hi,
                    std::string_view doc);
  bool boolean(std::string_view key, bool def, std::string_view doc);
  std::string string(std::string_view key, std::string def, std::string_view doc);
  std::string string_req(std::string_view key, std::string_view doc);
  /// A string that must be one of `choices`.
  std::string choice(std::string_view key, std::string def, const std::vector<std::string>& choices,
                     std::string_view doc);
  Eigen::Vector3d vec3(std::string_view key, const Eigen::Vector3d& def, Dim dim,
                       std::string_view doc);
  Eigen::Vector3d vec3_req(std::string_view key, Dim dim, std::string_view doc);
  /// A list of numbers (each with unit `dim`); `min_n`/`max_n` bound the count.
  std::vector<double> numbers(std::string_view key, const std::vector<double>& def, Dim dim,
                              Range r, std::size_t min_n, std::size_t max_n, std::string_view doc);
  /// A list of 3-vectors, e.g. waypoints.
  std::vector<Eigen::Vector3d> vec3_list(std::string_view key, Dim dim, std::size_t min_n,
                                         std::string_view doc);
  /// A path relative to the file that holds the key (empty if absent and not required).
  std::filesystem::path file_path(std::string_view key, bool required, std::string_view doc);
  /// A sub-map; absent gives an empty section (defaults apply).
  Section section(std::string_view key, std::string_view doc);
  /// A sequence of maps.
  std::vector<Section> sections(std::string_view key, std::string_view doc);
  /// The raw node (nullptr if absent), marks the key known. For free-form parts.
  const ConfigNode* raw(std::string_view key, std::string_view doc);
  /// Marks a key as known without reading it (read elsewhere).
  void known(std::string_view key);
  /// Marks every key of this map as known (the whole map is handed on, e.g. to a plug-in).
  void accept_all();
  /// The map this section reads (nullptr if absent or in schema mode).
  const ConfigNode* node() const { return node_; }

  /// Throws ConfigError on the first key that no getter asked for.
  void finish() const;

 private:
  const ConfigNode* get(std::string_view key) const;
  std::string child_path(std::string_view key) const;
  void record(std::string_view key, std::string type, std::string def, std::string_view doc);
  /// Records the default returned for the absent `key` (DefaultsRecorder), outside schema mode.
  void note_default(std::string_view key, ConfigNode value) const;
  double to_number(const ConfigNode& n, std::string_view key, Dim dim, Range r) const;

  const ConfigNode* node_ = nullptr;
  std::string path_;
  SourceLoc loc_;
  SchemaRecorder* rec_ = nullptr;
  std::shared_ptr<std::vector<std::string>> known_;
};

}  // namespace ofn::core
