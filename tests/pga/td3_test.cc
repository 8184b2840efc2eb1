// TD3 on toy tasks with a known Q: one-step episodes (done = 1) make Q(s, a) = r(s, a), so the
// critic must fit r, and a policy-gradient step must raise Q1 of the team's actions.

#include "mixme/pga/td3.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "mixme/core/rng.h"
#include "mixme/pga/pga_learner.h"

namespace mixme {
namespace {

// Agents: agent i observes obs[i] and drives action column i (one action each).
std::vector<PgaAgent> agents_of(std::size_t n, std::size_t hidden) {
  std::vector<PgaAgent> agents;
  for (std::size_t i = 0; i < n; ++i) {
    PgaAgent a;
    a.shape.input = 1;
    a.shape.hidden = {hidden};
    a.shape.output = 1;
    a.obs_offset = i;
    a.actuators = {i};
    agents.push_back(a);
  }
  return agents;
}

// Known reward of the toy task: r = -sum_i (a_i - target_i(s))^2 with target_0 = s/2,
// target_1 = -s/2 (state 1-D, every agent observes s).
double toy_reward(float s, const float* a, std::size_t n) {
  double r = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double target = (i % 2 == 0 ? 0.5 : -0.5) * s;
    r -= (a[i] - target) * (a[i] - target);
  }
  return r;
}

// `count` one-step transitions with uniform s and actions; `truncated_junk` more rows with
// truncated = 1 and a wrong reward (their error is masked: they must not move the fit).
ReplayBuffer toy_buffer(std::size_t agents, std::size_t count, std::size_t truncated_junk) {
  TransitionShape shape{.state = 1, .obs = agents, .action = agents};
  ReplayBuffer buffer(shape, count + truncated_junk);
  Transitions t;
  t.shape = shape;
  Rng rng(42);
  for (std::size_t k = 0; k < count + truncated_junk; ++k) {
    std::vector<float> row(shape.row(), 0.0f);
    const float s = static_cast<float>(rng.uniform(-1.0, 1.0));
    row[0] = s;
    for (std::size_t i = 0; i < agents; ++i) {
      row[shape.obs_at() + i] = s;
      row[shape.action_at() + i] = static_cast<float>(rng.uniform(-1.0, 1.0));
      row[shape.next_obs_at() + i] = s;
    }
    const bool junk = k >= count;
    row[shape.reward_at()] =
        junk ? 100.0f : static_cast<float>(toy_reward(s, row.data() + shape.action_at(), agents));
    row[shape.next_state_at()] = s;
    row[shape.done_at()] = 1.0f;
    row[shape.truncated_at()] = junk ? 1.0f : 0.0f;
    t.rows.insert(t.rows.end(), row.begin(), row.end());
  }
  buffer.add(t);
  return buffer;
}

Td3Config small_config() {
  Td3Config c;
  c.hidden = 32;
  c.batch = 64;
  c.critic_lr = 3e-3;
  return c;
}

std::vector<Gene> random_team(const std::vector<PgaAgent>& agents, std::uint64_t seed) {
  std::vector<Gene> team;
  Rng rng(seed);
  for (const PgaAgent& a : agents) {
    std::vector<Gene> genes(a.shape.parameter_count());
    lecun_uniform_init(a.shape, rng, genes.data());
    team.insert(team.end(), genes.begin(), genes.end());
  }
  return team;
}

// A Td3 over n agents (hidden 8) on toy_buffer(n, 2000, truncated_junk): its greedy actor
// from random_team(agents, 1), then `steps` critic steps of stream 7.
struct ToyCritic {
  ToyCritic(std::size_t n, std::size_t truncated_junk, std::size_t steps)
      : buffer(toy_buffer(n, 2000, truncated_junk)),
        agents(agents_of(n, 8)),
        td3(agents, buffer.shape(), small_config()) {
    td3.initialise(random_team(agents, 1).data(), 7);
    td3.train(buffer, 7, 1, steps);
  }
  ReplayBuffer buffer;
  std::vector<PgaAgent> agents;
  Td3 td3;
};

TEST(Td3, CriticFitsAKnownQAndIgnoresTruncatedRows) {
  const std::size_t n = 2;
  ToyCritic toy(n, 400, 1500);
  Td3& td3 = toy.td3;
  EXPECT_EQ(td3.critic_steps(), 1500u);
  // Fresh points: both heads within a small error of r (variance of r about 0.5).
  Rng rng(99);
  double sq1 = 0.0, sq2 = 0.0, var = 0.0;
  const int points = 500;
  std::vector<float> input(points * (1 + n)), q(points * 2);
  std::vector<double> r(points);
  for (int p = 0; p < points; ++p) {
    const float s = static_cast<float>(rng.uniform(-1.0, 1.0));
    input[p * (1 + n)] = s;
    for (std::size_t i = 0; i < n; ++i)
      input[p * (1 + n) + 1 + i] = static_cast<float>(rng.uniform(-1.0, 1.0));
    r[p] = toy_reward(s, input.data() + p * (1 + n) + 1, n);
  }
  td3.q_values(input.data(), points, q.data());
  double mean = 0.0;
  for (double v : r) mean += v / points;
  for (int p = 0; p < points; ++p) {
    sq1 += (q[2 * p] - r[p]) * (q[2 * p] - r[p]) / points;
    sq2 += (q[2 * p + 1] - r[p]) * (q[2 * p + 1] - r[p]) / points;
    var += (r[p] - mean) * (r[p] - mean) / points;
  }
  EXPECT_LT(sq1, 0.05 * var) << "Q1 mse " << sq1 << " vs variance " << var;
  EXPECT_LT(sq2, 0.05 * var) << "Q2 mse " << sq2 << " vs variance " << var;
}

TEST(Td3, PolicyGradientStepRaisesTheCriticsValueOfTheVariedAgentsOnly) {
  const std::size_t n = 2;
  ToyCritic toy(n, 0, 1000);
  const ReplayBuffer& buffer = toy.buffer;
  const std::vector<PgaAgent>& agents = toy.agents;
  Td3& td3 = toy.td3;
  const std::vector<Gene> parent = random_team(agents, 5);
  std::vector<std::size_t> all(buffer.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const double before = td3.mean_q1(buffer, all, parent.data());
  // 20 steps on minibatches of 64, agent 0 only.
  std::vector<std::size_t> batches;
  Rng rng(3);
  buffer.sample(rng, 20 * 64, &batches);
  std::vector<Gene> child(parent.size());
  td3.policy_gradient(buffer, batches, 64, 20, 1e-2, {1, 0}, parent.data(), child.data());
  const double after = td3.mean_q1(buffer, all, child.data());
  EXPECT_GT(after, before + 0.01) << before << " -> " << after;
  const std::size_t agent0 = agents[0].shape.parameter_count();
  EXPECT_NE(std::vector<Gene>(child.begin(), child.begin() + agent0),
            std::vector<Gene>(parent.begin(), parent.begin() + agent0));
  EXPECT_EQ(std::vector<Gene>(child.begin() + agent0, child.end()),
            std::vector<Gene>(parent.begin() + agent0, parent.end()));
  // The greedy actor was trained on the same critic: its value beats the random parent's.
  EXPECT_GT(td3.mean_q1(buffer, all, td3.actor().data()), before);
}

TEST(Td3, TrainingIsAFunctionOfItsStreamsAndSavesExactly) {
  const ReplayBuffer buffer = toy_buffer(1, 300, 0);
  const std::vector<PgaAgent> agents = agents_of(1, 4);
  Td3Config c = small_config();
  c.hidden = 8;
  Td3 a(agents, buffer.shape(), c), b(agents, buffer.shape(), c);
  const std::vector<Gene> team = random_team(agents, 2);
  a.initialise(team.data(), 11);
  b.initialise(team.data(), 11);
  a.train(buffer, 11, 1, 5);
  a.train(buffer, 11, 2, 5);
  b.train(buffer, 11, 1, 5);
  std::string bytes;
  b.save(&bytes);
  Td3 c2(agents, buffer.shape(), c);
  std::size_t pos = 0;
  c2.load(bytes, &pos);
  EXPECT_EQ(pos, bytes.size());
  c2.train(buffer, 11, 2, 5);  // resumed from the saved state
  EXPECT_TRUE(c2 == a);
  b.train(buffer, 11, 3, 5);  // another iteration's streams
  EXPECT_FALSE(b == a);
}

}  // namespace
}  // namespace mixme
