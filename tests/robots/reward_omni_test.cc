// Reward omni (QDax's NoForwardRewardWrapper): the v5 reward without its forward term, on the
// same trajectory, and a QD offset without the backward-speed allowance.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "../support/common_test_names.h"
#include "../support/input_error.h"
#include "mixme/core/error.h"
#include "mixme/core/rng.h"
#include "mixme/robots/ant_rules.h"
#include "mixme/robots/registry.h"
#include "mixme/robots/reward_kind.h"
#include "step_checks.h"

namespace mixme {
namespace {

TEST(RewardOmniTest, NamesParseAndUnknownOnesListTheChoices) {
  EXPECT_EQ(parse_reward_kind("forward"), default_reward_kind());
  EXPECT_STREQ(parse_reward_kind("omni")->name, "omni");
  EXPECT_TRUE(parse_reward_kind("forward")->pays_forward);
  EXPECT_FALSE(parse_reward_kind("omni")->pays_forward);
  EXPECT_THAT(error_of([&] { parse_reward_kind("fast"); }),
              AllOf(HasSubstr("reward 'fast'"), HasSubstr(join_choices(reward_kind_names()))));
}

TEST(RewardOmniTest, DropsTheForwardTermOnTheSameTrajectory) {
  for (const std::string& name : robot_names()) {
    RobotOptions omni_options;
    omni_options.reward = parse_reward_kind("omni");
    const auto forward = make_robot(name);
    const auto omni = make_robot(name, omni_options);
    ASSERT_EQ(forward->term_names().front(), "forward") << name;
    const testing::TwinStates twins = testing::reset_twins(*forward, *omni, 3);
    mjData* d1 = twins.a.get();
    mjData* d2 = twins.b.get();
    const std::size_t n = forward->term_names().size();
    std::vector<double> action(forward->num_actuators()), t1(n), t2(n);
    bool moved = false;
    for (int t = 0; t < 30; ++t) {
      for (std::size_t i = 0; i < action.size(); ++i) action[i] = 0.8 * std::sin(0.3 * t + i);
      const StepResult a = forward->step(d1, action.data(), t1.data());
      const StepResult b = omni->step(d2, action.data(), t2.data());
      ASSERT_EQ(d1->qpos[0], d2->qpos[0]) << name << " step " << t;  // same physics
      EXPECT_EQ(b.terminated, a.terminated) << name;
      EXPECT_EQ(t2[0], 0.0) << name;
      double rest = t2[1];
      for (std::size_t k = 2; k < n; ++k) rest += t2[k];
      EXPECT_EQ(b.reward, rest) << name;
      for (std::size_t k = 1; k < n; ++k) EXPECT_EQ(t2[k], t1[k]) << name;
      EXPECT_NEAR(a.reward - t1[0], b.reward, 1e-12) << name;
      moved |= t1[0] != 0.0;
      if (a.terminated) break;
    }
    EXPECT_TRUE(moved) << name;
  }
}

TEST(RewardOmniTest, MinRewardHasNoBackwardSpeedAllowance) {
  RobotOptions omni_options;
  omni_options.reward = parse_reward_kind("omni");
  const auto ant = make_robot("ant", omni_options);
  // healthy >= 0, control <= 0.5 x 8, contact <= 5e-4 x 6 x (nbody - 1): 4.039.
  EXPECT_EQ(ant->min_reward_per_step(), ant_v5::min_reward_per_step(ant->model(), 0.0));
  EXPECT_NEAR(ant->min_reward_per_step(), -(4.0 + 5e-4 * 6 * 13), 1e-12);
  EXPECT_EQ(make_robot("ant")->min_reward_per_step(),
            ant_v5::min_reward_per_step(ant->model(), 2.0));  // forward: unchanged
  // Humanoid omni: control 0.1 x 17 x 1^2 + contact cap 10.
  EXPECT_NEAR(make_robot("humanoid", omni_options)->min_reward_per_step(), -11.7, 1e-9);
  for (const std::string& name : robot_names()) {
    EXPECT_GT(make_robot(name, omni_options)->min_reward_per_step(),
              make_robot(name)->min_reward_per_step())
        << name;
  }
}

}  // namespace
}  // namespace mixme
