#include "mixme/rollout/rollout_evaluator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "fixture_robot.h"
#include "mixme/core/error.h"
#include "mixme/core/rng.h"
#include "mixme/policy/mlp.h"
#include "mixme/policy/mlp_shape.h"
#include "mixme/policy/team_policy.h"
#include "mixme/robots/factorisation.h"

namespace mixme {
namespace {

using testing::FixtureOptions;
using testing::make_fixture;

const std::vector<std::size_t> kHidden = {16, 16};

TeamBatch random_teams(const std::vector<AgentView>& views, std::size_t size, std::uint64_t seed,
                       float scale = 1.0f) {
  TeamBatch teams(team_policy_layout(views, kHidden), size);
  for (std::size_t b = 0; b < size; ++b) {
    Rng rng = Rng::stream(seed, Purpose::kInitialTeams, 0, b);
    for (std::size_t i = 0; i < views.size(); ++i) {
      lecun_uniform_init(agent_mlp_shape(views[i], kHidden), rng, teams.agent(b, i));
    }
  }
  for (Gene& g : teams.data()) g *= scale;
  return teams;
}

RolloutOptions options_with(int threads, int episode_length = 100) {
  RolloutOptions options;
  options.episode_length = episode_length;
  options.hidden = kHidden;
  options.threads = threads;
  return options;
}

// The same episode recomputed by a plain loop: robot's own gather, the scalar MLP reference.
struct PlainEpisode {
  double fitness = 0.0;
  int length = 0;
  std::vector<double> descriptor, terms;
};

PlainEpisode plain_episode(const Robot& robot, const std::vector<AgentView>& views,
                           const Gene* team, Rng rng, int episode_length) {
  const TeamLayout layout = team_policy_layout(views, kHidden);
  DataPtr data = robot.make_data();
  mjData* d = data.get();
  const mjModel* m = robot.model();
  robot.reset(d, rng);
  PlainEpisode out;
  out.descriptor.assign(robot.foot_bodies().size(), 0.0);
  out.terms.assign(robot.term_names().size(), 0.0);
  std::vector<double> action(m->nu, 0.0), terms(robot.term_names().size());
  for (int t = 0; t < episode_length; ++t) {
    for (std::size_t i = 0; i < views.size(); ++i) {
      std::vector<double> obs(views[i].obs_size());
      gather_observation(d, views[i], obs.data());
      std::vector<float> x(obs.begin(), obs.end());
      std::vector<double> low, high, y(views[i].act_size());
      for (int a : views[i].actuators) {
        low.push_back(m->actuator_ctrlrange[2 * a]);
        high.push_back(m->actuator_ctrlrange[2 * a + 1]);
      }
      mlp_forward_reference(agent_mlp_shape(views[i], kHidden), team + layout.agent_offset(i),
                            x.data(), low.data(), high.data(), y.data());
      for (int j = 0; j < views[i].act_size(); ++j) action[views[i].actuators[j]] = y[j];
    }
    const StepResult r = robot.step(d, action.data(), terms.data());
    ++out.length;
    out.fitness += r.reward;
    for (std::size_t k = 0; k < terms.size(); ++k) out.terms[k] += terms[k];
    for (std::size_t f = 0; f < out.descriptor.size(); ++f) {
      out.descriptor[f] += (r.event_mask >> f) & 1u;
    }
    if (r.terminated) break;
  }
  for (double& v : out.descriptor) v /= out.length;
  return out;
}

void expect_identical(const Evaluations& a, const Evaluations& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.fitness[i], b.fitness[i]) << "team " << i;
    EXPECT_EQ(a.length[i], b.length[i]) << "team " << i;
  }
  EXPECT_EQ(a.descriptors, b.descriptors);
  EXPECT_EQ(a.terms, b.terms);
  EXPECT_EQ(a.term_names, b.term_names);
  EXPECT_EQ(a.env_steps, b.env_steps);
}

TEST(RolloutEvaluatorTest, BitIdenticalForAnyThreadCount) {
  auto robot = make_fixture({0.25, 30.0});
  const auto views = agent_views(*robot, false, "");
  const TeamBatch teams = random_teams(views, 13, 7, 3.0f);
  const EvaluationKey key{42, 3, 100};
  Evaluations one, two, three;
  RolloutEvaluator(robot, views, options_with(1)).evaluate(teams, key, &one);
  RolloutEvaluator(robot, views, options_with(2)).evaluate(teams, key, &two);
  RolloutEvaluator evaluator3(robot, views, options_with(3));
  evaluator3.evaluate(teams, key, &three);
  expect_identical(one, two);
  expect_identical(one, three);
  // The pool and its reused mjData give the same bits on a second call.
  Evaluations again;
  evaluator3.evaluate(teams, key, &again);
  expect_identical(one, again);
}

TEST(RolloutEvaluatorTest, FitnessIsTheSumOfPerStepRewards) {
  auto robot = make_fixture({0.3, 30.0});
  for (bool single : {false, true}) {
    const auto views = agent_views(*robot, single, "");
    const TeamBatch teams = random_teams(views, 5, 11, 2.0f);
    const EvaluationKey key{9, 2, 40};
    Evaluations out;
    RolloutEvaluator(robot, views, options_with(2, 150)).evaluate(teams, key, &out);
    EXPECT_EQ(out.term_names, robot->term_names());
    std::uint64_t steps = 0;
    for (std::size_t b = 0; b < teams.size(); ++b) {
      const PlainEpisode plain = plain_episode(*robot, views, teams.team(b),
                                               Rng::stream(9, Purpose::kEnvReset, 2, 40 + b), 150);
      EXPECT_NEAR(out.fitness[b], plain.fitness, 1e-9 * (1 + std::abs(plain.fitness)));
      EXPECT_EQ(out.length[b], plain.length);
      for (std::size_t f = 0; f < plain.descriptor.size(); ++f) {
        EXPECT_DOUBLE_EQ(out.descriptor(b)[f], plain.descriptor[f]);
      }
      for (std::size_t k = 0; k < plain.terms.size(); ++k) {
        EXPECT_NEAR(out.terms[b * 2 + k], plain.terms[k], 1e-9 * (1 + std::abs(plain.terms[k])));
      }
      steps += plain.length;
    }
    EXPECT_EQ(out.env_steps, steps);
  }
}

TEST(RolloutEvaluatorTest, DescriptorIsAFractionOfSteps) {
  auto robot = make_fixture();
  const auto views = agent_views(*robot, false, "");
  const TeamBatch teams = random_teams(views, 8, 3, 4.0f);
  Evaluations out;
  RolloutEvaluator(robot, views, options_with(2)).evaluate(teams, {1, 0, 0}, &out);
  ASSERT_EQ(out.descriptor_dim, 2u);
  bool touched = false;
  for (double v : out.descriptors) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
    // A fraction of 100 steps.
    EXPECT_NEAR(v * 100, std::round(v * 100), 1e-9);
    touched |= v > 0.0;
  }
  EXPECT_TRUE(touched);
}

TEST(RolloutEvaluatorTest, TerminationShortensTheEpisode) {
  const auto views_of = [](const Robot& r) { return agent_views(r, false, ""); };
  auto never = make_fixture({0.0, 30.0});
  auto always = make_fixture({10.0, 30.0});  // torso always below 10 m: first step is terminal
  auto falls = make_fixture({0.4, 30.0});
  const TeamBatch teams = random_teams(views_of(*never), 6, 5, 4.0f);
  Evaluations full, first, partial;
  RolloutEvaluator(never, views_of(*never), options_with(1, 120)).evaluate(teams, {}, &full);
  RolloutEvaluator(always, views_of(*always), options_with(1, 120)).evaluate(teams, {}, &first);
  RolloutEvaluator(falls, views_of(*falls), options_with(1, 120)).evaluate(teams, {}, &partial);
  int shortened = 0;
  for (std::size_t b = 0; b < teams.size(); ++b) {
    EXPECT_EQ(full.length[b], 120);
    EXPECT_EQ(first.length[b], 1);
    EXPECT_LE(partial.length[b], 120);
    shortened += partial.length[b] < 120;
  }
  EXPECT_GT(shortened, 0);
  EXPECT_EQ(full.env_steps, 6u * 120);
  EXPECT_EQ(first.env_steps, 6u);
}

TEST(RolloutEvaluatorTest, DivergedEpisodeGivesNanFitnessNotACrash) {
  auto robot = make_fixture({0.0, 1e14});  // saturated actions blow the physics up
  const auto views = agent_views(*robot, false, "");
  TeamBatch teams = random_teams(views, 4, 2, 1e6f);
  // Team 3: NaN parameters -> NaN actions.
  for (std::size_t g = 0; g < teams.layout().total(); ++g) {
    teams.team(3)[g] = std::numeric_limits<float>::quiet_NaN();
  }
  Evaluations out;
  RolloutEvaluator(robot, views, options_with(2)).evaluate(teams, {}, &out);
  int diverged = 0;
  for (std::size_t b = 0; b < teams.size(); ++b) {
    if (std::isnan(out.fitness[b])) {
      ++diverged;
      EXPECT_LT(out.length[b], 100);
    }
  }
  EXPECT_TRUE(std::isnan(out.fitness[3]));
  EXPECT_GE(diverged, 2);
  // The same threads go on to score healthy teams.
  auto calm = make_fixture();
  const TeamBatch healthy = random_teams(views, 4, 2);
  RolloutEvaluator evaluator(calm, views, options_with(2));
  evaluator.evaluate(teams, {}, &out);
  evaluator.evaluate(healthy, {}, &out);
  for (double f : out.fitness) EXPECT_TRUE(std::isfinite(f));
}

TEST(RolloutEvaluatorTest, EveryOffspringAndIterationGetsAFreshInitialState) {
  auto robot = make_fixture();
  const auto views = agent_views(*robot, false, "");
  TeamBatch same(team_policy_layout(views, kHidden), 4);
  const TeamBatch one = random_teams(views, 1, 8, 2.0f);
  for (std::size_t b = 0; b < 4; ++b) std::copy_n(one.team(0), one.layout().total(), same.team(b));
  RolloutEvaluator evaluator(robot, views, options_with(2));
  Evaluations a, b, c;
  evaluator.evaluate(same, {5, 0, 0}, &a);
  evaluator.evaluate(same, {5, 1, 0}, &b);
  evaluator.evaluate(same, {5, 0, 0}, &c);
  std::set<double> values(a.fitness.begin(), a.fitness.end());
  EXPECT_EQ(values.size(), 4u);  // one team, four offspring slots, four initial states
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NE(a.fitness[i], b.fitness[i]);
  expect_identical(a, c);
}

// A sub-batch with its own first_index gives the same results as the whole batch (the MPI
// evaluator relies on this).
TEST(RolloutEvaluatorTest, SplittingTheBatchChangesNothing) {
  auto robot = make_fixture({0.3, 30.0});
  const auto views = agent_views(*robot, false, "");
  const TeamBatch teams = random_teams(views, 7, 4, 3.0f);
  RolloutEvaluator evaluator(robot, views, options_with(2));
  Evaluations whole;
  evaluator.evaluate(teams, {3, 6, 20}, &whole);
  for (std::size_t split : {1u, 3u, 6u}) {
    TeamBatch head(teams.layout(), split), tail(teams.layout(), 7 - split);
    std::copy_n(teams.team(0), split * teams.layout().total(), head.team(0));
    std::copy_n(teams.team(split), (7 - split) * teams.layout().total(), tail.team(0));
    Evaluations h, t;
    evaluator.evaluate(head, {3, 6, 20}, &h);
    evaluator.evaluate(tail, {3, 6, 20 + split}, &t);
    for (std::size_t b = 0; b < 7; ++b) {
      const Evaluations& part = b < split ? h : t;
      const std::size_t i = b < split ? b : b - split;
      EXPECT_EQ(whole.fitness[b], part.fitness[i]);
      EXPECT_EQ(whole.length[b], part.length[i]);
      EXPECT_EQ(whole.descriptor(b)[0], part.descriptor(i)[0]);
    }
  }
}

TEST(RolloutEvaluatorTest, SeveralEpisodesPerTeamAverage) {
  auto robot = make_fixture({0.3, 30.0});
  const auto views = agent_views(*robot, false, "");
  const TeamBatch teams = random_teams(views, 3, 6, 3.0f);
  RolloutOptions options = options_with(2);
  options.episodes = 3;
  Evaluations out;
  RolloutEvaluator(robot, views, options).evaluate(teams, {2, 1, 10}, &out);
  for (std::size_t b = 0; b < 3; ++b) {
    double mean = 0.0;
    std::uint64_t steps = 0;
    for (int e = 0; e < 3; ++e) {
      const PlainEpisode plain =
          plain_episode(*robot, views, teams.team(b),
                        Rng::stream(2, Purpose::kEnvReset, 1, (10 + b) * 3 + e), 100);
      mean += plain.fitness / 3;
      steps += plain.length;
    }
    EXPECT_NEAR(out.fitness[b], mean, 1e-9 * (1 + std::abs(mean)));
    EXPECT_EQ(out.length[b], static_cast<std::int32_t>(steps / 3));
  }
}

TEST(RolloutEvaluatorTest, EpisodesApiGivesOneResultPerFreshState) {
  auto robot = make_fixture({0.3, 30.0});
  const auto views = agent_views(*robot, false, "");
  const TeamBatch teams = random_teams(views, 2, 9, 3.0f);
  RolloutEvaluator evaluator(robot, views, options_with(2));
  EpisodeResults r, again;
  evaluator.evaluate_episodes(teams, {17, 4}, 1234, 10, &r);
  ASSERT_EQ(r.fitness.size(), 20u);
  ASSERT_EQ(r.descriptors.size(), 40u);
  std::set<double> distinct(r.fitness.begin(), r.fitness.begin() + 10);
  EXPECT_EQ(distinct.size(), 10u);
  std::uint64_t steps = 0;
  for (std::size_t e = 0; e < 10; ++e) {
    const PlainEpisode plain = plain_episode(*robot, views, teams.team(1),
                                             Rng::stream(1234, Purpose::kEvaluation, 4, e), 100);
    EXPECT_NEAR(r.episode_fitness(1, e), plain.fitness, 1e-9 * (1 + std::abs(plain.fitness)));
    EXPECT_EQ(r.length[10 + e], plain.length);
    EXPECT_DOUBLE_EQ(r.episode_descriptor(1, e)[1], plain.descriptor[1]);
  }
  for (std::int32_t l : r.length) steps += l;
  EXPECT_EQ(r.env_steps, steps);
  RolloutEvaluator(robot, views, options_with(1))
      .evaluate_episodes(teams, {17, 4}, 1234, 10, &again);
  EXPECT_EQ(r.fitness, again.fitness);
  EXPECT_EQ(r.descriptors, again.descriptors);
}

TEST(RolloutEvaluatorTest, RejectsMismatchedLayoutsAndOptions) {
  auto robot = make_fixture();
  const auto views = agent_views(*robot, false, "");
  RolloutEvaluator evaluator(robot, views, options_with(1));
  const TeamBatch single = random_teams(agent_views(*robot, true, ""), 2, 1);
  Evaluations out;
  EXPECT_THROW(evaluator.evaluate(single, {}, &out), InputError);
  EXPECT_THROW(RolloutEvaluator(robot, views, options_with(1, 0)), InputError);
  EXPECT_THROW(RolloutEvaluator(robot, views, options_with(-1)), InputError);
}

// The policy's float gather reads exactly what the robots library's gather_observation does.
TEST(TeamPolicyGatherTest, MatchesGatherObservation) {
  auto robot = make_fixture();
  for (bool single : {false, true}) {
    const auto views = agent_views(*robot, single, "");
    TeamPolicy policy(robot->model(), views, kHidden);
    DataPtr data = robot->make_data();
    policy.bind(data.get());
    Rng rng = Rng::stream(1, Purpose::kEnvReset, 0, 0);
    robot->reset(data.get(), rng);
    const TeamBatch team = random_teams(views, 1, 1);
    policy.set_team(team.team(0));
    std::vector<double> action(robot->num_actuators());
    data->qvel[0] = 25.0;  // beyond the full view's clip of 10
    policy.act(action.data());
    for (std::size_t i = 0; i < views.size(); ++i) {
      std::vector<double> expected(views[i].obs_size());
      gather_observation(data.get(), views[i], expected.data());
      for (int k = 0; k < views[i].obs_size(); ++k) {
        EXPECT_EQ(policy.last_observation(i)[k], static_cast<float>(expected[k]));
      }
    }
  }
}

}  // namespace
}  // namespace mixme
