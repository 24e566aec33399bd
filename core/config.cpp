#include "core/config.h"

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
// Locations and errors

std::string SourceLoc::str() const {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    s += ":" + std::to_string(line);
    if (column > 0) s += ":" + std::to_string(column);
  }
  return s;
}

std::string quote_value(std::string_view text, std::size_t max_bytes) {
  std::size_t n = std::min(text.size(), max_bytes);
  // Do not cut a UTF-8 character in two.
  while (n > 0 && n < text.size() && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;
  std::string q = "'";
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      q += "\\n";
    } else if (c == '\t') {
      q += "\\t";
    } else if (c < 0x20 || c == 0x7F) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02X", c);
      q += b;
    } else {
      q += static_cast<char>(c);
    }
  }
  q += "'";
  if (n < text.size()) q += "... (" + std::to_string(text.size()) + " bytes)";
  return q;
}

namespace {
std::string make_message(const SourceLoc& loc, const std::string& key, const std::string& msg) {
  // Values in messages are quoted short (quote_value); this bounds what is left (a list of
  // every valid key, a long path).
  constexpr std::size_t kMaxMessage = 4096;
  std::string s = loc.str() + ": ";
  if (!key.empty()) s += "key " + quote_value(key) + ": ";
  s += msg;
  if (s.size() > kMaxMessage) s = s.substr(0, kMaxMessage) + "... (message cut)";
  return s;
}
}  // namespace

ConfigError::ConfigError(SourceLoc loc, std::string key, std::string message)
    : std::runtime_error(make_message(loc, key, message)),
      loc_(std::move(loc)),
      key_(std::move(key)),
      detail_(std::move(message)) {}

// ---------------------------------------------------------------------------------------------
// ConfigNode

ConfigNode ConfigNode::scalar(std::string text, SourceLoc loc, bool quoted) {
  ConfigNode n;
  n.kind_ = Kind::kScalar;
  n.text_ = std::move(text);
  n.loc_ = std::move(loc);
  n.quoted_ = quoted;
  return n;
}

ConfigNode ConfigNode::map(SourceLoc loc) {
  ConfigNode n;
  n.kind_ = Kind::kMap;
  n.loc_ = std::move(loc);
  return n;
}

ConfigNode ConfigNode::sequence(SourceLoc loc) {
  ConfigNode n;
  n.kind_ = Kind::kSequence;
  n.loc_ = std::move(loc);
  return n;
}

const ConfigNode* ConfigNode::find(std::string_view key) const {
  for (const auto& [k, v] : entries_)
    if (k == key) return &v;
  return nullptr;
}

ConfigNode* ConfigNode::find(std::string_view key) {
  for (auto& [k, v] : entries_)
    if (k == key) return &v;
  return nullptr;
}

ConfigNode& ConfigNode::set(const std::string& key, ConfigNode value) {
  if (kind_ != Kind::kMap) {
    kind_ = Kind::kMap;
    items_.clear();
    text_.clear();
  }
  if (ConfigNode* existing = find(key)) {
    *existing = std::move(value);
    return *existing;
  }
  entries_.emplace_back(key, std::move(value));
  return entries_.back().second;
}

bool ConfigNode::erase(std::string_view key) {
  auto it =
      std::find_if(entries_.begin(), entries_.end(), [&](const auto& e) { return e.first == key; });
  if (it == entries_.end()) return false;
  entries_.erase(it);
  return true;
}

void ConfigNode::merge_from(const ConfigNode& over) {
  if (over.kind_ == Kind::kMap && kind_ == Kind::kMap) {
    for (const auto& [k, v] : over.entries_) {
      if (ConfigNode* mine = find(k)) {
        mine->merge_from(v);
      } else {
        entries_.emplace_back(k, v);
      }
    }
    loc_ = over.loc_;
    return;
  }
  *this = over;
}

namespace {

bool needs_quotes(const std::string& s) {
  if (s.empty()) return true;
  static const std::string kSpecialStart = "-?:,[]{}#&*!|>'\"%@`~ ";
  if (kSpecialStart.find(s.front()) != std::string::npos) {
    // A leading '-' followed by a digit is a negative number and fine unquoted.
    if (!(s.front() == '-' && s.size() > 1 &&
          (std::isdigit(static_cast<unsigned char>(s[1])) || s[1] == '.')))
      return true;
  }
  if (s.back() == ' ') return true;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '#' && i > 0 && s[i - 1] == ' ') return true;
    if (c == ':' && (i + 1 == s.size() || s[i + 1] == ' ')) return true;
    // yaml-cpp rejects '?' inside a plain scalar of a flow sequence ("[i=? x]", "[m=?+]"),
    // found by fuzz_override: quote any '?'.
    if (c == '?') return true;
    if (c == '\n' || c == '\t' || c == '\r' || static_cast<unsigned char>(c) < 0x20) return true;
    if (c == ',' || c == '[' || c == ']' || c == '{' || c == '}') return true;
  }
  return false;
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string scalar_text(const ConfigNode& n) {
  const std::string& t = n.text();
  // Quoted scalars stay quoted so "yes" or "1" keep being strings.
  if (n.quoted() || needs_quotes(t)) return quote(t);
  return t;
}

bool all_scalars(const ConfigNode& n) {
  for (const auto& i : n.items())
    if (!i.is_scalar() && !(i.is_sequence() && all_scalars(i) && !i.items().empty())) return false;
  return true;
}

void emit_flow(const ConfigNode& n, std::string& out) {
  if (n.is_scalar()) {
    out += scalar_text(n);
    return;
  }
  out += "[";
  for (std::size_t i = 0; i < n.items().size(); ++i) {
    if (i) out += ", ";
    emit_flow(n.items()[i], out);
  }
  out += "]";
}

}  // namespace

void ConfigNode::emit(std::string& out, int indent, bool in_sequence) const {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  if (kind_ == Kind::kMap) {
    bool first = true;
    for (const auto& [k, v] : entries_) {
      if (!(first && in_sequence)) out += pad;
      first = false;
      out += (needs_quotes(k) ? quote(k) : k) + ":";
      if (v.kind_ == Kind::kScalar) {
        out += " " + (v.resolved_path_.empty() ? scalar_text(v) : quote(v.resolved_path_)) + "\n";
      } else if (v.kind_ == Kind::kNull) {
        out += " null\n";
      } else if (v.kind_ == Kind::kMap && v.entries_.empty()) {
        out += " {}\n";
      } else if (v.kind_ == Kind::kSequence && (v.items_.empty() || all_scalars(v))) {
        out += " ";
        emit_flow(v, out);
        out += "\n";
      } else {
        out += "\n";
        v.emit(out, v.kind_ == Kind::kSequence ? indent : indent + 2, false);
      }
    }
  } else if (kind_ == Kind::kSequence) {
    for (const auto& item : items_) {
      out += pad + "- ";
      if (item.kind_ == Kind::kScalar) {
        out +=
            (item.resolved_path_.empty() ? scalar_text(item) : quote(item.resolved_path_)) + "\n";
      } else if (item.kind_ == Kind::kNull) {
        out += "null\n";
      } else if (item.kind_ == Kind::kMap && item.entries_.empty()) {
        out += "{}\n";
      } else if (item.kind_ == Kind::kSequence && (item.items_.empty() || all_scalars(item))) {
        emit_flow(item, out);
        out += "\n";
      } else if (item.kind_ == Kind::kSequence) {
        out += "\n";
        item.emit(out, indent + 2, false);
      } else {
        item.emit(out, indent + 2, true);
      }
    }
  } else if (kind_ == Kind::kScalar) {
    out += pad + scalar_text(*this) + "\n";
  } else {
    out += pad + "null\n";
  }
}

std::string ConfigNode::to_yaml() const {
  std::string out;
  if (kind_ == Kind::kMap && entries_.empty()) return "{}\n";
  emit(out, 0, false);
  return out;
}

// ---------------------------------------------------------------------------------------------
// YAML parsing

namespace {

constexpr std::size_t kMaxNodes = 2'000'000;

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
    switch (y.Type()) {
      case YAML::NodeType::Undefined:
      case YAML::NodeType::Null:
        return ConfigNode();
      case YAML::NodeType::Scalar:
        return ConfigNode::scalar(y.Scalar(), l, y.Tag() == "!");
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
          const std::string key = kv.first.Scalar();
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
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      n = 1, cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      n = 2, cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      n = 3, cp = c & 0x07;
    } else {
      *bad_at = i;
      return false;
    }
    for (std::size_t k = 1; k <= n; ++k) {
      if (i + k >= s.size() || (static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) {
        *bad_at = i;
        return false;
      }
      cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
    }
    static constexpr std::uint32_t kMin[4] = {0, 0x80, 0x800, 0x10000};
    if (cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) {
      *bad_at = i;
      return false;
    }
    i += n + 1;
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
  std::string why;
  auto text = read_regular_file(path, kMaxConfigFileBytes, &why);
  if (!text) {
    if (why == "not found") throw ConfigError(from, key, "file not found: " + path.string());
    if (why.rfind("larger", 0) == 0) why = "file " + why;
    throw ConfigError(from, key, why + ": " + path.string());
  }
  return std::move(*text);
}

struct Composer {
  std::vector<std::filesystem::path> stack;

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
    const std::string text = read_file_text(canon, from, key);
    ConfigNode root = parse_yaml(text, path.string());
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

std::string unit_list(Dim d) {
  std::string s;
  for (const auto& u : units_for(d)) s += (s.empty() ? "" : ", ") + std::string(u.name);
  return s;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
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
