// The cost of the Python guidance plug-in's interface (python/src/py_guidance.h), per call, with
// a class whose own code is nearly nothing (step returns None, sample a constant tuple): the
// overhead a Python planner pays on top of its own code. The issue's target: <= 20 us per
// guidance step. Run: build/python/bench_py_guidance (docs/python.md, "Performance").
#include <benchmark/benchmark.h>
#include <pybind11/embed.h>

#include <cstdio>
#include <string>
#include <vector>

#include "py_guidance.h"

namespace py = pybind11;

namespace {

const char* kPlanner = R"(
class Null:
    def __init__(self, config):
        self.p = tuple(config["mission"]["start"])
    def step(self, inputs):
        return None
    def sample(self, t):
        return (self.p, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), 0.0, 0.0)

class Touch(Null):
    # Reads what a planner reads: the position and the hit points.
    def step(self, inputs):
        p = inputs.nav.p_W
        hits = inputs.points["point_W"][inputs.points["hit"] == 1]
        return None
)";

struct Plugin {
  const ofn_guidance_api* api = ofn::python::python_guidance_api();
  void* self = nullptr;
  explicit Plugin(const std::string& cls) {
    const std::string cfg =
        R"({"mission": {"start": [0, 0, 10]}, "python": {"target": "ofnsim_bench_planner.)" + cls +
        R"("}})";
    char err[512] = {0};
    self = api->create(cfg.c_str(), nullptr, err, sizeof err);
    if (!self) std::fprintf(stderr, "create failed: %s\n", err);
  }
  ~Plugin() {
    if (self) api->destroy(self);
  }
};

ofn_guidance_inputs inputs(std::vector<ofn_lidar_point>& pts, std::size_t n) {
  pts.assign(n, ofn_lidar_point{});
  for (std::size_t i = 0; i < n; ++i) {
    pts[i].range = 10.0;
    pts[i].hit = static_cast<int32_t>(i % 2);
  }
  ofn_guidance_inputs in{};
  in.t_s = 1.0;
  in.nav.q_WB[0] = 1.0;
  in.points = pts.empty() ? nullptr : pts.data();
  in.n_points = n;
  return in;
}

void BM_Step(benchmark::State& state, const char* cls) {
  py::gil_scoped_release release;  // as in a run: the plug-in takes the GIL per call
  Plugin p(cls);
  std::vector<ofn_lidar_point> pts;
  const ofn_guidance_inputs in = inputs(pts, static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(p.api->step(p.self, &in));
}
BENCHMARK_CAPTURE(BM_Step, null, "Null")
    ->Arg(0)
    ->Arg(110)
    ->Arg(1000)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Step, touch, "Touch")->Arg(110)->Unit(benchmark::kMicrosecond);

void BM_Sample(benchmark::State& state) {
  py::gil_scoped_release release;
  Plugin p("Null");
  ofn_command_sample c{};
  for (auto _ : state) benchmark::DoNotOptimize(p.api->sample(p.self, 1.0, &c));
}
BENCHMARK(BM_Sample)->Unit(benchmark::kMicrosecond);

// One guidance period of the benchmark's rates: a step (one 110-beam scan) and ten samples
// (guidance 10 Hz, control 100 Hz).
void BM_GuidancePeriod(benchmark::State& state) {
  py::gil_scoped_release release;
  Plugin p("Null");
  std::vector<ofn_lidar_point> pts;
  const ofn_guidance_inputs in = inputs(pts, 110);
  ofn_command_sample c{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.api->step(p.self, &in));
    for (int i = 0; i < 10; ++i) benchmark::DoNotOptimize(p.api->sample(p.self, 1.0, &c));
  }
}
BENCHMARK(BM_GuidancePeriod)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  py::scoped_interpreter python;
  py::module_ types = py::module_::import("types");
  py::module_ m = types.attr("ModuleType")("ofnsim_bench_planner");
  py::exec(kPlanner, m.attr("__dict__"));
  py::module_::import("sys").attr("modules")["ofnsim_bench_planner"] = m;
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
