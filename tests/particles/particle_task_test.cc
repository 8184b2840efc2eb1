// simple_spread as a task: layout, descriptor space and offset, the evaluator's determinism
// (threads, per_slot reset states), its fitness against the world stepped by hand, the
// fitness floor, both action types.

#include "mixme/particles/particle_task.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "mixme/core/error.h"
#include "mixme/core/rng.h"
#include "mixme/policy/mlp.h"
#include "mixme/policy/mlp_shape.h"
#include "small_spread_options.h"

namespace mixme {
namespace {

ParticleTaskOptions options(std::size_t n, SpreadActions actions = SpreadActions::kContinuous) {
  return test_support::small_spread_options(n, actions);
}

TeamBatch random_teams(const ParticleTask& task, std::size_t count, std::uint64_t seed) {
  TeamBatch teams(task.spec().layout, count);
  task.initialise(&teams, seed);
  return teams;
}

void expect_same_bits(const Evaluations& a, const Evaluations& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.fitness.data(), b.fitness.data(), a.size() * sizeof(double)));
  ASSERT_EQ(a.descriptors.size(), b.descriptors.size());
  EXPECT_EQ(0, std::memcmp(a.descriptors.data(), b.descriptors.data(),
                           a.descriptors.size() * sizeof(double)));
  EXPECT_EQ(a.terms, b.terms);
}

TEST(ParticleTask, SpecOfThreeAgentsAndOfTheSingleAgentBaseline) {
  ParticleTaskOptions o = options(3);
  const TaskSpec multi = particle_task_spec(o);
  EXPECT_EQ(multi.name, "simple_spread/3x1");
  ASSERT_EQ(multi.layout.num_agents(), 3u);
  EXPECT_EQ(multi.layout.agent_size(0), MlpShape({18, {16}, 5}).parameter_count());
  EXPECT_EQ(multi.descriptor_dim, 3u);
  EXPECT_EQ(multi.descriptor_low, std::vector<double>(3, 0.0));
  EXPECT_EQ(multi.descriptor_high, std::vector<double>(3, 1.0));
  // 25 steps x (N (1 - lr) N 2 sqrt 2 + lr N (N - 1)) = 25 (4.5 * 2.828... + 3)
  EXPECT_NEAR(multi.qd_offset, 25.0 * (4.5 * 2.0 * std::sqrt(2.0) + 3.0), 1e-9);
  o.single_agent = true;
  const TaskSpec single = particle_task_spec(o);
  EXPECT_EQ(single.name, "simple_spread/single");
  ASSERT_EQ(single.layout.num_agents(), 1u);
  EXPECT_EQ(single.layout.agent_size(0), MlpShape({54, {16}, 15}).parameter_count());
  o.single_agent = false;
  o.descriptor = SpreadDescriptor::kSpreadCollisions;
  EXPECT_EQ(particle_task_spec(o).descriptor_dim, 2u);
  o.agents = 49;
  EXPECT_THROW(particle_task_spec(o), InputError);
}

TEST(ParticleTask, ResultsDoNotDependOnTheThreadCount) {
  for (SpreadActions actions : {SpreadActions::kContinuous, SpreadActions::kDiscrete}) {
    ParticleTaskOptions o1 = options(6, actions), o2 = o1;
    o2.threads = 2;
    ParticleTask one(o1), two(o2);
    const TeamBatch teams = random_teams(one, 9, 5);
    Evaluations a, b;
    one.evaluator().evaluate(teams, {11, 4, 100}, &a);
    two.evaluator().evaluate(teams, {11, 4, 100}, &b);
    expect_same_bits(a, b);
    // A sub-batch with its own first_index gives the same as its slice of the whole batch.
    TeamBatch tail(teams.layout(), 4);
    std::memcpy(tail.data().data(), teams.team(5), 4 * teams.layout().total() * sizeof(Gene));
    Evaluations c;
    two.evaluator().evaluate(tail, {11, 4, 105}, &c);
    for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(c.fitness[k], a.fitness[5 + k]);
  }
}

TEST(ParticleTask, PerSlotResetStatesRepeatAcrossIterations) {
  ParticleTaskOptions o = options(3);
  ParticleTask fresh(o);
  o.reset_states = ResetStates::kPerSlot;
  ParticleTask slot(o);
  const TeamBatch teams = random_teams(fresh, 4, 2);
  Evaluations s0, s7, f0, f7;
  slot.evaluator().evaluate(teams, {3, 0, 0}, &s0);
  slot.evaluator().evaluate(teams, {3, 7, 0}, &s7);
  fresh.evaluator().evaluate(teams, {3, 0, 0}, &f0);
  fresh.evaluator().evaluate(teams, {3, 7, 0}, &f7);
  expect_same_bits(s0, s7);
  expect_same_bits(s0, f0);  // iteration 0 is the same stream either way
  EXPECT_NE(f0.fitness, f7.fitness);
}

TEST(ParticleTask, FitnessIsTheSumOfTeamRewardsOfTheWorldSteppedByHand) {
  for (SpreadActions actions : {SpreadActions::kContinuous, SpreadActions::kDiscrete}) {
    for (bool single : {false, true}) {
      ParticleTaskOptions o = options(4, actions);
      o.single_agent = single;
      ParticleTask task(o);
      const TeamBatch teams = random_teams(task, 1, 9);
      Evaluations ev;
      task.evaluator().evaluate(teams, {21, 3, 6}, &ev);

      SpreadEpisodeRunner runner(o);
      runner.set_team(teams.team(0));
      Rng rng = Rng::stream(21, Purpose::kEnvReset, 3, 6);
      runner.world().reset(rng);
      std::vector<double> a(4 * 5);
      double fitness = 0.0, distance = 0.0;
      std::vector<double> near(4, 0.0);
      // Each agent's MLP on its full observation (SpreadWorld::observe), built here.
      std::vector<Mlp> mlps;
      const bool continuous = actions == SpreadActions::kContinuous;
      const std::size_t obs = spread_observation_size(4);
      if (!single) {
        for (std::size_t i = 0; i < 4; ++i) {
          mlps.emplace_back(MlpShape{obs, {16}, 5}, std::vector<double>(5, continuous ? 0.0 : -1.0),
                            std::vector<double>(5, 1.0));
          mlps.back().set_parameters(teams.agent(0, i));
        }
      }
      std::vector<float> ob(obs);
      double want[5];
      for (int t = 0; t < 25; ++t) {
        runner.act(a.data());
        for (std::size_t i = 0; i < mlps.size(); ++i) {
          runner.world().observe(i, ob.data());
          mlps[i].forward(ob.data(), want);
          for (int k = 0; k < 5; ++k) EXPECT_EQ(a[5 * i + k], want[k]) << t << " " << i;
        }
        for (double x : a) {
          if (actions == SpreadActions::kContinuous) EXPECT_TRUE(x >= 0.0 && x <= 1.0);
        }
        runner.world().step_actions(actions, a.data());
        fitness += runner.world().rewards().team;
        distance += 4.0 * (runner.world().rewards().global * 0.5);
        for (std::size_t i = 0; i < 4; ++i) near[i] += runner.world().nearest_landmark_distance(i);
      }
      EXPECT_EQ(ev.fitness[0], fitness);
      EXPECT_EQ(ev.terms[0], distance);
      EXPECT_NEAR(ev.terms[0] + ev.terms[1], fitness, 1e-9);
      for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(ev.descriptor(0)[i], std::fmin(near[i] / 25.0 / std::sqrt(2.0), 1.0));
      }
      EXPECT_EQ(ev.length[0], 25);
      EXPECT_EQ(ev.env_steps, 25u);
    }
  }
}

TEST(ParticleTask, SpreadCollisionsDescriptorByHand) {
  ParticleTaskOptions o = options(5, SpreadActions::kDiscrete);
  o.descriptor = SpreadDescriptor::kSpreadCollisions;
  ParticleTask task(o);
  const TeamBatch teams = random_teams(task, 3, 4);
  Evaluations ev;
  task.evaluator().evaluate(teams, {2, 1, 0}, &ev);
  ASSERT_EQ(ev.descriptor_dim, 2u);
  for (std::size_t b = 0; b < 3; ++b) {
    SpreadEpisodeRunner runner(o);
    runner.set_team(teams.team(b));
    Rng rng = Rng::stream(2, Purpose::kEnvReset, 1, b);
    runner.world().reset(rng);
    std::vector<double> a(25);
    double spread = 0.0, colliding = 0.0;
    for (int t = 0; t < 25; ++t) {
      runner.act(a.data());
      runner.world().step_actions(o.actions, a.data());
      const std::vector<double>& p = runner.world().agent_pos();
      double total = 0.0;
      for (std::size_t i = 0; i < 5; ++i) {
        for (std::size_t j = i + 1; j < 5; ++j) {
          total += std::hypot(p[2 * i] - p[2 * j], p[2 * i + 1] - p[2 * j + 1]);
        }
      }
      spread += total / 10.0;
      int hit = 0;
      for (std::size_t i = 0; i < 5; ++i) {
        bool any = false;
        for (std::size_t j = 0; j < 5; ++j) {
          if (j != i && std::hypot(p[2 * i] - p[2 * j], p[2 * i + 1] - p[2 * j + 1]) < 0.3) {
            any = true;
          }
        }
        hit += any ? 1 : 0;
      }
      colliding += hit / 5.0;
    }
    EXPECT_NEAR(ev.descriptor(b)[0], std::fmin(spread / 25.0 / (2.0 * std::sqrt(2.0)), 1.0), 1e-12);
    EXPECT_NEAR(ev.descriptor(b)[1], colliding / 25.0, 1e-12);
  }
}

TEST(ParticleTask, StepRewardIsAboveTheFloorWhileEverythingIsInTheBox) {
  for (std::size_t n : {2u, 3u, 12u, 48u}) {
    for (double lr : {0.0, 0.5, 1.0}) {
      SpreadWorld world(n, lr);
      const double floor = spread_min_team_reward(n, lr);
      for (std::uint64_t s = 0; s < 200; ++s) {
        Rng rng = Rng::stream(s, Purpose::kTask, n, 0);
        world.reset(rng);
        world.compute_rewards();
        EXPECT_GE(world.rewards().team, floor);
      }
      // The worst case in the box: every agent in one corner, every landmark in the other.
      std::vector<double> corner(2 * n, -1.0), far(2 * n, 1.0), zero(2 * n, 0.0);
      world.set_state(corner.data(), zero.data(), far.data());
      world.compute_rewards();
      EXPECT_NEAR(world.rewards().team, floor, 1e-9 * std::fabs(floor));
    }
  }
}

TEST(ParticleTask, RandomTeamsAreNotFloored) {
  for (std::size_t n : {3u, 12u}) {
    ParticleTaskOptions o = options(n);
    o.threads = 2;
    ParticleTask task(o);
    const TeamBatch teams = random_teams(task, 64, 1);
    Evaluations ev;
    task.evaluator().evaluate(teams, {1, 0, 0}, &ev);
    const double floor = 25.0 * spread_min_team_reward(n, 0.5);
    for (std::size_t b = 0; b < ev.size(); ++b) {
      EXPECT_GT(ev.fitness[b], floor);
      EXPECT_NEAR(ev.terms[2 * b] + ev.terms[2 * b + 1], ev.fitness[b], 1e-9);
      for (std::size_t k = 0; k < n; ++k) {
        EXPECT_TRUE(ev.descriptor(b)[k] >= 0.0 && ev.descriptor(b)[k] <= 1.0);
      }
    }
  }
}

TEST(ParticleTask, AFleeingTeamIsFlooredAtTheOffset) {
  // Zero weights, output biases +-20: every agent pushes +x at full force all episode; in 100
  // steps the team ends some 20 units out of the box, and the fitness is the floor.
  for (int steps : {25, 100}) {
    ParticleTaskOptions o = options(3);
    o.descriptor = SpreadDescriptor::kSpreadCollisions;
    o.episode_length = steps;
    ParticleTask task(o);
    TeamBatch teams(task.spec().layout, 1);
    const MlpShape shape{18, {16}, 5};
    for (std::size_t i = 0; i < 3; ++i) {
      Gene* g = teams.agent(0, i);
      std::fill(g, g + shape.parameter_count(), Gene(0));
      const std::size_t bias = shape.bias_offset(1);
      g[bias + 1] = 20;
      g[bias + 2] = -20;
      g[bias + 3] = -20;
      g[bias + 4] = -20;
    }
    const EpisodeResults r = task.evaluate_episodes(teams, {0}, 4, 50);
    int floored = 0;
    for (std::size_t e = 0; e < 50; ++e) {
      EXPECT_GE(r.episode_fitness(0, e), -task.spec().qd_offset);
      if (r.episode_fitness(0, e) == -task.spec().qd_offset) ++floored;
      const double* d = r.episode_descriptor(0, e);
      EXPECT_TRUE(d[0] >= 0.0 && d[0] <= 1.0 && d[1] >= 0.0 && d[1] <= 1.0);
    }
    if (steps == 100) EXPECT_EQ(floored, 50);
    std::printf("fleeing team, %d steps: %d of 50 episodes floored\n", steps, floored);
  }
}

TEST(ParticleTask, EvaluateEpisodesRepeatsAndDependsOnTheCell) {
  ParticleTaskOptions o = options(3, SpreadActions::kDiscrete);
  o.threads = 2;
  ParticleTask task(o);
  const TeamBatch teams = random_teams(task, 2, 3);
  const EpisodeResults a = task.evaluate_episodes(teams, {5, 6}, 1, 4);
  const EpisodeResults b = task.evaluate_episodes(teams, {5, 6}, 1, 4);
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.descriptors, b.descriptors);
  const EpisodeResults c = task.evaluate_episodes(teams, {5, 6}, 1, 2, 2);  // episodes 2, 3
  EXPECT_EQ(c.fitness[0], a.fitness[2]);
  EXPECT_EQ(c.fitness[3], a.fitness[7]);
  EXPECT_EQ(a.env_steps, 8u * 25u);
}

TEST(ParticleTask, EpisodesAreAveraged) {
  ParticleTaskOptions o = options(3);
  o.episodes = 3;
  ParticleTask task(o);
  const TeamBatch teams = random_teams(task, 2, 3);
  Evaluations ev;
  task.evaluator().evaluate(teams, {8, 2, 10}, &ev);
  ParticleTaskOptions one = options(3);
  SpreadEpisodeRunner runner(one);
  runner.set_team(teams.team(1));
  double sum = 0.0, d[3], t[2];
  for (int e = 0; e < 3; ++e) {
    Rng rng = Rng::stream(8, Purpose::kEnvReset, 2, (10 + 1) * 3 + e);
    sum += runner.play(rng, d, t);
  }
  EXPECT_EQ(ev.fitness[1], sum / 3);
  EXPECT_EQ(ev.env_steps, 2u * 3u * 25u);
}

}  // namespace
}  // namespace mixme
