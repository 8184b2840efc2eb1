#include "mixme/robots/perturbation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fixture_robot.h"
#include "mixme/core/error.h"
#include "mixme/robots/registry.h"
#include "step_checks.h"

namespace mixme {
namespace {

using testing::com_height_drop;
using testing_fixture::FixtureRobot;

RobotOptions perturbed(double gravity, double leg_strength) {
  RobotOptions options;
  options.perturbation.gravity = gravity;
  options.perturbation.leg_strength = leg_strength;
  return options;
}

TEST(PerturbationFixture, ZeroGravityDoesNotFall) {
  EXPECT_GT(com_height_drop(FixtureRobot(), 10), 0.01);
  EXPECT_NEAR(com_height_drop(FixtureRobot(perturbed(0.0, 1.0)), 10), 0.0, 1e-12);
}

TEST(PerturbationFixture, LegStrengthScalesOnlyTheLegActuators) {
  FixtureRobot normal;
  FixtureRobot weak(perturbed(1.0, 0.0));
  FixtureRobot strong(perturbed(1.0, 2.5));
  const mjModel* m = normal.model();
  auto forces = [](const Robot& robot) {
    auto data = robot.make_data();
    mj_resetData(robot.model(), data.get());
    for (int a = 0; a < robot.num_actuators(); ++a) data->ctrl[a] = 0.7;
    mj_forward(robot.model(), data.get());
    return std::vector<double>(data->qfrc_actuator, data->qfrc_actuator + robot.model()->nv);
  };
  const auto f1 = forces(normal), f0 = forces(weak), f25 = forces(strong);
  auto dof = [&](const char* joint) { return m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, joint)]; };
  // Leg = m_knee, m_ankle (gears 2, 4); hip and wag keep theirs (5, 3).
  EXPECT_DOUBLE_EQ(f1[dof("knee")], 0.7 * 2);
  EXPECT_EQ(f0[dof("knee")], 0.0);
  EXPECT_EQ(f0[dof("ankle")], 0.0);
  EXPECT_DOUBLE_EQ(f25[dof("ankle")], 2.5 * f1[dof("ankle")]);
  for (const char* joint : {"hip", "wag"}) {
    EXPECT_NE(f0[dof(joint)], 0.0) << joint;
    EXPECT_DOUBLE_EQ(f0[dof(joint)], f1[dof(joint)]) << joint;
    EXPECT_DOUBLE_EQ(f25[dof(joint)], f1[dof(joint)]) << joint;
  }
}

TEST(PerturbationFixture, GravityScalesAllComponents) {
  FixtureRobot robot(perturbed(2.5, 1.0));
  EXPECT_DOUBLE_EQ(robot.model()->opt.gravity[2], -9.81 * 2.5);
  EXPECT_EQ(robot.options().perturbation.gravity, 2.5);
}

TEST(PerturbationFixture, RejectsInvalidMultipliers) {
  for (double bad : std::vector<double>{-1.0, std::nan(""), INFINITY}) {
    EXPECT_THROW(FixtureRobot(perturbed(bad, 1.0)), InputError) << bad;
    EXPECT_THROW(FixtureRobot(perturbed(1.0, bad)), InputError) << bad;
  }
  try {
    FixtureRobot(perturbed(1.0, -0.5));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("perturbation.leg_strength"));
  }
}

}  // namespace
}  // namespace mixme
