// simple_spread's transitions for the gradient methods (particle_transition_layout): the row
// layout, rows against the world replayed by hand, and recording changing no result.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "mixme/core/rng.h"
#include "mixme/particles/particle_task.h"
#include "small_spread_options.h"

namespace mixme {
namespace {

ParticleTaskOptions options(std::size_t n, bool single = false) {
  ParticleTaskOptions o = test_support::small_spread_options(n, SpreadActions::kContinuous, 2);
  o.single_agent = single;
  return o;
}

TEST(ParticleTransitions, LayoutOfAgentsAndOfTheSingleAgentBaseline) {
  const TransitionLayout multi = particle_transition_layout(options(3));
  EXPECT_EQ(multi.shape.state, 18u);       // positions, velocities, landmarks: 3 x 2 each
  EXPECT_EQ(multi.shape.obs, 3u * 18u);    // 18 observations per agent
  EXPECT_EQ(multi.shape.action, 3u * 5u);  // 5 outputs per agent
  ASSERT_EQ(multi.agents.size(), 3u);
  EXPECT_EQ(multi.agents[2].obs_offset, 36u);
  EXPECT_EQ(multi.agents[2].obs_size, 18u);
  EXPECT_EQ(multi.agents[2].actions, (std::vector<std::size_t>{10, 11, 12, 13, 14}));

  const TransitionLayout single = particle_transition_layout(options(3, true));
  EXPECT_EQ(single.shape, multi.shape);
  ASSERT_EQ(single.agents.size(), 1u);
  EXPECT_EQ(single.agents[0].obs_size, 54u);
  EXPECT_EQ(single.agents[0].actions.size(), 15u);

  ParticleTaskOptions discrete = options(3);
  discrete.actions = SpreadActions::kDiscrete;
  EXPECT_TRUE(particle_transition_layout(discrete).empty());  // an argmax has no gradient
  EXPECT_TRUE(ParticleTask(discrete).transition_layout().empty());
  EXPECT_EQ(ParticleTask(options(3)).transition_layout().shape, multi.shape);
}

TEST(ParticleTransitions, RecordingChangesNoResult) {
  for (bool single : {false, true}) {
    ParticleTask task(options(4, single));
    TeamBatch teams(task.spec().layout, 5);
    task.initialise(&teams, 3);
    Evaluations plain, recorded;
    recorded.record_transitions = true;
    task.evaluator().evaluate(teams, {7, 2, 40}, &plain);
    task.evaluator().evaluate(teams, {7, 2, 40}, &recorded);
    EXPECT_EQ(0, std::memcmp(plain.fitness.data(), recorded.fitness.data(), 5 * sizeof(double)));
    EXPECT_EQ(plain.descriptors, recorded.descriptors);
    EXPECT_TRUE(plain.transitions.empty());
    ASSERT_EQ(recorded.transitions.size(), 5u);
    for (const Transitions& t : recorded.transitions) EXPECT_EQ(t.size(), 25u);
  }
}

// Every row of one episode against the same episode stepped by hand.
TEST(ParticleTransitions, RowsAreTheStatesActionsAndRewardsOfTheEpisode) {
  const ParticleTaskOptions o = options(3);
  ParticleTask task(o);
  TeamBatch teams(task.spec().layout, 1);
  task.initialise(&teams, 8);
  Evaluations ev;
  ev.record_transitions = true;
  task.evaluator().evaluate(teams, {5, 1, 2}, &ev);
  const Transitions& rec = ev.transitions[0];
  const TransitionShape sh = particle_transition_layout(o).shape;
  ASSERT_EQ(rec.shape, sh);
  ASSERT_EQ(rec.size(), 25u);

  SpreadEpisodeRunner runner(o);
  runner.set_team(teams.team(0));
  Rng rng = Rng::stream(5, Purpose::kEnvReset, 1, 2);
  SpreadWorld& w = runner.world();
  w.reset(rng);
  std::vector<double> a(15);
  std::vector<float> ob(18);
  double reward_sum = 0.0;
  for (std::size_t t = 0; t < 25; ++t) {
    const float* row = rec.rows.data() + t * sh.row();
    for (std::size_t k = 0; k < 6; ++k) {
      EXPECT_EQ(row[k], static_cast<float>(w.agent_pos()[k])) << t;
      EXPECT_EQ(row[6 + k], static_cast<float>(w.agent_vel()[k])) << t;
      EXPECT_EQ(row[12 + k], static_cast<float>(w.landmark_pos()[k])) << t;
    }
    for (std::size_t i = 0; i < 3; ++i) {
      w.observe(i, ob.data());
      for (std::size_t k = 0; k < 18; ++k) EXPECT_EQ(row[sh.obs_at() + 18 * i + k], ob[k]);
    }
    runner.act(a.data());
    for (std::size_t k = 0; k < 15; ++k) {
      const float tanh_space = row[sh.action_at() + k];
      EXPECT_GE(tanh_space, -1.0f);
      EXPECT_LE(tanh_space, 1.0f);
      EXPECT_NEAR(tanh_space, 2.0 * a[k] - 1.0, 1e-6);  // a = (tanh + 1) / 2
    }
    w.step_actions(SpreadActions::kContinuous, a.data());
    EXPECT_EQ(row[sh.reward_at()], static_cast<float>(w.rewards().team));
    reward_sum += w.rewards().team;
    // The next state is the next row's state (and the state after the step).
    EXPECT_EQ(row[sh.next_state_at()], static_cast<float>(w.agent_pos()[0]));
    if (t + 1 < 25) {
      const float* next = row + sh.row();
      EXPECT_EQ(0, std::memcmp(row + sh.next_state_at(), next, (sh.state + sh.obs) * 4)) << t;
    }
    EXPECT_EQ(row[sh.done_at()], 0.0f);  // simple_spread never terminates
    EXPECT_EQ(row[sh.truncated_at()], t == 24 ? 1.0f : 0.0f);
  }
  EXPECT_NEAR(ev.fitness[0], reward_sum, 1e-9);  // the floor does not bind in the box
}

}  // namespace
}  // namespace mixme
