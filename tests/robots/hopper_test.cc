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

#include "mixme/robots/factorisation.h"
#include "step_checks.h"

namespace mixme {
namespace {

using ::testing::ElementsAre;

// A fixed action sequence in [-1, 1]: step t, actuator i.
double scripted_action(int t, int i) { return std::sin(0.41 * t + 2.1 * i); }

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
      *robot, [](int t, int i) { return 1.5 * scripted_action(t, i); }, healthy_rule);
  EXPECT_GT(steps, 10);
}

// Puts the hopper at rest in a given pose, in the air.
void place(const Robot& robot, mjData* d, double z, double pitch, double thigh, double leg) {
  Rng rng = Rng::stream(4, Purpose::kEnvReset, 0, 0);
  robot.reset(d, rng);
  mju_zero(d->qvel, robot.model()->nv);
  d->qpos[1] = z;
  d->qpos[2] = pitch;
  d->qpos[3] = thigh;
  d->qpos[4] = leg;
  d->qpos[5] = 0.0;
  mj_forward(robot.model(), d);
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
  auto d = robot->make_data();
  // Keeps stepping after the termination on purpose.
  const testing::ZeroActionRun run = testing::run_zero_action(*robot, d.get(), 5, 1500, 1400);
  ASSERT_EQ(run.diverged_at, -1);
  // An unactuated hopper tips over: it stands for a while, then the episode ends.
  EXPECT_GT(run.first_termination, 20);
  EXPECT_LT(run.first_termination, 300);
  EXPECT_LT(d->qpos[1], 0.7);      // lying down
  EXPECT_EQ(run.late_events, 1u);  // with the foot on the floor
  for (int i = 0; i < 6; ++i) EXPECT_LT(std::abs(d->qvel[i]), 1e-3) << "qvel " << i;
}

}  // namespace
}  // namespace mixme
