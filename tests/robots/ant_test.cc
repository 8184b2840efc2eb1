#include "mixme/robots/ant.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "../support/common_test_names.h"
#include "mixme/robots/factorisation.h"
#include "step_checks.h"

namespace mixme {
namespace {

constexpr int kTorso = 1;

// The fixed action sequence of this test: step t, actuator i (testing::sine_action).
double scripted_action(int t, int i) { return testing::sine_action(t, i, 0.37, 1.3); }

// Sizes, total mass and timing: model_facts_test.cc.
TEST(Ant, ModelMatchesTheFacts) {
  const auto robot = make_ant({});
  const mjModel* m = robot->model();
  const char* actuators[] = {"hip_4", "ankle_4", "hip_1", "ankle_1",
                             "hip_2", "ankle_2", "hip_3", "ankle_3"};
  for (int a = 0; a < 8; ++a) {
    EXPECT_STREQ(mj_id2name(m, mjOBJ_ACTUATOR, a), actuators[a]);
    EXPECT_DOUBLE_EQ(m->actuator_gear[6 * a], 150.0);
    // Each motor drives the joint of the same name.
    EXPECT_STREQ(mj_id2name(m, mjOBJ_JOINT, m->actuator_trnid[2 * a]), actuators[a]);
  }
  EXPECT_EQ(m->geom_bodyid[0], 0);  // the floor (geom 0) belongs to the world
}

TEST(Ant, ViewsTermsFeetAndLeg) {
  const auto robot = make_ant({});
  EXPECT_THAT(robot->term_names(), ElementsAre("forward", "healthy", "control", "contact"));
  EXPECT_EQ(robot->full_view().obs_size(), 27);
  EXPECT_THAT(robot->full_view().actuators, ElementsAre(0, 1, 2, 3, 4, 5, 6, 7));
  EXPECT_FALSE(robot->full_view().needs_contact_forces());

  RobotOptions with_forces;
  with_forces.contact_forces = true;
  EXPECT_EQ(make_ant(with_forces)->full_view().obs_size(), 105);

  const mjModel* m = robot->model();
  std::vector<std::string> feet;
  for (int b : robot->foot_bodies()) feet.push_back(mj_id2name(m, mjOBJ_BODY, b));
  EXPECT_THAT(feet,
              ElementsAre("front_left_foot", "front_right_foot", "back_foot", "right_back_foot"));
  EXPECT_THAT(robot->leg_actuators(), ElementsAre(0, 1));  // hip_4, ankle_4
  // Offset: backward-speed bound + largest control cost (+ contact cost).
  EXPECT_NEAR(robot->min_reward_per_step(), -(2.0 + 0.5 * 8 + 5e-4 * 78), 1e-12);
}

TEST(Ant, FactorisedViewsHaveMaMuJoCoSizes) {
  const auto robot = make_ant({});
  EXPECT_EQ(robot->joint_graph().default_partition, "4x2");
  const auto legs = factorise(*robot, "4x2");
  ASSERT_EQ(legs.size(), 4u);
  for (const AgentView& v : legs) {
    EXPECT_EQ(v.obs_size(), 18);
    EXPECT_EQ(v.act_size(), 2);
  }
  EXPECT_THAT(legs[0].actuators, ElementsAre(2, 3));  // hip_1, ankle_1
  EXPECT_THAT(legs[3].actuators, ElementsAre(0, 1));  // hip_4, ankle_4
  const auto front_back = factorise(*robot, "2x4");
  ASSERT_EQ(front_back.size(), 2u);
  EXPECT_THAT(front_back[0].actuators, ElementsAre(2, 3, 4, 5));
  EXPECT_THAT(front_back[1].actuators, ElementsAre(6, 7, 0, 1));
  const auto diagonal = factorise(*robot, "2x4d");
  ASSERT_EQ(diagonal.size(), 2u);
  EXPECT_THAT(diagonal[0].actuators, ElementsAre(2, 3, 6, 7));
  EXPECT_THAT(diagonal[1].actuators, ElementsAre(4, 5, 0, 1));
  // Own 2 joints (qpos, qvel), the other 3 hips (qpos), then 11 globals; 4 own joints + 2 hips.
  EXPECT_EQ(front_back[0].obs_size(), 8 + 2 + 11);
  EXPECT_EQ(diagonal[1].obs_size(), 8 + 2 + 11);
}

TEST(Ant, ResetStartsNearTheStandingPose) {
  const auto robot = make_ant({});
  auto d = testing::reset_data(*robot, 3);
  const double pose[15] = {0, 0, 0.55, 1, 0, 0, 0, 0, 1, 0, -1, 0, -1, 0, 1};
  for (int i = 0; i < 15; ++i) EXPECT_NEAR(d->qpos[i], pose[i], 0.1) << "qpos " << i;
  double sum_sq = 0.0;
  for (int i = 0; i < 14; ++i) sum_sq += d->qvel[i] * d->qvel[i];
  EXPECT_GT(sum_sq, 0.0);
  EXPECT_LT(std::sqrt(sum_sq / 14), 0.5);  // 0.1 N(0, 1): a 5-sigma RMS bound
  EXPECT_DOUBLE_EQ(d->time, 0.0);
}

TEST(Ant, RewardTermsEqualARecomputationFromTheState) {
  const auto robot = make_ant({});
  const mjModel* m = robot->model();
  auto d = testing::reset_data(*robot, 5);
  double action[8], terms[4];
  double largest_contact = 0.0;
  for (int t = 0; t < 60; ++t) {
    for (int i = 0; i < 8; ++i) action[i] = 1.2 * scripted_action(t, i);  // some outside +-1
    const double x_before = d->xpos[3 * kTorso];
    const StepResult r = robot->step(d.get(), action, terms);
    ASSERT_FALSE(r.diverged);
    const double forward = (d->xpos[3 * kTorso] - x_before) / 0.05;
    const double z = d->qpos[2];
    const bool healthy = z >= 0.2 && z <= 1.0;
    double control = 0.0;
    for (double a : action) control += a * a;  // on the raw action, not the clamped ctrl
    double contact = 0.0;
    for (int i = 0; i < 6 * m->nbody; ++i) {
      const double f = std::clamp(d->cfrc_ext[i], -1.0, 1.0);
      contact += f * f;
    }
    EXPECT_NEAR(terms[0], forward, 1e-12);
    EXPECT_EQ(terms[1], healthy ? 1.0 : 0.0);
    EXPECT_NEAR(terms[2], -0.5 * control, 1e-12);
    EXPECT_NEAR(terms[3], -5e-4 * contact, 1e-15);
    EXPECT_NEAR(r.reward, terms[0] + terms[1] + terms[2] + terms[3], 1e-12);
    EXPECT_EQ(r.terminated, !healthy);
    largest_contact = std::max(largest_contact, -terms[3]);
    if (r.terminated) break;
  }
  // The feet stand on the floor, so cfrc_ext (mj_rnePostConstraint) is really computed.
  EXPECT_GT(largest_contact, 1e-4);
}

TEST(Ant, ContactCostDoesNotDependOnTheObservationFlag) {
  RobotOptions with_forces;
  with_forces.contact_forces = true;
  const auto plain = make_ant({});
  const auto observed = make_ant(with_forces);
  const testing::TwinStates twins = testing::reset_twins(*plain, *observed, 6);
  mjData* d1 = twins.a.get();
  mjData* d2 = twins.b.get();
  double action[8], t1[4], t2[4];
  for (int t = 0; t < 10; ++t) {
    for (int i = 0; i < 8; ++i) action[i] = scripted_action(t, i);
    plain->step(d1, action, t1);
    observed->step(d2, action, t2);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(t1[k], t2[k]);
  }
  // The observed contact forces are the clipped cfrc_ext rows of the bodies (no world row).
  std::vector<double> obs(105);
  gather_observation(d2, observed->full_view(), obs.data());
  for (int i = 0; i < 78; ++i) EXPECT_EQ(obs[27 + i], std::clamp(d2->cfrc_ext[6 + i], -1.0, 1.0));
}

// Sets the state to the standing pose with the torso at height z (and vertical speed vz).
void place_torso(const Robot& robot, mjData* d, double z, double vz) {
  testing::place_from_reset(robot, d, 7, [&](mjData* s) {
    s->qpos[2] = z;
    s->qvel[2] = vz;
  });
}

TEST(Ant, TerminatesOutsideTheHealthyHeights) {
  const auto robot = make_ant({});
  auto d = robot->make_data();
  const double zero[8] = {};
  double terms[4];

  place_torso(*robot, d.get(), 1.5, 0.0);  // in the air above z 1.0
  StepResult r = robot->step(d.get(), zero, terms);
  EXPECT_GT(d->qpos[2], 1.0);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.diverged);
  EXPECT_EQ(terms[1], 0.0);  // no healthy reward once unhealthy

  place_torso(*robot, d.get(), 0.95, 0.0);  // in the air, inside the range
  r = robot->step(d.get(), zero, terms);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(terms[1], 1.0);

  // Flying up through z 1.0 within one step.
  place_torso(*robot, d.get(), 0.98, 2.0);
  r = robot->step(d.get(), zero, terms);
  EXPECT_GT(d->qpos[2], 1.0);
  EXPECT_TRUE(r.terminated);

  // Below z 0.2 the torso sphere (radius 0.25) is inside the floor, which pushes it out within
  // a step from shallow depths; started 3 m deep it is still below 0.2 after one step.
  place_torso(*robot, d.get(), -3.0, 0.0);
  r = robot->step(d.get(), zero, terms);
  ASSERT_FALSE(r.diverged);
  EXPECT_LT(d->qpos[2], 0.2);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(terms[1], 0.0);
}

TEST(Ant, ZeroActionStandsStillOnFourFeet) {
  const auto robot = make_ant({});
  auto d = robot->make_data();
  const testing::ZeroActionRun run = testing::run_zero_action(*robot, d.get(), 8, 300, 250);
  ASSERT_EQ(run.diverged_at, -1);
  ASSERT_EQ(run.first_termination, -1);
  EXPECT_EQ(run.late_events, 0xfu);
  EXPECT_GT(d->qpos[2], 0.25);
  EXPECT_LT(d->qpos[2], 0.6);
  for (int i = 0; i < 14; ++i) EXPECT_LT(std::abs(d->qvel[i]), 0.05) << "qvel " << i;
}

}  // namespace
}  // namespace mixme
