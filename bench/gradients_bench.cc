// PGA-ME step 1: the cost of one TD3 critic step and of one policy-gradient step for 49
// offspring on one core, on the engine's differentiable MLPs (mixme/policy/mlp_grad.h,
// adam.h) and, when built with -DMIXME_BENCH_TORCH=ON, on libtorch at the same sizes.
// After the table it prints torch time / mixme time per step (> 1: ours is faster), from the
// "min" aggregate when run with --benchmark_repetitions, else from the single run.
//
// Sizes (docs/PERFORMANCE.md, "Gradients (PGA-ME step 1)"): global state 17, joint action 6,
// critic input 23, each critic head (256, 256) -> 1 (ReLU, linear head), policy 17 -> (64, 64)
// -> 6 (ReLU, tanh head), batch 256 transitions.
//   CriticStep: both heads: forward, MSE against fixed targets, backward, Adam (lr 3e-4).
//     (The TD3 target, from the target actor and target critics, is not included.)
//   PolicyGradStep: 49 offspring, each its own policy and Adam (lr 1e-3): policy forward,
//     Q1 forward on (state, action) through the fixed critic, d(-mean Q1)/d(action) by the
//     critic's input gradient, policy backward, Adam. One minibatch shared by all 49.
//   PolicyOnlyStep: as PolicyGradStep with a fixed d(loss)/d(action) instead of the critic.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "mixme/core/rng.h"
#include "mixme/policy/adam.h"
#include "mixme/policy/mlp.h"
#include "mixme/policy/mlp_grad.h"
#include "mixme/policy/mlp_shape.h"

#ifdef MIXME_BENCH_TORCH
#include <torch/torch.h>
#endif

namespace mixme {
namespace {

constexpr std::size_t kState = 17, kAction = 6, kBatch = 256, kOffspring = 49;
const MlpShape kCritic{kState + kAction, {256, 256}, 1};
const MlpShape kPolicy{kState, {64, 64}, kAction};

double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
#define MIXME_GRAD_BENCH(f) \
  BENCHMARK(f)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", min_of)

std::vector<float> uniform(std::size_t n, std::uint64_t seed, double lo = -1.0, double hi = 1.0) {
  Rng rng(seed);
  std::vector<float> x(n);
  for (float& v : x) v = static_cast<float>(rng.uniform(lo, hi));
  return x;
}

std::vector<Gene> init(const MlpShape& shape, std::uint64_t seed) {
  std::vector<Gene> p(shape.parameter_count());
  Rng rng(seed);
  lecun_uniform_init(shape, rng, p.data());
  return p;
}

void BM_CriticStep_mixme(benchmark::State& state) {
  const std::vector<float> input = uniform(kBatch * kCritic.input, 1);
  const std::vector<float> target = uniform(kBatch, 2);
  std::vector<Gene> params[2] = {init(kCritic, 3), init(kCritic, 4)};
  MlpGrad net(kCritic, MlpHead::kLinear);
  Adam adam[2] = {Adam(kCritic.parameter_count(), AdamConfig{kAdamCriticLearningRate}),
                  Adam(kCritic.parameter_count(), AdamConfig{kAdamCriticLearningRate})};
  std::vector<float> q(kBatch), up(kBatch);
  std::vector<Gene> grad(kCritic.parameter_count());
  for (auto _ : state) {
    for (int h = 0; h < 2; ++h) {
      net.forward(params[h].data(), input.data(), kBatch, q.data());
      for (std::size_t b = 0; b < kBatch; ++b) up[b] = 2.0f * (q[b] - target[b]) / kBatch;
      net.backward(up.data(), grad.data(), nullptr);
      adam[h].step(params[h].data(), grad.data());
    }
    benchmark::DoNotOptimize(params[0].data());
  }
}
MIXME_GRAD_BENCH(BM_CriticStep_mixme);

// The same critic step on Eigen (products at the bench's compile flags, the project's
// baseline: no -march, so SSE2 on x86-64), its matrices mapped onto the genes' layout: the
// Eigen-or-own-kernels decision of docs/PERFORMANCE.md.
using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using MapMat = Eigen::Map<RowMat>;
using MapRow = Eigen::Map<Eigen::RowVectorXf>;

void BM_CriticStep_eigen(benchmark::State& state) {
  const std::vector<float> input_data = uniform(kBatch * kCritic.input, 1);
  const std::vector<float> target_data = uniform(kBatch, 2);
  const Eigen::Map<const RowMat> x(input_data.data(), kBatch, kCritic.input);
  const Eigen::Map<const Eigen::VectorXf> target(target_data.data(), kBatch);
  std::vector<Gene> params[2] = {init(kCritic, 3), init(kCritic, 4)};
  Adam adam[2] = {Adam(kCritic.parameter_count(), AdamConfig{kAdamCriticLearningRate}),
                  Adam(kCritic.parameter_count(), AdamConfig{kAdamCriticLearningRate})};
  std::vector<Gene> grad(kCritic.parameter_count());
  const auto kernel = [](Gene* p, std::size_t l) {
    return MapMat(p + kCritic.kernel_offset(l), kCritic.layer_inputs(l), kCritic.layer_outputs(l));
  };
  const auto bias = [](Gene* p, std::size_t l) {
    return MapRow(p + kCritic.bias_offset(l), kCritic.layer_outputs(l));
  };
  RowMat h1(kBatch, 256), h2(kBatch, 256), q(kBatch, 1), g3(kBatch, 1), g2(kBatch, 256),
      g1(kBatch, 256);
  for (auto _ : state) {
    for (int h = 0; h < 2; ++h) {
      Gene* p = params[h].data();
      Gene* g = grad.data();
      h1.noalias() = x * kernel(p, 0);
      h1 = (h1.rowwise() + bias(p, 0)).cwiseMax(0.0f);
      h2.noalias() = h1 * kernel(p, 1);
      h2 = (h2.rowwise() + bias(p, 1)).cwiseMax(0.0f);
      q.noalias() = h2 * kernel(p, 2);
      q.array() += bias(p, 2)(0);
      g3 = (q - target) * (2.0f / kBatch);
      kernel(g, 2).noalias() = h2.transpose() * g3;
      bias(g, 2) = g3.colwise().sum();
      g2.noalias() = g3 * kernel(p, 2).transpose();
      g2 = (h2.array() > 0.0f).select(g2, 0.0f);
      kernel(g, 1).noalias() = h1.transpose() * g2;
      bias(g, 1) = g2.colwise().sum();
      g1.noalias() = g2 * kernel(p, 1).transpose();
      g1 = (h1.array() > 0.0f).select(g1, 0.0f);
      kernel(g, 0).noalias() = x.transpose() * g1;
      bias(g, 0) = g1.colwise().sum();
      adam[h].step(p, g);
    }
    benchmark::DoNotOptimize(params[0].data());
  }
}
MIXME_GRAD_BENCH(BM_CriticStep_eigen);

void policy_grad_mixme(benchmark::State& state, bool through_critic) {
  const std::vector<float> obs = uniform(kBatch * kState, 1);
  const std::vector<Gene> critic = init(kCritic, 2);
  const std::vector<float> fixed_da = uniform(kBatch * kAction, 3, -1e-3, 1e-3);
  std::vector<std::vector<Gene>> policies;
  std::vector<Adam> adams;
  for (std::size_t k = 0; k < kOffspring; ++k) {
    policies.push_back(init(kPolicy, 10 + k));
    adams.emplace_back(kPolicy.parameter_count(), AdamConfig{kAdamPolicyGradientLearningRate});
  }
  MlpGrad policy(kPolicy, MlpHead::kTanh), q1(kCritic, MlpHead::kLinear);
  std::vector<float> action(kBatch * kAction), sa(kBatch * kCritic.input), q(kBatch);
  std::vector<float> up(kBatch, -1.0f / kBatch), dsa(kBatch * kCritic.input);
  std::vector<float> da(kBatch * kAction);
  std::vector<Gene> grad(kPolicy.parameter_count());
  for (auto _ : state) {
    for (std::size_t k = 0; k < kOffspring; ++k) {
      policy.forward(policies[k].data(), obs.data(), kBatch, action.data());
      const float* upstream = fixed_da.data();
      if (through_critic) {
        for (std::size_t b = 0; b < kBatch; ++b) {
          std::copy(obs.data() + b * kState, obs.data() + (b + 1) * kState,
                    sa.data() + b * kCritic.input);
          std::copy(action.data() + b * kAction, action.data() + (b + 1) * kAction,
                    sa.data() + b * kCritic.input + kState);
        }
        q1.forward(critic.data(), sa.data(), kBatch, q.data());
        q1.backward(up.data(), nullptr, dsa.data());
        for (std::size_t b = 0; b < kBatch; ++b) {
          std::copy(dsa.data() + b * kCritic.input + kState, dsa.data() + (b + 1) * kCritic.input,
                    da.data() + b * kAction);
        }
        upstream = da.data();
      }
      policy.backward(upstream, grad.data(), nullptr);
      adams[k].step(policies[k].data(), grad.data());
    }
    benchmark::DoNotOptimize(policies[0].data());
  }
}
void BM_PolicyGradStep_mixme(benchmark::State& state) { policy_grad_mixme(state, true); }
void BM_PolicyOnlyStep_mixme(benchmark::State& state) { policy_grad_mixme(state, false); }
MIXME_GRAD_BENCH(BM_PolicyGradStep_mixme);
MIXME_GRAD_BENCH(BM_PolicyOnlyStep_mixme);

#ifdef MIXME_BENCH_TORCH
torch::nn::Sequential torch_mlp(const MlpShape& s) {
  return torch::nn::Sequential(torch::nn::Linear(s.input, s.hidden[0]), torch::nn::ReLU(),
                               torch::nn::Linear(s.hidden[0], s.hidden[1]), torch::nn::ReLU(),
                               torch::nn::Linear(s.hidden[1], s.output));
}

void BM_CriticStep_torch(benchmark::State& state) {
  torch::set_num_threads(1);
  torch::manual_seed(1);
  const torch::Tensor input = torch::rand({static_cast<long>(kBatch), 23}) * 2 - 1;
  const torch::Tensor target = torch::rand({static_cast<long>(kBatch), 1}) * 2 - 1;
  auto c1 = torch_mlp(kCritic), c2 = torch_mlp(kCritic);
  std::vector<torch::Tensor> params = c1->parameters();
  for (auto& p : c2->parameters()) params.push_back(p);
  torch::optim::Adam opt(params, torch::optim::AdamOptions(kAdamCriticLearningRate));
  for (auto _ : state) {
    opt.zero_grad();
    auto loss =
        torch::mse_loss(c1->forward(input), target) + torch::mse_loss(c2->forward(input), target);
    loss.backward();
    opt.step();
  }
}
MIXME_GRAD_BENCH(BM_CriticStep_torch);

void policy_grad_torch(benchmark::State& state, bool through_critic) {
  torch::set_num_threads(1);
  torch::manual_seed(1);
  const torch::Tensor obs = torch::rand({static_cast<long>(kBatch), 17}) * 2 - 1;
  const torch::Tensor fixed_da = (torch::rand({static_cast<long>(kBatch), 6}) * 2 - 1) * 1e-3;
  auto critic = torch_mlp(kCritic);
  for (auto& p : critic->parameters()) p.set_requires_grad(false);
  std::vector<torch::nn::Sequential> policies;
  std::vector<std::unique_ptr<torch::optim::Adam>> opts;
  for (std::size_t k = 0; k < kOffspring; ++k) {
    policies.push_back(torch_mlp(kPolicy));
    opts.push_back(std::make_unique<torch::optim::Adam>(
        policies.back()->parameters(), torch::optim::AdamOptions(kAdamPolicyGradientLearningRate)));
  }
  for (auto _ : state) {
    for (std::size_t k = 0; k < kOffspring; ++k) {
      opts[k]->zero_grad();
      auto action = torch::tanh(policies[k]->forward(obs));
      if (through_critic) {
        auto loss = -critic->forward(torch::cat({obs, action}, 1)).mean();
        loss.backward();
      } else {
        action.backward(fixed_da);
      }
      opts[k]->step();
    }
  }
}
void BM_PolicyGradStep_torch(benchmark::State& state) { policy_grad_torch(state, true); }
void BM_PolicyOnlyStep_torch(benchmark::State& state) { policy_grad_torch(state, false); }
MIXME_GRAD_BENCH(BM_PolicyGradStep_torch);
MIXME_GRAD_BENCH(BM_PolicyOnlyStep_torch);
#endif

// Console output as usual, and each benchmark's time kept for the ratios.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  RatioReporter() : ConsoleReporter(isatty(STDOUT_FILENO) ? OO_Defaults : OO_Tabular) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const std::string name = run.run_name.function_name;
      if (run.run_type == Run::RT_Iteration) {
        single_[name] = {run.GetAdjustedRealTime(), run.GetAdjustedCPUTime()};
      } else if (run.aggregate_name == "min") {
        min_[name] = {run.GetAdjustedRealTime(), run.GetAdjustedCPUTime()};
      } else if (run.aggregate_name == "median") {
        median_[name] = {run.GetAdjustedRealTime(), run.GetAdjustedCPUTime()};
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Ratios() const {
    std::printf("simd target: %s\n", mlp_simd_target().c_str());
    if (min_.empty()) {
      Ratios(single_, "single run");
    } else {
      Ratios(min_, "min");
      Ratios(median_, "median");
    }
  }

 private:
  using Times = std::map<std::string, std::pair<double, double>>;
  static void Ratios(const Times& times, const char* what) {
    for (const auto& [name, mixme] : times) {
      const auto suffix = name.rfind("_mixme");
      if (suffix == std::string::npos) continue;
      for (const char* other : {"torch", "eigen"}) {
        const auto it = times.find(name.substr(0, suffix) + "_" + other);
        if (it == times.end()) continue;
        std::printf("ratio %s %s/mixme (%s): real %.2f, cpu %.2f\n",
                    name.substr(3, suffix - 3).c_str(), other, what, it->second.first / mixme.first,
                    it->second.second / mixme.second);
      }
    }
  }
  Times single_, min_, median_;
};

}  // namespace
}  // namespace mixme

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  mixme::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.Ratios();
  benchmark::Shutdown();
  return 0;
}
