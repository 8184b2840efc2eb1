// Where the particle world's engine time goes beside the MLPs (docs/PERFORMANCE.md, "The
// particle world"): every agent's observation, the rewards, and one step (actions, contacts,
// integration, rewards) of simple_spread with N agents, per team-step. The state is a random
// reset, the actions random in [0, 1] (the range of the continuous policy head).
#include <benchmark/benchmark.h>

#include <vector>

#include "mixme/core/rng.h"
#include "mixme/particles/spread_world.h"

namespace {

using mixme::Rng;
using mixme::SpreadActions;
using mixme::SpreadWorld;

struct Scene {
  explicit Scene(std::size_t n) : world(n, 0.5), rng(Rng::stream(7, mixme::Purpose::kEnvReset, 0)) {
    world.reset(rng);
    actions.resize(n * mixme::SpreadConstants::kActionSize);
    for (double& a : actions) a = rng.uniform(0.0, 1.0);
    obs.resize(n * world.observation_size());
  }
  SpreadWorld world;
  Rng rng;
  std::vector<double> actions;
  std::vector<float> obs;
};

void BM_ObserveEveryAgent(benchmark::State& state) {
  Scene s(static_cast<std::size_t>(state.range(0)));
  const std::size_t n = s.world.num_agents(), size = s.world.observation_size();
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) s.world.observe_moving_part(i, s.obs.data() + i * size);
    benchmark::DoNotOptimize(s.obs.data());
  }
}

void BM_Rewards(benchmark::State& state) {
  Scene s(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    s.world.compute_rewards();
    benchmark::DoNotOptimize(s.world.rewards().team);
  }
}

// 25-step episodes from fresh resets, as the evaluator plays them (reset amortised over 25).
void BM_StepEpisode(benchmark::State& state) {
  Scene s(static_cast<std::size_t>(state.range(0)));
  int t = 0;
  for (auto _ : state) {
    if (t++ % 25 == 0) s.world.reset(s.rng);
    s.world.step_actions(SpreadActions::kContinuous, s.actions.data());
    benchmark::DoNotOptimize(s.world.rewards().team);
  }
}

BENCHMARK(BM_ObserveEveryAgent)->Arg(3)->Arg(24);
BENCHMARK(BM_Rewards)->Arg(3)->Arg(24);
BENCHMARK(BM_StepEpisode)->Arg(3)->Arg(24);

}  // namespace

BENCHMARK_MAIN();
