// Long checks (MIXME_LONG_TESTS=1), one instance per robot: the backward-speed bound behind
// each robot's min_reward_per_step holds against random-action episodes and against a search
// for the fastest sustained backward motion (backward_speed.h). HalfCheetah and Humanoid run
// the periodic-gait search in their own tests.

#include "backward_speed.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <memory>
#include <ostream>
#include <string>

#include "mixme/robots/registry.h"
#include "mixme/robots/robot.h"

namespace mixme {
namespace {

// The forward position each robot's reward differentiates.
double root_x(const mjData* d) { return d->qpos[0]; }
double torso_x(const mjData* d) { return d->xpos[3]; }  // body 1's x (Ant-v5's torso)

struct BackwardSpeedCase {
  const char* label;      // the instance name
  const char* robot;      // make_robot's name
  const char* partition;  // "" = the default
  double (*forward_position)(const mjData*);
  // The offset's allowance besides the backward speed: control_weight * nu for the actions
  // in [-1, 1], plus contact_weight * 6 * (nbody - 1) for Ant-v5's clipped contact forces.
  double control_weight;
  double contact_weight;
  bool random_episodes;  // also the 600 random-action episodes
  int random_controllers;
  int es_steps;
};

// gtest names an instance by its label (not by the bytes of the case).
void PrintTo(const BackwardSpeedCase& c, std::ostream* os) { *os << c.label; }

constexpr BackwardSpeedCase kCases[] = {
    {"hopper", "hopper", "", root_x, 1e-3, 0.0, true, 1000, 3000},
    {"walker2d", "walker2d", "", root_x, 1e-3, 0.0, true, 1000, 3000},
    {"ant", "ant", "", torso_x, 0.5, 5e-4, true, 200, 400},
    {"manyagent_ant_2x1", "manyagent_ant", "2x1", torso_x, 0.5, 5e-4, false, 200, 400},
    {"manyagent_ant_2x3", "manyagent_ant", "2x3", torso_x, 0.5, 5e-4, false, 200, 400},
    {"manyagent_swimmer_2x2", "manyagent_swimmer", "2x2", root_x, 1e-4, 0.0, false, 200, 400},
    {"manyagent_swimmer_16x2", "manyagent_swimmer", "16x2", root_x, 1e-4, 0.0, false, 200, 400},
};

class RobotBackwardSpeed : public ::testing::TestWithParam<BackwardSpeedCase> {
 protected:
  void SetUp() override {
    if (!testing::long_tests_enabled()) GTEST_SKIP() << "MIXME_LONG_TESTS=1";
    RobotOptions options;
    options.partition = GetParam().partition;
    robot_ = make_robot(GetParam().robot, options);
  }
  // The backward speed (m/s) min_reward_per_step allows for.
  double bound() const {
    const mjModel* m = robot_->model();
    return -robot_->min_reward_per_step() -
           (GetParam().control_weight * m->nu + GetParam().contact_weight * 6 * (m->nbody - 1));
  }
  std::unique_ptr<Robot> robot_;
};

TEST_P(RobotBackwardSpeed, BackwardSpeedBoundHoldsOverManyRandomEpisodes) {
  if (!GetParam().random_episodes) GTEST_SKIP() << "the search alone for this robot";
  testing::expect_random_episodes_within_bound(*robot_, GetParam().forward_position, bound(),
                                               GetParam().label);
}

TEST_P(RobotBackwardSpeed, BackwardSpeedSearchStaysWithinTheBound) {
  testing::expect_backward_search_within_bound(*robot_, GetParam().forward_position,
                                               GetParam().random_controllers, GetParam().es_steps,
                                               bound(), GetParam().label);
}

INSTANTIATE_TEST_SUITE_P(Robots, RobotBackwardSpeed, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.label); });

}  // namespace
}  // namespace mixme
