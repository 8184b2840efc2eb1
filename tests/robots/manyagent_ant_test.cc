#include "mixme/robots/manyagent_ant.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "../support/common_test_names.h"
#include "mixme/core/error.h"
#include "mixme/robots/factorisation.h"
#include "step_checks.h"
#include "view_sizes.h"

namespace mixme {
namespace {

std::unique_ptr<Robot> ant(const std::string& partition, bool contact_forces = false) {
  RobotOptions options;
  options.partition = partition;
  options.contact_forces = contact_forces;
  return make_manyagent_ant(options);
}

class AntSize : public ::testing::TestWithParam<int> {};

TEST_P(AntSize, ModelMatchesTheFacts) {
  const int n = GetParam();
  const auto robot = ant(std::to_string(n) + "x1");
  const mjModel* m = robot->model();
  EXPECT_EQ(robot->name(), "manyagent_ant");
  EXPECT_EQ(m->nq, 7 + 4 * n);  // free root + 4 hinges per segment
  EXPECT_EQ(m->nv, 6 + 4 * n);
  EXPECT_EQ(m->nu, 4 * n);
  EXPECT_EQ(m->nbody, 1 + 7 * n);  // torso + 2 x (leg, thigh, foot) per segment
  EXPECT_EQ(mj_name2id(m, mjOBJ_BODY, "torso_0"), 1);
  EXPECT_EQ(m->opt.integrator, mjINT_RK4);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.01);
  EXPECT_EQ(robot->frame_skip(), 5);
  EXPECT_DOUBLE_EQ(m->qpos0[2], 0.75);
  const char* joints[] = {"hip1_", "ankle1_", "hip2_", "ankle2_"};
  for (int a = 0; a < m->nu; ++a) {
    const std::string joint = joints[a % 4] + std::to_string(a / 4);
    const int j = m->actuator_trnid[2 * a];
    EXPECT_STREQ(mj_id2name(m, mjOBJ_JOINT, j), joint.c_str());
    EXPECT_DOUBLE_EQ(m->actuator_gear[6 * a], 150.0);
    EXPECT_DOUBLE_EQ(m->dof_armature[m->jnt_dofadr[j]], 1.0);
    EXPECT_DOUBLE_EQ(m->dof_damping[m->jnt_dofadr[j]], 1.0);
    // Hips -30..30 deg; ankles 30..70 on segment 0, -70..-30 behind it.
    const double lo = a % 2 == 0 ? -30 : (a < 4 ? 30 : -70);
    EXPECT_NEAR(m->jnt_range[2 * j] * 180.0 / M_PI, lo, 1e-9) << joint;
  }
  EXPECT_EQ(robot->foot_bodies().size(), static_cast<std::size_t>(2 * n));
  EXPECT_EQ(robot->event_names().back(), "foot2_" + std::to_string(n - 1));
  // Leg dysfunction: both legs of the last segment.
  EXPECT_EQ(robot->leg_actuators(), (std::vector<int>{4 * n - 4, 4 * n - 3, 4 * n - 2, 4 * n - 1}));
  EXPECT_NEAR(robot->min_reward_per_step(), -(2.5 + 0.5 * 4 * n + 5e-4 * 6 * 7 * n), 1e-12);
  EXPECT_EQ(robot->joint_graph().hyperedges.size(), static_cast<std::size_t>(4 * n - 1));
  EXPECT_EQ(robot->full_view().obs_size(), 11 + 8 * n);  // qpos[2:] + qvel
  EXPECT_EQ(ant(std::to_string(n) + "x1", true)->full_view().obs_size(), 11 + 8 * n + 42 * n);
}

INSTANTIATE_TEST_SUITE_P(Counts, AntSize, ::testing::Values(2, 3, 6, 16));

TEST(ManyAgentAnt, PartitionNamesTheBodyAndTheAgents) {
  EXPECT_EQ(ant("")->num_actuators(), 24);  // default 2x3
  const auto robot = ant("2x3");
  const auto views = factorise(*robot, "2x3");
  ASSERT_EQ(views.size(), 2u);
  // 12 own joints (qpos, qvel), the two hips of the neighbouring segment, 11 torso globals.
  EXPECT_EQ(views[0].obs_size(), 24 + 2 + 11);
  EXPECT_EQ(views[1].obs_size(), 24 + 2 + 11);
  EXPECT_EQ(views[1].actuators.front(), 12);
  const auto four = factorise(*ant("4x1"), "4x1");
  EXPECT_THAT(testing::obs_sizes(four), ElementsAre(21, 23, 23, 21));
}

TEST(ManyAgentAnt, BadPartitionsNameTheRule) {
  for (const char* bad : {"ant", "1x1", "17x1", "4x5", "0x3"}) {
    EXPECT_THAT(error_of([&] { ant(bad); }),
                AllOf(HasSubstr("partition for manyagent_ant must be AxS"), HasSubstr("A*S <= 16")))
        << bad;
  }
}

TEST(ManyAgentAnt, RewardTermsEqualARecomputationFromTheState) {
  const auto robot = ant("2x1");
  const mjModel* m = robot->model();
  auto d = testing::reset_data(*robot, 3);
  std::vector<double> action(8), terms(4);
  int steps = 0;
  for (; steps < 200; ++steps) {
    for (int i = 0; i < 8; ++i) action[i] = 1.2 * std::sin(0.37 * steps + 1.3 * i);
    const double x_before = d->xpos[3];
    const StepResult r = robot->step(d.get(), action.data(), terms.data());
    ASSERT_FALSE(r.diverged);
    double control = 0.0, contact = 0.0;
    for (double a : action) control += a * a;
    for (int i = 0; i < 6 * m->nbody; ++i) {
      const double f = std::clamp(d->cfrc_ext[i], -1.0, 1.0);
      contact += f * f;
    }
    const bool healthy = d->qpos[2] >= 0.2 && d->qpos[2] <= 1.0;
    EXPECT_NEAR(terms[0], (d->xpos[3] - x_before) / 0.05, 1e-12);
    EXPECT_EQ(terms[1], healthy ? 1.0 : 0.0);
    EXPECT_NEAR(terms[2], -0.5 * control, 1e-12);
    EXPECT_NEAR(terms[3], -5e-4 * contact, 1e-12);
    EXPECT_EQ(r.terminated, !healthy);
    if (r.terminated) break;
  }
  EXPECT_GT(steps, 10);
}

TEST(ManyAgentAnt, TerminatesOutsideTheHealthyHeights) {
  const auto robot = ant("2x1");
  auto d = robot->make_data();
  const std::vector<double> zero(8, 0.0);
  std::vector<double> terms(4);
  for (const auto& [z, healthy] : std::vector<std::pair<double, bool>>{{1.5, false}, {0.9, true}}) {
    mj_resetData(robot->model(), d.get());
    d->qpos[2] = z;
    mj_forward(robot->model(), d.get());
    const StepResult r = robot->step(d.get(), zero.data(), terms.data());
    EXPECT_EQ(r.terminated, !healthy) << z;
    EXPECT_EQ(terms[1], healthy ? 1.0 : 0.0) << z;
  }
}

// Unactuated, the chain drops from 0.75 m onto its legs and comes to rest, healthy, with
// feet on the floor.
TEST(ManyAgentAnt, ZeroActionLandsOnItsFeet) {
  const auto robot = ant("2x3");
  auto d = robot->make_data();
  const testing::ZeroActionRun run = testing::run_zero_action(*robot, d.get(), 5, 300, 250);
  ASSERT_EQ(run.diverged_at, -1);
  ASSERT_EQ(run.first_termination, -1);
  std::printf("manyagent_ant 2x3 at rest: torso_0 z %.3f, feet mask %#x\n", d->qpos[2],
              run.late_events);
  EXPECT_NE(run.late_events, 0u);
  for (int i = 0; i < robot->model()->nv; ++i) EXPECT_LT(std::abs(d->qvel[i]), 0.05) << i;
}

}  // namespace
}  // namespace mixme
