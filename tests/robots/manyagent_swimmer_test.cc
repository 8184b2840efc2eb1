#include "mixme/robots/manyagent_swimmer.h"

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

using ::testing::Each;

std::unique_ptr<Robot> swimmer(const std::string& partition) {
  RobotOptions options;
  options.partition = partition;
  return make_manyagent_swimmer(options);
}

// A capsule of radius 0.1 and length 1 at density 1000.
constexpr double kLinkMass = 1000.0 * (M_PI * 0.01 * 1.0 + 4.0 / 3.0 * M_PI * 0.001);

class SwimmerSize : public ::testing::TestWithParam<int> {};

TEST_P(SwimmerSize, ModelMatchesTheFacts) {
  const int n = GetParam();
  const auto robot = swimmer(std::to_string(n) + "x1");
  const mjModel* m = robot->model();
  EXPECT_EQ(robot->name(), "manyagent_swimmer");
  EXPECT_EQ(m->nq, n + 3);  // slider1, slider2, rot, rot0..rot<n-1>
  EXPECT_EQ(m->nv, n + 3);
  EXPECT_EQ(m->nu, n);
  EXPECT_EQ(m->nbody, n + 2);  // world, torso, n links
  EXPECT_NEAR(mj_getTotalmass(m), (n + 1) * kLinkMass, 1e-6 * n * kLinkMass);
  EXPECT_EQ(m->opt.integrator, mjINT_RK4);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.01);
  EXPECT_DOUBLE_EQ(m->opt.viscosity, 0.1);
  EXPECT_DOUBLE_EQ(m->opt.density, 4000.0);
  EXPECT_EQ(robot->frame_skip(), 4);
  EXPECT_DOUBLE_EQ(robot->dt(), 0.04);
  for (int a = 0; a < n; ++a) {
    const std::string joint = "rot" + std::to_string(a);
    const int j = m->actuator_trnid[2 * a];
    EXPECT_STREQ(mj_id2name(m, mjOBJ_JOINT, j), joint.c_str());
    EXPECT_DOUBLE_EQ(m->actuator_gear[6 * a], 150.0);
    EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * a + 1], 1.0);
    EXPECT_NEAR(m->jnt_range[2 * j + 1], 100.0 * M_PI / 180.0, 1e-12);
    EXPECT_DOUBLE_EQ(m->dof_armature[m->jnt_dofadr[j]], 0.1);
    // MaMuJoCo alternates the inner links' axes: -z for mid<i> with even i >= 2.
    const bool inner_even = a >= 2 && a <= n - 2 && a % 2 == 0;
    EXPECT_DOUBLE_EQ(m->jnt_axis[3 * j + 2], inner_even ? -1.0 : 1.0) << joint;
  }
  EXPECT_EQ(m->ngeom, n + 2);  // floor, torso, links: no contacts (contype 0)
  for (int g = 0; g < m->ngeom; ++g) EXPECT_EQ(m->geom_contype[g], 0);
}

TEST_P(SwimmerSize, FullViewIsTheV5Observation) {
  const int n = GetParam();
  const auto robot = swimmer(std::to_string(n) + "x1");
  EXPECT_THAT(robot->term_names(), ElementsAre("forward", "control"));
  EXPECT_EQ(robot->full_view().obs_size(), 2 * n + 4);  // qpos[2:] + qvel
  EXPECT_EQ(robot->full_view().observation.front().index, 2);
  EXPECT_TRUE(robot->foot_bodies().empty());
  EXPECT_EQ(robot->event_names().size(), static_cast<std::size_t>(n));
}

INSTANTIATE_TEST_SUITE_P(Counts, SwimmerSize, ::testing::Values(2, 3, 8, 20));

TEST(ManyAgentSwimmer, PartitionNamesTheBody) {
  EXPECT_EQ(swimmer("")->num_actuators(), 20);  // default 10x2
  EXPECT_EQ(swimmer("")->joint_graph().default_partition, "10x2");
  const auto robot = swimmer("8x2");
  EXPECT_EQ(robot->num_actuators(), 16);
  EXPECT_THAT(robot->event_names(), ::testing::Contains("agent_7_bends_left"));
  EXPECT_EQ(robot->joint_graph().partitions.size(), 1u);
  const auto views = factorise(*robot, "8x2");
  ASSERT_EQ(views.size(), 8u);
  EXPECT_THAT(testing::act_sizes(views), Each(2));
  // Own joints (qpos, qvel), neighbours' qpos, no globals (MaMuJoCo).
  EXPECT_THAT(testing::obs_sizes(views), ElementsAre(5, 6, 6, 6, 6, 6, 6, 5));
  EXPECT_THAT(views[3].actuators, ElementsAre(6, 7));
  EXPECT_THAT(robot->leg_actuators(), ElementsAre(0, 1));  // the head agent's joints
  EXPECT_NEAR(robot->min_reward_per_step(), -(0.25 + 0.045 * 16 + 1e-4 * 16), 1e-12);
}

TEST(ManyAgentSwimmer, BadPartitionsNameTheRule) {
  for (const char* bad : {"foo", "8", "x2", "8x", "0x2", "1x1", "8x2x", "-2x2", "33x1", "2x17"}) {
    EXPECT_THAT(
        error_of([&] { swimmer(bad); }),
        AllOf(HasSubstr("partition for manyagent_swimmer must be AxS"),
              HasSubstr("e.g. 2x2, 4x2, 8x2, 16x1"), HasSubstr(std::string("'") + bad + "'")))
        << bad;
  }
}

TEST(ManyAgentSwimmer, ResetAddsUniformNoiseToPositionsAndVelocities) {
  const auto robot = swimmer("4x2");
  auto d = testing::reset_data(*robot, 2);
  double spread = 0.0;
  for (int i = 0; i < robot->model()->nq; ++i) {
    EXPECT_LE(std::abs(d->qpos[i]), 0.1);
    EXPECT_LE(std::abs(d->qvel[i]), 0.1);
    spread += std::abs(d->qpos[i]) + std::abs(d->qvel[i]);
  }
  EXPECT_GT(spread, 0.0);
}

TEST(ManyAgentSwimmer, RewardTermsAndBendEventsEqualARecomputation) {
  const auto robot = swimmer("4x2");
  const mjModel* m = robot->model();
  auto d = testing::reset_data(*robot, 3);
  std::vector<double> action(8), terms(2);
  unsigned seen = 0;
  for (int t = 0; t < 300; ++t) {
    for (int i = 0; i < 8; ++i) action[i] = 1.2 * std::sin(0.3 * t + (i < 4 ? 0.0 : 2.0) + i);
    const double x_before = d->qpos[0];
    const StepResult r = robot->step(d.get(), action.data(), terms.data());
    ASSERT_FALSE(r.diverged);
    EXPECT_FALSE(r.terminated);  // Swimmer never terminates
    double control = 0.0;
    for (double a : action) control += a * a;
    EXPECT_NEAR(terms[0], (d->qpos[0] - x_before) / 0.04, 1e-12);
    EXPECT_NEAR(terms[1], -1e-4 * control, 1e-15);
    unsigned expected = 0;
    for (int k = 0; k < 4; ++k) {
      double bend = 0.0;
      for (int i = 2 * k; i < 2 * k + 2; ++i) {
        const int j = mj_name2id(m, mjOBJ_JOINT, ("rot" + std::to_string(i)).c_str());
        bend += m->jnt_axis[3 * j + 2] * d->qpos[m->jnt_qposadr[j]];
      }
      if (bend > 0.0) expected |= 1u << k;
    }
    EXPECT_EQ(r.event_mask, expected) << "step " << t;
    seen |= r.event_mask;
  }
  EXPECT_EQ(seen, 0xfu);  // every section bent left at some point
}

// A straight swimmer with one section curled left, at rest: only that section's bit is set.
TEST(ManyAgentSwimmer, BendEventNamesTheCurledSection) {
  const auto robot = swimmer("4x2");
  const mjModel* m = robot->model();
  auto d = robot->make_data();
  const std::vector<double> zero(8, 0.0);
  std::vector<double> terms(2);
  for (int k = 0; k < 4; ++k) {
    mj_resetData(m, d.get());
    for (int i = 2 * k; i < 2 * k + 2; ++i) {
      const int j = mj_name2id(m, mjOBJ_JOINT, ("rot" + std::to_string(i)).c_str());
      d->qpos[m->jnt_qposadr[j]] = 0.5 * m->jnt_axis[3 * j + 2];  // left in the world frame
    }
    mj_forward(m, d.get());
    EXPECT_EQ(robot->step(d.get(), zero.data(), terms.data()).event_mask, 1u << k);
  }
}

// A travelling wave down the body swims: the torso moves, and reversing the wave reverses
// the direction.
TEST(ManyAgentSwimmer, TravellingWaveSwimsBothWays) {
  const auto robot = swimmer("4x1");
  const mjModel* m = robot->model();
  double displacement[2];
  for (int dir = 0; dir < 2; ++dir) {
    auto d = robot->make_data();
    mj_resetData(m, d.get());
    mj_forward(m, d.get());
    std::vector<double> action(4), terms(2);
    for (int t = 0; t < 300; ++t) {
      for (int i = 0; i < 4; ++i) {
        const int j = m->actuator_trnid[2 * i];
        const double phase = (dir == 0 ? -1.0 : 1.0) * 1.2 * i;
        action[i] = m->jnt_axis[3 * j + 2] * std::sin(2 * M_PI * 0.8 * t * robot->dt() + phase);
      }
      robot->step(d.get(), action.data(), terms.data());
    }
    displacement[dir] = d->qpos[0];
  }
  std::printf("swimmer 4x1 travelling waves: x displacement %.3f and %.3f m in 12 s\n",
              displacement[0], displacement[1]);
  EXPECT_GT(std::abs(displacement[0]), 0.1);
  EXPECT_LT(displacement[0] * displacement[1], 0.0);
}

}  // namespace
}  // namespace mixme
