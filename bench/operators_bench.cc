// Each variation operator on a 6,000-parameter team (3 agents x 2,000), one offspring per
// benchmark iteration with its own counter-based stream, as the emitter runs them. Reports
// ns per offspring (Time column) and, for the normal fill, ns per draw against Rng::normal.

#include <benchmark/benchmark.h>

#include <vector>

#include "mixme/core/team.h"
#include "mixme/variation/gaussian.h"
#include "mixme/variation/gaussian_mutation.h"
#include "mixme/variation/isoline.h"
#include "mixme/variation/polynomial_mutation.h"
#include "mixme/variation/sbx.h"
#include "mixme/variation/team_crossover.h"

namespace mixme {
namespace {

constexpr std::size_t kGenes = 6000;

std::vector<Gene> random_team(std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Gene> x(kGenes);
  for (auto& g : x) g = static_cast<Gene>(rng.uniform(-0.5, 0.5));
  return x;
}

void BM_PolynomialMutation(benchmark::State& state) {
  VariationParams params;  // eta 10, rate 0.1, bounds [-0.5, 0.5]
  const auto parent = random_team(1);
  std::vector<Gene> child(kGenes);
  std::uint64_t b = 0;
  for (auto _ : state) {
    std::copy(parent.begin(), parent.end(), child.begin());
    Rng rng = Rng::stream(0, Purpose::kMutation, 1, b++);
    polynomial_mutation(child, params, rng);
    benchmark::DoNotOptimize(child.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PolynomialMutation);

void BM_Isoline(benchmark::State& state) {
  const auto x1 = random_team(1), x2 = random_team(2);
  std::vector<Gene> child(kGenes);
  std::uint64_t b = 0;
  for (auto _ : state) {
    Rng rng = Rng::stream(0, Purpose::kIsoline, 1, b++);
    isoline(x1, x2, child, 0.005, 0.05, rng);
    benchmark::DoNotOptimize(child.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Isoline);

void BM_TeamCrossover(benchmark::State& state) {
  const TeamLayout layout({2000, 2000, 2000});
  std::vector<std::vector<Gene>> teams = {random_team(1), random_team(2), random_team(3)};
  const std::vector<const Gene*> parents = {teams[1].data(), teams[2].data(), teams[0].data()};
  std::vector<Gene> child(kGenes);
  for (auto _ : state) {
    team_crossover(layout, parents, child.data());
    benchmark::DoNotOptimize(child.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TeamCrossover);

void BM_GaussianMutation(benchmark::State& state) {
  const auto parent = random_team(1);
  std::vector<Gene> child(kGenes);
  std::uint64_t b = 0;
  for (auto _ : state) {
    Rng rng = Rng::stream(0, Purpose::kGaussian, 1, b++);
    gaussian_mutation(parent, child, 0.005, rng);
    benchmark::DoNotOptimize(child.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GaussianMutation);

void BM_Sbx(benchmark::State& state) {
  VariationParams params;  // eta 15, rate 0.5
  const auto x1 = random_team(1), x2 = random_team(2);
  std::vector<Gene> child(kGenes);
  std::uint64_t b = 0;
  for (auto _ : state) {
    Rng rng = Rng::stream(0, Purpose::kSbx, 1, b++);
    sbx(x1, x2, child, params.sbx_eta, params.sbx_rate, rng);
    benchmark::DoNotOptimize(child.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Sbx);

// Draws per second of the fast fill and of the polar method it replaces.
void BM_FillStandardNormal(benchmark::State& state) {
  std::vector<float> z(kGenes);
  Rng rng(3);
  for (auto _ : state) {
    fill_standard_normal(rng, z.data(), z.size());
    benchmark::DoNotOptimize(z.data());
  }
  state.SetItemsProcessed(state.iterations() * kGenes);
}
BENCHMARK(BM_FillStandardNormal);

void BM_FillStandardNormalBaseline(benchmark::State& state) {
  std::vector<float> z(kGenes);
  Rng rng(3);
  for (auto _ : state) {
    detail::fill_standard_normal_baseline(rng, z.data(), z.size());
    benchmark::DoNotOptimize(z.data());
  }
  state.SetItemsProcessed(state.iterations() * kGenes);
}
BENCHMARK(BM_FillStandardNormalBaseline);

void BM_RngNormalPolar(benchmark::State& state) {
  std::vector<float> z(kGenes);
  Rng rng(3);
  for (auto _ : state) {
    for (auto& v : z) v = static_cast<float>(rng.normal());
    benchmark::DoNotOptimize(z.data());
  }
  state.SetItemsProcessed(state.iterations() * kGenes);
}
BENCHMARK(BM_RngNormalPolar);

}  // namespace
}  // namespace mixme

BENCHMARK_MAIN();
