// The host side of the guidance plug-in interface (include/ofnsim/guidance_plugin.h): loading a
// plug-in (built in, or from a shared library), creating an instance from validated
// configuration, and calling it with C++ types.
#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/types.h"
#include "ofnsim/guidance_plugin.h"

namespace ofn::guidance {

/// A plug-in linked into the executable. `parse` validates the scenario's `guidance` section
/// (units, ranges, unknown keys, with file and line) and returns it as SI JSON for create().
struct BuiltinGuidance {
  std::string name;  ///< selected by `guidance.plugin: builtin:NAME`
  const ofn_guidance_api* api = nullptr;
  std::function<nlohmann::json(core::Section&)> parse;
  std::string doc;
};

/// An open plug-in and one instance of it. Not copyable; destroying it destroys the instance
/// and closes the library.
class GuidanceInstance {
 public:
  /// Opens `spec`: "builtin:NAME" (looked up in `builtins`) or a path to a shared library that
  /// exports OFN_GUIDANCE_ENTRY_SYMBOL. For a builtin, `section` is validated by its parser; for
  /// a library, the section is passed as JSON (numbers as numbers, other scalars as strings) and
  /// the plug-in validates it. "python:TARGET" is a Python class (docs/python.md), flown by the
  /// builtin named "python" if `builtins` has one (the Python package's), else by the library
  /// libofnsim_pyguidance.so ($OFNSIM_PYTHON_PLUGIN, or found next to the executable); its
  /// section is passed as for a library, and the context gets "python": {"target": TARGET}.
  /// Throws core::ConfigError (bad spec, unknown builtin, ABI mismatch, create() failure)
  /// naming the `guidance.plugin` key.
  static std::unique_ptr<GuidanceInstance> open(const std::string& spec, core::Section& section,
                                                const std::vector<BuiltinGuidance>& builtins,
                                                nlohmann::json context,
                                                const ofn_guidance_host* host);
  ~GuidanceInstance();
  GuidanceInstance(const GuidanceInstance&) = delete;
  GuidanceInstance& operator=(const GuidanceInstance&) = delete;

  const std::string& name() const { return name_; }
  /// The configuration JSON the instance was created with.
  const nlohmann::json& config() const { return config_; }
  int step(const ofn_guidance_inputs& in) { return api_->step(self_, &in); }
  /// Samples the command trajectory at t; returns an invalid sample on failure.
  core::CommandSample sample(double t_s) const;
  bool set_runtime(const std::string& key, double value);
  /// The plug-in's log column names, each one CSV field: ',', '"' and control characters
  /// become '_', a null or empty name is "column_I".
  std::vector<std::string> log_columns() const;
  void log_values(std::vector<double>& out) const;
  nlohmann::json summary() const;
  std::string last_error() const;

 private:
  GuidanceInstance() = default;
  const ofn_guidance_api* api_ = nullptr;
  void* self_ = nullptr;
  void* library_ = nullptr;
  std::string name_;
  nlohmann::json config_;
  mutable std::vector<double> scratch_;
};

/// Converts a configuration subtree to JSON (for library plug-ins): maps to objects, sequences
/// to arrays, scalars to numbers when they parse as plain numbers (integers as integers), booleans,
/// else strings.
nlohmann::json to_json(const core::ConfigNode& n);

/// Fills a C navigation struct from the kernel's navigation solution.
ofn_nav_state to_c(const core::NavState& nav);

}  // namespace ofn::guidance
