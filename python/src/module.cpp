// _ofnsim: the C++ side of the Python package `ofnsim` (python/ofnsim/__init__.py is the API,
// docs/python.md documents it). It runs the same code as the ofnsim program: sim::load_scenario,
// sim::Simulation (run, or begin/step/finish), app::run_sweep. The GIL is released while a
// scenario loads and while the simulation steps; a Python guidance plug-in takes it per call.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/config.h"
#include "core/interrupt.h"
#include "py_guidance.h"
#include "sim/app/app.h"
#include "sim/app/sweep.h"
#include "sim/run_recorder.h"
#include "sim/simulation.h"

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

using ofn::sim::Scenario;
using ofn::sim::Simulation;

// The program's built-in plug-ins plus the Python one, flown in this interpreter.
const std::vector<ofn::guidance::BuiltinGuidance>& builtins() {
  static const std::vector<ofn::guidance::BuiltinGuidance> b = [] {
    auto v = ofn::app::builtin_guidance();
    ofn::guidance::BuiltinGuidance p;
    p.name = "python";
    p.api = ofn::python::python_guidance_api();
    p.doc = "a Python class (python:MODULE.CLASS or python:FILE.py:CLASS)";
    v.push_back(std::move(p));
    return v;
  }();
  return b;
}

Scenario load(const std::string& scenario, bool is_text, const std::vector<std::string>& sets,
              std::optional<std::uint64_t> seed) {
  if (is_text) return ofn::sim::load_scenario_text(scenario, "<dict>", sets, seed, false);
  return ofn::sim::load_scenario(scenario, sets, seed, false);
}

py::object to_py(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

py::array_t<double> vec(const Eigen::Vector3d& v) {
  return py::array_t<double>(3, v.data());
}

py::array_t<double> quat(const Eigen::Quaterniond& q) {
  const double wxyz[4] = {q.w(), q.x(), q.y(), q.z()};
  return py::array_t<double>(4, wxyz);
}

// Steps `sim` up to `n` ticks with the GIL released, in chunks between which Python's signal
// handlers run (Ctrl-C raises KeyboardInterrupt in the main thread). Returns false once the run
// has ended; throws py::error_already_set when a handler raised.
bool step_checked(Simulation& sim, long long n) {
  // 1 s of simulated time at the default base step (1 s of wall time in a --realtime run);
  // taking the GIL back costs microseconds, 100 ticks at least a millisecond.
  constexpr long long kChunk = 100;
  while (n > 0) {
    const long long k = std::min(n, kChunk);
    bool going = false;
    {
      py::gil_scoped_release release;
      going = sim.step(k);
    }
    if (!going) return false;
    n -= k;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  return true;
}

// A simulation stepped from Python: built, begun into a folder, stepped, finished.
class PySimulation {
 public:
  PySimulation(const std::string& scenario, bool is_text, const std::vector<std::string>& sets,
               std::optional<std::uint64_t> seed) {
    py::gil_scoped_release release;
    sim_ = std::make_unique<Simulation>(load(scenario, is_text, sets, seed), builtins());
  }
  ~PySimulation() {
    // The Python plug-in's destroy() takes the GIL: release it while the C++ side goes.
    py::gil_scoped_release release;
    sim_.reset();
  }

  void begin(const std::string& out, bool force_out) {
    {
      py::gil_scoped_release release;
      sim_->begin(out, &interrupt_, force_out);
    }
    sim_->keep_lidar(true);
  }
  bool step(long long n) {
    if (n < 1) throw py::value_error("step(n_ticks): expected n_ticks >= 1");
    return step_checked(*sim_, n);
  }
  bool done() const { return sim_->done(); }
  py::object finish() {
    ofn::sim::RunResult r;
    {
      py::gil_scoped_release release;
      r = sim_->finish();
    }
    return to_py(r.summary);
  }
  long long tick() const { return sim_->tick(); }
  double time_s() const { return sim_->time_s(); }
  double base_step_s() const { return sim_->scenario().run.h; }
  long long guidance_period_ticks() const { return sim_->scenario().run.rates.guidance; }
  long long n_ticks() const { return sim_->scenario().run.n_ticks; }
  std::string resolved_yaml() const { return sim_->resolved_yaml(); }

  py::dict state() const {
    const ofn::core::VehicleState x = sim_->state();
    return py::dict("t_s"_a = sim_->time_s(), "p_W"_a = vec(x.p_W), "v_W"_a = vec(x.v_W),
                    "a_W"_a = vec(x.a_W), "q_WB"_a = quat(x.q_WB), "w_B"_a = vec(x.w_B),
                    "rotor_speed_rad_s"_a = x.rotor_speed_rad_s, "power_W"_a = x.power_W,
                    "on_ground"_a = x.on_ground);
  }
  py::dict nav() const {
    const ofn::core::NavState& n = sim_->bus().nav;
    return py::dict("t_s"_a = n.t_s, "p_W"_a = vec(n.p_W), "v_W"_a = vec(n.v_W),
                    "a_W"_a = vec(n.a_W), "q_WB"_a = quat(n.q_WB), "w_B"_a = vec(n.w_B));
  }
  py::dict command() const {
    const ofn::core::CommandSample& c = sim_->bus().command;
    return py::dict("valid"_a = c.valid, "p_W"_a = vec(c.p_W), "v_W"_a = vec(c.v_W),
                    "a_W"_a = vec(c.a_W), "yaw"_a = c.yaw, "yaw_rate"_a = c.yaw_rate);
  }
  py::array lidar() const {
    const auto& p = sim_->recent_lidar();
    return ofn::python::lidar_array(p.data(), p.size());
  }
  py::list waypoints() const {
    py::list l;
    for (const auto& w : sim_->mission().waypoints) l.append(vec(w));
    return l;
  }

 private:
  std::unique_ptr<Simulation> sim_;
  std::atomic<int> interrupt_{0};
};

py::object run(const std::string& scenario, bool is_text, const std::vector<std::string>& sets,
               std::optional<std::uint64_t> seed, const std::string& out, bool force_out) {
  // Simulation::run's own loop (begin, step to the end, finish), stepped in chunks so that
  // Ctrl-C is noticed: the run then ends as `interrupted`, its files written, as the program's
  // does, and KeyboardInterrupt is raised.
  std::unique_ptr<Simulation> sim;
  ofn::sim::RunResult r;
  {
    py::gil_scoped_release release;
    sim = std::make_unique<Simulation>(load(scenario, is_text, sets, seed), builtins());
    sim->begin(out, nullptr, force_out);
  }
  auto release_and_drop = [&] {
    py::gil_scoped_release release;
    sim.reset();  // a Python plug-in's destroy() takes the GIL itself
  };
  try {
    while (step_checked(*sim, std::numeric_limits<long long>::max())) {
    }
  } catch (py::error_already_set&) {
    {
      py::gil_scoped_release release;
      sim->finish();
    }
    release_and_drop();
    throw;
  }
  {
    py::gil_scoped_release release;
    r = sim->finish();
  }
  release_and_drop();
  return to_py(r.summary);
}

// `ofnsim sweep SPEC --out DIR --jobs N`, each run a child process of `exe`; returns the exit
// status (app::run_sweep's).
int sweep(const std::string& spec, const std::string& out, int jobs, const std::string& exe) {
  ofn::app::SweepOptions o;
  o.spec = spec;
  o.out_dir = out;
  o.jobs = jobs;
  o.exe = exe;
  o.quiet = true;
  py::gil_scoped_release release;
  return ofn::app::run_sweep(o, nullptr);
}

py::dict kernel_units() {
  py::dict d;
  for (const auto& c : ofn::sim::kernel_columns()) d[c.name] = c.unit;
  return d;
}

}  // namespace

PYBIND11_MODULE(_ofnsim, m) {
  m.doc() = "ofnsim's C++ kernel (use the package ofnsim, not this module)";
  static py::exception<ofn::core::ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  static py::exception<ofn::core::OutputError> output_error(m, "OutputError", PyExc_OSError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ofn::core::ConfigError& e) {
      config_error(e.what());
    } catch (const ofn::core::OutputError& e) {
      output_error(e.what());
    }
  });

  m.def("run", &run, "scenario"_a, "is_text"_a, "sets"_a, "seed"_a, "out"_a, "force_out"_a);
  m.def("sweep", &sweep, "spec"_a, "out"_a, "jobs"_a, "exe"_a);
  m.def("kernel_units", &kernel_units);
  m.def("lidar_dtype", [] { return ofn::python::lidar_dtype(); });

  py::class_<PySimulation>(m, "Simulation")
      .def(py::init<const std::string&, bool, const std::vector<std::string>&,
                    std::optional<std::uint64_t>>(),
           "scenario"_a, "is_text"_a, "sets"_a, "seed"_a)
      .def("begin", &PySimulation::begin, "out"_a, "force_out"_a)
      .def("step", &PySimulation::step, "n_ticks"_a)
      .def("done", &PySimulation::done)
      .def("finish", &PySimulation::finish)
      .def("tick", &PySimulation::tick)
      .def("time_s", &PySimulation::time_s)
      .def("base_step_s", &PySimulation::base_step_s)
      .def("guidance_period_ticks", &PySimulation::guidance_period_ticks)
      .def("n_ticks", &PySimulation::n_ticks)
      .def("resolved_yaml", &PySimulation::resolved_yaml)
      .def("state", &PySimulation::state)
      .def("nav", &PySimulation::nav)
      .def("command", &PySimulation::command)
      .def("lidar", &PySimulation::lidar)
      .def("waypoints", &PySimulation::waypoints);
}
