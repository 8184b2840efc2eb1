// simple_spread through the config: keys, defaults (25 steps, 3 agents), checks, the one route
// make_task / task_shape, and every method training on it, bit for bit at any thread count.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "mixme/core/error.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/experiment.h"
#include "mixme/experiment/particle_options.h"
#include "mixme/particles/particle_task.h"

namespace mixme {
namespace {

using ::testing::HasSubstr;

ExperimentConfig spread_config(std::vector<std::string> overrides) {
  ExperimentConfig cfg;
  apply_config_override("env=simple_spread", &cfg);
  for (const std::string& o : overrides) apply_config_override(o, &cfg);
  validate_config(&cfg);
  return cfg;
}

std::string error_of(std::vector<std::string> overrides) {
  try {
    spread_config(std::move(overrides));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ParticleConfig, DefaultsAreThreeAgentsAnd25Steps) {
  const ExperimentConfig cfg = spread_config({});
  EXPECT_EQ(cfg.episode_length, 25u);
  const ParticleTaskOptions o = particle_task_options(cfg);
  EXPECT_EQ(o.agents, 3u);
  EXPECT_EQ(o.actions, SpreadActions::kContinuous);
  EXPECT_EQ(o.local_ratio, 0.5);
  EXPECT_EQ(o.descriptor, SpreadDescriptor::kLandmarkDistance);
  // Given explicitly, any length stays, 300 included.
  EXPECT_EQ(spread_config({"episode_length=300"}).episode_length, 300u);
  EXPECT_EQ(spread_config({"episode_length=40"}).episode_length, 40u);
  // A robot keeps its 300.
  ExperimentConfig hopper;
  apply_config_override("env=hopper", &hopper);
  validate_config(&hopper);
  EXPECT_EQ(hopper.episode_length, 300u);
}

TEST(ParticleConfig, KeysReachTheTask) {
  const ExperimentConfig cfg =
      spread_config({"agents=12", "particles.actions=discrete", "particles.local_ratio=0.25",
                     "particles.descriptor=spread_collisions", "method=single",
                     "reset_states=per_slot", "episodes=2"});
  const ParticleTaskOptions o = particle_task_options(cfg);
  EXPECT_EQ(o.agents, 12u);
  EXPECT_EQ(o.actions, SpreadActions::kDiscrete);
  EXPECT_EQ(o.local_ratio, 0.25);
  EXPECT_EQ(o.descriptor, SpreadDescriptor::kSpreadCollisions);
  EXPECT_TRUE(o.single_agent);
  EXPECT_EQ(o.reset_states, ResetStates::kPerSlot);
  EXPECT_EQ(o.episodes, 2);
  // The resolved config.yaml reads back to the same options.
  const ExperimentConfig resolved = resolved_config(cfg);
  const std::string yaml = config_to_yaml(resolved);
  EXPECT_THAT(yaml, HasSubstr("agents: 12"));
  EXPECT_THAT(yaml, HasSubstr("actions: discrete"));
  const ExperimentConfig back = config_from_yaml(yaml, "test");
  EXPECT_EQ(config_to_yaml(back), yaml);
  EXPECT_EQ(particle_task_options(back).agents, 12u);
  EXPECT_EQ(back.episode_length, 25u);
}

TEST(ParticleConfig, BadValuesNameTheKey) {
  EXPECT_THAT(error_of({"agents=1"}), HasSubstr("'agents'"));
  EXPECT_THAT(error_of({"agents=49"}), HasSubstr("2 to 48"));
  EXPECT_THAT(error_of({"particles.actions=grid"}), HasSubstr("continuous, discrete"));
  EXPECT_THAT(error_of({"particles.descriptor=x"}),
              HasSubstr("landmark_distance, spread_collisions"));
  EXPECT_THAT(error_of({"particles.local_ratio=1.5"}), HasSubstr("particles.local_ratio"));
  EXPECT_THAT(error_of({"partition=4x2"}), HasSubstr("partition"));
  EXPECT_THAT(error_of({"descriptor=final_xy"}), HasSubstr("particles.descriptor"));
  ExperimentConfig hopper;
  apply_config_override("env=hopper", &hopper);
  apply_config_override("particles.actions=discrete", &hopper);
  try {
    validate_config(&hopper);
    ADD_FAILURE() << "particles.actions on a robot";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("simple_spread only"));
  }
  ExperimentConfig unknown;
  apply_config_override("env=simple_sprad", &unknown);
  try {
    validate_config(&unknown);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("simple_spread"));  // listed among the valid envs
  }
}

TEST(ParticleConfig, MakeTaskAndTaskShapeAgree) {
  for (const char* method : {"single", "naive", "mixme"}) {
    const ExperimentConfig cfg = spread_config({"agents=6", std::string("method=") + method});
    const std::unique_ptr<Task> task = make_task(cfg);
    ASSERT_NE(dynamic_cast<ParticleTask*>(task.get()), nullptr);
    const TaskShape shape = task_shape(cfg);
    EXPECT_EQ(shape.spec.name, task->spec().name);
    EXPECT_EQ(shape.spec.layout, task->spec().layout);
    EXPECT_EQ(shape.spec.qd_offset, task->spec().qd_offset);
    EXPECT_EQ(shape.spec.descriptor_dim, 6u);
    EXPECT_EQ(task->spec().layout.num_agents(), std::string(method) == "single" ? 1u : 6u);
  }
}

// A few iterations of each method, at 1 and 2 threads: the same archive, bit for bit.
TEST(ParticleConfig, EveryMethodTrainsTheSameAtAnyThreadCount) {
  for (const char* actions : {"continuous", "discrete"}) {
    for (const char* method : {"single", "naive", "mixme"}) {
      std::vector<std::vector<double>> fitness;
      for (const char* threads : {"1", "2"}) {
        const ExperimentConfig cfg = spread_config(
            {"agents=12", std::string("method=") + method, std::string("threads=") + threads,
             std::string("particles.actions=") + actions, "batch_size=16", "policy.hidden=[8]",
             "archive.cells=32", "archive.cvt_samples=2000", "seed=3"});
        Experiment exp = build_experiment(cfg);
        EXPECT_EQ(exp.config.archive_type, "cvt");
        for (int it = 0; it < 4; ++it) exp.algorithm->step(exp.task->evaluator());
        const Archive& archive = exp.algorithm->archive();
        EXPECT_GT(archive.num_filled(), 0u) << method;
        std::vector<double> f;
        for (CellIndex c : archive.filled_cells()) {
          f.push_back(static_cast<double>(c));
          f.push_back(archive.fitness(c));
          EXPECT_GE(archive.fitness(c), -exp.task->spec().qd_offset);
        }
        fitness.push_back(f);
      }
      EXPECT_EQ(fitness[0], fitness[1]) << method << " " << actions;
    }
  }
}

}  // namespace
}  // namespace mixme
