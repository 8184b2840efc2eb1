#include "mixme/robots/factorisation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "../support/common_test_names.h"
#include "../support/input_error.h"
#include "fixture_robot.h"
#include "mixme/core/error.h"
#include "mixme/robots/registry.h"

namespace mixme {
namespace {

using testing_fixture::FixtureRobot;

// (field, index) pairs of a view, for compact expectations.
std::vector<std::pair<ObsField, int>> sources(const AgentView& view) {
  std::vector<std::pair<ObsField, int>> out;
  for (const ObsSource& s : view.observation) out.emplace_back(s.field, s.index);
  return out;
}

constexpr ObsField kQpos = ObsField::kQpos;
constexpr ObsField kQvel = ObsField::kQvel;

TEST(FactorisationFixture, DepthsSortedByLabelWithDefaultCategories) {
  FixtureRobot robot;
  const auto views = factorise(robot, "3");
  ASSERT_EQ(views.size(), 3u);
  // Agent 0 = {knee, hip}: depth 0 sorted hip (qpos 5, dof 4), knee (qpos 6, dof 5) with
  // [qpos, qvel]; depth 1 = {ankle, wag} with [qpos]; depth 2 empty; then the two globals.
  EXPECT_THAT(sources(views[0]),
              ElementsAre(std::pair{kQpos, 5}, std::pair{kQvel, 4}, std::pair{kQpos, 6},
                          std::pair{kQvel, 5}, std::pair{kQpos, 7}, std::pair{kQpos, 8},
                          std::pair{kQpos, 0}, std::pair{kQvel, 0}));
  // Agent 1 = {ankle}: depth 1 knee, depth 2 hip (the last category list repeats).
  EXPECT_THAT(sources(views[1]),
              ElementsAre(std::pair{kQpos, 7}, std::pair{kQvel, 6}, std::pair{kQpos, 6},
                          std::pair{kQpos, 5}, std::pair{kQpos, 0}, std::pair{kQvel, 0}));
  // Agent 2 = {wag}: depth 1 hip, depth 2 knee.
  EXPECT_THAT(sources(views[2]),
              ElementsAre(std::pair{kQpos, 8}, std::pair{kQvel, 7}, std::pair{kQpos, 5},
                          std::pair{kQpos, 6}, std::pair{kQpos, 0}, std::pair{kQvel, 0}));
  // Globals keep their own clip.
  EXPECT_EQ(views[0].observation.back().clip, 5.0);
}

TEST(FactorisationFixture, ActionsAreTheJointsActuatorsInPartitionOrder) {
  FixtureRobot robot;
  const auto views = factorise(robot, "3");
  // ctrl order m_knee 0, m_wag 1, m_ankle 2, m_hip 3; agent 0 lists knee then hip.
  EXPECT_THAT(views[0].actuators, ElementsAre(0, 3));
  EXPECT_THAT(views[1].actuators, ElementsAre(2));
  EXPECT_THAT(views[2].actuators, ElementsAre(1));
}

TEST(FactorisationFixture, ObskZeroSeesOnlyOwnNodes) {
  FixtureRobot robot;
  robot.mutable_graph().obsk = 0;
  const auto views = factorise(robot, "3");
  EXPECT_THAT(sources(views[1]), ElementsAre(std::pair{kQpos, 7}, std::pair{kQvel, 6},
                                             std::pair{kQpos, 0}, std::pair{kQvel, 0}));
}

TEST(FactorisationFixture, BodyCategoriesReadEachBodyOncePerAgent) {
  FixtureRobot robot;
  JointGraph& graph = robot.mutable_graph();
  graph.obsk = 1;
  graph.categories = {{ObsField::kQpos, ObsField::kCinert, ObsField::kCvel}, {ObsField::kQvel}};
  graph.node_bodies = {{"knee", {"lower", "upper"}}};
  graph.field_clip = {{ObsField::kCvel, 2.0}};
  graph.globals.clear();
  const mjModel* m = robot.model();
  const int upper = mj_name2id(m, mjOBJ_BODY, "upper");
  const int lower = mj_name2id(m, mjOBJ_BODY, "lower");
  const auto views = factorise(robot, "3");
  // Agent 0: hip (qpos, cinert upper, cvel upper), knee (qpos, cinert lower, cvel lower: upper
  // already read), depth 1 ankle, wag qvel.
  std::vector<std::pair<ObsField, int>> expected = {{kQpos, 5}};
  for (int k = 0; k < 10; ++k) expected.emplace_back(ObsField::kCinert, 10 * upper + k);
  for (int k = 0; k < 6; ++k) expected.emplace_back(ObsField::kCvel, 6 * upper + k);
  expected.emplace_back(kQpos, 6);
  for (int k = 0; k < 10; ++k) expected.emplace_back(ObsField::kCinert, 10 * lower + k);
  for (int k = 0; k < 6; ++k) expected.emplace_back(ObsField::kCvel, 6 * lower + k);
  expected.emplace_back(kQvel, 6);
  expected.emplace_back(kQvel, 7);
  EXPECT_EQ(sources(views[0]), expected);
  for (const ObsSource& s : views[0].observation) {
    EXPECT_EQ(s.clip, s.field == ObsField::kCvel ? 2.0 : std::numeric_limits<double>::infinity());
  }
  // Agent 1 = {ankle}: its joint's own body (foot) by default.
  const int foot = mj_name2id(m, mjOBJ_BODY, "foot");
  EXPECT_EQ(views[1].observation[1].field, ObsField::kCinert);
  EXPECT_EQ(views[1].observation[1].index, 10 * foot);
  EXPECT_FALSE(views[1].needs_contact_forces());
}

TEST(FactorisationFixture, EveryActuatorInExactlyOneAgent) {
  FixtureRobot robot;
  EXPECT_THAT(error_of([&] { factorise(robot, "missing"); }), HasSubstr("belongs to 0 agents"));
  EXPECT_THAT(error_of([&] { factorise(robot, "twice"); }),
              AllOf(HasSubstr("m_knee"), HasSubstr("belongs to 2 agents")));
}

TEST(FactorisationFixture, UnknownPartitionListsPartitions) {
  FixtureRobot robot;
  EXPECT_THAT(error_of([&] { factorise(robot, "5x1"); }),
              AllOf(HasSubstr("'5x1'"), HasSubstr("3, missing, twice")));
}

TEST(FactorisationFixture, UnknownNodeNamesTheJoints) {
  FixtureRobot robot;
  robot.mutable_graph().nodes.push_back("elbow");
  EXPECT_THROW(factorise(robot, "3"), InputError);
}

TEST(FactorisationFixture, AgentViewsSingleAgentIsTheFullView) {
  FixtureRobot robot;
  const auto single = agent_views(robot, true, "ignored");
  ASSERT_EQ(single.size(), 1u);
  EXPECT_EQ(single[0].obs_size(), robot.full_view().obs_size());
  EXPECT_EQ(single[0].act_size(), 4);
  EXPECT_EQ(agent_views(robot, false, "").size(), 3u);  // default partition
}

// The real robots: sizes from docs/ROBOTS.md (MaMuJoCo v1 rule, obsk 1).
struct Expected {
  const char* robot;
  const char* partition;
  std::vector<int> obs;
  std::vector<int> act;
};

class RobotFactorisation : public ::testing::TestWithParam<Expected> {};

TEST_P(RobotFactorisation, SizesAndActuatorOwnership) {
  const Expected& e = GetParam();
  const auto robot = make_robot(e.robot);
  const auto views = factorise(*robot, e.partition);
  std::vector<int> obs, act;
  std::multiset<int> owned;
  for (const AgentView& v : views) {
    obs.push_back(v.obs_size());
    act.push_back(v.act_size());
    owned.insert(v.actuators.begin(), v.actuators.end());
    for (const ObsSource& s : v.observation) {
      ASSERT_GE(s.index, 0);
      const mjModel* m = robot->model();
      const int limit = s.field == ObsField::kQpos      ? m->nq
                        : s.field == ObsField::kCinert  ? 10 * m->nbody
                        : s.field == ObsField::kCvel    ? 6 * m->nbody
                        : s.field == ObsField::kCfrcExt ? 6 * m->nbody
                                                        : m->nv;
      ASSERT_LT(s.index, limit) << "source past the end of its field";
    }
  }
  EXPECT_EQ(obs, e.obs);
  EXPECT_EQ(act, e.act);
  for (int a = 0; a < robot->num_actuators(); ++a) EXPECT_EQ(owned.count(a), 1u) << a;
  EXPECT_EQ(static_cast<int>(owned.size()), robot->num_actuators());
}

INSTANTIATE_TEST_SUITE_P(
    Paper, RobotFactorisation,
    ::testing::Values(Expected{"ant", "4x2", {18, 18, 18, 18}, {2, 2, 2, 2}},
                      Expected{"halfcheetah", "6x1", {9, 9, 8, 9, 9, 8}, {1, 1, 1, 1, 1, 1}},
                      Expected{"hopper", "3x1", {8, 9, 8}, {1, 1, 1}},
                      Expected{"walker2d", "2x3", {12, 12}, {3, 3}},
                      Expected{"humanoid", "9|8", {242, 170}, {9, 8}}),
    [](const auto& info) { return std::string(info.param.robot); });

}  // namespace
}  // namespace mixme
