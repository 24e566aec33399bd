#include "py_guidance.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace pybind11::literals;

namespace ofn::python {

namespace {

// One instance: the user's object and its bound methods, looked up once.
struct Instance {
  py::object obj;
  py::object step, sample, log_values, summary, set_runtime;
  py::object ns;        // types.SimpleNamespace
  py::object json_mod;  // json (summary dicts to text)
  std::vector<std::string> columns;
  std::string error;
  std::string summary_text;
  const ofn_guidance_host* host = nullptr;
  std::shared_ptr<const ofn_guidance_host*> host_cell;  ///< the services' view of `host`
  bool log_error_reported = false;
  ~Instance() {
    if (host_cell) *host_cell = nullptr;
  }
};

void copy_error(const std::string& text, char* err, std::size_t err_len) {
  if (!err || err_len == 0) return;
  std::snprintf(err, err_len, "%s", text.c_str());
}

// The first line of a Python exception ("TypeError: ..."), and the traceback's last frame.
std::string describe(const py::error_already_set& e) {
  std::string s = e.what();
  // pybind11 appends "\n\nAt:\n  file(line): function" frames; keep the message and the
  // innermost frame (the user's line).
  const auto at = s.find("\n\nAt:\n");
  if (at == std::string::npos) return s;
  std::string msg = s.substr(0, at);
  const std::string frames = s.substr(at + 6);
  const auto nl = frames.find('\n');
  std::string first = frames.substr(0, nl);
  first.erase(0, first.find_first_not_of(' '));
  if (!first.empty()) msg += " (at " + first + ")";
  return msg;
}

void emit(Instance& g, const nlohmann::json& event) {
  if (g.host && g.host->event) g.host->event(g.host->ctx, event.dump().c_str());
}

// Loads the class TARGET names: "pkg.mod.Class", "pkg.mod:Class" or "path/file.py:Class".
py::object load_class(const std::string& target) {
  std::string mod_part, cls_part;
  if (const auto colon = target.rfind(':'); colon != std::string::npos) {
    mod_part = target.substr(0, colon);
    cls_part = target.substr(colon + 1);
  } else if (const auto dot = target.rfind('.'); dot != std::string::npos) {
    mod_part = target.substr(0, dot);
    cls_part = target.substr(dot + 1);
  }
  if (mod_part.empty() || cls_part.empty())
    throw std::runtime_error("expected python:MODULE.CLASS, python:MODULE:CLASS or " +
                             std::string("python:FILE.py:CLASS, got 'python:") + target + "'");
  py::object module;
  const bool is_file = mod_part.find('/') != std::string::npos ||
                       (mod_part.size() > 3 && mod_part.substr(mod_part.size() - 3) == ".py");
  if (is_file) {
    py::module_ os_path = py::module_::import("os.path");
    const std::string path = py::str(os_path.attr("abspath")(mod_part));
    if (!py::bool_(os_path.attr("isfile")(path)))
      throw std::runtime_error("Python plug-in file not found: " + path);
    // One module per file (and modification time), shared by every instance: bench flies six
    // cases at once; a file edited between two runs of one process is loaded again.
    const std::string mtime =
        py::str(py::module_::import("os").attr("stat")(path).attr("st_mtime_ns"));
    const std::string name = "ofnsim_plugin_file:" + path + ":" + mtime;
    py::dict modules = py::module_::import("sys").attr("modules");
    if (modules.contains(name)) {
      module = modules[name.c_str()];
    } else {
      py::module_ util = py::module_::import("importlib.util");
      py::object spec = util.attr("spec_from_file_location")(name, path);
      module = util.attr("module_from_spec")(spec);
      modules[name.c_str()] = module;
      try {
        spec.attr("loader").attr("exec_module")(module);
      } catch (...) {
        modules.attr("pop")(name, py::none());
        throw;
      }
    }
  } else {
    module = py::module_::import("importlib").attr("import_module")(mod_part);
  }
  py::object cls = module;
  std::size_t start = 0;
  while (true) {
    const auto dot = cls_part.find('.', start);
    const std::string attr = cls_part.substr(start, dot - start);
    if (!py::hasattr(cls, attr.c_str()))
      throw std::runtime_error("'" + mod_part + "' has no attribute '" + cls_part + "'");
    cls = cls.attr(attr.c_str());
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return cls;
}

py::object method(const py::object& obj, const char* name) {
  return py::hasattr(obj, name) ? obj.attr(name) : py::object();
}

void* create(const char* config_json, const ofn_guidance_host* host, char* err,
             std::size_t err_len) {
  py::gil_scoped_acquire gil;
  auto* g = new Instance();
  g->host = host;
  try {
    const auto cfg = nlohmann::json::parse(config_json ? config_json : "{}");
    if (!cfg.contains("python") || !cfg["python"].contains("target"))
      throw std::runtime_error("no python.target in the configuration (use python:MODULE.CLASS)");
    const std::string target = cfg["python"]["target"].get<std::string>();
    py::object cls = load_class(target);
    g->json_mod = py::module_::import("json");
    g->ns = py::module_::import("types").attr("SimpleNamespace");
    py::object config = g->json_mod.attr("loads")(std::string(config_json));
    // The host's services, for a class whose constructor takes a second argument:
    // host.event(dict) appends to events.jsonl; host.output_dir() is the run's folder for the
    // plug-in's own files (set when the run begins); host.claim_output(name) below.
    // They hold the host through a shared cell that destroy() empties: a class that keeps them
    // past its instance calls nothing.
    g->host_cell = std::make_shared<const ofn_guidance_host*>(host);
    std::shared_ptr<const ofn_guidance_host*> cell = g->host_cell;
    py::object dumps = g->json_mod.attr("dumps");
    py::cpp_function event([cell, dumps](py::object e) {
      const ofn_guidance_host* h = *cell;
      if (!h || !h->event) return;
      const std::string text = py::str(dumps(e));
      h->event(h->ctx, text.c_str());
    });
    py::cpp_function output_dir([cell]() {
      const ofn_guidance_host* h = *cell;
      return std::string(h && h->output_dir ? h->output_dir : "");
    });
    // host.claim_output(name) -> bool: call before placing a file under output_dir (the host
    // lists it in the run folder's manifest first; False: the name is taken, do not write it).
    py::cpp_function claim_output([cell](const std::string& name) {
      const ofn_guidance_host* h = *cell;
      if (!h || !h->claim_output || !h->output_dir || !*h->output_dir) return true;
      return h->claim_output(h->ctx, name.c_str()) == 0;
    });
    py::object services =
        g->ns("event"_a = event, "output_dir"_a = output_dir, "claim_output"_a = claim_output);
    const std::size_t n_args =
        py::len(py::module_::import("inspect").attr("signature")(cls).attr("parameters"));
    g->obj = n_args >= 2 ? cls(config, services) : cls(config);
    g->step = method(g->obj, "step");
    g->sample = method(g->obj, "sample");
    if (!g->step || !g->sample)
      throw std::runtime_error("'" + target + "' has no step(inputs) or no sample(t) method");
    g->log_values = method(g->obj, "log_values");
    g->summary = method(g->obj, "summary");
    g->set_runtime = method(g->obj, "set_runtime");
    if (py::object cols = method(g->obj, "log_columns")) {
      for (py::handle c : cols()) g->columns.push_back(py::str(c));
      if (!g->columns.empty() && !g->log_values)
        throw std::runtime_error("'" + target + "' has log_columns() but no log_values()");
    }
  } catch (py::error_already_set& e) {
    copy_error(describe(e), err, err_len);
    delete g;
    return nullptr;
  } catch (const std::exception& e) {
    copy_error(e.what(), err, err_len);
    delete g;
    return nullptr;
  }
  return g;
}

py::array_t<double> vec(const double* v, py::ssize_t n) {
  return py::array_t<double>(n, v);
}

int step(void* self, const ofn_guidance_inputs* in) {
  auto& g = *static_cast<Instance*>(self);
  py::gil_scoped_acquire gil;
  try {
    const ofn_nav_state& n = in->nav;
    py::object nav =
        g.ns("t_s"_a = n.t_s, "p_W"_a = vec(n.p_W, 3), "v_W"_a = vec(n.v_W, 3),
             "a_W"_a = vec(n.a_W, 3), "q_WB"_a = vec(n.q_WB, 4), "w_B"_a = vec(n.w_B, 3));
    py::object inputs =
        g.ns("t_s"_a = in->t_s, "nav"_a = nav, "points"_a = lidar_array(in->points, in->n_points),
             "climb_limit_hint_mps"_a = in->climb_limit_hint_mps);
    py::object r = g.step(inputs);
    if (r.is_none()) return OFN_GUIDANCE_OK;
    if (py::isinstance<py::int_>(r)) {
      const long v = r.cast<long>();
      if (v == OFN_GUIDANCE_OK || v == OFN_GUIDANCE_ARRIVED) return static_cast<int>(v);
      if (v == OFN_GUIDANCE_ERROR) {
        if (g.error.empty()) g.error = "step() returned 2 (error)";
        return OFN_GUIDANCE_ERROR;
      }
    }
    g.error = "step() returned " + std::string(py::repr(r)) + "; expected None, 0 (ok), " +
              "1 (arrived) or 2 (error)";
    return OFN_GUIDANCE_ERROR;
  } catch (py::error_already_set& e) {
    g.error = "step(): " + describe(e);
    return OFN_GUIDANCE_ERROR;
  } catch (const std::exception& e) {
    g.error = std::string("step(): ") + e.what();
    return OFN_GUIDANCE_ERROR;
  }
}

void read3(const py::handle& h, double* out, const char* what) {
  if (!PySequence_Check(h.ptr()) || py::len(h) != 3)
    throw std::runtime_error(std::string(what) + ": expected a sequence of 3 numbers, got " +
                             std::string(py::repr(h)));
  const auto s = py::reinterpret_borrow<py::sequence>(h);
  for (int i = 0; i < 3; ++i) out[i] = s[i].cast<double>();
}

int sample(void* self, double t_s, ofn_command_sample* out) {
  auto& g = *static_cast<Instance*>(self);
  py::gil_scoped_acquire gil;
  std::memset(out, 0, sizeof *out);
  try {
    py::object r = g.sample(t_s);
    if (r.is_none()) return 0;  // no command yet
    if (py::isinstance<py::dict>(r)) {
      py::dict d = r;
      read3(d["p_W"], out->p_W, "sample()['p_W']");
      if (d.contains("v_W")) read3(d["v_W"], out->v_W, "sample()['v_W']");
      if (d.contains("a_W")) read3(d["a_W"], out->a_W, "sample()['a_W']");
      out->yaw = d.contains("yaw") ? d["yaw"].cast<double>() : 0.0;
      out->yaw_rate = d.contains("yaw_rate") ? d["yaw_rate"].cast<double>() : 0.0;
    } else {
      py::sequence s = r;
      if (py::len(s) != 5)
        throw std::runtime_error("sample() returned a sequence of " + std::to_string(py::len(s)) +
                                 " items; expected (p_W, v_W, a_W, yaw, yaw_rate)");
      read3(s[0], out->p_W, "p_W");
      read3(s[1], out->v_W, "v_W");
      read3(s[2], out->a_W, "a_W");
      out->yaw = s[3].cast<double>();
      out->yaw_rate = s[4].cast<double>();
    }
    out->valid = 1;
    return 0;
  } catch (const std::exception& e) {
    std::string msg;
    if (auto* pe = dynamic_cast<const py::error_already_set*>(&e))
      msg = describe(*pe);
    else
      msg = e.what();
    g.error = "sample(): " + msg;
    emit(g, {{"type", "python_error"}, {"call", "sample"}, {"message", msg}});
    // A non-finite command: the kernel ends the run with status error (its message carries
    // last_error()).
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int i = 0; i < 3; ++i) out->p_W[i] = out->v_W[i] = out->a_W[i] = nan;
    out->yaw = out->yaw_rate = nan;
    out->valid = 1;
    return 0;
  }
}

int set_runtime(void* self, const char* key, double value) {
  auto& g = *static_cast<Instance*>(self);
  py::gil_scoped_acquire gil;
  if (!g.set_runtime) return 1;
  try {
    return py::bool_(g.set_runtime(std::string(key), value)) ? 0 : 1;
  } catch (py::error_already_set& e) {
    g.error = "set_runtime(): " + describe(e);
    return 1;
  }
}

std::size_t log_column_count(void* self) {
  return static_cast<Instance*>(self)->columns.size();
}

const char* log_column_name(void* self, std::size_t i) {
  return static_cast<Instance*>(self)->columns.at(i).c_str();
}

void log_values(void* self, double* out) {
  auto& g = *static_cast<Instance*>(self);
  const std::size_t n = g.columns.size();
  std::fill(out, out + n, std::numeric_limits<double>::quiet_NaN());
  if (n == 0) return;
  py::gil_scoped_acquire gil;
  try {
    py::sequence v = g.log_values();
    if (py::len(v) != n)
      throw std::runtime_error("log_values() returned " + std::to_string(py::len(v)) +
                               " values for " + std::to_string(n) + " log_columns()");
    for (std::size_t i = 0; i < n; ++i) out[i] = v[i].cast<double>();
  } catch (const std::exception& e) {
    // Logged values are not fed back; the row holds NaN and the run's events say why (once).
    if (!g.log_error_reported) {
      g.log_error_reported = true;
      emit(g, {{"type", "python_error"}, {"call", "log_values"}, {"message", e.what()}});
    }
  }
}

const char* summary_json(void* self) {
  auto& g = *static_cast<Instance*>(self);
  py::gil_scoped_acquire gil;
  g.summary_text = "{}";
  if (!g.summary) return g.summary_text.c_str();
  try {
    py::object s = g.summary();
    if (!s.is_none()) g.summary_text = py::str(g.json_mod.attr("dumps")(s));
  } catch (py::error_already_set& e) {
    g.summary_text = nlohmann::json{{"python_error", describe(e)}}.dump();
  }
  return g.summary_text.c_str();
}

const char* last_error(void* self) {
  return static_cast<Instance*>(self)->error.c_str();
}

void destroy(void* self) {
  py::gil_scoped_acquire gil;
  delete static_cast<Instance*>(self);
}

const ofn_guidance_api kApi = {
    OFN_GUIDANCE_ABI_VERSION, "python",        create,     step,         sample,     set_runtime,
    log_column_count,         log_column_name, log_values, summary_json, last_error, destroy};

}  // namespace

const ofn_guidance_api* python_guidance_api() {
  return &kApi;
}

py::dtype lidar_dtype() {
  // Built once per interpreter and never released (a static py::object would be decref'd after
  // the interpreter ended); the layout is checked against the C struct.
  static PyObject* cached = nullptr;
  if (!cached) {
    py::list fields;
    fields.append(py::make_tuple("t_s", "<f8"));
    fields.append(py::make_tuple("origin_W", "<f8", py::make_tuple(3)));
    fields.append(py::make_tuple("point_W", "<f8", py::make_tuple(3)));
    fields.append(py::make_tuple("range", "<f8"));
    fields.append(py::make_tuple("hit", "<i4"));
    fields.append(py::make_tuple("object_class", "<i4"));
    py::dtype dt = py::module_::import("numpy").attr("dtype")(fields);
    if (static_cast<std::size_t>(dt.itemsize()) != sizeof(ofn_lidar_point))
      throw std::runtime_error("LIDAR point dtype does not match ofn_lidar_point");
    cached = dt.release().ptr();
  }
  return py::reinterpret_borrow<py::dtype>(cached);
}

py::array lidar_array(const ofn_lidar_point* points, std::size_t n) {
  // A new array, filled with one memcpy (numpy's own copy of a structured dtype goes field by
  // field: 4x slower for a 1000-point scan).
  py::array a(lidar_dtype(), std::vector<py::ssize_t>{static_cast<py::ssize_t>(n)},
              std::vector<py::ssize_t>{}, nullptr);
  if (n) std::memcpy(a.mutable_data(), points, n * sizeof(ofn_lidar_point));
  return a;
}

}  // namespace ofn::python
