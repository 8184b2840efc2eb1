// Counts heap allocations through operator new to check that the step loop allocates
// nothing: evaluating a batch costs the same allocations whatever the episode length.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "../support/allocation_counter.h"  // counts this program's operator new calls
#include "fixture_robot.h"
#include "mixme/policy/team_policy.h"
#include "mixme/robots/factorisation.h"
#include "mixme/rollout/rollout_evaluator.h"

namespace mixme {
namespace {

long allocations_of_one_batch(int episode_length, int threads) {
  auto robot = testing::make_fixture();  // never terminates: every episode runs to the end
  const auto views = agent_views(*robot, false, "");
  const std::vector<std::size_t> hidden = {16, 16};
  RolloutEvaluator evaluator(robot, views, RolloutOptions{episode_length, hidden, threads, 1});
  TeamBatch teams(team_policy_layout(views, hidden), 6);
  for (std::size_t b = 0; b < 6; ++b) {
    Rng rng = Rng::stream(1, Purpose::kInitialTeams, 0, b);
    for (std::size_t i = 0; i < views.size(); ++i) {
      lecun_uniform_init(agent_mlp_shape(views[i], hidden), rng, teams.agent(b, i));
    }
  }
  Evaluations out;
  evaluator.evaluate(teams, {1, 0, 0}, &out);  // warm-up: sizes every array
  const long before = test_support::allocations();
  evaluator.evaluate(teams, {1, 1, 0}, &out);
  EXPECT_EQ(out.env_steps, 6u * episode_length);
  return test_support::allocations() - before;
}

TEST(AllocationTest, StepLoopAllocatesNothing) {
  for (int threads : {1, 2}) {
    const long short_episodes = allocations_of_one_batch(5, threads);
    const long long_episodes = allocations_of_one_batch(400, threads);
    EXPECT_EQ(short_episodes, long_episodes) << threads << " threads";
  }
}

}  // namespace
}  // namespace mixme
