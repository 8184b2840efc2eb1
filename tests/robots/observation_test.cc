#include "mixme/robots/observation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "fixture_robot.h"
#include "mixme/robots/registry.h"

namespace mixme {
namespace {

using testing_fixture::FixtureRobot;

TEST(Observation, GatherReadsFlatIndicesOfEachField) {
  FixtureRobot robot;
  auto data = robot.make_data();
  mjData* d = data.get();
  const mjModel* m = robot.model();
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = 0.1 * i;
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = -0.2 * i;
  mj_forward(m, d);
  mj_rnePostConstraint(m, d);
  AgentView view;
  view.observation = {
      {ObsField::kQpos, 6},         {ObsField::kQvel, 5},         {ObsField::kCinert, 10 * 3 + 4},
      {ObsField::kCvel, 6 * 2 + 5}, {ObsField::kQfrcActuator, 4}, {ObsField::kCfrcExt, 6 * 5 + 2}};
  std::vector<double> out(view.obs_size());
  gather_observation(d, view, out.data());
  EXPECT_EQ(out[0], d->qpos[6]);
  EXPECT_EQ(out[1], d->qvel[5]);
  EXPECT_EQ(out[2], d->cinert[34]);
  EXPECT_EQ(out[3], d->cvel[17]);
  EXPECT_EQ(out[4], d->qfrc_actuator[4]);
  EXPECT_EQ(out[5], d->cfrc_ext[32]);
  EXPECT_TRUE(view.needs_contact_forces());
  view.observation.pop_back();
  EXPECT_FALSE(view.needs_contact_forces());
}

TEST(Observation, ClipBoundsBothSides) {
  FixtureRobot robot;
  auto data = robot.make_data();
  data->qvel[0] = 25.0;
  data->qvel[1] = -25.0;
  data->qvel[2] = 3.0;
  AgentView view;
  view.observation = {{ObsField::kQvel, 0, 10.0},
                      {ObsField::kQvel, 1, 10.0},
                      {ObsField::kQvel, 2, 10.0},
                      {ObsField::kQvel, 0}};
  std::vector<double> out(4);
  gather_observation(data.get(), view, out.data());
  EXPECT_THAT(out, ::testing::ElementsAre(10.0, -10.0, 3.0, 25.0));
}

TEST(Observation, NonFiniteValuesPassThrough) {
  // The rollout detects divergence from the state; the gather must not hide it.
  FixtureRobot robot;
  auto data = robot.make_data();
  data->qpos[0] = std::numeric_limits<double>::quiet_NaN();
  AgentView view;
  view.observation = {{ObsField::kQpos, 0, 1.0}};
  double out = 0.0;
  gather_observation(data.get(), view, &out);
  EXPECT_TRUE(std::isnan(out));
}

// Gymnasium v5 single-agent observation sizes (docs/ROBOTS.md).
TEST(Observation, FullViewSizesOfTheFiveRobots) {
  const std::vector<std::pair<std::string, int>> expected = {
      {"ant", 27}, {"halfcheetah", 17}, {"hopper", 11}, {"walker2d", 17}, {"humanoid", 348}};
  for (const auto& [name, size] : expected) {
    const auto robot = make_robot(name);
    EXPECT_EQ(robot->full_view().obs_size(), size) << name;
    EXPECT_EQ(robot->full_view().act_size(), robot->num_actuators()) << name;
  }
  RobotOptions with_contacts;
  with_contacts.contact_forces = true;
  EXPECT_EQ(make_robot("ant", with_contacts)->full_view().obs_size(), 105);
}

}  // namespace
}  // namespace mixme
