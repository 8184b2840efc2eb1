// simple_spread against the test vectors of tests/particles/make_vectors.py (our numpy
// implementation of the pinned reference's formulas, PettingZoo's MPE): positions,
// velocities, observations and rewards after every step, to 1e-9.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mixme/particles/spread_world.h"

namespace mixme {
namespace {

constexpr double kTol = 1e-9;

struct VectorStep {
  std::vector<double> action, pos, vel, obs, rewards;
  double team = 0.0;
  int colliding = 0;
};

struct VectorFile {
  std::size_t agents = 0;
  std::string actions;
  double local_ratio = 0.0;
  int steps = 0;
  std::vector<double> pos, vel, landmarks, obs;
  std::vector<VectorStep> trajectory;
};

std::vector<double> read_values(std::istringstream& line) {
  std::vector<double> out;
  std::string token;
  while (line >> token) out.push_back(std::stod(token));
  return out;
}

VectorFile load(const std::string& name) {
  const std::string path = std::string(MIXME_SOURCE_DIR) + "/tests/particles/vectors/" + name;
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  VectorFile v;
  std::string text;
  bool ended = false;
  while (std::getline(in, text)) {
    if (text.empty() || text[0] == '#') continue;
    std::istringstream line(text);
    std::string key;
    line >> key;
    if (key == "agents")
      line >> v.agents;
    else if (key == "actions")
      line >> v.actions;
    else if (key == "local_ratio")
      line >> v.local_ratio;
    else if (key == "steps")
      line >> v.steps;
    else if (key == "initial_agent_pos")
      v.pos = read_values(line);
    else if (key == "initial_agent_vel")
      v.vel = read_values(line);
    else if (key == "landmark_pos")
      v.landmarks = read_values(line);
    else if (key == "initial_obs")
      v.obs = read_values(line);
    else if (key == "step")
      v.trajectory.emplace_back();
    else if (key == "action")
      v.trajectory.back().action = read_values(line);
    else if (key == "pos")
      v.trajectory.back().pos = read_values(line);
    else if (key == "vel")
      v.trajectory.back().vel = read_values(line);
    else if (key == "obs")
      v.trajectory.back().obs = read_values(line);
    else if (key == "rewards")
      v.trajectory.back().rewards = read_values(line);
    else if (key == "team")
      line >> v.trajectory.back().team;
    else if (key == "colliding")
      line >> v.trajectory.back().colliding;
    else if (key == "end")
      ended = true;
    else
      ADD_FAILURE() << "unknown line " << key;
  }
  EXPECT_TRUE(ended) << path << " is cut short";
  return v;
}

void expect_near_all(const std::vector<double>& got, const std::vector<double>& want,
                     const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_NEAR(got[k], want[k], kTol) << what << " [" << k << "]";
  }
}

std::vector<double> all_observations(const SpreadWorld& world) {
  const std::size_t n = world.num_agents(), obs = world.observation_size();
  std::vector<double> out(n * obs);
  for (std::size_t i = 0; i < n; ++i) world.observe(i, out.data() + i * obs);
  return out;
}

class TrajectoryTest : public ::testing::TestWithParam<std::string> {};

TEST_P(TrajectoryTest, MatchesTheReferenceToOneInABillion) {
  const VectorFile v = load(GetParam() + ".txt");
  ASSERT_GE(v.agents, 3u);
  ASSERT_EQ(v.trajectory.size(), static_cast<std::size_t>(v.steps));
  SpreadWorld world(v.agents, v.local_ratio);
  world.set_state(v.pos.data(), v.vel.data(), v.landmarks.data());
  expect_near_all(all_observations(world), v.obs, "initial observation");
  const SpreadActions actions = parse_spread_actions(v.actions);
  int total_pairs = 0;
  for (std::size_t t = 0; t < v.trajectory.size(); ++t) {
    const VectorStep& s = v.trajectory[t];
    ASSERT_EQ(s.action.size(), v.agents * SpreadConstants::kActionSize);
    world.step_actions(actions, s.action.data());
    const std::string at = " after step " + std::to_string(t + 1);
    expect_near_all(world.agent_pos(), s.pos, "positions" + at);
    expect_near_all(world.agent_vel(), s.vel, "velocities" + at);
    expect_near_all(all_observations(world), s.obs, "observations" + at);
    expect_near_all(world.rewards().agent, s.rewards, "agent rewards" + at);
    EXPECT_NEAR(world.rewards().team, s.team, kTol) << "team reward" << at;
    EXPECT_EQ(static_cast<int>(world.rewards().colliding_pairs), s.colliding) << at;
    total_pairs += s.colliding;
  }
  EXPECT_GT(total_pairs, 0) << "the vector should exercise collisions";
}

INSTANTIATE_TEST_SUITE_P(Vectors, TrajectoryTest,
                         ::testing::Values("n3_continuous", "n3_discrete", "n6_continuous",
                                           "n6_discrete"));

}  // namespace
}  // namespace mixme
