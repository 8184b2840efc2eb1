#include "mixme/robots/hopper.h"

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
TEST(Hopper, ModelMatchesTheFacts) {
  const auto robot = make_hopper({});
  const mjModel* m = robot->model();
  const double masses[] = {0.0, 3.665, 4.058, 2.781, 5.316};
  for (int b = 1; b < 5; ++b) EXPECT_NEAR(m->body_mass[b], masses[b], 0.01 * masses[b]);
  const char* actuators[] = {"thigh_joint", "leg_joint", "foot_joint"};
  for (int a = 0; a < 3; ++a) {
    EXPECT_STREQ(mj_id2name(m, mjOBJ_ACTUATOR, a), actuators[a]);
    EXPECT_STREQ(mj_id2name(m, mjOBJ_JOINT, m->actuator_trnid[2 * a]), actuators[a]);
    EXPECT_DOUBLE_EQ(m->actuator_gear[6 * a], 200.0);
  }
  EXPECT_DOUBLE_EQ(m->qpos0[1], 1.25);  // rootz ref: qpos[1] is the torso height
}

TEST(Hopper, ViewsTermsFeetAndLeg) {
  const auto robot = make_hopper({});
  const mjModel* m = robot->model();
  EXPECT_THAT(robot->term_names(), ElementsAre("forward", "healthy", "control"));
  EXPECT_EQ(robot->full_view().obs_size(), 11);
  EXPECT_THAT(robot->full_view().actuators, ElementsAre(0, 1, 2));
  ASSERT_EQ(robot->foot_bodies().size(), 1u);
  EXPECT_STREQ(mj_id2name(m, mjOBJ_BODY, robot->foot_bodies()[0]), "foot");
  EXPECT_THAT(robot->leg_actuators(), ElementsAre(2));  // foot_joint
  // Offset: backward-speed bound + largest control cost (+ contact cost).
  EXPECT_NEAR(robot->min_reward_per_step(), -(1.5 + 1e-3 * 3), 1e-12);

  // Observation: qpos[1:], then qvel clipped to +-10.
  auto d = testing::reset_data(*robot, 1);
  d->qvel[0] = 25.0;
  d->qvel[4] = -12.0;
  std::vector<double> obs(11);
  gather_observation(d.get(), robot->full_view(), obs.data());
  for (int i = 0; i < 5; ++i) EXPECT_EQ(obs[i], d->qpos[1 + i]);
  EXPECT_EQ(obs[5], 10.0);
  EXPECT_EQ(obs[9], -10.0);
  EXPECT_EQ(obs[6], d->qvel[1]);
}

TEST(Hopper, FactorisedViewsHaveMaMuJoCoSizes) {
  const auto robot = make_hopper({});
  const auto views = factorise(*robot, robot->joint_graph().default_partition);
  ASSERT_EQ(views.size(), 3u);
  EXPECT_EQ(views[0].obs_size(), 8);
  EXPECT_EQ(views[1].obs_size(), 9);
  EXPECT_EQ(views[2].obs_size(), 8);
  EXPECT_THAT(views[0].actuators, ElementsAre(0));
  EXPECT_THAT(views[1].actuators, ElementsAre(1));
  EXPECT_THAT(views[2].actuators, ElementsAre(2));
  // The globals end every view: torso height, pitch, root velocities clipped to +-10.
  const auto& tail = views[1].observation;
  EXPECT_EQ(tail[tail.size() - 5].field, ObsField::kQpos);
  EXPECT_EQ(tail[tail.size() - 5].index, 1);
  EXPECT_EQ(tail.back().field, ObsField::kQvel);
  EXPECT_EQ(tail.back().index, 2);
  EXPECT_EQ(tail.back().clip, 10.0);
}

TEST(Hopper, ResetAddsSmallUniformNoise) {
  const auto robot = make_hopper({});
  auto d = testing::reset_data(*robot, 2);
  const double qpos0[] = {0, 1.25, 0, 0, 0, 0};
  bool any_noise = false;
  for (int i = 0; i < 6; ++i) {
    EXPECT_LE(std::abs(d->qpos[i] - qpos0[i]), 5e-3);
    EXPECT_LE(std::abs(d->qvel[i]), 5e-3);
    any_noise = any_noise || d->qpos[i] != qpos0[i];
  }
  EXPECT_TRUE(any_noise);
}

bool healthy_rule(const mjData* d) {
  bool ok = d->qpos[1] > 0.7 && std::abs(d->qpos[2]) < 0.2;
  for (int i = 2; i < 6; ++i) ok = ok && std::abs(d->qpos[i]) < 100.0;
  for (int i = 0; i < 6; ++i) ok = ok && std::abs(d->qvel[i]) < 100.0;
  return ok;
}

TEST(Hopper, RewardTermsEqualARecomputationFromTheState) {
  const auto robot = make_hopper({});
  const int steps = testing::expect_forward_healthy_control_terms(
      *robot, [](int t, int i) { return 1.5 * testing::sine_action(t, i, 0.41, 2.1); },
      healthy_rule);
  EXPECT_GT(steps, 10);
}

// Puts the hopper at rest in a given pose, in the air.
void place(const Robot& robot, mjData* d, double z, double pitch, double thigh, double leg) {
  testing::place_from_reset(robot, d, 4, [&](mjData* s) {
    const double pose[5] = {z, pitch, thigh, leg, 0.0};  // qpos[1..5]
    mju_copy(s->qpos + 1, pose, 5);
  });
}

TEST(Hopper, TerminatesAtTheHealthyBounds) {
  const auto robot = make_hopper({});
  auto d = robot->make_data();
  const double zero[3] = {};
  double terms[3];

  place(*robot, d.get(), 1.3, 0.0, 0.0, 0.0);  // upright in the air: healthy
  StepResult r = robot->step(d.get(), zero, terms);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(terms[1], 1.0);

  place(*robot, d.get(), 1.3, 0.25, 0.0, 0.0);  // pitched beyond 0.2 rad
  r = robot->step(d.get(), zero, terms);
  EXPECT_GT(d->qpos[2], 0.2);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(terms[1], 0.0);

  place(*robot, d.get(), 1.3, -0.25, 0.0, 0.0);
  EXPECT_TRUE(robot->step(d.get(), zero, terms).terminated);

  // Legs folded (thigh -1.5 rad, knee -2 rad) so the torso is at 0.5 m without touching.
  place(*robot, d.get(), 0.5, 0.0, -1.5, -2.0);
  ASSERT_EQ(d->ncon, 0);
  r = robot->step(d.get(), zero, terms);
  EXPECT_LT(d->qpos[1], 0.7);
  EXPECT_LT(std::abs(d->qpos[2]), 0.2);
  EXPECT_TRUE(r.terminated);

  // |qvel| >= 100 (sliding at 150 m/s in the air).
  place(*robot, d.get(), 1.3, 0.0, 0.0, 0.0);
  d->qvel[0] = 150.0;
  r = robot->step(d.get(), zero, terms);
  EXPECT_FALSE(r.diverged);
  EXPECT_TRUE(r.terminated);
  EXPECT_NEAR(terms[0], 150.0, 1e-6);
}

TEST(Hopper, ZeroActionFallsCleanlyAndComesToRestOnTheFloor) {
  const auto robot = make_hopper({});
  // An unactuated hopper tips over: it stands for a while, then the episode ends; it comes to
  // rest lying down (torso below 0.7 m) with the foot on the floor (event mask 1).
  testing::expect_falls_and_comes_to_rest(*robot, 0.7, 1u, 1e-3);
}

}  // namespace
}  // namespace mixme
