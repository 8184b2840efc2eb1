// The particle world's pieces one by one: constants, action forces, contact force, reset
// draws, observation layout, rewards.

#include "mixme/particles/spread_world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mixme/core/error.h"
#include "mixme/core/rng.h"

namespace mixme {
namespace {

TEST(SpreadWorld, ObservationHas18ValuesForThreeAgents) {
  EXPECT_EQ(spread_observation_size(3), 18u);
  EXPECT_EQ(spread_observation_size(2), 12u);
  EXPECT_EQ(spread_observation_size(48), 4u + 96u + 94u + 94u);
}

TEST(SpreadWorld, AgentsOutsideTwoToFortyEightAreRefused) {
  EXPECT_THROW(SpreadWorld(1, 0.5), InputError);
  EXPECT_THROW(SpreadWorld(49, 0.5), InputError);
  EXPECT_THROW(SpreadWorld(3, 1.5), InputError);
  EXPECT_NO_THROW(SpreadWorld(2, 0.0));
  EXPECT_NO_THROW(SpreadWorld(48, 1.0));
}

TEST(SpreadWorld, ContinuousActionIsTheReferenceDifferenceTimesFive) {
  const double a[5] = {0.9, 0.75, 0.25, 0.0, 1.0};
  double u[2];
  spread_action_force(SpreadActions::kContinuous, a, u);
  EXPECT_DOUBLE_EQ(u[0], (0.75 - 0.25) * 5.0);
  EXPECT_DOUBLE_EQ(u[1], (0.0 - 1.0) * 5.0);
  const double out_of_box[5] = {0.0, 1.5, -0.5, 2.0, 0.5};  // clipped to [0, 1] first
  spread_action_force(SpreadActions::kContinuous, out_of_box, u);
  EXPECT_DOUBLE_EQ(u[0], 5.0);
  EXPECT_DOUBLE_EQ(u[1], 2.5);
}

TEST(SpreadWorld, DiscreteActionIsTheArgmaxFirstOnTies) {
  const double scores[5] = {0.1, 0.3, 0.3, -2.0, 0.2};
  EXPECT_EQ(spread_argmax(scores), 1);
  double u[2];
  spread_action_force(SpreadActions::kDiscrete, scores, u);
  EXPECT_EQ(u[0], -5.0);
  EXPECT_EQ(u[1], 0.0);
  const double expected[5][2] = {{0, 0}, {-5, 0}, {5, 0}, {0, -5}, {0, 5}};
  for (int k = 0; k < 5; ++k) {
    spread_discrete_force(k, u);
    EXPECT_EQ(u[0], expected[k][0]) << k;
    EXPECT_EQ(u[1], expected[k][1]) << k;
  }
}

TEST(SpreadWorld, LogaddexpMatchesItsDefinition) {
  for (double x : {-800.0, -30.0, -1.0, -1e-6, 0.0, 1e-6, 1.0, 30.0, 700.0}) {
    const double direct = x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x));
    EXPECT_NEAR(logaddexp0(x), direct, 1e-15 * std::fmax(1.0, std::fabs(x))) << x;
  }
  EXPECT_EQ(logaddexp0(0.0), std::log(2.0));
}

TEST(SpreadWorld, ContactForceOfTwoOverlappingAgents) {
  SpreadWorld world(2, 0.5);
  const double pos[4] = {0.0, 0.0, 0.2, 0.0};  // 0.1 inside each other
  const double zero[4] = {0, 0, 0, 0};
  const double lm[4] = {5.0, 5.0, -5.0, -5.0};
  world.set_state(pos, zero, lm);
  world.compute_rewards();  // of the initial state: they collide
  EXPECT_EQ(world.rewards().colliding_pairs, 1u);
  EXPECT_EQ(world.rewards().local[0], -1.0);
  EXPECT_EQ(world.rewards().local[1], -1.0);
  const double no_force[4] = {0, 0, 0, 0};
  world.step(no_force);
  const double pen = 1e-3 * std::log1p(std::exp(-(0.2 - 0.3) / 1e-3));  // ~0.1
  const double f = 100.0 * pen;  // along -x on agent 0, +x on agent 1
  EXPECT_NEAR(world.agent_vel()[0], -f * 0.1, 1e-12);
  EXPECT_NEAR(world.agent_vel()[2], f * 0.1, 1e-12);
  EXPECT_NEAR(world.agent_pos()[0], -f * 0.1 * 0.1, 1e-12);
  EXPECT_EQ(world.agent_vel()[1], 0.0);
  EXPECT_EQ(world.rewards().colliding_pairs, 0u);  // one step pushes them 0.4 apart
}

TEST(SpreadWorld, FarAgentsFeelNoContactAtAll) {
  SpreadWorld world(2, 0.5);
  const double pos[4] = {0.0, 0.0, 1.06, 0.0};  // beyond the cutoff: exactly zero force
  const double vel[4] = {0.1, -0.2, 0.3, 0.4};
  const double lm[4] = {0, 0, 0, 0};
  world.set_state(pos, vel, lm);
  const double u[4] = {1.0, 2.0, -1.0, 0.5};
  world.step(u);
  const double want_v0 = 0.1 * 0.75 + 1.0 * 0.1;
  EXPECT_EQ(world.agent_vel()[0], want_v0);
  EXPECT_EQ(world.agent_pos()[0], 0.0 + want_v0 * 0.1);
  // Past the cutoff the reference's own formula gives exactly zero too.
  EXPECT_EQ(100.0 * 1e-3 * logaddexp0(-(1.06 - 0.3) / 1e-3), 0.0);
}

TEST(SpreadWorld, ResetDrawsAgentsThenLandmarksUniformInTheBox) {
  SpreadWorld world(4, 0.5);
  Rng rng = Rng::stream(7, Purpose::kEnvReset, 3, 11);
  world.reset(rng);
  Rng again = Rng::stream(7, Purpose::kEnvReset, 3, 11);
  for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(world.agent_pos()[k], again.uniform(-1.0, 1.0));
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_EQ(world.landmark_pos()[k], again.uniform(-1.0, 1.0));
  }
  for (double v : world.agent_vel()) EXPECT_EQ(v, 0.0);
  for (double p : world.agent_pos()) EXPECT_TRUE(p >= -1.0 && p < 1.0);
}

TEST(SpreadWorld, ObservationLayoutIsTheReferences) {
  SpreadWorld world(3, 0.5);
  const double pos[6] = {0.1, 0.2, -0.3, 0.4, 0.5, -0.6};
  const double vel[6] = {1, 2, 3, 4, 5, 6};
  const double lm[6] = {0.9, 0.8, 0.7, 0.6, 0.5, 0.4};
  world.set_state(pos, vel, lm);
  std::vector<double> o(18);
  world.observe(1, o.data());
  const std::vector<double> want = {3,         4,         -0.3,      0.4,  // own vel, pos
                                    0.9 + 0.3, 0.8 - 0.4, 0.7 + 0.3, 0.6 - 0.4,
                                    0.5 + 0.3, 0.4 - 0.4,                         // landmarks - own
                                    0.1 + 0.3, 0.2 - 0.4, 0.5 + 0.3, -0.6 - 0.4,  // others
                                    0,         0,         0,         0};          // their comm
  for (std::size_t k = 0; k < 18; ++k) EXPECT_DOUBLE_EQ(o[k], want[k]) << k;
}

TEST(SpreadWorld, RewardsCombineGlobalAndLocalByTheLocalRatio) {
  SpreadWorld world(3, 0.25);
  const double pos[6] = {0.0, 0.0, 0.1, 0.0, 2.0, 2.0};  // agents 0, 1 collide
  const double zero[6] = {0, 0, 0, 0, 0, 0};
  const double lm[6] = {0.0, 1.0, 2.0, 2.0, 3.0, 2.0};
  world.set_state(pos, zero, lm);
  world.compute_rewards();
  const SpreadRewards& r = world.rewards();
  EXPECT_DOUBLE_EQ(r.global, -(1.0 + 0.0 + 1.0));
  EXPECT_EQ(r.local[0], -1.0);
  EXPECT_EQ(r.local[1], -1.0);
  EXPECT_EQ(r.local[2], 0.0);
  EXPECT_DOUBLE_EQ(r.agent[0], -2.0 * 0.75 + -1.0 * 0.25);
  EXPECT_DOUBLE_EQ(r.agent[2], -2.0 * 0.75);
  EXPECT_DOUBLE_EQ(r.team, r.agent[0] + r.agent[1] + r.agent[2]);
  EXPECT_EQ(r.colliding_pairs, 1u);
}

}  // namespace
}  // namespace mixme
