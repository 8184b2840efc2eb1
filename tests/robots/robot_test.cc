// The Robot base: model loading, feet and leg resolution, simulate() and divergence.
#include "mixme/robots/robot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <thread>
#include <vector>

#include "../support/common_test_names.h"
#include "../support/input_error.h"
#include "fixture_robot.h"
#include "mixme/core/error.h"

namespace mixme {
namespace {

using testing_fixture::FixtureRobot;

class BrokenRobot : public Robot {
 public:
  explicit BrokenRobot(const std::string& file) { load_model(file, {}); }
  void reset_state(mjData*, Rng&) const override {}
  StepResult step_rules(mjData* d, const double* a, double*) const override {
    return simulate(d, a);
  }
};

TEST(RobotBase, ModelThatDoesNotCompileReportsMuJoCosMessage) {
  testing_fixture::ScopedModelsDir models;
  std::ofstream(models.dir() + "/mixme_broken.xml")
      << "<mujoco><worldbody><body><joint type=\"bogus\"/></body></worldbody></mujoco>";
  EXPECT_THAT(error_of([&] { BrokenRobot robot("mixme_broken.xml"); }),
              AllOf(HasSubstr("mixme_broken.xml"), HasSubstr("bogus")));
}

TEST(RobotBase, MissingFootOrLegNamesTheModelsChoices) {
  FixtureRobot robot;
  EXPECT_THAT(error_of([&] {
                robot.set_feet({"foot", "paw"});
              }),
              AllOf(HasSubstr("'paw'"), HasSubstr("world, base, head, upper, lower, foot, tail")));
  EXPECT_THAT(error_of([&] { robot.set_leg({"m_elbow"}); }),
              HasSubstr("m_knee, m_wag, m_ankle, m_hip"));
}

TEST(RobotBase, ResolvesFeetAndLeg) {
  FixtureRobot robot;
  const mjModel* m = robot.model();
  EXPECT_EQ(robot.foot_bodies(), (std::vector<int>{mj_name2id(m, mjOBJ_BODY, "foot"),
                                                   mj_name2id(m, mjOBJ_BODY, "base")}));
  EXPECT_EQ(robot.leg_actuators(), (std::vector<int>{0, 2}));
  EXPECT_DOUBLE_EQ(robot.dt(), 0.02);
}

TEST(RobotBase, SimulateAppliesActionForFrameSkipSubsteps) {
  FixtureRobot robot;
  auto data = robot.make_data();
  mjData* d = data.get();
  mj_resetData(robot.model(), d);
  const std::vector<double> action = {0.5, -0.25, 2.0, 0.0};
  const StepResult r = robot.step(d, action.data(), nullptr);
  EXPECT_FALSE(r.diverged);
  EXPECT_FALSE(r.terminated);
  EXPECT_NEAR(d->time, 4 * 0.005, 1e-12);
  for (int a = 0; a < 4; ++a) EXPECT_EQ(d->ctrl[a], action[a]);
  EXPECT_NEAR(d->actuator_force[2], 1.0, 1e-12);  // clamped to ctrlrange by MuJoCo
}

TEST(RobotBase, NonFiniteActionIsDivergenceWithoutStepping) {
  FixtureRobot robot;
  auto data = robot.make_data();
  mjData* d = data.get();
  mj_resetData(robot.model(), d);
  const std::vector<double> action = {0.0, std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};
  const StepResult r = robot.step(d, action.data(), nullptr);
  EXPECT_TRUE(r.diverged);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(d->time, 0.0);
}

TEST(RobotBase, BadStateIsDivergenceAndMuJoCoWarningsAreCounted) {
  FixtureRobot robot;
  auto data = robot.make_data();
  mjData* d = data.get();
  mj_resetData(robot.model(), d);
  const std::uint64_t before = mujoco_warning_count();
  const std::vector<double> zero(4, 0.0);
  // A huge velocity: MuJoCo's mj_checkVel resets the data (and warns) on the first substep.
  d->qvel[4] = 1e20;
  StepResult r = robot.step(d, zero.data(), nullptr);
  EXPECT_TRUE(r.diverged);
  EXPECT_TRUE(r.terminated);
  EXPECT_GT(mujoco_warning_count(), before);
  // A NaN in qpos: the same.
  mj_resetData(robot.model(), d);
  d->qpos[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(robot.step(d, zero.data(), nullptr).diverged);
  // A healthy step after reset is not divergence, even though warnings were raised before.
  mj_resetData(robot.model(), d);
  EXPECT_FALSE(robot.step(d, zero.data(), nullptr).diverged);
}

// One robot shared by threads, each with its own mjData, all diverging at once: every
// thread sees its divergence and the warning route counts them without crashing.
TEST(RobotBase, ConcurrentDivergenceIsReportedPerThread) {
  const FixtureRobot robot;
  constexpr int kThreads = 4;
  const std::uint64_t before = mujoco_warning_count();
  std::vector<int> diverged(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      auto data = robot.make_data();
      const std::vector<double> zero(4, 0.0);
      for (int episode = 0; episode < 25; ++episode) {
        mj_resetData(robot.model(), data.get());
        data->qvel[5] = std::numeric_limits<double>::infinity();
        diverged[t] += robot.step(data.get(), zero.data(), nullptr).diverged;
      }
    });
  }
  for (auto& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(diverged[t], 25);
  EXPECT_GE(mujoco_warning_count() - before, 100u);
}

}  // namespace
}  // namespace mixme
