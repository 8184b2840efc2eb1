#include "mixme/rollout/robot_task.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "mixme/core/error.h"
#include "mixme/policy/mlp_shape.h"
#include "mixme/robots/registry.h"

namespace mixme {
namespace {

RobotTaskOptions options_for(const std::string& robot, bool single = false, int threads = 2) {
  return {.robot = robot, .single_agent = single, .threads = threads};
}

TEST(RobotTaskTest, SpecFollowsTheRobot) {
  const std::map<std::string, std::pair<std::size_t, std::size_t>> expected = {
      {"ant", {4, 4}},
      {"halfcheetah", {6, 2}},
      {"hopper", {3, 1}},
      {"walker2d", {2, 2}},
      {"humanoid", {2, 2}}};
  for (const auto& [name, agents_and_feet] : expected) {
    RobotTask task(options_for(name, false, 1));
    const TaskSpec& spec = task.spec();
    EXPECT_EQ(spec.layout.num_agents(), agents_and_feet.first) << name;
    EXPECT_EQ(spec.descriptor_dim, agents_and_feet.second) << name;
    EXPECT_EQ(spec.descriptor_low, std::vector<double>(spec.descriptor_dim, 0.0));
    EXPECT_EQ(spec.descriptor_high, std::vector<double>(spec.descriptor_dim, 1.0));
    EXPECT_DOUBLE_EQ(spec.qd_offset, 300 * std::max(0.0, -task.robot().min_reward_per_step()));
    EXPECT_EQ(spec.name, name + "/" + task.robot().joint_graph().default_partition);
    for (std::size_t i = 0; i < spec.layout.num_agents(); ++i) {
      const AgentView& view = task.views()[i];
      EXPECT_EQ(
          spec.layout.agent_size(i),
          (MlpShape{view.observation.size(), {64, 64}, view.actuators.size()}.parameter_count()));
    }
    RobotTask single(options_for(name, true, 1));
    EXPECT_EQ(single.spec().layout.num_agents(), 1u);
    EXPECT_EQ(single.spec().name, name + "/single");
    EXPECT_EQ(single.views()[0].actuators.size(),
              static_cast<std::size_t>(single.robot().num_actuators()));
  }
}

TEST(RobotTaskTest, InitialiseIsLecunUniformPerTeamStream) {
  RobotTask task(options_for("halfcheetah"));
  TeamBatch a(task.spec().layout, 3), b(task.spec().layout, 3);
  task.initialise(&a, 5);
  task.initialise(&b, 5);
  EXPECT_EQ(a.data(), b.data());
  // Team 1 alone (a batch of 2 whose second slot is team 1) gets the same genes.
  TeamBatch c(task.spec().layout, 2);
  task.initialise(&c, 5);
  EXPECT_TRUE(std::equal(c.team(1), c.team(1) + c.layout().total(), a.team(1)));
  EXPECT_FALSE(std::equal(a.team(0), a.team(0) + a.layout().total(), a.team(1)));
  const MlpShape shape{task.views()[0].observation.size(), {64, 64}, 1};
  const Gene* agent = a.agent(0, 0);
  const float limit = static_cast<float>(std::sqrt(3.0 / shape.input));
  for (std::size_t k = 0; k < shape.input * 64; ++k) EXPECT_LE(std::abs(agent[k]), limit);
  for (std::size_t o = 0; o < 64; ++o) EXPECT_EQ(agent[shape.bias_offset(0) + o], 0.0f);
}

TEST(RobotTaskTest, EvaluatesEveryRobot) {
  for (const std::string& name : robot_names()) {
    for (bool single : {false, true}) {
      RobotTask task(options_for(name, single));
      TeamBatch teams(task.spec().layout, 3);
      task.initialise(&teams, 1);
      Evaluations out;
      task.evaluator().evaluate(teams, {1, 0, 0}, &out);
      ASSERT_EQ(out.size(), 3u);
      EXPECT_EQ(out.term_names, task.robot().term_names());
      std::uint64_t steps = 0;
      for (std::size_t b = 0; b < 3; ++b) {
        EXPECT_TRUE(std::isfinite(out.fitness[b])) << name;
        EXPECT_GE(out.length[b], 1);
        EXPECT_LE(out.length[b], 300);
        steps += out.length[b];
        for (std::size_t f = 0; f < out.descriptor_dim; ++f) {
          EXPECT_GE(out.descriptor(b)[f], 0.0);
          EXPECT_LE(out.descriptor(b)[f], 1.0);
        }
        // The fitness is no lower than the QD offset assumes.
        EXPECT_GE(out.fitness[b] + task.spec().qd_offset, 0.0) << name;
      }
      EXPECT_EQ(out.env_steps, steps);
    }
  }
}

TEST(RobotTaskTest, RealRobotsAreBitIdenticalAcrossThreadCounts) {
  for (const std::string name : {"ant", "humanoid"}) {
    RobotTask one(options_for(name, false, 1)), three(options_for(name, false, 3));
    TeamBatch teams(one.spec().layout, 5);
    one.initialise(&teams, 4);
    Evaluations a, b;
    one.evaluator().evaluate(teams, {6, 2, 30}, &a);
    three.evaluator().evaluate(teams, {6, 2, 30}, &b);
    EXPECT_EQ(a.fitness, b.fitness) << name;
    EXPECT_EQ(a.descriptors, b.descriptors) << name;
    EXPECT_EQ(a.length, b.length) << name;
    EXPECT_EQ(a.terms, b.terms) << name;
    EXPECT_EQ(a.env_steps, b.env_steps) << name;
  }
}

TEST(RobotTaskTest, PerturbationChangesThePhysicsNotTheLayout) {
  RobotTaskOptions options = options_for("halfcheetah");
  RobotTask plain(options);
  RobotTask heavy(options, Perturbation{3.0, 1.0});
  RobotTask weak(options, Perturbation{1.0, 0.0});
  EXPECT_TRUE(plain.spec().layout == heavy.spec().layout);
  EXPECT_DOUBLE_EQ(heavy.robot().model()->opt.gravity[2],
                   3.0 * plain.robot().model()->opt.gravity[2]);
  TeamBatch teams(plain.spec().layout, 2);
  plain.initialise(&teams, 3);
  Evaluations a, b, c;
  plain.evaluator().evaluate(teams, {2, 0, 0}, &a);
  heavy.evaluator().evaluate(teams, {2, 0, 0}, &b);
  weak.evaluator().evaluate(teams, {2, 0, 0}, &c);
  for (std::size_t t = 0; t < 2; ++t) {
    EXPECT_NE(a.fitness[t], b.fitness[t]);
    EXPECT_NE(a.fitness[t], c.fitness[t]);
  }
}

TEST(RobotTaskTest, EpisodesOfOneTeamUseFreshStates) {
  RobotTask task(options_for("hopper"));
  TeamBatch teams(task.spec().layout, 1);
  task.initialise(&teams, 8);
  const EpisodeResults r = task.evaluate_episodes(teams.team(0), 12, 99, 16);
  ASSERT_EQ(r.fitness.size(), 16u);
  ASSERT_EQ(r.descriptors.size(), 16u);
  EXPECT_EQ(std::set<double>(r.fitness.begin(), r.fitness.end()).size(), 16u);
  const EpisodeResults same = task.evaluate_episodes(teams.team(0), 12, 99, 16);
  EXPECT_EQ(r.fitness, same.fitness);
  const EpisodeResults other_cell = task.evaluate_episodes(teams.team(0), 13, 99, 16);
  EXPECT_NE(r.fitness, other_cell.fitness);
}

TEST(RobotTaskTest, RejectsBadOptions) {
  EXPECT_THROW(RobotTask(options_for("spider")), InputError);
  RobotTaskOptions bad_partition = options_for("ant");
  bad_partition.partition = "3x3";
  EXPECT_THROW(RobotTask{bad_partition}, InputError);
  RobotTaskOptions no_hidden = options_for("hopper");
  no_hidden.hidden = {};
  EXPECT_THROW(RobotTask{no_hidden}, InputError);
  RobotTaskOptions zero_length = options_for("hopper");
  zero_length.episode_length = 0;
  EXPECT_THROW(RobotTask{zero_length}, InputError);
}

}  // namespace
}  // namespace mixme
