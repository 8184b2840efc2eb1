#include "mixme/policy/team_policy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "mixme/core/error.h"
#include "mixme/core/rng.h"

namespace mixme {
namespace {

// A model/data pair built by hand (no MuJoCo call): 3 actuators, qpos 4, qvel 3.
struct FakeRobot {
  mjModel model{};
  mjData data{};
  std::vector<mjtNum> ctrlrange = {-1.0, 1.0, -0.4, 0.4, 0.0, 0.0};
  std::vector<mjtByte> ctrllimited = {1, 1, 0};
  std::vector<mjtNum> qpos = {0.1, -0.2, 0.3, 5.0};
  std::vector<mjtNum> qvel = {1.5, -20.0, 0.25};
  FakeRobot() {
    model.nq = 4;
    model.nv = 3;
    model.nu = 3;
    model.nbody = 2;
    model.actuator_ctrlrange = ctrlrange.data();
    model.actuator_ctrllimited = ctrllimited.data();
    data.qpos = qpos.data();
    data.qvel = qvel.data();
  }
};

std::vector<AgentView> two_agents() {
  AgentView a{"a", {{ObsField::kQpos, 0}, {ObsField::kQvel, 1, 10.0}}, {0, 2}};
  AgentView b{"b", {{ObsField::kQpos, 3}, {ObsField::kQpos, 1}, {ObsField::kQvel, 0}}, {1}};
  return {a, b};
}

TEST(TeamPolicyTest, LayoutIsPerAgentParameterCounts) {
  const TeamLayout layout = team_policy_layout(two_agents(), {8, 4});
  ASSERT_EQ(layout.num_agents(), 2u);
  EXPECT_EQ(layout.agent_size(0), (MlpShape{2, {8, 4}, 2}.parameter_count()));
  EXPECT_EQ(layout.agent_size(1), (MlpShape{3, {8, 4}, 1}.parameter_count()));
}

TEST(TeamPolicyTest, GathersClippedFloatObservations) {
  FakeRobot robot;
  TeamPolicy policy(&robot.model, two_agents(), {8});
  policy.bind(&robot.data);
  std::vector<Gene> genes(policy.layout().total(), 0.0f);
  policy.set_team(genes.data());
  std::vector<double> action(3, 7.0);
  policy.act(action.data());
  const float* a = policy.last_observation(0);
  EXPECT_EQ(a[0], 0.1f);
  EXPECT_EQ(a[1], -10.0f);  // qvel[1] = -20 clipped to +-10
  const float* b = policy.last_observation(1);
  EXPECT_EQ(b[0], 5.0f);
  EXPECT_EQ(b[1], -0.2f);
  EXPECT_EQ(b[2], 1.5f);
  // Zero networks output the middle of each ctrlrange; unlimited actuator 2 uses [-1, 1].
  EXPECT_DOUBLE_EQ(action[0], 0.0);
  EXPECT_DOUBLE_EQ(action[1], 0.0);
  EXPECT_DOUBLE_EQ(action[2], 0.0);
  // The gather follows the bound data.
  robot.qpos[0] = -3.0;
  policy.act(action.data());
  EXPECT_EQ(policy.last_observation(0)[0], -3.0f);
}

TEST(TeamPolicyTest, EachAgentDrivesItsActuatorsWithItsOwnMlp) {
  FakeRobot robot;
  const std::vector<AgentView> views = two_agents();
  const std::vector<std::size_t> hidden = {16, 16};
  TeamPolicy policy(&robot.model, views, hidden);
  policy.bind(&robot.data);
  std::vector<Gene> genes(policy.layout().total());
  for (std::size_t i = 0; i < views.size(); ++i) {
    Rng rng = Rng::stream(4, Purpose::kInitialTeams, 0, i);
    lecun_uniform_init(agent_mlp_shape(views[i], hidden), rng,
                       genes.data() + policy.layout().agent_offset(i));
  }
  policy.set_team(genes.data());
  std::vector<double> action(3);
  policy.act(action.data());

  // Agent a: inputs (qpos0, clip(qvel1)), actuators 0 (range +-1) and 2 (unlimited: +-1).
  const float xa[2] = {0.1f, -10.0f};
  double ya[2];
  const double la[2] = {-1.0, -1.0}, ha[2] = {1.0, 1.0};
  mlp_forward_reference(agent_mlp_shape(views[0], hidden), genes.data(), xa, la, ha, ya);
  EXPECT_NEAR(action[0], ya[0], 1e-6);
  EXPECT_NEAR(action[2], ya[1], 1e-6);
  // Agent b: actuator 1 with range +-0.4.
  const float xb[3] = {5.0f, -0.2f, 1.5f};
  double yb;
  const double lb = -0.4, hb = 0.4;
  mlp_forward_reference(agent_mlp_shape(views[1], hidden),
                        genes.data() + policy.layout().agent_offset(1), xb, &lb, &hb, &yb);
  EXPECT_NEAR(action[1], yb, 1e-6);
  EXPECT_LE(std::abs(action[1]), 0.4);
}

TEST(TeamPolicyTest, RejectsViewsOutsideTheModel) {
  FakeRobot robot;
  std::vector<AgentView> bad_actuator = {{"x", {{ObsField::kQpos, 0}}, {3}}};
  EXPECT_THROW(TeamPolicy(&robot.model, bad_actuator, {8}), InputError);
  std::vector<AgentView> bad_index = {{"x", {{ObsField::kQvel, 3}}, {0}}};
  EXPECT_THROW(TeamPolicy(&robot.model, bad_index, {8}), InputError);
  std::vector<AgentView> blind = {{"x", {}, {0}}};
  EXPECT_THROW(TeamPolicy(&robot.model, blind, {8}), InputError);
  std::vector<AgentView> idle = {{"x", {{ObsField::kQpos, 0}}, {}}};
  EXPECT_THROW(TeamPolicy(&robot.model, idle, {8}), InputError);
}

}  // namespace
}  // namespace mixme
