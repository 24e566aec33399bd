// YAML parsing into core::ConfigNode (yaml-cpp's event parser, limits counted before the tree
// is built) and `--set` overrides (config.h).
#include "core/config.h"

#include "core/read_file.h"
#include "core/text.h"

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
// YAML parsing

namespace {

constexpr std::size_t kMaxNodes = 2'000'000;

// A scalar or key as yaml-cpp decoded it, as UTF-8. yaml-cpp decodes the escapes "\N" (NEL,
// U+0085) and "\_" (no-break space, U+00A0) to the single bytes 0x85 and 0xA0, not to UTF-8
// (every other escape it encodes as UTF-8). The file itself is checked to be UTF-8 before it is
// parsed, so a byte that starts no UTF-8 character here came from one of those two escapes, and
// it is re-encoded as the character YAML means (found by fuzz_sweep_spec: a listed "\_" made
// plan.json unwritable, "invalid UTF-8 byte"). Any other such byte is refused.
std::string as_utf8(std::string text, const SourceLoc& at) {
  std::string out;       // built only once a byte needs re-encoding
  std::size_t done = 0;  // text[0, done) is in out
  for (std::size_t i = 0; i < text.size();) {
    if (const std::size_t n = utf8_sequence_length(text, i); n != 0) {
      i += n;
      continue;
    }
    const auto c = static_cast<unsigned char>(text[i]);
    if (c != 0x85 && c != 0xA0)
      throw ConfigError(at, "", "not UTF-8 text after decoding its escapes: expected UTF-8");
    out.append(text, done, i - done);
    out += static_cast<char>(0xC2);
    out += static_cast<char>(c);
    done = ++i;
  }
  if (done == 0) return text;
  out.append(text, done);
  return out;
}

// YAML tags: what ofnsim reads of them. A node without one ("?" from yaml-cpp) and a scalar with
// the non-specific "!" (every quoted or block scalar) are the YAML of the schema; the core
// schema's str, map and seq tags say what the node already is (a !!str scalar is text, as if
// quoted). Any other tag would be dropped: the scalar's text was then taken as plain, so a
// quoted "'x" under a tag became the plain 'x, which no YAML reader can take back (found by
// fuzz_sweep_spec: an accepted sweep spec whose override --set could not read). Refused.
constexpr std::string_view kStrTag = "tag:yaml.org,2002:str";
void check_tag(const YAML::Node& y, const SourceLoc& l) {
  const std::string& t = y.Tag();
  if (t.empty() || t == "?") return;
  if (y.IsScalar() && (t == "!" || t == kStrTag)) return;
  if (y.IsMap() && t == "tag:yaml.org,2002:map") return;
  if (y.IsSequence() && t == "tag:yaml.org,2002:seq") return;
  throw ConfigError(l, "",
                    "YAML tag " + quote_value(t) +
                        " is not read by ofnsim: remove it (quote a value to make it text; "
                        "!!str, !!map and !!seq on their own kind are accepted)");
}

struct Converter {
  std::string file;
  std::size_t nodes = 0;

  SourceLoc loc(const YAML::Mark& m) const { return {file, m.line + 1, m.column + 1}; }

  ConfigNode convert(const YAML::Node& y, int depth) {
    if (++nodes > kMaxNodes)
      throw ConfigError({file, 0, 0}, "",
                        "document too large: more than " + std::to_string(kMaxNodes) + " nodes");
    const SourceLoc l = loc(y.Mark());
    if (depth > kMaxNodeDepth)
      throw ConfigError(l, "", "nesting deeper than " + std::to_string(kMaxNodeDepth) + " levels");
    check_tag(y, l);
    switch (y.Type()) {
      case YAML::NodeType::Undefined:
      case YAML::NodeType::Null:
        return ConfigNode();
      case YAML::NodeType::Scalar:
        return ConfigNode::scalar(as_utf8(y.Scalar(), l), l, y.Tag() == "!" || y.Tag() == kStrTag);
      case YAML::NodeType::Sequence: {
        ConfigNode s = ConfigNode::sequence(l);
        for (const auto& item : y) s.push_back(convert(item, depth + 1));
        return s;
      }
      case YAML::NodeType::Map: {
        ConfigNode m = ConfigNode::map(l);
        for (const auto& kv : y) {
          if (!kv.first.IsScalar())
            throw ConfigError(loc(kv.first.Mark()), "",
                              "map keys must be plain strings (null, Null, NULL and ~ read as "
                              "null: quote them)");
          check_tag(kv.first, loc(kv.first.Mark()));
          const std::string key = as_utf8(kv.first.Scalar(), loc(kv.first.Mark()));
          if (m.find(key))
            throw ConfigError(loc(kv.first.Mark()), key, "duplicate key in the same map");
          ConfigNode v = convert(kv.second, depth + 1);
          if (v.is_null()) v.set_loc(loc(kv.first.Mark()));
          m.set(key, std::move(v));
        }
        return m;
      }
    }
    return ConfigNode();
  }
};

// yaml-cpp recurses on flow collections; refuse pathological nesting before it sees the text.
void check_flow_depth(std::string_view text, const std::string& file) {
  int depth = 0;
  int line = 1;
  char in_quote = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      if (in_quote == '#') in_quote = 0;
      continue;
    }
    if (in_quote) {
      if (in_quote == '"' && c == '\\') {
        ++i;
      } else if (c == in_quote) {
        in_quote = 0;
      }
      continue;
    }
    if (c == '"' || c == '\'') {
      in_quote = c;
    } else if (c == '#') {
      in_quote = '#';
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxNodeDepth)
        throw ConfigError({file, line, 0}, "",
                          "nesting deeper than " + std::to_string(kMaxNodeDepth) + " levels");
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
  }
}

// Whether `s` is well-formed UTF-8 (no overlong forms, no surrogates, at most U+10FFFF).
bool valid_utf8(std::string_view s, std::size_t* bad_at) {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = utf8_sequence_length(s, i);
    if (n == 0) {
      *bad_at = i;
      return false;
    }
    i += n;
  }
  return true;
}

// A pass over yaml-cpp's events, before any tree is built: counts the nodes the document will
// expand to (an alias counts its anchor's whole subtree), so an oversized document or an alias
// bomb is refused in bounded memory and time, and refuses a second document.
class NodeCounter : public YAML::EventHandler {
 public:
  explicit NodeCounter(const std::string& file) : file_(file) {}
  void OnDocumentStart(const YAML::Mark& m) override {
    if (++documents_ > 1)
      throw ConfigError({file_, m.line + 1, m.column + 1}, "",
                        "a second YAML document (after '---'): expected one document per file");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t a) override { leaf(m, a); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t a) override {
    has_alias_ = true;
    const auto it = sizes_.find(a);
    add(m, it == sizes_.end() ? 1 : it->second);
  }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t a,
                const std::string&) override {
    leaf(m, a);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a,
                       YAML::EmitterStyle::value) override {
    open(m, a);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a,
                  YAML::EmitterStyle::value) override {
    open(m, a);
  }
  void OnMapEnd() override { close(); }

 private:
  void add(const YAML::Mark& m, std::uint64_t n) {
    count_ = count_ + n < count_ ? UINT64_MAX : count_ + n;
    if (count_ > kMaxNodes)
      throw ConfigError({file_, m.line + 1, m.column + 1}, "",
                        "document too large: more than " + std::to_string(kMaxNodes) + " nodes" +
                            std::string(has_alias_ ? " once its aliases are expanded" : ""));
  }
  void leaf(const YAML::Mark& m, YAML::anchor_t a) {
    add(m, 1);
    if (a != YAML::NullAnchor) sizes_[a] = 1;
  }
  void open(const YAML::Mark& m, YAML::anchor_t a) {
    add(m, 1);
    stack_.push_back({a, count_ - 1});
  }
  void close() {
    if (stack_.empty()) return;
    const auto [a, start] = stack_.back();
    stack_.pop_back();
    if (a != YAML::NullAnchor) sizes_[a] = count_ - start;
  }
  const std::string& file_;
  int documents_ = 0;
  bool has_alias_ = false;
  std::uint64_t count_ = 0;
  std::vector<std::pair<YAML::anchor_t, std::uint64_t>> stack_;
  std::map<YAML::anchor_t, std::uint64_t> sizes_;
};

// Line and column (1-based) of byte `at` of `text`.
SourceLoc loc_of_byte(std::string_view text, std::size_t at, const std::string& file) {
  int line = 1, col = 1;
  for (std::size_t i = 0; i < at && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {file, line, col};
}

}  // namespace

ConfigNode parse_yaml(std::string_view text, const std::string& file) {
  if (text.size() > kMaxConfigFileBytes)
    throw ConfigError({file, 0, 0}, "",
                      "file larger than " + std::to_string(kMaxConfigFileBytes) + " bytes");
  if (text.find('\0') != std::string_view::npos)
    throw ConfigError({file, 0, 0}, "", "not a text file (contains a NUL byte)");
  if (std::size_t bad = 0; !valid_utf8(text, &bad))
    throw ConfigError(loc_of_byte(text, bad, file), "",
                      "not UTF-8 text (byte " + std::to_string(bad) +
                          " starts no valid UTF-8 character): expected UTF-8");
  check_flow_depth(text, file);
  try {
    {
      std::stringstream in{std::string(text)};
      YAML::Parser parser(in);
      NodeCounter counter(file);
      while (parser.HandleNextDocument(counter)) {
      }
    }
    const YAML::Node root = YAML::Load(std::string(text));
    Converter c{file};
    return c.convert(root, 0);
  } catch (const YAML::Exception& e) {
    throw ConfigError({file, e.mark.line + 1, e.mark.column + 1}, "",
                      "YAML syntax error: " + e.msg);
  }
}

namespace {

std::string read_file_text(const std::filesystem::path& path, const SourceLoc& from,
                           const std::string& key) {
  Result<std::string> text = read_regular_file(path, kMaxConfigFileBytes);
  if (!text) {
    std::string why = text.error();
    if (why == "not found") throw ConfigError(from, key, "file not found: " + path.string());
    if (why.rfind("larger", 0) == 0) why = "file " + why;
    throw ConfigError(from, key, why + ": " + path.string());
  }
  return std::move(*text);
}

std::size_t count_nodes(const ConfigNode& n) {
  std::size_t c = 1;
  for (const auto& item : n.items()) c += count_nodes(item);
  for (const auto& [k, v] : n.entries()) c += count_nodes(v);
  return c;
}

// Composes a file with its `extends`/`include` files. A file included many times (an alias of a
// map that includes it, a list of objects that each include one) is read and parsed once; the
// composed tree is bounded as one document is (kMaxNodes), so a short file that includes a
// large one through many aliases is refused instead of growing without bound.
struct Composer {
  std::vector<std::filesystem::path> stack;
  std::map<std::pair<std::filesystem::path, std::string>, ConfigNode> parsed;
  std::size_t nodes = 0;

  const ConfigNode& parse_once(const std::filesystem::path& canon, const std::string& name,
                               const SourceLoc& from, const std::string& key) {
    auto it = parsed.find({canon, name});
    if (it == parsed.end())
      it =
          parsed.emplace(std::pair{canon, name}, parse_yaml(read_file_text(canon, from, key), name))
              .first;
    nodes += count_nodes(it->second);
    if (nodes > kMaxNodes)
      throw ConfigError(from, key,
                        "composition too large: more than " + std::to_string(kMaxNodes) +
                            " nodes once its extends/include files are expanded");
    return it->second;
  }

  ConfigNode load(const std::filesystem::path& path, const SourceLoc& from,
                  const std::string& key) {
    std::error_code ec;
    std::filesystem::path canon = std::filesystem::weakly_canonical(path, ec);
    if (ec) canon = path;
    if (auto it = std::find(stack.begin(), stack.end(), canon); it != stack.end()) {
      // Name the whole cycle: A includes B includes A.
      std::string chain;
      for (; it != stack.end(); ++it) chain += it->string() + " includes ";
      throw ConfigError(
          from, key,
          "include cycle: " + chain + canon.string() + (stack.back() == canon ? " (itself)" : ""));
    }
    if (static_cast<int>(stack.size()) >= kMaxIncludeDepth)
      throw ConfigError(from, key,
                        "includes nested deeper than " + std::to_string(kMaxIncludeDepth));
    ConfigNode root = parse_once(canon, path.string(), from, key);
    stack.push_back(canon);
    resolve(root, canon.parent_path(), path.string());
    stack.pop_back();
    return root;
  }

  // Resolves `extends`/`include` keys in every map below `n`.
  void resolve(ConfigNode& n, const std::filesystem::path& dir, const std::string& file) {
    if (n.is_sequence()) {
      for (auto& item : n.items()) resolve(item, dir, file);
      return;
    }
    if (!n.is_map()) return;
    for (const char* kw : {"extends", "include"}) {
      ConfigNode* inc = n.find(kw);
      if (!inc) continue;
      std::vector<const ConfigNode*> paths;
      if (inc->is_scalar()) {
        paths.push_back(inc);
      } else if (inc->is_sequence()) {
        for (const auto& p : inc->items()) paths.push_back(&p);
      }
      if (paths.empty())
        throw ConfigError(inc->loc(), kw, "expected a file path or a list of file paths");
      ConfigNode base = ConfigNode::map(n.loc());
      for (const ConfigNode* p : paths) {
        if (!p->is_scalar() || p->text().empty())
          throw ConfigError(p->loc(), kw, "expected a file path");
        std::filesystem::path target = p->text();
        if (target.is_relative()) target = dir / target;
        ConfigNode loaded = load(target, p->loc(), kw);
        if (!loaded.is_map())
          throw ConfigError(p->loc(), kw, "included file must hold a map: " + target.string());
        base.merge_from(loaded);
      }
      n.erase(kw);
      for (auto& [k, v] : n.entries()) resolve(v, dir, file);
      base.merge_from(n);
      base.set_loc(n.loc());
      n = std::move(base);
      return;
    }
    for (auto& [k, v] : n.entries()) resolve(v, dir, file);
  }
};

}  // namespace

ConfigNode load_yaml_file(const std::filesystem::path& path) {
  Composer c;
  ConfigNode root = c.load(path, {path.string(), 0, 0}, "");
  if (root.is_null()) root = ConfigNode::map({path.string(), 1, 1});
  return root;
}

ConfigNode load_yaml_text(std::string_view text, const std::string& name,
                          const std::filesystem::path& base_dir) {
  if (text.size() > kMaxConfigFileBytes)
    throw ConfigError(
        {name, 0, 0}, "",
        "text larger than the limit of " + std::to_string(kMaxConfigFileBytes) + " bytes");
  Composer c;
  ConfigNode root = parse_yaml(text, name);
  c.resolve(root, base_dir, name);
  if (root.is_null()) root = ConfigNode::map({name, 1, 1});
  return root;
}

// ---------------------------------------------------------------------------------------------
// Overrides

namespace {
// `text` with control characters written as \xNN, for error messages.
std::string printable(std::string_view text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}
}  // namespace

void apply_override(ConfigNode& root, std::string_view assignment) {
  const SourceLoc loc{"--set " + printable(assignment), 0, 0};
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw ConfigError(loc, "", "expected KEY=VALUE (e.g. guidance.sensor_range=60)");
  const std::string key(assignment.substr(0, eq));
  const std::string value(assignment.substr(eq + 1));
  std::vector<std::string> parts;
  {
    std::size_t start = 0;
    while (true) {
      const auto dot = key.find('.', start);
      parts.push_back(key.substr(start, dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
  }
  for (const auto& p : parts) {
    if (p.empty()) throw ConfigError(loc, key, "empty component in dotted key");
    // Scenario keys are identifiers (and list indices); anything else (a control character, a
    // quote, a YAML indicator) could not be written back into scenario.resolved.yaml as a plain
    // key (found by fuzz_override's round trip).
    if (p == "null" || p == "Null" || p == "NULL")
      throw ConfigError(loc, key,
                        "key component '" + p + "' reads as YAML null, not as a key name");
    for (const char c : p)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
        throw ConfigError(loc, printable(key),
                          "key component '" + printable(p) +
                              "' may only hold letters, digits, '_' and '-' (scenario keys)");
  }
  ConfigNode parsed;
  try {
    parsed = parse_yaml(value, "--set " + key);
  } catch (const ConfigError& e) {
    throw ConfigError(loc, key, "value is not valid YAML: " + e.detail());
  }
  if (parsed.is_null() && value.empty()) parsed = ConfigNode::scalar("", loc, true);
  std::function<void(ConfigNode&)> relocate = [&](ConfigNode& n) {
    n.set_loc(loc);
    for (auto& [k, v] : n.entries()) relocate(v);
    for (auto& i : n.items()) relocate(i);
  };
  relocate(parsed);

  ConfigNode* cur = &root;
  std::string path;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    path += (path.empty() ? "" : ".") + part;
    const bool last = i + 1 == parts.size();
    if (cur->is_sequence()) {
      std::size_t idx = 0;
      const auto r = std::from_chars(part.data(), part.data() + part.size(), idx);
      if (r.ec != std::errc() || r.ptr != part.data() + part.size())
        throw ConfigError(loc, path, "expected a list index (0, 1, ...) into a list");
      if (idx >= cur->items().size())
        throw ConfigError(loc, path,
                          "list index out of range (the list has " +
                              std::to_string(cur->items().size()) + " items)");
      if (last) {
        cur->items()[idx] = parsed;
        return;
      }
      cur = &cur->items()[idx];
      continue;
    }
    if (cur->is_scalar()) throw ConfigError(loc, path, "cannot set a key below a scalar value");
    if (last) {
      cur->set(part, parsed);
      return;
    }
    ConfigNode* next = cur->find(part);
    if (!next) next = &cur->set(part, ConfigNode::map(loc));
    if (next->is_null()) *next = ConfigNode::map(loc);
    cur = next;
  }
}

}  // namespace ofn::core
