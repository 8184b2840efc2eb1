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

// The reference's step, pair by pair with no shortcut (PettingZoo's apply_environment_force
// and integrate_state, as SpreadWorld::step documents them), for the bit-for-bit check below.
void reference_step(std::size_t n, std::vector<double>& pos, std::vector<double>& vel,
                    const std::vector<double>& u) {
  std::vector<double> force = u;
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      const double dx = pos[2 * a] - pos[2 * b], dy = pos[2 * a + 1] - pos[2 * b + 1];
      const double dist = std::sqrt(dx * dx + dy * dy);
      const double penetration = logaddexp0(-(dist - 0.3) / 1e-3) * 1e-3;
      const double fx = 100.0 * dx / dist * penetration, fy = 100.0 * dy / dist * penetration;
      force[2 * a] = fx + force[2 * a];
      force[2 * a + 1] = fy + force[2 * a + 1];
      force[2 * b] = -fx + force[2 * b];
      force[2 * b + 1] = -fy + force[2 * b + 1];
    }
  }
  for (std::size_t i = 0; i < 2 * n; ++i) {
    vel[i] = vel[i] * (1.0 - 0.25);
    vel[i] += (force[i] / 1.0) * 0.1;
    pos[i] += vel[i] * 0.1;
  }
}

TEST(SpreadWorld, SkippedContactsChangeNoBit) {
  // The step skips pairs whose contact force provably rounds away (spread_world.cc,
  // contact_is_negligible). Against the reference with every pair computed: crowded and
  // sparse worlds, forces of every size, exact zeros (a clipped continuous action, a
  // discrete one), 24-step episodes; the states must agree to the last bit.
  Rng rng = Rng::stream(11, Purpose::kTask, 0);
  std::size_t skipped_somewhere = 0;
  for (std::size_t n : {2u, 3u, 6u, 24u, 48u}) {
    for (int episode = 0; episode < 40; ++episode) {
      SpreadWorld world(n, 0.5);
      const double box = episode % 4 == 0 ? 0.3 : 1.0;  // a quarter of them crowded
      std::vector<double> pos(2 * n), vel(2 * n), lm(2 * n);
      for (double& p : pos) p = rng.uniform(-box, box);
      for (double& v : vel) v = rng.uniform(-0.1, 0.1);
      for (double& l : lm) l = rng.uniform(-1.0, 1.0);
      world.set_state(pos.data(), vel.data(), lm.data());
      for (int t = 0; t < 24; ++t) {
        std::vector<double> u(2 * n);
        for (double& f : u) {
          const double r = rng.uniform(0.0, 1.0);
          const double scale = std::ldexp(1.0, static_cast<int>(rng.uniform(-70.0, 12.0)));
          f = r < 0.2 ? 0.0 : (r < 0.6 ? 5.0 * (r - 0.6) : scale * (r - 0.8));
        }
        for (std::size_t a = 0; a + 1 < n; ++a) {
          const double dx = pos[2 * a] - pos[2 * a + 2], dy = pos[2 * a + 1] - pos[2 * a + 3];
          if (dx * dx + dy * dy > 0.35 * 0.35 && u[2 * a] != 0.0) ++skipped_somewhere;
        }
        world.step(u.data());
        reference_step(n, pos, vel, u);
        for (std::size_t i = 0; i < 2 * n; ++i) {
          ASSERT_EQ(world.agent_pos()[i], pos[i]) << "n " << n << " episode " << episode;
          ASSERT_EQ(world.agent_vel()[i], vel[i]) << "n " << n << " episode " << episode;
        }
      }
    }
  }
  EXPECT_GT(skipped_somewhere, 1000u);  // the shortcut's region was visited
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
