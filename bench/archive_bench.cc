// Archive insertion and nearest-centroid lookup. Time per offspring is the counter
// "per_offspring" (seconds, lower is better). MIXME_BENCH_SMOKE=1 shrinks every size so the
// ctest smoke run takes well under a second.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "mixme/archive/archive.h"
#include "mixme/archive/centroid_cache.h"
#include "mixme/archive/cvt.h"
#include "mixme/archive/nearest_centroid.h"
#include "mixme/core/rng.h"

namespace mixme {
namespace {

bool smoke() {
  const char* v = std::getenv("MIXME_BENCH_SMOKE");
  return v != nullptr && v[0] != '\0' && v[0] != '0';
}

// Full sizes: 4,096 offspring of a 6,000-parameter team (3 agents x 2,000).
std::size_t batch_size() { return smoke() ? 64 : 4096; }
std::size_t agent_size() { return smoke() ? 100 : 2000; }
std::size_t cells_arg(std::int64_t cells) {
  return smoke() ? std::min<std::size_t>(64, cells) : static_cast<std::size_t>(cells);
}

// CVT centroids on [0, 1]^dim, computed once per (cells, dim) per process (and cached on
// disk under the usual cache directory, so later runs skip k-means).
const std::vector<double>& centroids(std::size_t cells, std::size_t dim) {
  static std::map<std::pair<std::size_t, std::size_t>, std::vector<double>> memo;
  auto& slot = memo[{cells, dim}];
  if (slot.empty()) {
    CvtKey key;
    key.num_cells = cells;
    key.dim = dim;
    key.low.assign(dim, 0.0);
    key.high.assign(dim, 1.0);
    key.num_samples = smoke() ? cells * 4 : 50000;
    key.seed = 0;
    slot = cvt_centroids(key, smoke() ? std::nullopt : default_centroid_cache_dir());
  }
  return slot;
}

std::vector<double> uniform_queries(std::size_t n, std::size_t dim, std::uint64_t seed) {
  Rng rng = Rng::stream(seed, Purpose::kTask, 0, 0);
  std::vector<double> q(n * dim);
  for (double& v : q) v = rng.uniform();
  return q;
}

// Archive::add with every batch winner replacing its incumbent (fitness grows with each
// batch): the worst case, where every winning cell copies 6,000 genes.
void BM_ArchiveAdd(benchmark::State& state) {
  const std::size_t cells = cells_arg(state.range(0));
  const auto dim = static_cast<std::size_t>(state.range(1));
  const std::size_t batch = batch_size();
  const TeamLayout layout({agent_size(), agent_size(), agent_size()});
  Archive archive(std::make_unique<CvtTessellation>(centroids(cells, dim), dim), layout);

  TeamBatch teams(layout, batch);
  Rng rng = Rng::stream(1, Purpose::kTask, 0, 0);
  for (Gene& g : teams.data()) g = static_cast<Gene>(rng.uniform(-1.0, 1.0));
  Evaluations evals;
  evals.resize(batch, dim);
  evals.descriptors = uniform_queries(batch, dim, 2);
  std::vector<double> base_fitness(batch);
  for (double& f : base_fitness) f = rng.uniform();
  std::vector<AddOutcome> outcomes;
  double round = 0.0;
  for (auto _ : state) {
    for (std::size_t b = 0; b < batch; ++b) evals.fitness[b] = base_fitness[b] + round;
    round += 1.0;
    archive.add(teams, evals, &outcomes);
    benchmark::DoNotOptimize(outcomes.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * batch));
  state.counters["per_offspring"] =
      benchmark::Counter(static_cast<double>(state.iterations() * batch),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["genes"] = static_cast<double>(layout.total());
  state.counters["filled"] = static_cast<double>(archive.num_filled());
}
BENCHMARK(BM_ArchiveAdd)
    ->ArgNames({"cells", "dim"})
    ->Args({1024, 2})
    ->Args({1024, 4})
    ->Args({10000, 2})
    ->Args({10000, 4})
    ->Unit(benchmark::kMicrosecond);

// cells_of alone: 4,096 uniform queries; method 0 = k-d tree, 1 = brute force. The sweep
// over cells and dims gives the crossover NearestCentroid::choose encodes.
void BM_CellsOf(benchmark::State& state) {
  const std::size_t cells = cells_arg(state.range(0));
  const auto dim = static_cast<std::size_t>(state.range(1));
  const NearestSearch method =
      state.range(2) == 0 ? NearestSearch::kKdTree : NearestSearch::kBruteForce;
  // Uniform random centroids: the lookup cost does not depend on their k-means quality.
  const CvtTessellation cvt(uniform_queries(cells, dim, 3), dim, method);
  const std::size_t n = batch_size();
  const auto queries = uniform_queries(n, dim, 4);
  std::vector<CellIndex> out(n);
  for (auto _ : state) {
    cvt.cells_of(queries.data(), n, out.data());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
  state.counters["per_query"] =
      benchmark::Counter(static_cast<double>(state.iterations() * n),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
void cells_of_args(benchmark::internal::Benchmark* b) {
  for (std::int64_t dim : {1, 2, 3, 4, 6, 8, 12, 16}) {
    for (std::int64_t cells : {16, 32, 64, 128, 256, 512, 1024, 10000}) {
      for (std::int64_t method : {0, 1}) b->Args({cells, dim, method});
    }
  }
}
BENCHMARK(BM_CellsOf)->ArgNames({"cells", "dim", "brute"})->Apply(cells_of_args);

// Lloyd's k-means for the archive sizes used in the paper (a one-off cost per config, cached
// on disk afterwards).
void BM_KMeans(benchmark::State& state) {
  const std::size_t cells = cells_arg(state.range(0));
  const auto dim = static_cast<std::size_t>(state.range(1));
  const std::size_t samples = smoke() ? cells * 4 : 50000;
  KMeansReport report;
  for (auto _ : state) {
    auto c = compute_cvt_centroids(cells, dim, std::vector<double>(dim, 0.0),
                                   std::vector<double>(dim, 1.0), samples, 0, {}, &report);
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["iterations"] = static_cast<double>(report.iterations);
  state.counters["converged"] = report.converged ? 1.0 : 0.0;
}
BENCHMARK(BM_KMeans)
    ->ArgNames({"cells", "dim"})
    ->Args({1024, 2})
    ->Args({10000, 4})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mixme

BENCHMARK_MAIN();
