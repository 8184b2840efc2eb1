#include "mixme/robots/halfcheetah.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

#include "../support/common_test_names.h"
#include "backward_speed.h"
#include "mixme/robots/factorisation.h"
#include "step_checks.h"
#include "view_sizes.h"

namespace mixme {
namespace {

class HalfCheetahTest : public ::testing::Test {
 protected:
  std::unique_ptr<Robot> robot_ = make_halfcheetah({});
  const mjModel* m_ = robot_->model();
};

// Sizes, total mass and timing: model_facts_test.cc.
TEST_F(HalfCheetahTest, ModelMatchesTheReferenceActuators) {
  const char* actuators[] = {"bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"};
  const double gears[] = {120, 90, 60, 120, 60, 30};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(mj_name2id(m_, mjOBJ_ACTUATOR, actuators[i]), i);
    EXPECT_EQ(m_->actuator_gear[6 * i], gears[i]);
  }
}

TEST_F(HalfCheetahTest, FullViewIsTheV5Observation) {
  const AgentView& view = robot_->full_view();
  ASSERT_EQ(view.obs_size(), 17);
  EXPECT_EQ(view.act_size(), 6);
  EXPECT_FALSE(view.needs_contact_forces());
  auto d = testing::reset_data(*robot_, 3);
  std::vector<double> obs(17);
  gather_observation(d.get(), view, obs.data());
  for (int i = 0; i < 8; ++i) EXPECT_EQ(obs[i], d->qpos[i + 1]);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(obs[8 + i], d->qvel[i]);
  EXPECT_EQ(robot_->term_names(), (std::vector<std::string>{"forward", "control"}));
}

TEST_F(HalfCheetahTest, FactorisationGivesMaMuJoCoSizes) {
  const auto six = factorise(*robot_, "6x1");
  ASSERT_EQ(six.size(), 6u);
  const int sizes[] = {9, 9, 8, 9, 9, 8};
  for (int a = 0; a < 6; ++a) {
    EXPECT_EQ(six[a].obs_size(), sizes[a]) << "agent " << a;
    ASSERT_EQ(six[a].act_size(), 1);
    EXPECT_EQ(six[a].actuators[0], a);  // 6x1 order is the actuator order
  }
  EXPECT_EQ(robot_->joint_graph().default_partition, "6x1");
  const auto legs = factorise(*robot_, "2x3");
  ASSERT_EQ(legs.size(), 2u);
  EXPECT_THAT(testing::obs_sizes(legs), ElementsAre(12, 12));
  EXPECT_THAT(testing::act_sizes(legs), ElementsAre(3, 3));
}

TEST_F(HalfCheetahTest, ResetAddsBoundedNoise) {
  auto d = robot_->make_data();
  Rng rng = Rng::stream(5, Purpose::kEnvReset, 1, 2);
  robot_->reset(d.get(), rng);
  double spread = 0.0;
  for (int i = 0; i < m_->nq; ++i) {
    EXPECT_LE(std::abs(d->qpos[i] - m_->qpos0[i]), 0.1);
    spread += std::abs(d->qpos[i] - m_->qpos0[i]);
  }
  EXPECT_GT(spread, 0.0);
  for (int i = 0; i < m_->nv; ++i) EXPECT_LT(std::abs(d->qvel[i]), 0.1 * 6);
  EXPECT_EQ(d->time, 0.0);
}

TEST_F(HalfCheetahTest, RewardTermsMatchARecomputationFromTheState) {
  auto d = testing::reset_data(*robot_, 1);
  std::vector<double> terms(2);
  double moved = 0.0;
  for (int t = 0; t < 40; ++t) {
    const auto action = testing::sine_actions(t, 6, 0.3, 1.1);
    const double x_before = d->qpos[0];
    const StepResult result = robot_->step(d.get(), action.data(), terms.data());
    double norm2 = 0.0;
    for (double a : action) norm2 += a * a;
    EXPECT_DOUBLE_EQ(terms[0], (d->qpos[0] - x_before) / 0.05);
    EXPECT_DOUBLE_EQ(terms[1], -0.1 * norm2);
    EXPECT_DOUBLE_EQ(result.reward, terms[0] + terms[1]);
    EXPECT_FALSE(result.terminated);
    moved += std::abs(terms[0]);
  }
  EXPECT_GT(moved, 0.0);
}

TEST_F(HalfCheetahTest, NeverTerminatesOnAFiniteState) {
  auto d = testing::reset_data(*robot_, 1);
  d->qpos[1] = 5.0;    // far above the floor
  d->qpos[2] = 3.14;   // upside down
  d->qvel[0] = -20.0;  // flying backwards
  mj_forward(m_, d.get());
  std::vector<double> terms(2), zero(6, 0.0);
  for (int t = 0; t < 20; ++t) {
    const StepResult result = robot_->step(d.get(), zero.data(), terms.data());
    EXPECT_FALSE(result.terminated);
    EXPECT_FALSE(result.diverged);
  }
}

TEST_F(HalfCheetahTest, ZeroActionSettlesOnBothFeet) {
  auto d = robot_->make_data();
  // 10 s; the events of the last step.
  const testing::ZeroActionRun run = testing::run_zero_action(*robot_, d.get(), 9, 200, 199);
  ASSERT_EQ(run.diverged_at, -1);
  ASSERT_EQ(run.first_termination, -1);
  EXPECT_EQ(run.late_events, 0b11u);  // bfoot and ffoot on the floor
  for (int i = 0; i < m_->nv; ++i) EXPECT_LT(std::abs(d->qvel[i]), 1e-2) << "dof " << i;
  EXPECT_LT(std::abs(d->qpos[2]), 0.5);  // upright
  EXPECT_LT(std::abs(run.last_terms[0]), 1e-2);
}

TEST_F(HalfCheetahTest, FeetLegAndOffset) {
  ASSERT_EQ(robot_->foot_bodies().size(), 2u);
  EXPECT_EQ(robot_->foot_bodies()[0], mj_name2id(m_, mjOBJ_BODY, "bfoot"));
  EXPECT_EQ(robot_->foot_bodies()[1], mj_name2id(m_, mjOBJ_BODY, "ffoot"));
  EXPECT_EQ(robot_->leg_actuators(), (std::vector<int>{3, 4, 5}));
  EXPECT_DOUBLE_EQ(robot_->min_reward_per_step(), -(10.0 + 0.6));  // backward speed + control
}

TEST_F(HalfCheetahTest, LegStrengthScalesTheFrontLegGears) {
  RobotOptions options;
  options.perturbation.leg_strength = 0.5;
  options.perturbation.gravity = 2.0;
  const auto weak = make_halfcheetah(options);
  for (int i = 0; i < 6; ++i) {
    const double expected = m_->actuator_gear[6 * i] * (i >= 3 ? 0.5 : 1.0);
    EXPECT_DOUBLE_EQ(weak->model()->actuator_gear[6 * i], expected);
  }
  EXPECT_DOUBLE_EQ(weak->model()->opt.gravity[2], 2.0 * m_->opt.gravity[2]);
}

// Long: MIXME_LONG_TESTS=1. The fastest backward gait the search finds stays well inside the
// bound min_reward_per_step allows for.
TEST_F(HalfCheetahTest, BackwardSpeedSearchStaysInsideTheOffsetBound) {
  if (!testing::long_tests_enabled()) GTEST_SKIP() << "MIXME_LONG_TESTS=1";
  testing::expect_periodic_search_inside_bound(
      *robot_, [](const mjData* d) { return d->qpos[0]; }, 10.0, "halfcheetah");
}

}  // namespace
}  // namespace mixme
