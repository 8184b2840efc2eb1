#include "mixme/robots/humanoid.h"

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

// Gymnasium's mass_center, written out independently of the robot.
double mass_center_x(const mjModel* m, const mjData* d) {
  double mass = 0.0, moment = 0.0;
  for (int b = 0; b < m->nbody; ++b) {
    mass += m->body_mass[b];
    moment += m->body_mass[b] * d->xipos[3 * b];
  }
  return moment / mass;
}

class HumanoidTest : public ::testing::Test {
 protected:
  void reset(mjData* d, std::uint64_t seed) {
    Rng rng = Rng::stream(seed, Purpose::kEnvReset, 0, 0);
    robot_->reset(d, rng);
  }
  std::unique_ptr<Robot> robot_ = make_humanoid({});
  const mjModel* m_ = robot_->model();
  std::vector<double> terms_ = std::vector<double>(4);
  std::vector<double> zero_ = std::vector<double>(17, 0.0);
};

// Sizes, total mass and timing: model_facts_test.cc.
TEST_F(HumanoidTest, ModelMatchesTheReferenceSolverAndActuators) {
  EXPECT_EQ(m_->opt.solver, mjSOL_PGS);
  EXPECT_EQ(m_->opt.iterations, 50);
  // Actuator order abdomen_y, abdomen_z, abdomen_x, ...; joint order has abdomen_z first.
  EXPECT_EQ(mj_name2id(m_, mjOBJ_ACTUATOR, "abdomen_y"), 0);
  EXPECT_EQ(mj_name2id(m_, mjOBJ_ACTUATOR, "left_elbow"), 16);
  EXPECT_LT(mj_name2id(m_, mjOBJ_JOINT, "abdomen_z"), mj_name2id(m_, mjOBJ_JOINT, "abdomen_y"));
  EXPECT_EQ(m_->actuator_gear[6 * mj_name2id(m_, mjOBJ_ACTUATOR, "right_hip_y")], 300);
  EXPECT_EQ(m_->actuator_gear[6 * mj_name2id(m_, mjOBJ_ACTUATOR, "left_knee")], 200);
  EXPECT_EQ(m_->actuator_ctrlrange[1], 0.4);
}

TEST_F(HumanoidTest, FullViewIsTheV5Observation) {
  const AgentView& view = robot_->full_view();
  ASSERT_EQ(view.obs_size(), 348);
  EXPECT_EQ(view.act_size(), 17);
  EXPECT_TRUE(view.needs_contact_forces());
  auto d = robot_->make_data();
  reset(d.get(), 3);
  for (int t = 0; t < 60; ++t) robot_->step(d.get(), zero_.data(), terms_.data());  // on the floor
  std::vector<double> obs(348);
  gather_observation(d.get(), view, obs.data());
  std::vector<double> expected;
  expected.insert(expected.end(), d->qpos + 2, d->qpos + 24);
  expected.insert(expected.end(), d->qvel, d->qvel + 23);
  expected.insert(expected.end(), d->cinert + 10, d->cinert + 140);
  expected.insert(expected.end(), d->cvel + 6, d->cvel + 84);
  expected.insert(expected.end(), d->qfrc_actuator + 6, d->qfrc_actuator + 23);
  expected.insert(expected.end(), d->cfrc_ext + 6, d->cfrc_ext + 84);
  EXPECT_EQ(obs, expected);
  EXPECT_GT(*std::max_element(obs.end() - 78, obs.end()), 0.0);  // contact forces present
  EXPECT_EQ(robot_->term_names(),
            (std::vector<std::string>{"forward", "healthy", "control", "contact"}));
}

TEST_F(HumanoidTest, FactorisationGivesMaMuJoCoSizes) {
  const auto agents = factorise(*robot_, "9|8");
  ASSERT_EQ(agents.size(), 2u);
  EXPECT_THAT(testing::obs_sizes(agents), ElementsAre(242, 170));
  EXPECT_THAT(testing::act_sizes(agents), ElementsAre(9, 8));
  std::vector<int> all = agents[0].actuators;
  all.insert(all.end(), agents[1].actuators.begin(), agents[1].actuators.end());
  std::sort(all.begin(), all.end());
  for (int i = 0; i < 17; ++i) EXPECT_EQ(all[i], i);  // every actuator driven exactly once
  for (const AgentView& agent : agents) {
    for (const ObsSource& s : agent.observation) {  // every source inside its mjData array
      const int limit = s.field == ObsField::kQpos     ? m_->nq
                        : s.field == ObsField::kCinert ? 10 * m_->nbody
                        : (s.field == ObsField::kCvel || s.field == ObsField::kCfrcExt)
                            ? 6 * m_->nbody
                            : m_->nv;
      EXPECT_GE(s.index, 0);
      EXPECT_LT(s.index, limit);
    }
  }
  EXPECT_EQ(robot_->joint_graph().default_partition, "9|8");
}

TEST_F(HumanoidTest, ResetAddsBoundedNoise) {
  auto d = robot_->make_data();
  reset(d.get(), 5);
  double spread = 0.0;
  for (int i = 0; i < m_->nq; ++i) {
    EXPECT_LE(std::abs(d->qpos[i] - m_->qpos0[i]), 0.01);
    spread += std::abs(d->qpos[i] - m_->qpos0[i]);
  }
  for (int i = 0; i < m_->nv; ++i) EXPECT_LE(std::abs(d->qvel[i]), 0.01);
  EXPECT_GT(spread, 0.0);
  EXPECT_NEAR(d->qpos[2], 1.4, 0.01);
}

TEST_F(HumanoidTest, RewardTermsMatchARecomputationFromTheState) {
  auto d = robot_->make_data();
  reset(d.get(), 1);
  double contact_seen = 0.0;
  for (int t = 0; t < 120; ++t) {  // upright, falling, then lying in contact with the floor
    const auto action =
        testing::sine_actions(t, 17, 0.2, 0.7);  // beyond ctrlrange +-0.4 on purpose
    const double x_before = mass_center_x(m_, d.get());
    const StepResult result = robot_->step(d.get(), action.data(), terms_.data());
    ASSERT_FALSE(result.diverged);
    const double z = d->qpos[2];
    const bool healthy = z > 1.0 && z < 2.0;
    double action2 = 0.0;
    for (double a : action) action2 += a * a;
    // cfrc_ext must already be the post-constraint forces of this state.
    const std::vector<double> cfrc(d->cfrc_ext, d->cfrc_ext + 6 * m_->nbody);
    mj_rnePostConstraint(m_, d.get());
    double force2 = 0.0;
    for (int i = 0; i < 6 * m_->nbody; ++i) {
      EXPECT_EQ(cfrc[i], d->cfrc_ext[i]);
      force2 += d->cfrc_ext[i] * d->cfrc_ext[i];
    }
    EXPECT_DOUBLE_EQ(terms_[0], 1.25 * (mass_center_x(m_, d.get()) - x_before) / 0.015);
    EXPECT_EQ(terms_[1], healthy ? 5.0 : 0.0);
    EXPECT_DOUBLE_EQ(terms_[2], -0.1 * action2);
    EXPECT_DOUBLE_EQ(terms_[3], -std::min(5e-7 * force2, 10.0));
    EXPECT_DOUBLE_EQ(result.reward, terms_[0] + terms_[1] + terms_[2] + terms_[3]);
    EXPECT_EQ(result.terminated, !healthy);
    contact_seen += -terms_[3];
  }
  EXPECT_GT(contact_seen, 0.0);
}

TEST_F(HumanoidTest, TerminatesOutsideTheHealthyHeight) {
  auto d = robot_->make_data();
  for (double z : {0.95, 2.05, 1.4, 1.05, 1.95}) {
    reset(d.get(), 4);
    d->qpos[2] = z;
    if (z < 1.3) {  // lie it down horizontally (pitch 90 deg) so no limb starts in the floor
      d->qpos[3] = d->qpos[5] = std::sqrt(0.5);
      d->qpos[4] = d->qpos[6] = 0.0;
    }
    std::fill(d->qvel, d->qvel + m_->nv, 0.0);
    mj_forward(m_, d.get());
    const StepResult result = robot_->step(d.get(), zero_.data(), terms_.data());
    const bool healthy = z > 1.0 && z < 2.0;
    EXPECT_EQ(result.terminated, !healthy) << "z " << z;
    EXPECT_FALSE(result.diverged);
    EXPECT_EQ(terms_[1], healthy ? 5.0 : 0.0) << "z " << z;
  }
}

TEST_F(HumanoidTest, ZeroActionFallsAndComesToRestOnTheFloor) {
  auto d = robot_->make_data();
  // 6 s; keep stepping after termination to see it settle.
  const testing::ZeroActionRun run = testing::run_zero_action(*robot_, d.get(), 9, 400, 0);
  ASSERT_EQ(run.diverged_at, -1);
  EXPECT_GT(run.first_termination, 10);  // it stands for a moment before it collapses
  EXPECT_EQ(run.late_events, 0b11u);     // both feet touched the floor
  EXPECT_GT(d->qpos[2], 0.0);            // lying on, not through, the floor
  EXPECT_LT(d->qpos[2], 0.5);
  double speed = 0.0;
  for (int i = 0; i < m_->nv; ++i) speed = std::max(speed, std::abs(d->qvel[i]));
  EXPECT_LT(speed, 0.5);
}

TEST_F(HumanoidTest, FeetLegAndOffset) {
  ASSERT_EQ(robot_->foot_bodies().size(), 2u);
  EXPECT_EQ(robot_->foot_bodies()[0], mj_name2id(m_, mjOBJ_BODY, "right_foot"));
  EXPECT_EQ(robot_->foot_bodies()[1], mj_name2id(m_, mjOBJ_BODY, "left_foot"));
  std::vector<int> leg;
  for (const char* name : {"left_hip_x", "left_hip_z", "left_hip_y", "left_knee"})
    leg.push_back(mj_name2id(m_, mjOBJ_ACTUATOR, name));
  EXPECT_EQ(robot_->leg_actuators(), leg);
  EXPECT_DOUBLE_EQ(robot_->min_reward_per_step(), -(1.25 * 3.0 + 1.7 + 10.0));
}

TEST_F(HumanoidTest, MassCenterHelperMatchesGymnasium) {
  auto d = robot_->make_data();
  reset(d.get(), 6);
  EXPECT_DOUBLE_EQ(humanoid_mass_center_x(m_, d.get()), mass_center_x(m_, d.get()));
}

// Long: MIXME_LONG_TESTS=1. The fastest backward gait the search finds (by the centre of mass
// the reward differentiates) stays well inside the bound min_reward_per_step allows for.
TEST_F(HumanoidTest, BackwardSpeedSearchStaysInsideTheOffsetBound) {
  if (!testing::long_tests_enabled()) GTEST_SKIP() << "MIXME_LONG_TESTS=1";
  const mjModel* m = m_;
  testing::expect_periodic_search_inside_bound(
      *robot_, [m](const mjData* d) { return humanoid_mass_center_x(m, d); }, 3.0, "humanoid");
}

}  // namespace
}  // namespace mixme
