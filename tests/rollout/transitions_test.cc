// Transition recording for the gradient methods (Evaluations::record_transitions): off by
// default, the same evaluations either way, rows that chain within an episode, done only on a
// terminal step, truncation only at the length limit, and the same rows for any thread count.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "mixme/core/rng.h"
#include "mixme/policy/mlp_shape.h"
#include "mixme/policy/team_policy.h"
#include "mixme/robots/factorisation.h"
#include "mixme/robots/registry.h"
#include "mixme/rollout/rollout_evaluator.h"

namespace mixme {
namespace {

const std::vector<std::size_t> kHidden = {8};

TeamBatch teams_for(const std::vector<AgentView>& views, std::size_t size) {
  TeamBatch teams(team_policy_layout(views, kHidden), size);
  for (std::size_t b = 0; b < size; ++b) {
    Rng rng = Rng::stream(3, Purpose::kInitialTeams, 0, b);
    for (std::size_t i = 0; i < views.size(); ++i) {
      lecun_uniform_init(agent_mlp_shape(views[i], kHidden), rng, teams.agent(b, i));
    }
  }
  return teams;
}

RolloutOptions options(int threads, int length) {
  return {.episode_length = length, .hidden = kHidden, .threads = threads};
}

TEST(Transitions, RecordedOnlyWhenAskedAndEvaluationsUnchanged) {
  std::shared_ptr<const Robot> robot = make_robot("hopper");
  const auto views = agent_views(*robot, false, "");
  const TeamBatch teams = teams_for(views, 6);
  RolloutEvaluator eval(robot, views, options(2, 60));
  Evaluations plain, recorded;
  eval.evaluate(teams, {1, 2, 0}, &plain);
  EXPECT_TRUE(plain.transitions.empty());
  recorded.record_transitions = true;
  eval.evaluate(teams, {1, 2, 0}, &recorded);
  EXPECT_EQ(plain.fitness, recorded.fitness);
  EXPECT_EQ(plain.descriptors, recorded.descriptors);
  EXPECT_EQ(plain.length, recorded.length);
  ASSERT_EQ(recorded.transitions.size(), teams.size());
  std::uint64_t rows = 0;
  for (const Transitions& t : recorded.transitions) rows += t.size();
  EXPECT_EQ(rows, recorded.env_steps);  // no diverged step: one row per control step
}

TEST(Transitions, RowsChainWithinAnEpisodeAndFlagTheirEnd) {
  std::shared_ptr<const Robot> robot = make_robot("hopper");
  const auto views = agent_views(*robot, false, "");
  const TeamBatch teams = teams_for(views, 8);
  const int length = 80;
  RolloutEvaluator eval(robot, views, options(1, length));
  Evaluations out;
  out.record_transitions = true;
  eval.evaluate(teams, {1, 2, 0}, &out);
  int terminated = 0, truncated = 0;
  for (std::size_t b = 0; b < teams.size(); ++b) {
    const Transitions& t = out.transitions[b];
    const TransitionShape& sh = t.shape;
    EXPECT_EQ(sh.state, robot->full_view().observation.size());
    EXPECT_EQ(sh.action, static_cast<std::size_t>(robot->num_actuators()));
    ASSERT_EQ(t.size(), static_cast<std::size_t>(out.length[b]));
    for (std::size_t r = 0; r < t.size(); ++r) {
      const float* row = t.rows.data() + r * sh.row();
      for (std::size_t a = 0; a < sh.action; ++a) {
        EXPECT_LE(std::abs(row[sh.action_at() + a]), 1.0f);
      }
      const bool last = r + 1 == t.size();
      EXPECT_EQ(row[sh.done_at()] != 0.0f, last && t.size() < static_cast<std::size_t>(length));
      EXPECT_EQ(row[sh.truncated_at()] != 0.0f,
                last && t.size() == static_cast<std::size_t>(length));
      if (!last) {  // the next row starts where this one ended
        const float* next = row + sh.row();
        EXPECT_TRUE(std::equal(row + sh.next_state_at(),
                               row + sh.next_state_at() + sh.state + sh.obs, next));
      }
    }
    const float* end = t.rows.data() + (t.size() - 1) * sh.row();
    terminated += end[sh.done_at()] != 0.0f;
    truncated += end[sh.truncated_at()] != 0.0f;
    // The rewards sum to the fitness (float rows, double sums).
    double sum = 0.0;
    for (std::size_t r = 0; r < t.size(); ++r) sum += t.rows[r * sh.row() + sh.reward_at()];
    EXPECT_NEAR(sum, out.fitness[b], 1e-3 * (1.0 + std::abs(out.fitness[b])));
  }
  EXPECT_EQ(terminated + truncated, static_cast<int>(teams.size()));
}

TEST(Transitions, SameRowsForAnyThreadCount) {
  std::shared_ptr<const Robot> robot = make_robot("walker2d");
  const auto views = agent_views(*robot, false, "");
  const TeamBatch teams = teams_for(views, 7);
  Evaluations one, three;
  one.record_transitions = three.record_transitions = true;
  RolloutEvaluator(robot, views, options(1, 40)).evaluate(teams, {4, 1, 0}, &one);
  RolloutEvaluator(robot, views, options(3, 40)).evaluate(teams, {4, 1, 0}, &three);
  for (std::size_t b = 0; b < teams.size(); ++b) {
    EXPECT_EQ(one.transitions[b].rows, three.transitions[b].rows) << "team " << b;
  }
}

}  // namespace
}  // namespace mixme
