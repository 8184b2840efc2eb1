#include "mixme/robots/feet_contact.h"

#include <gtest/gtest.h>

#include <vector>

#include "fixture_robot.h"
#include "mixme/robots/registry.h"

namespace mixme {
namespace {

using testing_fixture::FixtureRobot;

TEST(FeetContactFixture, FootReadsZeroInTheAirThenOneOnTheFloor) {
  FixtureRobot robot;  // feet: foot (bit 0), base (bit 1); the foot starts 2 cm above the floor
  auto data = robot.make_data();
  mjData* d = data.get();
  Rng rng(1);
  robot.reset(d, rng);
  const int foot = mj_name2id(robot.model(), mjOBJ_BODY, "foot");
  EXPECT_EQ(feet_touching_floor(robot.model(), d, {foot}), 0u);
  const std::vector<double> zero(robot.num_actuators(), 0.0);
  unsigned mask = 0;
  for (int step = 0; step < 40 && mask == 0; ++step)
    mask = robot.step(d, zero.data(), nullptr).event_mask;
  EXPECT_EQ(mask, 1u);  // only the foot; the base never reaches the floor
  EXPECT_EQ(feet_touching_floor(robot.model(), d, {foot}), 1u);
  // Bit order follows the list given.
  const int base = mj_name2id(robot.model(), mjOBJ_BODY, "base");
  EXPECT_EQ(feet_touching_floor(robot.model(), d, {base, foot}), 2u);
}

TEST(FeetContactFixture, ContactsBetweenRobotBodiesDoNotCount) {
  FixtureRobot robot;
  auto data = robot.make_data();
  mjData* d = data.get();
  mj_resetData(robot.model(), d);
  const mjModel* m = robot.model();
  // Fold the leg so the foot presses into the base from below (no floor contact).
  d->qpos[0] = 0.5;  // lift the base 0.5 m
  d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "knee")]] = 3.0;
  mj_forward(m, d);
  const int foot = mj_name2id(m, mjOBJ_BODY, "foot");
  ASSERT_GT(d->ncon, 0) << "the folded foot should touch the base";
  for (int c = 0; c < d->ncon; ++c) {
    EXPECT_NE(m->geom_bodyid[d->contact[c].geom1], 0);
    EXPECT_NE(m->geom_bodyid[d->contact[c].geom2], 0);
  }
  EXPECT_EQ(feet_touching_floor(m, d, {foot}), 0u);
}

// Fraction of control steps with each foot in contact, as the rollout's descriptor.
std::vector<double> contact_fraction(const Robot& robot, mjData* d, int steps) {
  std::vector<double> fraction(robot.foot_bodies().size(), 0.0);
  std::vector<double> zero(robot.num_actuators(), 0.0);
  std::vector<double> terms(robot.term_names().size());
  for (int s = 0; s < steps; ++s) {
    const StepResult r = robot.step(d, zero.data(), terms.data());
    for (size_t f = 0; f < fraction.size(); ++f) fraction[f] += (r.event_mask >> f) & 1u;
  }
  for (double& x : fraction) x /= steps;
  return fraction;
}

TEST(FeetContactRobots, AntRestingUnderZeroActionKeepsFeetDown) {
  const auto robot = make_robot("ant");
  auto data = robot->make_data();
  Rng rng = Rng::stream(3, Purpose::kEnvReset);
  robot->reset(data.get(), rng);
  // One paper-length episode (300 steps): the reset noise makes it bounce for about a second,
  // then all four feet stay down.
  const auto fraction = contact_fraction(*robot, data.get(), 300);
  ASSERT_EQ(fraction.size(), 4u);
  for (double x : fraction) EXPECT_GT(x, 0.9);
  const auto settled = contact_fraction(*robot, data.get(), 20);
  for (double x : settled) EXPECT_EQ(x, 1.0);
}

TEST(FeetContactRobots, HopperDroppedFromOneMetreReadsZeroUntilItLands) {
  const auto robot = make_robot("hopper");
  const mjModel* m = robot->model();
  auto data = robot->make_data();
  mjData* d = data.get();
  mj_resetData(m, d);
  d->qpos[1] += 1.0;  // rootz slide: 1 m higher
  mj_forward(m, d);
  ASSERT_EQ(feet_touching_floor(m, d, robot->foot_bodies()), 0u);
  const std::vector<double> zero(robot->num_actuators(), 0.0);
  std::vector<double> terms(robot->term_names().size());
  int first_contact = -1;
  for (int s = 0; s < 200 && first_contact < 0; ++s) {
    if (robot->step(d, zero.data(), terms.data()).event_mask) first_contact = s;
  }
  ASSERT_GE(first_contact, 0) << "never landed";
  // Free fall of ~1.04 m takes sqrt(2 * 1.04 / 9.81) = 0.46 s.
  const double landed_at = (first_contact + 1) * robot->dt();
  EXPECT_GT(landed_at, 0.40);
  EXPECT_LT(landed_at, 0.55);
}

}  // namespace
}  // namespace mixme
