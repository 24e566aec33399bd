#include "guidance/plugin_host.h"

#include <dlfcn.h>

#include <charconv>
#include <cstdlib>
#include <filesystem>

namespace ofn::guidance {

namespace {

core::ConfigError plugin_error(core::Section& s, const std::string& msg) {
  return core::ConfigError(s.loc_of("plugin"), s.path().empty() ? "plugin" : s.path() + ".plugin",
                           msg);
}

// The library that flies `python:` plug-ins in a program without a Python interpreter of its
// own (python/src/py_guidance_embed.cpp): $OFNSIM_PYTHON_PLUGIN, else next to the executable as
// the build tree has it (python/) or as `cmake --install` puts it (../lib/ofnsim/).
std::string python_plugin_library(std::string* looked) {
  if (const char* env = std::getenv("OFNSIM_PYTHON_PLUGIN"); env && *env) return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const char* name = "libofnsim_pyguidance.so";
  for (const auto& p : {exe.parent_path() / "python" / name,
                        exe.parent_path().parent_path() / "lib" / "ofnsim" / name}) {
    *looked += (looked->empty() ? "" : ", ") + p.string();
    if (std::filesystem::exists(p, ec)) return p.string();
  }
  return {};
}

}  // namespace

nlohmann::json to_json(const core::ConfigNode& n) {
  switch (n.kind()) {
    case core::ConfigNode::Kind::kNull:
      return nullptr;
    case core::ConfigNode::Kind::kScalar: {
      const std::string& t = n.text();
      if (!n.quoted()) {
        if (t == "true") return true;
        if (t == "false") return false;
        // Integers stay integers (a double would print as "1.0", which integer keys refuse).
        long long i = 0;
        const auto ri = std::from_chars(t.data(), t.data() + t.size(), i);
        if (ri.ec == std::errc() && ri.ptr == t.data() + t.size()) return i;
        double v = 0.0;
        const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
        if (r.ec == std::errc() && r.ptr == t.data() + t.size()) return v;
      }
      return t;
    }
    case core::ConfigNode::Kind::kSequence: {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& i : n.items()) a.push_back(to_json(i));
      return a;
    }
    case core::ConfigNode::Kind::kMap: {
      nlohmann::json o = nlohmann::json::object();
      for (const auto& [k, v] : n.entries()) o[k] = to_json(v);
      return o;
    }
  }
  return nullptr;
}

ofn_nav_state to_c(const core::NavState& nav) {
  ofn_nav_state c{};
  c.t_s = nav.t_s;
  for (int i = 0; i < 3; ++i) {
    c.p_W[i] = nav.p_W[i];
    c.v_W[i] = nav.v_W[i];
    c.a_W[i] = nav.a_W[i];
    c.w_B[i] = nav.w_B[i];
  }
  c.q_WB[0] = nav.q_WB.w();
  c.q_WB[1] = nav.q_WB.x();
  c.q_WB[2] = nav.q_WB.y();
  c.q_WB[3] = nav.q_WB.z();
  return c;
}

std::unique_ptr<GuidanceInstance> GuidanceInstance::open(
    const std::string& spec, core::Section& section, const std::vector<BuiltinGuidance>& builtins,
    nlohmann::json context, const ofn_guidance_host* host) {
  std::unique_ptr<GuidanceInstance> g(new GuidanceInstance());
  nlohmann::json cfg;
  bool python = false;
  if (spec.rfind("builtin:", 0) == 0) {
    const std::string name = spec.substr(8);
    const BuiltinGuidance* b = nullptr;
    std::string names;
    for (const auto& bi : builtins) {
      names += (names.empty() ? "" : ", ") + ("builtin:" + bi.name);
      if (bi.name == name) b = &bi;
    }
    if (!b)
      throw plugin_error(section, "unknown built-in guidance '" + name + "'; known: " + names);
    g->api_ = b->api;
    cfg = b->parse(section);  // validates, throws ConfigError with locations
  } else if (spec.rfind("python:", 0) == 0) {
    // A Python class (python/src/py_guidance.h): flown by the host's built-in "python" when it
    // has one (the Python package), else by the embedding library. The class validates its
    // section itself, as a shared-library plug-in does.
    const std::string target = spec.substr(7);
    if (target.empty())
      throw plugin_error(section, "expected python:MODULE.CLASS or python:FILE.py:CLASS");
    for (const auto& bi : builtins)
      if (bi.name == "python") g->api_ = bi.api;
    if (!g->api_) {
      std::string looked;
      const std::string path = python_plugin_library(&looked);
      if (path.empty())
        throw plugin_error(section, "'" + spec + "' needs libofnsim_pyguidance.so (built with " +
                                        "the Python package, cmake -DOFN_PYTHON=ON); not found " +
                                        "in " + looked + "; set OFNSIM_PYTHON_PLUGIN to its path");
      void* lib = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!lib)
        throw plugin_error(section,
                           "cannot load the Python plug-in library '" + path + "': " + ::dlerror());
      g->library_ = lib;
      auto entry = reinterpret_cast<ofn_guidance_entry_fn>(::dlsym(lib, OFN_GUIDANCE_ENTRY_SYMBOL));
      g->api_ = entry ? entry() : nullptr;
      if (!g->api_) throw plugin_error(section, "'" + path + "' is not an ofnsim plug-in");
    }
    cfg = section.node() ? to_json(*section.node()) : nlohmann::json::object();
    cfg.erase("plugin");
    section.accept_all();
    context["python"] = {{"target", target}};
    python = true;
  } else {
    void* lib = ::dlopen(spec.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!lib)
      throw plugin_error(section, "cannot load guidance plug-in '" + spec + "': " + ::dlerror());
    g->library_ = lib;
    auto entry = reinterpret_cast<ofn_guidance_entry_fn>(::dlsym(lib, OFN_GUIDANCE_ENTRY_SYMBOL));
    if (!entry)
      throw plugin_error(section, "'" + spec + "' does not export " +
                                      std::string(OFN_GUIDANCE_ENTRY_SYMBOL) +
                                      "(): not an ofnsim guidance plug-in");
    g->api_ = entry();
    if (!g->api_) throw plugin_error(section, "'" + spec + "' returned no plug-in table");
    // Everything but `plugin` is the plug-in's own configuration; the plug-in validates it.
    cfg = section.node() ? to_json(*section.node()) : nlohmann::json::object();
    cfg.erase("plugin");
    section.accept_all();
  }
  if (g->api_->abi_version != OFN_GUIDANCE_ABI_VERSION)
    throw plugin_error(section, "guidance plug-in ABI version " +
                                    std::to_string(g->api_->abi_version) + " is not supported " +
                                    "(this ofnsim speaks version " +
                                    std::to_string(OFN_GUIDANCE_ABI_VERSION) + ")");
  g->name_ = g->api_->name ? g->api_->name : spec;
  // A Python plug-in is named by its class (events, summaries, error messages).
  if (python) g->name_ = spec;
  context["guidance"] = cfg;
  g->config_ = context;
  char err[1024] = {0};
  const std::string text = context.dump();
  g->self_ = g->api_->create(text.c_str(), host, err, sizeof err);
  if (!g->self_)
    throw plugin_error(section, "guidance '" + g->name_ + "' refused its configuration: " +
                                    std::string(err[0] ? err : "(no message)"));
  return g;
}

GuidanceInstance::~GuidanceInstance() {
  if (self_ && api_) api_->destroy(self_);
  if (library_) ::dlclose(library_);
}

core::CommandSample GuidanceInstance::sample(double t_s) const {
  ofn_command_sample c{};
  core::CommandSample out;
  if (api_->sample(self_, t_s, &c) != 0 || !c.valid) return out;
  for (int i = 0; i < 3; ++i) {
    out.p_W[i] = c.p_W[i];
    out.v_W[i] = c.v_W[i];
    out.a_W[i] = c.a_W[i];
  }
  out.yaw = c.yaw;
  out.yaw_rate = c.yaw_rate;
  out.valid = true;
  return out;
}

bool GuidanceInstance::set_runtime(const std::string& key, double value) {
  return api_->set_runtime && api_->set_runtime(self_, key.c_str(), value) == 0;
}

std::vector<std::string> GuidanceInstance::log_columns() const {
  std::vector<std::string> cols;
  if (!api_->log_column_count) return cols;
  const std::size_t n = api_->log_column_count(self_);
  for (std::size_t i = 0; i < n; ++i) {
    // A name must stay one CSV field of the timeseries.csv header: a comma, a quote or a
    // control character in it becomes '_', a missing name "column_I" (found by
    // fuzz_plugin_json: a name with a comma shifted every later column).
    const char* name = api_->log_column_name(self_, i);
    std::string c = name && *name ? name : "column_" + std::to_string(i);
    for (char& ch : c)
      if (ch == ',' || ch == '"' || static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = '_';
    cols.push_back(std::move(c));
  }
  return cols;
}

void GuidanceInstance::log_values(std::vector<double>& out) const {
  if (!api_->log_column_count) return;
  const std::size_t n = api_->log_column_count(self_);
  scratch_.assign(n, 0.0);
  if (n) api_->log_values(self_, scratch_.data());
  out.insert(out.end(), scratch_.begin(), scratch_.end());
}

nlohmann::json GuidanceInstance::summary() const {
  if (!api_->summary_json) return nlohmann::json::object();
  const char* s = api_->summary_json(self_);
  if (!s || !*s) return nlohmann::json::object();
  auto j = nlohmann::json::parse(s, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    return nlohmann::json{{"guidance_summary_error", "plug-in returned invalid JSON"}};
  return j;
}

std::string GuidanceInstance::last_error() const {
  if (!api_->last_error) return {};
  const char* e = api_->last_error(self_);
  return e ? e : "";
}

}  // namespace ofn::guidance
