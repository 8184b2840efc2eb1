// The gradient methods (pga-single, pga-naive, pga-mixme) on simple_spread with continuous
// actions: the learner's agents and rows, thread-count invariance, resume bit for bit with a
// full replay buffer, the memory estimate, and the refusal of discrete actions.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "../../support/run_fixtures.h"
#include "mixme/core/error.h"
#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/experiment.h"
#include "mixme/experiment/memory_budget.h"
#include "mixme/experiment/train.h"
#include "mixme/pga/pga_learner.h"
#include "mixme/pga/replay_buffer.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// 16 offspring of 25 steps per iteration (400 rows) into a 600-row buffer: full and
// overwriting from the second iteration on.
ExperimentConfig spread_pga(const std::string& method, std::uint64_t iterations,
                            const std::string& threads = "2") {
  ExperimentConfig cfg;
  const std::vector<std::string> overrides = {"env=simple_spread",
                                              "agents=4",
                                              "method=" + method,
                                              "iterations=" + std::to_string(iterations),
                                              "threads=" + threads,
                                              "batch_size=16",
                                              "policy.hidden=[8]",
                                              "archive.cells=32",
                                              "archive.cvt_samples=2000",
                                              "seed=4",
                                              "td3.buffer=600",
                                              "td3.critic_steps=5",
                                              "td3.batch=32",
                                              "td3.hidden=16",
                                              "pg.steps=3",
                                              "pg.batch=32"};
  for (const std::string& o : overrides) {
    apply_config_override(o, &cfg);
  }
  validate_config(&cfg);
  return cfg;
}

fs::path fresh_dir(const std::string& name) {
  return test_support::fresh_subdir("particle_pga", name);
}

const PgaLearner& learner_of(const Experiment& exp) {
  const auto* learner = dynamic_cast<const PgaLearner*>(exp.algorithm->gradient_learner());
  if (learner == nullptr) throw std::runtime_error("no PGA learner");
  return *learner;
}

TEST(ParticlePga, EveryGradientMethodLearnsFromTheEpisodesRows) {
  for (const char* method : {"pga-single", "pga-naive", "pga-mixme"}) {
    Experiment exp = build_experiment(spread_pga(method, 2));
    for (int it = 0; it < 3; ++it) exp.algorithm->step(exp.task->evaluator());
    const PgaLearner& learner = learner_of(exp);
    // Rows: 6N state, N x 6N observations, 5N actions.
    EXPECT_EQ(learner.buffer().shape(), (TransitionShape{24, 4 * 24, 20})) << method;
    EXPECT_EQ(learner.buffer().size(), 600u) << method;
    EXPECT_GT(learner.td3().critic_steps(), 0u);
    EXPECT_GT(exp.algorithm->archive().num_filled(), 0u);
  }
}

TEST(ParticlePga, ResultsDoNotDependOnTheThreadCount) {
  const fs::path one = fresh_dir("one");
  const fs::path two = fresh_dir("two");
  train_new_run(spread_pga("pga-mixme", 2, "1"), one.string(), {.quiet = true});
  train_new_run(spread_pga("pga-mixme", 2, "2"), two.string(), {.quiet = true});
  const Checkpoint a = read_checkpoint((one / "checkpoint.h5").string());
  const Checkpoint b = read_checkpoint((two / "checkpoint.h5").string());
  test_support::expect_same_archive(a, b);
  EXPECT_TRUE(a.gradient_state == b.gradient_state);
}

TEST(ParticlePga, ResumeWithAFullReplayBufferEqualsUninterruptedBitForBit) {
  const fs::path whole = fresh_dir("whole");
  const fs::path parts = fresh_dir("parts");
  train_new_run(spread_pga("pga-naive", 3), whole.string(), {.quiet = true});
  train_new_run(spread_pga("pga-naive", 1), parts.string(), {.quiet = true});
  resume_run(parts.string(), {"iterations=3"}, {.quiet = true});
  test_support::expect_same_run_state((whole / "checkpoint.h5").string(),
                                      (parts / "checkpoint.h5").string());
  EXPECT_EQ(test_support::metrics_without_time(whole / "metrics.csv"),
            test_support::metrics_without_time(parts / "metrics.csv"));
}

TEST(ParticlePga, TheMemoryEstimateHoldsTheReplayBuffer) {
  const ExperimentConfig cfg = spread_pga("pga-mixme", 1);
  const MemoryEstimate e = estimate_memory(cfg);
  EXPECT_GT(e.gradients, 3 * ReplayBuffer::bytes_for(TransitionShape{24, 96, 20}, 600) - 1);
  ExperimentConfig plain;
  for (const char* o : {"env=simple_spread", "agents=4", "method=mixme"}) {
    apply_config_override(o, &plain);
  }
  validate_config(&plain);
  EXPECT_EQ(estimate_memory(plain).gradients, 0u);
}

TEST(ParticlePga, DiscreteActionsAreRefusedNamingTheKey) {
  ExperimentConfig cfg;
  for (const char* o : {"env=simple_spread", "method=pga-mixme", "particles.actions=discrete"}) {
    apply_config_override(o, &cfg);
  }
  try {
    validate_config(&cfg);
    ADD_FAILURE() << "pga-mixme with discrete actions";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("mix.pg"));
    EXPECT_THAT(e.what(), HasSubstr("particles.actions: continuous"));
  }
}

}  // namespace
}  // namespace mixme
