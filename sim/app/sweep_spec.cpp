// Sweep specs: reading (core::Section, so every error names file, line and key) and expansion
// into runs (grid, zip, seeded samples). The format is documented in docs/sweeps.md.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>
#include <string_view>
#include <tuple>
#include <utility>

#include "core/rng.h"
#include "core/text.h"
#include "sim/app/sweep.h"

namespace ofn::app {

namespace {

using core::ConfigError;
using core::ConfigNode;
using core::Dim;
using core::Section;

// Every dimension, in the order used to pick a column's unit suffix.
constexpr Dim kDims[] = {Dim::kNone,    Dim::kLength, Dim::kSpeed,     Dim::kAccel,
                         Dim::kTime,    Dim::kAngle,  Dim::kAngRate,   Dim::kMass,
                         Dim::kForce,   Dim::kPower,  Dim::kFrequency, Dim::kFraction,
                         Dim::kInertia, Dim::kArea,   Dim::kDensity};
constexpr unsigned kAllDims = (1u << std::size(kDims)) - 1u;

// Column suffix of a dimension's SI unit ("" for pure numbers and fractions).
const char* column_suffix(Dim d) {
  switch (d) {
    case Dim::kLength:
      return "_m";
    case Dim::kSpeed:
      return "_mps";
    case Dim::kAccel:
      return "_mps2";
    case Dim::kTime:
      return "_s";
    case Dim::kAngle:
      return "_rad";
    case Dim::kAngRate:
      return "_radps";
    case Dim::kMass:
      return "_kg";
    case Dim::kForce:
      return "_N";
    case Dim::kPower:
      return "_W";
    case Dim::kFrequency:
      return "_Hz";
    case Dim::kInertia:
      return "_kgm2";
    case Dim::kArea:
      return "_m2";
    case Dim::kDensity:
      return "_kgpm3";
    case Dim::kNone:
    case Dim::kFraction:
      return "";
  }
  return "";
}

// Bit mask of the dimensions for which `text` is a valid quantity (0: not a number).
unsigned dims_of(const std::string& text) {
  unsigned m = 0;
  for (std::size_t i = 0; i < std::size(kDims); ++i)
    if (core::parse_quantity(text, kDims[i])) m |= 1u << i;
  return m;
}

// Shortest text that reads back as the value used everywhere (table and override).
std::string fmt_number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.15g", v);
  return b;
}

// YAML's line breaks beyond ASCII, NEL (U+0085), LS (U+2028) and PS (U+2029), and the escapes
// that give each back through yaml-cpp. Raw, they end a plain scalar or fold inside a quoted one
// (found by fuzz_sweep_spec: a quoted key "\N" made every run's override unreadable, "end of map
// flow not found"). The text is UTF-8 (the YAML reader re-encodes yaml-cpp's single-byte "\N"
// and "\_", core/config_yaml.cpp), so NEL is written as \x85, which yaml-cpp reads as UTF-8 (its
// "\N" would not be).
// The escape of a YAML line break at t[i] (its length in *len), or empty.
std::string_view line_break_escape(std::string_view t, std::size_t i, std::size_t* len) {
  const std::size_t n = core::utf8_sequence_length(t, i);
  *len = n ? n : 1;
  const std::string_view seq = t.substr(i, *len);
  if (seq == "\xC2\x85") return "\\x85";
  if (seq == "\xE2\x80\xA8") return "\\L";
  if (seq == "\xE2\x80\xA9") return "\\P";
  return "";
}

// A scalar as a YAML double-quoted string. Control characters as \xNN escapes: raw, a NUL
// made the override unreadable and a newline would be folded into a space (found by
// fuzz_sweep_spec: a listed "\x00"); the line breaks above as their escapes.
std::string double_quoted(const std::string& text) {
  std::string q = "\"";
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const auto u = static_cast<unsigned char>(c);
    std::size_t len = 1;
    if (const std::string_view esc = line_break_escape(text, i, &len); !esc.empty()) {
      q += esc;
      i += len - 1;
      continue;
    }
    if (len > 1) {  // a whole UTF-8 sequence, so that no continuation byte is read alone
      q.append(text, i, len);
      i += len - 1;
      continue;
    }
    if (u < 0x20 || u == 0x7f) {
      char esc[5];
      std::snprintf(esc, sizeof esc, "\\x%02x", u);
      q += esc;
      continue;
    }
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

// Whether a plain scalar of the spec stays the same plain scalar inside a flow collection: in a
// block a plain scalar may hold ',', brackets or braces, which end it in a flow collection
// (found by fuzz_sweep_spec: "illegal flow end" in every run's override). A control character
// (possible in a quoted key, which reaches here without its quotes) needs a double-quoted
// escape: raw, a NUL in a map key made every run's override unreadable (fuzz_sweep_spec).
bool plain_in_flow(const std::string& t) {
  if (t.empty() || t.front() == ' ' || t.back() == ' ' || t.back() == ':') return false;
  // A text that reads as null when plain ("~", "null", "Null", "NULL"): a key written so was
  // refused, "map keys must be plain strings" (found by fuzz_sweep_spec); a value would change.
  if (t == "~" || t == "null" || t == "Null" || t == "NULL") return false;
  for (const char c : t)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return false;
  for (std::size_t i = 0, len = 1; i < t.size(); i += len)
    if (!line_break_escape(t, i, &len).empty()) return false;
  // '?', ':' and '-' start a plain scalar only before a non-space ("- x" is a sequence entry:
  // a quoted key "- x" made every run's override unreadable, found by fuzz_sweep_spec).
  if (std::string_view("?:-,[]{}#&*!|>'\"%@`").find(t.front()) != std::string_view::npos &&
      !(t.size() > 1 && (t.front() == '?' || t.front() == ':' || t.front() == '-') && t[1] != ' '))
    return false;
  if (t.find_first_of(",[]{}") != std::string::npos) return false;
  return t.find(": ") == std::string::npos && t.find(" #") == std::string::npos;
}

constexpr std::size_t kMaxImplicitKey = 1000;  // bytes; YAML's limit is 1024 characters

// YAML flow text of a node, for passing a collection through `--set KEY=VALUE`.
std::string to_flow(const ConfigNode& n, bool nested = false) {
  if (n.is_scalar()) {
    if (!n.quoted() && (!nested || plain_in_flow(n.text()))) return n.text();
    return double_quoted(n.text());
  }
  std::string out;
  if (n.is_sequence()) {
    out = "[";
    for (std::size_t i = 0; i < n.items().size(); ++i)
      out += (i ? ", " : "") + to_flow(n.items()[i], true);
    return out + "]";
  }
  if (n.is_map()) {
    out = "{";
    bool first = true;
    for (const auto& [k, v] : n.entries()) {
      const std::string key = plain_in_flow(k) ? k : double_quoted(k);
      // YAML limits an implicit key to 1024 characters; a longer one (possible as an explicit
      // `? KEY` in the spec) is written explicit too: as `"...": v` it made every run's override
      // unreadable, "end of map flow not found" (found by fuzz_sweep_spec). Bytes >= characters.
      out += (first ? "" : ", ") + std::string(key.size() > kMaxImplicitKey ? "? " : "") + key +
             ": " + to_flow(v, true);
      first = false;
    }
    return out + "}";
  }
  return "null";
}

// One value of a parameter: the override text and the table value.
struct Value {
  std::string text;
  nlohmann::ordered_json table;
};

// A parameter being read: its values (lists and ranges) or its distribution (samples).
struct ParamReader {
  std::string key;
  std::string source;
  std::string path;  // section path, for messages
  core::SourceLoc loc;
  std::string unit;           // `unit:` (unit of bare numbers), or empty
  unsigned mask = kAllDims;   // dimensions consistent with every number seen
  std::vector<Value> values;  // lists and ranges
  // Samples.
  enum class Dist { kNone, kUniform, kNormal, kInteger, kChoice } dist = Dist::kNone;
  double a = 0.0, b = 0.0;

  [[noreturn]] void fail(const core::SourceLoc& at, const std::string& what) const {
    throw ConfigError(at, path, "parameter '" + key + "': " + what);
  }

  // Reads a numeric scalar (with `unit` applied to a bare number) into SI; records its dims.
  double number(const ConfigNode& n, const std::string& what) {
    if (!n.is_scalar() || n.quoted())
      fail(n.loc(), "expected a number for " + what + ", got " +
                        (n.is_scalar() ? "the string '" + n.text() + "'" : "a collection"));
    std::string t = n.text();
    unsigned m = dims_of(t);
    if (m == 0)
      fail(n.loc(), "expected a number (optionally with a unit) for " + what + ", got " +
                        core::quote_value(t));
    if (m == kAllDims && !unit.empty()) {
      t += " " + unit;
      m = dims_of(t);
    }
    if ((mask & m) == 0)
      fail(n.loc(), core::quote_value(n.text()) +
                        " has another dimension than the parameter's other values");
    mask &= m;
    for (std::size_t i = 0; i < std::size(kDims); ++i)
      if (m & (1u << i)) return *core::parse_quantity(t, kDims[i]);
    return 0.0;
  }

  // The parameter's dimension once every number is read (kNone if unknown or unit-less).
  Dim dim() const {
    if (mask == kAllDims) return Dim::kNone;
    for (std::size_t i = 0; i < std::size(kDims); ++i)
      if (mask & (1u << i)) return kDims[i];
    return Dim::kNone;
  }

  // Override text of a computed SI value: with its SI unit, so the run checks the dimension.
  std::string si_text(double v) const {
    const Dim d = dim();
    std::string t = fmt_number(v);
    if (d != Dim::kNone && d != Dim::kFraction) t += std::string(" ") + core::dim_si_unit(d);
    return t;
  }

  // A value given in a list: passed as written (with `unit` on a bare number).
  Value listed(const ConfigNode& n) {
    Value v;
    if (n.is_scalar() && !n.quoted() && dims_of(n.text()) != 0) {
      const double si = number(n, "a listed value");
      v.text = n.text();
      if (dims_of(n.text()) == kAllDims && !unit.empty()) v.text += " " + unit;
      v.table = si;
      // A bare integer stays an integer in the table (seeds, counts).
      long long k = 0;
      const std::string& t = n.text();
      const auto res = std::from_chars(t.data(), t.data() + t.size(), k);
      if (unit.empty() && res.ec == std::errc() && res.ptr == t.data() + t.size()) v.table = k;
      return v;
    }
    v.text = to_flow(n);
    v.table = n.is_scalar() ? nlohmann::ordered_json(n.text()) : nlohmann::ordered_json(v.text);
    return v;
  }

  std::string column() const { return key + column_suffix(dim()); }
};

// Reads `key` and `unit` of a parameter entry.
ParamReader begin_param(Section& p, const std::string& source, std::set<std::string>& seen) {
  ParamReader r;
  r.source = source;
  r.path = p.path();
  r.loc = p.loc_of("key");
  r.key = p.string_req("key", "scenario key to vary, e.g. guidance.cruise_speed");
  if (r.key.empty() || r.key.find('=') != std::string::npos || r.key.front() == '.' ||
      r.key.back() == '.' || r.key.find("..") != std::string::npos)
    p.fail("key", "expected a dotted scenario key such as guidance.cruise_speed, got " +
                      core::quote_value(r.key));
  // The key must be one `--set` accepts, or every run fails after the spec was accepted (found
  // by fuzz_sweep_spec: key "2 m").
  try {
    ConfigNode scratch = ConfigNode::map(r.loc);
    core::apply_override(scratch, r.key + "=0");
  } catch (const ConfigError& e) {
    p.fail("key", "expected a dotted scenario key such as guidance.cruise_speed: " + e.detail());
  }
  if (!seen.insert(r.key).second) p.fail("key", "parameter '" + r.key + "' is given twice");
  // One parameter inside another ('a' and 'a.c'): setting a scalar 'a' makes 'a.c' fail in
  // every run (found by fuzz_sweep_spec).
  for (const std::string& other : seen)
    if (other != r.key && (other.rfind(r.key + ".", 0) == 0 || r.key.rfind(other + ".", 0) == 0))
      p.fail("key", "parameter '" + r.key + "' and parameter '" + other +
                        "' overlap (one lies inside the other)");
  r.unit = p.string("unit", "", "unit of the numbers given without one (e.g. ft/s)");
  if (!r.unit.empty() && (dims_of("1 " + r.unit) & ~1u) == 0)
    p.fail("unit", "expected a known unit (m, ft, m/s, ft/s, s, deg, kg, hp, Hz, %, ...), got '" +
                       r.unit + "'");
  return r;
}

// The list/range of a grid or zip parameter.
void read_values(Section& p, ParamReader& r) {
  const ConfigNode* values = p.raw("values", "list of values (numbers with units, or any YAML)");
  Section range = p.section("range", "start, stop (inclusive) and step or count");
  const bool has_range = p.has("range");
  p.finish();  // unknown keys first: a misspelt `values` is reported as such
  if ((values != nullptr) == has_range)
    p.fail(values ? "range" : "values",
           "parameter '" + r.key + "': expected exactly one of `values` or `range`");
  if (values) {
    if (!values->is_sequence() || values->items().empty())
      throw ConfigError(values->loc(), p.path() + ".values",
                        "expected a non-empty list of values, e.g. [5 ft/s, 10 ft/s]");
    for (const auto& item : values->items()) r.values.push_back(r.listed(item));
    return;
  }
  const ConfigNode* start = range.raw("start", "first value");
  const ConfigNode* stop = range.raw("stop", "last value (included when a whole step away)");
  const ConfigNode* step = range.raw("step", "increment (sign matching stop - start)");
  const bool has_count = range.has("count");
  const long long count = range.integer("count", 0, 1, static_cast<long long>(kMaxSweepRuns),
                                        "number of evenly spaced values from start to stop");
  range.finish();
  if (!start) range.fail("start", "required key is missing: expected a number");
  if (!stop) range.fail("stop", "required key is missing: expected a number");
  if ((step != nullptr) == has_count)
    range.fail(step ? "count" : "step", "expected exactly one of `step` or `count`");
  const double a = r.number(*start, "range.start");
  const double b = r.number(*stop, "range.stop");
  // A NaN or infinite end made the count of values NaN, and its conversion to an integer
  // undefined behaviour (found by fuzz_sweep_spec under UBSan: `stop: nan m`).
  for (const auto& [end, v, what] :
       {std::tuple{start, a, "range.start"}, std::tuple{stop, b, "range.stop"}})
    if (!std::isfinite(v))
      r.fail(end->loc(), std::string(what) + " " + core::quote_value(end->text()) +
                             " is not a finite number; expected a finite number");
  if (has_count) {
    if (count == 1 && a != b)
      range.fail("count", "count 1 needs start == stop; expected a count of at least 2");
    for (long long i = 0; i < count; ++i) {
      const double v = count == 1 ? a : a + (b - a) * static_cast<double>(i) / (count - 1);
      const std::string t = fmt_number(v);
      r.values.push_back({"", std::strtod(t.c_str(), nullptr)});
    }
  } else {
    const double h = r.number(*step, "range.step");
    if (h == 0.0 || !std::isfinite(h)) range.fail("step", "expected a non-zero step");
    const double n_real = (b - a) / h;
    if (n_real < -1e-9)
      range.fail("step", "the step's sign does not go from start to stop (start " + fmt_number(a) +
                             ", stop " + fmt_number(b) + ", step " + fmt_number(h) + ", in SI)");
    if (n_real + 1.0 > static_cast<double>(kMaxSweepRuns))
      range.fail("step", "the range has more than " + std::to_string(kMaxSweepRuns) + " values");
    // Stop is included when it is a whole number of steps away (to 1e-9 of a step).
    const long long n = static_cast<long long>(std::floor(n_real + 1e-9)) + 1;
    for (long long i = 0; i < n; ++i) {
      const std::string t = fmt_number(a + static_cast<double>(i) * h);
      r.values.push_back({"", std::strtod(t.c_str(), nullptr)});
    }
  }
  for (auto& v : r.values) v.text = r.si_text(v.table.get<double>());
}

// The distribution of a sampled parameter.
void read_distribution(Section& p, ParamReader& r) {
  struct Option {
    const char* key;
    ParamReader::Dist dist;
    const char* doc;
  };
  const Option options[] = {
      {"uniform", ParamReader::Dist::kUniform, "[low, high): uniform"},
      {"normal", ParamReader::Dist::kNormal, "[mean, sigma]: normal"},
      {"integer", ParamReader::Dist::kInteger, "[low, high]: uniform integer, both included"},
      {"choice", ParamReader::Dist::kChoice, "list of values: one of them, equally likely"}};
  const ConfigNode* node = nullptr;
  std::string which;
  const ConfigNode* given[std::size(options)];
  for (std::size_t i = 0; i < std::size(options); ++i)
    given[i] = p.raw(options[i].key, options[i].doc);
  p.finish();
  for (std::size_t i = 0; i < std::size(options); ++i) {
    const Option& o = options[i];
    const ConfigNode* n = given[i];
    if (!n) continue;
    if (node)
      p.fail(o.key, "parameter '" + r.key + "': expected one distribution, got both " + which +
                        " and " + o.key);
    node = n;
    which = o.key;
    r.dist = o.dist;
  }
  if (!node)
    p.fail("key", "parameter '" + r.key +
                      "': expected a distribution: uniform, normal, integer or choice");
  const std::string where = p.path() + "." + which;
  if (r.dist == ParamReader::Dist::kChoice) {
    if (!node->is_sequence() || node->items().empty())
      throw ConfigError(node->loc(), where, "expected a non-empty list of values");
    for (const auto& item : node->items()) r.values.push_back(r.listed(item));
    return;
  }
  if (!node->is_sequence() || node->items().size() != 2)
    throw ConfigError(node->loc(), where,
                      std::string("expected ") +
                          (r.dist == ParamReader::Dist::kNormal ? "[mean, sigma]" : "[low, high]"));
  const ConfigNode& n0 = node->items()[0];
  const ConfigNode& n1 = node->items()[1];
  if (r.dist == ParamReader::Dist::kInteger) {
    auto integer = [&](const ConfigNode& n) {
      char* end = nullptr;
      const long long v = n.is_scalar() ? std::strtoll(n.text().c_str(), &end, 10) : 0;
      if (!n.is_scalar() || n.text().empty() || *end != '\0')
        throw ConfigError(n.loc(), where,
                          "expected an integer, got " + core::quote_value(to_flow(n)));
      return static_cast<double>(v);
    };
    r.a = integer(n0);
    r.b = integer(n1);
    if (r.b < r.a) throw ConfigError(n1.loc(), where, "expected high >= low");
    return;
  }
  r.a = r.number(n0, which + "[0]");
  r.b = r.number(n1, which + "[1]");
  if (r.dist == ParamReader::Dist::kUniform && !(r.b > r.a))
    throw ConfigError(n1.loc(), where, "expected high > low");
  if (r.dist == ParamReader::Dist::kNormal && r.b < 0.0)
    throw ConfigError(n1.loc(), where, "expected sigma >= 0");
}

// Draws `count` values of a sampled parameter from its own stream.
void draw_samples(ParamReader& r, std::uint64_t seed, std::size_t count) {
  core::Rng rng(seed, "sweep.samples." + r.key);
  std::vector<Value> choices = std::move(r.values);
  r.values.clear();
  for (std::size_t j = 0; j < count; ++j) {
    Value v;
    switch (r.dist) {
      case ParamReader::Dist::kUniform:
      case ParamReader::Dist::kNormal: {
        const double x =
            r.dist == ParamReader::Dist::kNormal ? rng.normal(r.a, r.b) : rng.uniform(r.a, r.b);
        const std::string t = fmt_number(x);
        const double xs = std::strtod(t.c_str(), nullptr);
        v = {r.si_text(xs), xs};
        break;
      }
      case ParamReader::Dist::kInteger: {
        const double u = rng.uniform();
        const double span = r.b - r.a + 1.0;
        const double k = std::min(r.b, r.a + std::floor(u * span));
        v = {fmt_number(k), static_cast<long long>(k)};
        break;
      }
      case ParamReader::Dist::kChoice: {
        const double u = rng.uniform();
        const std::size_t k =
            std::min(choices.size() - 1, static_cast<std::size_t>(u * choices.size()));
        v = choices[k];
        break;
      }
      case ParamReader::Dist::kNone:
        break;
    }
    r.values.push_back(std::move(v));
  }
}

// Appends one run with value index `idx[p]` of each parameter.
void add_run(SweepPlan& plan, const std::vector<std::string>& fixed,
             const std::vector<const ParamReader*>& params, const std::vector<std::size_t>& idx) {
  SweepRun run;
  run.sets = fixed;
  run.params = nlohmann::ordered_json::object();
  for (std::size_t p = 0; p < params.size(); ++p) {
    const Value& v = params[p]->values[idx[p]];
    // A NaN or an infinity (given, or a range or sample beyond the double range) is written as
    // null in plan.json and the table, so a resumed sweep would read another plan (found by
    // fuzz_sweep_spec).
    if (v.table.is_number_float() && !std::isfinite(v.table.get<double>()))
      params[p]->fail(params[p]->loc, "value '" + v.text + "' is not a finite number");
    run.sets.push_back(params[p]->key + "=" + v.text);
    run.params[params[p]->column()] = v.table;
  }
  plan.runs.push_back(std::move(run));
}

// A fixed override's key (for the overlap check against the parameters).
struct FixedKey {
  std::string key;
  core::SourceLoc loc;
  std::size_t index;
};

// `set`: the fixed overrides, each checked by applying it to an empty tree.
std::vector<FixedKey> read_fixed_overrides(Section& s, std::vector<std::string>& fixed) {
  std::vector<FixedKey> fixed_keys;
  if (const ConfigNode* set = s.raw("set", "overrides applied to every run: [KEY=VALUE, ...]")) {
    if (!set->is_sequence())
      throw ConfigError(set->loc(), "set", "expected a list of KEY=VALUE strings");
    for (const auto& item : set->items()) {
      if (!item.is_scalar())
        throw ConfigError(item.loc(), "set", "expected a KEY=VALUE string, got a collection");
      ConfigNode scratch = ConfigNode::map(item.loc());
      try {
        core::apply_override(scratch, item.text());
      } catch (const ConfigError& e) {
        throw ConfigError(item.loc(), "set", e.detail() + " in '" + item.text() + "'");
      }
      fixed.push_back(item.text());
      fixed_keys.push_back(
          {item.text().substr(0, item.text().find('=')), item.loc(), fixed_keys.size()});
    }
  }
  return fixed_keys;
}

// `samples`: the seeded random parameters and their count (0 without the section).
std::vector<ParamReader> read_samples(Section& s, std::set<std::string>& seen,
                                      std::size_t& n_samples) {
  std::vector<ParamReader> sampled;
  n_samples = 0;
  if (s.has("samples")) {
    Section sm = s.section("samples", "seeded random samples (Monte Carlo)");
    n_samples = static_cast<std::size_t>(
        sm.integer("count", 0, 1, static_cast<long long>(kMaxSweepRuns), "number of samples"));
    if (!sm.has("count")) sm.fail("count", "required key is missing: expected a count >= 1");
    const auto seed = static_cast<std::uint64_t>(sm.integer(
        "seed", 1, 0, 9007199254740991LL, "seed of the samples (each parameter has its stream)"));
    for (Section& p : sm.sections("parameters", "sampled parameters")) {
      ParamReader r = begin_param(p, "sample", seen);
      read_distribution(p, r);
      p.finish();
      draw_samples(r, seed, n_samples);
      sampled.push_back(std::move(r));
    }
    if (sampled.empty()) sm.fail("parameters", "expected at least one sampled parameter");
    sm.finish();
  }
  return sampled;
}

void check_fixed_overlap(const std::vector<FixedKey>& fixed_keys,
                         const std::set<std::string>& seen) {
  // A fixed override and a parameter on the same key, or one inside the other ('a' and 'a.c'):
  // the runs' overrides then either silently drop the fixed value or fail in every run
  // (setting 'a.c' inside a scalar 'a'), so it is an error here, at the `set` entry.
  for (const FixedKey& f : fixed_keys)
    for (const std::string& p : seen)
      if (p == f.key || p.rfind(f.key + ".", 0) == 0 || f.key.rfind(p + ".", 0) == 0)
        throw ConfigError(
            f.loc, "set." + std::to_string(f.index),
            "the fixed override of '" + f.key + "' and parameter '" + p +
                (p == f.key ? "' set the same key" : "' overlap (one lies inside the other)") +
                ": expected each key either fixed in `set` or varied as a "
                "parameter, not both");
}

// The combinations of the grid (or zip) parameters: one index per parameter each.
std::vector<std::vector<std::size_t>> combinations(const std::vector<ParamReader>& grid,
                                                   const std::string& combine) {
  std::vector<std::vector<std::size_t>> combos;
  if (grid.empty()) {
    combos.emplace_back();
  } else if (combine == "zip") {
    const std::size_t n = grid.front().values.size();
    for (const auto& g : grid)
      if (g.values.size() != n)
        throw ConfigError(g.loc, g.path,
                          "combine: zip needs lists of equal length: '" + grid.front().key +
                              "' has " + std::to_string(n) + " values, '" + g.key + "' has " +
                              std::to_string(g.values.size()));
    for (std::size_t i = 0; i < n; ++i) combos.emplace_back(grid.size(), i);
  } else {
    double total = 1.0;
    for (const auto& g : grid) total *= static_cast<double>(g.values.size());
    if (total > static_cast<double>(kMaxSweepRuns))
      throw ConfigError(grid.front().loc, "parameters",
                        "the grid has " + fmt_number(total) + " combinations, more than " +
                            std::to_string(kMaxSweepRuns));
    // An odometer: the last parameter varies fastest.
    std::vector<std::size_t> idx(grid.size(), 0);
    for (bool done = false; !done;) {
      combos.push_back(idx);
      done = true;
      for (std::size_t p = grid.size(); p-- > 0;) {
        if (++idx[p] < grid[p].values.size()) {
          done = false;
          break;
        }
        idx[p] = 0;
      }
    }
  }
  return combos;
}

}  // namespace

SweepPlan expand_sweep_spec(const ConfigNode& root, const std::filesystem::path& spec_file) {
  SweepPlan plan;
  std::error_code ec;
  plan.spec_file = std::filesystem::absolute(spec_file, ec).lexically_normal();
  const core::SourceLoc file_loc{spec_file.string(), 0, 0};
  if (!root.is_map()) throw ConfigError(file_loc, "", "expected a sweep spec (a map of keys)");
  Section s(&root, "", file_loc);
  plan.name = s.string("name", spec_file.stem().string(), "name of the sweep");
  s.string("description", "", "free text");
  plan.base = s.file_path("base", true, "base scenario (path relative to this spec)");

  // Fixed overrides, checked by applying them to an empty tree.
  std::vector<std::string> fixed;
  const std::vector<FixedKey> fixed_keys = read_fixed_overrides(s, fixed);
  const std::string combine =
      s.choice("combine", "grid", {"grid", "zip"},
               "grid: every combination (first parameter varies slowest); zip: i-th values "
               "together");

  std::set<std::string> seen;
  std::vector<ParamReader> grid;
  for (Section& p : s.sections("parameters", "parameters to vary (grid or zip)")) {
    ParamReader r = begin_param(p, combine, seen);
    read_values(p, r);
    p.finish();
    grid.push_back(std::move(r));
  }

  std::size_t n_samples = 0;
  std::vector<ParamReader> sampled = read_samples(s, seen, n_samples);
  s.finish();
  check_fixed_overlap(fixed_keys, seen);

  const std::vector<std::vector<std::size_t>> combos = combinations(grid, combine);
  const std::size_t per_combo = sampled.empty() ? 1 : n_samples;
  if (static_cast<double>(combos.size()) * static_cast<double>(per_combo) >
      static_cast<double>(kMaxSweepRuns))
    throw ConfigError(file_loc, "samples",
                      "grid x samples gives more than " + std::to_string(kMaxSweepRuns) + " runs");

  std::vector<const ParamReader*> all;
  for (const auto& g : grid) all.push_back(&g);
  for (const auto& m : sampled) all.push_back(&m);
  for (const auto* p : all) plan.params.push_back({p->key, p->column(), p->source});
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (all[i]->column() == all[j]->column())
        throw ConfigError(all[i]->loc, all[i]->path,
                          "two parameters give the same column '" + all[i]->column() + "'");

  for (const auto& c : combos) {
    for (std::size_t j = 0; j < per_combo; ++j) {
      std::vector<std::size_t> idx = c;
      for (std::size_t m = 0; m < sampled.size(); ++m) idx.push_back(j);
      add_run(plan, fixed, all, idx);
    }
  }
  const std::size_t width =
      std::max<std::size_t>(4, std::to_string(plan.runs.empty() ? 0 : plan.runs.size() - 1).size());
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    std::string id = std::to_string(i);
    plan.runs[i].id = std::string(width - id.size(), '0') + id;
  }
  return plan;
}

SweepPlan load_sweep_spec(const std::filesystem::path& spec_file) {
  const ConfigNode root = core::load_yaml_file(spec_file);
  return expand_sweep_spec(root, spec_file);
}

nlohmann::ordered_json plan_to_json(const SweepPlan& plan) {
  nlohmann::ordered_json j;
  j["format"] = "ofnsim-sweep-plan-1";
  j["name"] = plan.name;
  j["spec"] = plan.spec_file.string();
  j["base"] = plan.base.string();
  j["params"] = nlohmann::ordered_json::array();
  for (const auto& p : plan.params)
    j["params"].push_back({{"key", p.key}, {"column", p.column}, {"source", p.source}});
  j["runs"] = nlohmann::ordered_json::array();
  for (const auto& r : plan.runs)
    j["runs"].push_back({{"id", r.id}, {"sets", r.sets}, {"params", r.params}});
  return j;
}

SweepPlan plan_from_json(const nlohmann::ordered_json& j, const std::string& where) {
  const core::SourceLoc loc{where, 0, 0};
  try {
    if (j.value("format", "") != "ofnsim-sweep-plan-1")
      throw ConfigError(loc, "format",
                        "expected an ofnsim sweep plan (format ofnsim-sweep-plan-1)");
    SweepPlan plan;
    plan.name = j.at("name").get<std::string>();
    plan.spec_file = j.at("spec").get<std::string>();
    plan.base = j.at("base").get<std::string>();
    for (const auto& p : j.at("params"))
      plan.params.push_back({p.at("key").get<std::string>(), p.at("column").get<std::string>(),
                             p.at("source").get<std::string>()});
    for (const auto& r : j.at("runs")) {
      SweepRun run;
      run.id = r.at("id").get<std::string>();
      run.sets = r.at("sets").get<std::vector<std::string>>();
      run.params = r.at("params");
      plan.runs.push_back(std::move(run));
    }
    return plan;
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(loc, "", std::string("not a valid sweep plan: ") + e.what());
  }
}

}  // namespace ofn::app
