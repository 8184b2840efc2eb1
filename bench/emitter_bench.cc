// Emitter::ask, the whole batch as the MAP-Elites loop asks for it: 128 offspring of a
// 6,000-parameter team (3 agents x 2,000) from a full 256-cell archive, per method preset.
// Reports ns per batch (Time) and offspring per second; the operator dispatch, parent draws
// and prefetching are included, evaluation is not.

#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "mixme/archive/grid.h"
#include "mixme/emitter/emitter.h"
#include "mixme/emitter/method.h"

namespace mixme {
namespace {

constexpr std::size_t kCells = 256, kBatch = 128;

std::unique_ptr<Archive> full_archive(const TeamLayout& layout) {
  auto archive = std::make_unique<Archive>(
      std::make_unique<GridTessellation>(std::vector<std::size_t>{kCells}, std::vector<double>{0.0},
                                         std::vector<double>{static_cast<double>(kCells)}),
      layout);
  std::vector<Gene> genes(layout.total());
  for (std::size_t c = 0; c < kCells; ++c) {
    Rng rng(c);
    for (auto& g : genes) g = static_cast<Gene>(rng.uniform(-0.5, 0.5));
    const double d = c + 0.5;
    archive->set_cell(static_cast<CellIndex>(c), static_cast<double>(c), &d, genes.data());
  }
  return archive;
}

void ask(benchmark::State& state, Method method) {
  const TeamLayout layout({2000, 2000, 2000});
  const auto archive = full_archive(layout);
  const Emitter emitter({}, default_proportions(method));
  TeamBatch out;
  std::vector<Operator> ops;
  std::uint64_t iteration = 1;
  for (auto _ : state) {
    emitter.ask(*archive, 7, iteration++, kBatch, &out, &ops);
    benchmark::DoNotOptimize(out.data().data());
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

void BM_EmitterAskNaive(benchmark::State& state) { ask(state, Method::kNaive); }
BENCHMARK(BM_EmitterAskNaive);
void BM_EmitterAskMixMe(benchmark::State& state) { ask(state, Method::kMixMe); }
BENCHMARK(BM_EmitterAskMixMe);

}  // namespace
}  // namespace mixme

BENCHMARK_MAIN();
