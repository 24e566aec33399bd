// core::ConfigNode (the YAML tree with source locations), locations and errors (config.h).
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

ConfigNode& ConfigNode::operator=(const ConfigNode& other) {
  if (this != &other) take(ConfigNode(other));
  return *this;
}

ConfigNode& ConfigNode::operator=(ConfigNode&& other) noexcept {
  if (this != &other) take(ConfigNode(std::move(other)));
  return *this;
}

void ConfigNode::take(ConfigNode&& from) noexcept {
  kind_ = from.kind_;
  quoted_ = from.quoted_;
  text_ = std::move(from.text_);
  loc_ = std::move(from.loc_);
  resolved_path_ = std::move(from.resolved_path_);
  entries_ = std::move(from.entries_);
  items_ = std::move(from.items_);
}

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

bool all_scalars(const ConfigNode& n) {
  for (const auto& i : n.items())
    if (!i.is_scalar() && !(i.is_sequence() && all_scalars(i) && !i.items().empty())) return false;
  return true;
}

// A scalar as written: double-quoted when it was quoted in its source (so "yes" or "1" stay
// strings), when it needs quotes to parse back (needs_quotes), and for a resolved path; plain
// otherwise.
void emit_scalar(YAML::Emitter& e, const std::string& text, bool force_quotes) {
  if (force_quotes || needs_quotes(text))
    e << YAML::DoubleQuoted << text;
  else
    e << text;
}

}  // namespace

// The tree through yaml-cpp's emitter: block maps and sequences, except that a sequence of
// scalars (or of such sequences) is written in flow style, [a, b, c].
void ConfigNode::emit(YAML::Emitter& e, bool flow) const {
  switch (kind_) {
    case Kind::kMap:
      if (entries_.empty()) {
        e << YAML::Flow << YAML::BeginMap << YAML::EndMap;
        return;
      }
      e << YAML::BeginMap;
      for (const auto& [k, v] : entries_) {
        e << YAML::Key;
        emit_scalar(e, k, false);
        e << YAML::Value;
        v.emit(e, false);
      }
      e << YAML::EndMap;
      return;
    case Kind::kSequence: {
      const bool as_flow = flow || items_.empty() || all_scalars(*this);
      if (as_flow) e << YAML::Flow;
      e << YAML::BeginSeq;
      for (const auto& item : items_) item.emit(e, as_flow);
      e << YAML::EndSeq;
      return;
    }
    case Kind::kScalar:
      if (!resolved_path_.empty())
        emit_scalar(e, resolved_path_, true);
      else
        emit_scalar(e, text_, quoted_);
      return;
    case Kind::kNull:
      e << YAML::Null;
      return;
  }
}

std::string ConfigNode::to_yaml() const {
  YAML::Emitter e;
  e.SetIndent(2);
  e.SetNullFormat(YAML::LowerNull);
  emit(e, false);
  if (!e.good())
    throw std::logic_error("ConfigNode::to_yaml: yaml-cpp's emitter failed: " + e.GetLastError());
  return std::string(e.c_str()) + "\n";
}

}  // namespace ofn::core
