// The whole MAP-Elites loop on the 100-D sphere with linear projection, set up as pyribs'
// sphere example "map_elites_line": 100 x 100 grid over [-256, 256]^2, 555 offspring per
// iteration (15 emitters x 37), isoline only with pyribs' defaults iso_sigma 0.01 and
// line_sigma 0.2, 10,000 iterations. Reports evaluations per second and the final QD score.
// MIXME_BENCH_SMOKE=1: 50 iterations; MIXME_BENCH_ITERATIONS=N: N iterations (for profilers such
// as callgrind, whose instruction counts per evaluation need no full run).

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>

#include "mixme/algorithm/map_elites.h"
#include "mixme/archive/grid.h"
#include "mixme/benchmarks/benchmark_tasks.h"

namespace mixme {
namespace {

// CPU time of this thread: the machine may be shared, and the loop runs on one core.
double thread_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

bool smoke() {
  const char* env = std::getenv("MIXME_BENCH_SMOKE");
  return env && env[0] == '1';
}

void BM_SphereLoop(benchmark::State& state) {
  const char* iterations_env = std::getenv("MIXME_BENCH_ITERATIONS");
  const std::size_t iterations = iterations_env ? std::strtoul(iterations_env, nullptr, 10)
                                 : smoke()      ? 50
                                                : 10000;
  const std::size_t batch = 555;
  auto task = make_benchmark_task("sphere");
  const TaskSpec& spec = task->spec();
  VariationParams params;
  params.iso_sigma = 0.01;
  params.line_sigma = 0.2;
  IterationMetrics last;
  double seconds = 0.0, cpu_seconds = 0.0;
  std::uint64_t evaluations = 0;
  for (auto _ : state) {
    auto archive = std::make_unique<Archive>(
        std::make_unique<GridTessellation>(
            std::vector<std::size_t>{kBenchmarkGridCells, kBenchmarkGridCells}, spec.descriptor_low,
            spec.descriptor_high),
        spec.layout);
    MapElites loop(*task, std::move(archive), Emitter(params, {0.0, 1.0, 0.0}),
                   {.seed = 0, .batch_size = batch});
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = thread_cpu_seconds();
    loop.step(task->evaluator());  // the initial batch
    for (std::size_t i = 0; i < iterations; ++i) last = loop.step(task->evaluator());
    cpu_seconds += thread_cpu_seconds() - cpu_start;
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    evaluations += last.counters.evaluations;
  }
  state.counters["evals_per_s"] = static_cast<double>(evaluations) / seconds;
  state.counters["evals_per_cpu_s"] = static_cast<double>(evaluations) / cpu_seconds;
  state.counters["qd_score"] = last.stats.qd_score;
  state.counters["coverage"] = last.stats.coverage;
  state.counters["max_fitness"] = last.stats.max_fitness;
  std::printf(
      "sphere 100-D, %zu iterations x %zu (%llu evaluations): %.3g evaluations/s wall, %.3g per "
      "CPU second, QD score %.1f, coverage %.4f, max %.3f\n",
      iterations, batch, static_cast<unsigned long long>(evaluations),
      static_cast<double>(evaluations) / seconds, static_cast<double>(evaluations) / cpu_seconds,
      last.stats.qd_score, last.stats.coverage, last.stats.max_fitness);
}
BENCHMARK(BM_SphereLoop)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace mixme

BENCHMARK_MAIN();
