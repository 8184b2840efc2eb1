#include "mixme/experiment/external_task.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "../support/input_error.h"
#include "mixme/core/error.h"
#include "mixme/rollout/robot_task.h"

namespace mixme {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

ExternalProblem genes_problem() {
  ExternalProblem p;
  p.name = "mine";
  p.agent_sizes = {3, 2, 4};
  p.descriptor_low = {0.0, -1.0};
  p.descriptor_high = {1.0, 0.1};
  p.qd_offset = 12.5;
  return p;
}

std::string error_of(const ExternalProblem& p) {
  return test_support::error_of([&] { validate_problem(p); });
}

TEST(ExternalTask, SpecLayoutAndSingleAgentFromAgentSizes) {
  const ExternalTask task(genes_problem(), false);
  const TaskSpec& spec = task.spec();
  EXPECT_EQ(spec.name, "mine");
  EXPECT_EQ(spec.layout.agent_sizes(), (std::vector<std::size_t>{3, 2, 4}));
  EXPECT_EQ(spec.descriptor_dim, 2u);
  EXPECT_EQ(spec.descriptor_high, (std::vector<double>{1.0, 0.1}));
  EXPECT_EQ(spec.qd_offset, 12.5);
  const ExternalTask single(genes_problem(), true);
  EXPECT_EQ(single.spec().layout.agent_sizes(), (std::vector<std::size_t>{9}));
}

TEST(ExternalTask, UniformInitIsTheSameStreamForSingleAndTeams) {
  const ExternalTask team(genes_problem(), false);
  const ExternalTask single(genes_problem(), true);
  TeamBatch a(team.spec().layout, 5), b(single.spec().layout, 5);
  team.initialise(&a, 3);
  single.initialise(&b, 3);
  EXPECT_EQ(a.data(), b.data());
  for (Gene g : a.data()) {
    EXPECT_GE(g, -1.0f);
    EXPECT_LT(g, 1.0f);
  }
}

TEST(ExternalTask, MlpInitEqualsTheRobotTasks) {
  RobotTaskOptions o;
  o.robot = "hopper";
  o.hidden = {8, 8};
  o.threads = 1;
  RobotTask robot(o);
  ExternalProblem p;
  for (const AgentView& view : robot.rollout().views()) {
    p.observation_sizes.push_back(view.obs_size());
    p.action_sizes.push_back(view.act_size());
  }
  p.hidden = {8, 8};
  p.descriptor_low = {0.0};
  p.descriptor_high = {1.0};
  const ExternalTask task(p, false);
  ASSERT_EQ(task.spec().layout, robot.spec().layout);
  TeamBatch a(task.spec().layout, 4), b(robot.spec().layout, 4);
  task.initialise(&a, 11);
  robot.initialise(&b, 11);
  EXPECT_EQ(a.data(), b.data());
}

TEST(ExternalTask, EvaluatorRefusesToEvaluate) {
  ExternalTask task(genes_problem(), false);
  TeamBatch batch(task.spec().layout, 1);
  Evaluations evals;
  EXPECT_THAT(
      test_support::error_of([&] { task.evaluator().evaluate(batch, EvaluationKey{}, &evals); }),
      HasSubstr("problem of your own"));
}

TEST(ExternalTask, ValidationNamesTheKey) {
  // One fault each, on the valid genes_problem(), and what its error must name.
  const std::pair<void (*)(ExternalProblem&), const char*> faults[] = {
      {[](ExternalProblem& p) { p.observation_sizes = {2}; }, "both given"},
      {[](ExternalProblem& p) {
         p.agent_sizes = {3, 0};
       },
       "problem.agent_sizes"},
      {[](ExternalProblem& p) { p.descriptor_high = {1.0}; }, "problem.descriptor_high"},
      {[](ExternalProblem& p) {
         p.descriptor_low = {0.0, 0.5};
       },
       "problem.descriptor_low[1]"},
      {[](ExternalProblem& p) { p.init = "lecun_uniform"; }, "needs an MLP genome"},
      {[](ExternalProblem& p) { p.init = "zeros"; }, "unknown problem.init 'zeros'"},
      {[](ExternalProblem& p) { p.qd_offset = std::nan(""); }, "problem.qd_offset"},
  };
  for (const auto& [fault, message] : faults) {
    ExternalProblem p = genes_problem();
    fault(p);
    EXPECT_THAT(error_of(p), HasSubstr(message));
  }
  EXPECT_EQ(error_of(genes_problem()), "(no InputError)");
}

TEST(ExternalTask, ProblemYamlRoundTripsAndSplitsFromTheConfig) {
  ExternalProblem p = genes_problem();
  p.descriptor_low = {0.1, -1.0 / 3.0};
  p.init = "normal";
  p.init_sigma = 0.3;
  ExperimentConfig cfg;
  cfg.iterations = 7;
  validate_external_config(&cfg);
  EXPECT_EQ(cfg.task, kExternalTaskName);
  const std::string text = external_config_yaml(cfg, p);
  const RunConfigText split = split_problem(text, "test");
  ASSERT_TRUE(split.problem.has_value());
  EXPECT_EQ(problem_to_yaml(*split.problem), problem_to_yaml(p));
  EXPECT_EQ(split.problem->descriptor_low, p.descriptor_low);  // exact doubles
  ExperimentConfig back;
  apply_config_yaml(split.config_yaml, "test", &back);
  validate_external_config(&back);
  EXPECT_EQ(config_to_yaml(back), config_to_yaml(cfg));
  const RunConfigText plain = split_problem(config_to_yaml(cfg), "test");
  EXPECT_FALSE(plain.problem.has_value());
  EXPECT_THROW(problem_from_yaml("problem: {agent_sizes: [2], nope: 1}", "t"), InputError);
}

TEST(ExternalTask, ConfigChecksNameTheExternalTask) {
  ExperimentConfig cfg;
  cfg.env = "hopper";
  EXPECT_THROW(validate_external_config(&cfg), InputError);
  ExperimentConfig omni;
  omni.reward = "omni";
  EXPECT_THAT(test_support::error_of([&] { validate_external_config(&omni); }),
              AllOf(HasSubstr("task 'external'"), Not(HasSubstr("sphere"))));
}

TEST(ExternalTask, BuildChecksTheMemoryBudget) {
  ExperimentConfig cfg;
  cfg.archive_type = "grid";
  cfg.archive_grid_shape = {1000, 1000};
  cfg.memory_limit = "16M";
  EXPECT_THAT(test_support::error_of([&] { build_external_experiment(cfg, genes_problem()); }),
              HasSubstr("the limit is 16.0 MiB"));
}

TEST(ExternalTask, BuildAndRestoreAnExperiment) {
  ExperimentConfig cfg;
  cfg.archive_type = "grid";
  cfg.archive_grid_shape = {4, 4};
  cfg.batch_size = 8;
  Experiment exp = build_external_experiment(cfg, genes_problem());
  EXPECT_EQ(exp.config.task, kExternalTaskName);
  EXPECT_EQ(exp.config.dimension, 9u);
  EXPECT_EQ(exp.config.agents, 3u);
  EXPECT_EQ(exp.algorithm->archive().num_cells(), 16u);
  const TeamBatch& batch = exp.algorithm->ask();
  Evaluations evals;
  evals.resize(batch.size(), 2);
  for (std::size_t b = 0; b < batch.size(); ++b) {
    evals.fitness[b] = -static_cast<double>(b);
    evals.descriptor(b)[0] = 0.1 * static_cast<double>(b);
    evals.descriptor(b)[1] = -0.5;
  }
  exp.algorithm->tell(evals);
  const Checkpoint ckpt = make_checkpoint(exp, 0.0);
  Experiment back = restore_external_experiment(ckpt, exp.config, genes_problem());
  EXPECT_EQ(back.algorithm->archive().num_filled(), exp.algorithm->archive().num_filled());
  EXPECT_EQ(back.algorithm->ask().data(), exp.algorithm->ask().data());
}

}  // namespace
}  // namespace mixme
