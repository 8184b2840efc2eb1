#include "mixme/robots/walker2d.h"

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

// Sizes, total mass and timing: model_facts_test.cc.
TEST(Walker2d, ModelMatchesTheFacts) {
  const auto robot = make_walker2d({});
  const mjModel* m = robot->model();
  const char* actuators[] = {"thigh_joint",      "leg_joint",      "foot_joint",
                             "thigh_left_joint", "leg_left_joint", "foot_left_joint"};
  for (int a = 0; a < 6; ++a) {
    EXPECT_STREQ(mj_id2name(m, mjOBJ_ACTUATOR, a), actuators[a]);
    EXPECT_STREQ(mj_id2name(m, mjOBJ_JOINT, m->actuator_trnid[2 * a]), actuators[a]);
    EXPECT_DOUBLE_EQ(m->actuator_gear[6 * a], 100.0);
  }
  // v5 feet friction 1.9.
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * mj_name2id(m, mjOBJ_GEOM, "foot_geom")], 1.9);
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * mj_name2id(m, mjOBJ_GEOM, "foot_left_geom")], 1.9);
}

TEST(Walker2d, ViewsTermsFeetAndLeg) {
  const auto robot = make_walker2d({});
  const mjModel* m = robot->model();
  EXPECT_THAT(robot->term_names(), ElementsAre("forward", "healthy", "control"));
  EXPECT_EQ(robot->full_view().obs_size(), 17);
  EXPECT_THAT(robot->full_view().actuators, ElementsAre(0, 1, 2, 3, 4, 5));
  std::vector<std::string> feet;
  for (int b : robot->foot_bodies()) feet.push_back(mj_id2name(m, mjOBJ_BODY, b));
  EXPECT_THAT(feet, ElementsAre("foot", "foot_left"));
  EXPECT_THAT(robot->leg_actuators(), ElementsAre(3, 4, 5));  // the left leg
  // Offset: backward-speed bound + largest control cost (+ contact cost).
  EXPECT_NEAR(robot->min_reward_per_step(), -(3.0 + 1e-3 * 6), 1e-12);

  auto d = testing::reset_data(*robot, 1);
  d->qvel[2] = -30.0;
  std::vector<double> obs(17);
  gather_observation(d.get(), robot->full_view(), obs.data());
  for (int i = 0; i < 8; ++i) EXPECT_EQ(obs[i], d->qpos[1 + i]);
  EXPECT_EQ(obs[8 + 2], -10.0);
  EXPECT_EQ(obs[8 + 5], d->qvel[5]);
}

TEST(Walker2d, FactorisedViewsHaveMaMuJoCoSizes) {
  const auto robot = make_walker2d({});
  EXPECT_EQ(robot->joint_graph().default_partition, "2x3");
  const auto views = factorise(*robot, "2x3");
  ASSERT_EQ(views.size(), 2u);
  // Own 3 joints (qpos, qvel) + the other thigh (qpos) + 5 globals, torso pitch included.
  EXPECT_EQ(views[0].obs_size(), 12);
  EXPECT_EQ(views[1].obs_size(), 12);
  EXPECT_THAT(views[0].actuators, ElementsAre(2, 1, 0));  // foot, leg, thigh (MaMuJoCo order)
  EXPECT_THAT(views[1].actuators, ElementsAre(5, 4, 3));
  bool sees_pitch = false;
  for (const ObsSource& s : views[1].observation)
    sees_pitch = sees_pitch || (s.field == ObsField::kQpos && s.index == 2);
  EXPECT_TRUE(sees_pitch);
}

TEST(Walker2d, ResetAddsSmallUniformNoise) {
  const auto robot = make_walker2d({});
  auto d = testing::reset_data(*robot, 2);
  const mjModel* m = robot->model();
  for (int i = 0; i < 9; ++i) {
    EXPECT_LE(std::abs(d->qpos[i] - m->qpos0[i]), 5e-3);
    EXPECT_LE(std::abs(d->qvel[i]), 5e-3);
  }
  EXPECT_NEAR(d->qpos[1], 1.25, 5e-3);
}

TEST(Walker2d, RewardTermsEqualARecomputationFromTheState) {
  const auto robot = make_walker2d({});
  const int steps = testing::expect_forward_healthy_control_terms(
      *robot, [](int t, int i) { return 1.3 * testing::sine_action(t, i, 0.29, 0.9); },
      [](const mjData* d) {
        const double z = d->qpos[1];
        return z > 0.8 && z < 2.0 && d->qpos[2] > -1.0 && d->qpos[2] < 1.0;
      });
  EXPECT_GT(steps, 10);
}

// Puts the walker at rest in the air, both legs in the same pose.
void place(const Robot& robot, mjData* d, double z, double pitch, double thigh, double leg) {
  testing::place_from_reset(robot, d, 4, [&](mjData* s) {
    const double pose[9] = {0.0, z, pitch, thigh, leg, 0.0, thigh, leg, 0.0};
    mju_copy(s->qpos, pose, 9);
  });
}

TEST(Walker2d, TerminatesAtTheHealthyBounds) {
  const auto robot = make_walker2d({});
  auto d = robot->make_data();
  const double zero[6] = {};
  double terms[3];

  place(*robot, d.get(), 1.3, 0.0, 0.0, 0.0);
  StepResult r = robot->step(d.get(), zero, terms);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(terms[1], 1.0);

  place(*robot, d.get(), 1.3, 0.9, 0.0, 0.0);  // pitched, still inside (-1, 1)
  EXPECT_FALSE(robot->step(d.get(), zero, terms).terminated);

  for (double pitch : {1.05, -1.05}) {
    place(*robot, d.get(), 1.3, pitch, 0.0, 0.0);
    r = robot->step(d.get(), zero, terms);
    EXPECT_GT(std::abs(d->qpos[2]), 1.0);
    EXPECT_TRUE(r.terminated);
    EXPECT_EQ(terms[1], 0.0);
  }

  place(*robot, d.get(), 2.1, 0.0, 0.0, 0.0);  // above 2.0
  r = robot->step(d.get(), zero, terms);
  EXPECT_GT(d->qpos[1], 2.0);
  EXPECT_TRUE(r.terminated);

  // Legs folded so the torso is at 0.5 m without touching the floor.
  place(*robot, d.get(), 0.5, 0.0, -1.5, -2.0);
  ASSERT_EQ(d->ncon, 0);
  r = robot->step(d.get(), zero, terms);
  EXPECT_LT(d->qpos[1], 0.8);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.diverged);
}

TEST(Walker2d, ZeroActionFallsCleanlyAndComesToRestOnTheFloor) {
  const auto robot = make_walker2d({});
  // It comes to rest collapsed (torso below 0.8 m) with both feet on the floor (event mask 3).
  testing::expect_falls_and_comes_to_rest(*robot, 0.8, 3u, 0.05);
}

}  // namespace
}  // namespace mixme
