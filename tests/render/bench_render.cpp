// bench_render: frames per second at 1280x720 on the synthetic benchmark-size run (a wall,
// a pole, a sphere, ground grid, 400-sample track, 40 horizon solves, LIDAR hits, cuboids, a
// 600-cell obstacle grid, the helicopter and the text overlay), per view; the frame pipeline
// with PNG encoding; and a whole 40 s replay at 10 fps (400 frames).
//
// OFN_RENDER_DUMP=DIR writes one image per view into DIR for looking at.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "sim/render/renderer.h"
#include "sim/render/run_replay.h"
#include "tests/render/synthetic_run.h"

namespace fs = std::filesystem;
namespace core = ofn::core;
using namespace ofn::render;

namespace {

// This process's own folder (a fresh mkdtemp name, removed at exit): two benchmark runs at once
// do not collide, and no file the benchmark did not make is touched.
struct BenchTmp {
  fs::path dir;
  BenchTmp() {
    std::string t = (fs::temp_directory_path() / "ofn_bench_render_XXXXXX").string();
    if (::mkdtemp(t.data()) == nullptr) {
      std::perror("bench_render: mkdtemp");
      std::exit(1);
    }
    dir = t;
  }
  ~BenchTmp() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

const fs::path& bench_tmp() {
  static const BenchTmp t;
  return t.dir;
}

const fs::path& run_dir() {
  static const fs::path d = [] {
    const fs::path p = bench_tmp() / "run";
    testing::write_synthetic_run(p, true);
    return p;
  }();
  return d;
}

// A new file name in the folder for each write (outputs never replace a file), removed after.
fs::path next_png(const char* stem) {
  static int n = 0;
  return bench_tmp() / (std::string(stem) + std::to_string(n++) + ".png");
}

// CPU time of the whole process (all threads, llvmpipe's included) [s]. Per frame it bounds the
// wall time a frame needs on an otherwise idle machine with at least one free core, which the
// real-time figures on a shared machine do not show.
double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Setup {
  RunData run;
  std::unique_ptr<Renderer> renderer;
  std::vector<MeshDraw> draws;
};

bool setup(Setup* s, int msaa, benchmark::State& state) {
  core::Result<RunData> run = load_run(run_dir());
  if (!run) {
    state.SkipWithError(run.error().c_str());
    return false;
  }
  s->run = std::move(*run);
  core::Result<std::unique_ptr<Renderer>> renderer = Renderer::create(1280, 720, msaa);
  if (!renderer) {
    state.SkipWithError(renderer.error().c_str());
    return false;
  }
  s->renderer = std::move(*renderer);
  if (s->run.scene) s->draws = upload_scene(*s->renderer, *s->run.scene);
  return true;
}

void BM_RenderFrame(benchmark::State& state) {
  const View view = static_cast<View>(state.range(0));
  const int msaa = static_cast<int>(state.range(1));
  Setup s;
  if (!setup(&s, msaa, state)) return;
  FrameStyle style;
  style.view = view;
  const Bounds b = run_bounds(s.run);
  Image img;
  double t = 0.0;
  const double cpu0 = process_cpu_s();
  for (auto _ : state) {
    const Frame f = build_frame(s.run, s.draws, t, style);
    const Camera cam = fit_camera(view, b, 1280.0 / 720.0, vehicle_at(s.run.track, t));
    if (const core::Status st = s.renderer->render(f, cam, &img); !st) {
      state.SkipWithError(st.what.c_str());
      return;
    }
    benchmark::DoNotOptimize(img.rgb.data());
    t = t + 0.1 > 40.0 ? 0.0 : t + 0.1;
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["cpu_ms_per_frame"] =
      1e3 * (process_cpu_s() - cpu0) /
      static_cast<double>(std::max<std::int64_t>(state.iterations(), 1));
  state.counters["triangles"] = static_cast<double>(s.renderer->last_stats().triangles);
  state.counters["points"] = static_cast<double>(s.renderer->last_stats().points);
  state.SetLabel(std::string(view_name(view)) + (msaa ? " msaa4" : " no-msaa"));
  if (const char* dump = std::getenv("OFN_RENDER_DUMP")) {
    const Frame f = build_frame(s.run, s.draws, 25.0, style);
    core::Status st = s.renderer->render(
        f, fit_camera(view, b, 1280.0 / 720.0, vehicle_at(s.run.track, 25.0)), &img);
    if (st)
      st = write_png(fs::path(dump) / (std::string("bench_") + view_name(view) + ".png"), img);
    if (!st) std::fprintf(stderr, "OFN_RENDER_DUMP: %s\n", st.what.c_str());
  }
}
BENCHMARK(BM_RenderFrame)
    ->UseRealTime()
    ->ArgsProduct({{int(View::kIso), int(View::kTop), int(View::kSide), int(View::kChase),
                    int(View::kFollow)},
                   {4}})
    ->Args({int(View::kIso), 0})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

// Render plus PNG encoding to a file: /<0 fast, 1 small>/<msaa samples> (replay frames: 0, 0;
// stills: 1, 4).
void BM_RenderAndWritePng(benchmark::State& state) {
  Setup s;
  if (!setup(&s, static_cast<int>(state.range(1)), state)) return;
  FrameStyle style;
  const Bounds b = run_bounds(s.run);
  Image img;
  double t = 0.0;
  std::uintmax_t bytes = 0;
  for (auto _ : state) {
    const Frame f = build_frame(s.run, s.draws, t, style);
    core::Status st = s.renderer->render(f, fit_camera(View::kIso, b, 1280.0 / 720.0), &img);
    const fs::path out = next_png("frame");
    if (st) st = write_png(out, img, state.range(0) == 0 ? PngSpeed::kFast : PngSpeed::kSmall);
    if (!st) {
      state.SkipWithError(st.what.c_str());
      return;
    }
    bytes = fs::file_size(out);
    fs::remove(out);
    t = t + 0.1 > 40.0 ? 0.0 : t + 0.1;
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["png_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_RenderAndWritePng)
    ->UseRealTime()
    ->Args({0, 0})
    ->Args({1, 4})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

// PNG encoding alone of a rendered 1280x720 frame: /<0 fast, 1 small>.
void BM_EncodePng(benchmark::State& state) {
  Setup s;
  if (!setup(&s, 0, state)) return;
  Image img;
  if (const core::Status st =
          s.renderer->render(build_frame(s.run, s.draws, 25.0, FrameStyle{}),
                             fit_camera(View::kIso, run_bounds(s.run), 1280.0 / 720.0), &img);
      !st) {
    state.SkipWithError(st.what.c_str());
    return;
  }
  std::uintmax_t bytes = 0;
  for (auto _ : state) {
    const fs::path out = next_png("encode");
    if (const core::Status st =
            write_png(out, img, state.range(0) == 0 ? PngSpeed::kFast : PngSpeed::kSmall);
        !st) {
      state.SkipWithError(st.what.c_str());
      return;
    }
    bytes = fs::file_size(out);
    fs::remove(out);
  }
  state.counters["png_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodePng)->UseRealTime()->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// The whole replay: 40 s at 10 fps, 401 frames, chase view, with the MP4 when ffmpeg exists.
void BM_Replay40sAt10Fps(benchmark::State& state) {
  RenderOptions o;
  o.run_dir = run_dir();
  o.view = View::kChase;
  o.frames = true;
  o.fps = 10.0;
  o.video = state.range(0) != 0;
  o.out_dir = bench_tmp() / ("replay" + std::to_string(state.range(0)));
  RenderSummary sum;
  rusage c0{};
  getrusage(RUSAGE_CHILDREN, &c0);
  const double cpu0 = process_cpu_s();
  for (auto _ : state) {
    core::Result<RenderSummary> rendered = render_run(o);
    if (!rendered) {
      state.SkipWithError(rendered.error().c_str());
      return;
    }
    sum = std::move(*rendered);
  }
  rusage c1{};
  getrusage(RUSAGE_CHILDREN, &c1);
  const double child_s = double(c1.ru_utime.tv_sec - c0.ru_utime.tv_sec) +
                         1e-6 * double(c1.ru_utime.tv_usec - c0.ru_utime.tv_usec);
  state.counters["cpu_s"] = process_cpu_s() - cpu0;
  state.counters["ffmpeg_cpu_s"] = child_s;
  state.counters["frames"] = static_cast<double>(sum.images.size());
  state.SetLabel(sum.video.empty() ? "no mp4" : "with mp4");
}
BENCHMARK(BM_Replay40sAt10Fps)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
