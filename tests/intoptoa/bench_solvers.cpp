// bench_solvers: every recorded horizon problem (guidance/intoptoa/problem_record.h) solved by
// each backend side by side, against Ipopt at tight tolerance (tol 1e-10, constr_viol_tol 1e-9,
// bound_relax_factor 0, max_iter 3000) as the reference.
//   OFN_CORPUS=out/corpus/problems build/tests/intoptoa/bench_solvers
// (default corpus: the committed tests/intoptoa/corpus; OFN_CORPUS_LIMIT=N takes the first N;
// OFN_CORPUS_REFERENCE=FILE caches the reference solves, see reference()).
// Per backend (one benchmark each, every problem solved once): median / p95 / max solve time
// (thread CPU time of the solver), mean and max iterations, failures (not converged), capped
// (stopped by the iteration bound), and against the reference where it converged: the largest
// relative objective gap |f - f_ref| / max(1, |f_ref|), how many gaps exceed 1e-4 (with how many
// of those are lower than the reference: another, better local minimum), the largest row
// violation. After the benchmarks a Markdown table of the same figures is printed.
#include <benchmark/benchmark.h>
#include <algorithm>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "corpus_runner.h"

namespace ofn::intoptoa {
namespace {

using testing::CorpusOutcome;
using testing::CorpusRunner;
using testing::CorpusSolver;

const std::vector<RecordedProblem>& corpus() {
  static const std::vector<RecordedProblem> problems = [] {
    const char* dir = std::getenv("OFN_CORPUS");
    const std::string path = dir && *dir ? dir : OFN_SOURCE_DIR "/tests/intoptoa/corpus";
    std::vector<RecordedProblem> out;
    std::size_t limit = static_cast<std::size_t>(-1);
    if (const char* l = std::getenv("OFN_CORPUS_LIMIT")) limit = std::strtoul(l, nullptr, 10);
    for (const auto& f : list_problems(path)) {
      if (out.size() >= limit) break;
      out.push_back(load_problem(f));
    }
    std::fprintf(stderr, "bench_solvers: %zu problems from %s\n", out.size(), path.c_str());
    return out;
  }();
  return problems;
}

// The reference outcomes; with OFN_CORPUS_REFERENCE=FILE they are read from FILE when it holds
// every problem of the corpus (name,converged,objective,violation per line), else computed and
// written there, so the backends can be re-measured without re-solving the reference.
const std::vector<CorpusOutcome>& reference() {
  static const std::vector<CorpusOutcome> ref = [] {
    const char* cache = std::getenv("OFN_CORPUS_REFERENCE");
    std::map<std::string, CorpusOutcome> cached;
    if (cache && *cache) {
      std::ifstream in(cache);
      std::string name;
      CorpusOutcome o;
      char c1, c2, c3;
      while (std::getline(in, name, ',') &&
             in >> o.converged >> c1 >> o.objective >> c2 >> o.violation >> c3) {
        cached[name] = o;
        in.ignore(1);
      }
    }
    std::vector<CorpusOutcome> out;
    bool complete = true;
    for (const RecordedProblem& p : corpus()) {
      const auto it = cached.find(p.name);
      complete = complete && it != cached.end();
      if (!complete) break;
      out.push_back(it->second);
    }
    if (complete && !out.empty()) {
      std::fprintf(stderr, "bench_solvers: reference read from %s\n", cache);
      return out;
    }
    out.clear();
    CorpusRunner r(CorpusSolver::kIpoptTight);
    for (const RecordedProblem& p : corpus()) out.push_back(r.solve(p));
    if (cache && *cache) {
      std::ofstream f(cache);
      f.precision(17);
      for (std::size_t k = 0; k < out.size(); ++k) {
        f << corpus()[k].name << ',' << out[k].converged << ',' << out[k].objective << ','
          << out[k].violation << ",\n";
      }
    }
    return out;
  }();
  return ref;
}

struct Row {
  std::string backend;
  int problems = 0, failures = 0, capped = 0, gaps = 0, better = 0, compared = 0;
  double median_ms = 0, p95_ms = 0, max_ms = 0, mean_it = 0, max_it = 0, gap_max = 0, viol_max = 0;
};
std::vector<Row>& table() {
  static std::vector<Row> t;
  return t;
}

void BM_Corpus(benchmark::State& state) {
  const auto kind = static_cast<CorpusSolver>(state.range(0));
  const std::vector<CorpusOutcome>& ref = reference();  // computed before timing starts
  Row row;
  row.backend = testing::to_string(kind);
  for (auto _ : state) {
    CorpusRunner runner(kind);
    std::vector<double> ms;
    double it_sum = 0;
    row = Row{row.backend};
    for (std::size_t k = 0; k < corpus().size(); ++k) {
      const CorpusOutcome o = runner.solve(corpus()[k]);
      ms.push_back(o.cpu_ms);
      it_sum += o.iterations;
      row.max_it = std::max(row.max_it, static_cast<double>(o.iterations));
      row.failures += !o.converged;
      row.capped += o.capped;
      if (o.converged) row.viol_max = std::max(row.viol_max, o.violation);
      if (o.converged && ref[k].converged) {
        ++row.compared;
        const double gap = testing::relative_gap(o.objective, ref[k].objective);
        row.gap_max = std::max(row.gap_max, gap);
        if (gap > 1e-4) {
          ++row.gaps;
          row.better += o.objective < ref[k].objective;
        }
      }
    }
    row.problems = static_cast<int>(ms.size());
    row.median_ms = testing::quantile(ms, 0.5);
    row.p95_ms = testing::quantile(ms, 0.95);
    // The largest directly (a third by-value copy into quantile() trips GCC 12's
    // -Wfree-nonheap-object false positive here once inlined).
    row.max_ms = ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end());
    row.mean_it = row.problems ? it_sum / row.problems : 0.0;
  }
  state.counters["problems"] = row.problems;
  state.counters["median_ms"] = row.median_ms;
  state.counters["p95_ms"] = row.p95_ms;
  state.counters["max_ms"] = row.max_ms;
  state.counters["iterations"] = row.mean_it;
  state.counters["max_iterations"] = row.max_it;
  state.counters["failures"] = row.failures;
  state.counters["capped"] = row.capped;
  state.counters["gap_max"] = row.gap_max;
  state.counters["gaps_over_1e-4"] = row.gaps;
  state.counters["lower_than_ref"] = row.better;
  state.counters["violation_max"] = row.viol_max;
  table().push_back(row);
}
BENCHMARK(BM_Corpus)
    ->ArgName("solver")
    ->Arg(static_cast<int>(CorpusSolver::kIpoptTight))
    ->Arg(static_cast<int>(CorpusSolver::kIpopt))
    ->Arg(static_cast<int>(CorpusSolver::kSqp))
    ->Arg(static_cast<int>(CorpusSolver::kSqpCold))
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ofn::intoptoa

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf(
      "\n| backend | problems | median ms | p95 ms | max ms | iterations (mean / max) | failures "
      "| capped | objective gap max | gaps > 1e-4 (lower) | violation max |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& r : ofn::intoptoa::table()) {
    std::printf(
        "| %s | %d | %.2f | %.2f | %.2f | %.1f / %.0f | %d | %d | %.2e | %d (%d) | %.1e |\n",
        r.backend.c_str(), r.problems, r.median_ms, r.p95_ms, r.max_ms, r.mean_it, r.max_it,
        r.failures, r.capped, r.gap_max, r.gaps, r.better, r.viol_max);
  }
  return 0;
}
