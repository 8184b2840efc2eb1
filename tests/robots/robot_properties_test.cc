// Properties every registered robot must have, one suite parameterised over the registry (and
// over sized_robot_examples() for the many-agent robots): sizes and actuator ownership, seeded
// resets, bit-identical trajectories, divergence handling, the QD offset over random episodes,
// and the gravity and leg perturbations. A robot's own test file holds only its particular
// facts (model numbers, reward recomputation, termination bounds, long offset searches).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "mixme/core/rng.h"
#include "mixme/robots/factorisation.h"
#include "mixme/robots/registry.h"
#include "step_checks.h"

namespace mixme {
namespace {

using testing::com_height_drop;

struct RobotCase {
  std::string robot;
  std::string partition;  // "" = a fixed-body robot
  std::string label() const { return partition.empty() ? robot : robot + "_" + partition; }
};

std::vector<RobotCase> registered_robots() {
  std::vector<RobotCase> cases;
  for (const std::string& name : robot_names()) {
    const std::vector<std::string> sizes = sized_robot_examples(name);
    if (sizes.empty()) cases.push_back({name, ""});
    for (const std::string& partition : sizes) cases.push_back({name, partition});
  }
  return cases;
}

class RobotProperties : public ::testing::TestWithParam<RobotCase> {
 protected:
  std::unique_ptr<Robot> build(double gravity = 1.0, double leg_strength = 1.0) const {
    RobotOptions options;
    options.partition = GetParam().partition;
    options.perturbation.gravity = gravity;
    options.perturbation.leg_strength = leg_strength;
    return make_robot(GetParam().robot, options);
  }
};

// The fixed action sequence of this test: step t, actuator i (testing::sine_action).
double scripted_action(int t, int i) { return testing::sine_action(t, i, 0.37, 1.3); }

// qpos after each of `steps` scripted steps from the reset drawn from `seed`; actuators not in
// `driven` (if given) get 0.
std::vector<double> trajectory(const Robot& robot, std::uint64_t seed, int steps,
                               const std::vector<bool>* driven = nullptr) {
  auto d = robot.make_data();
  Rng rng = Rng::stream(seed, Purpose::kEnvReset, 1, 3);
  robot.reset(d.get(), rng);
  std::vector<double> action(robot.num_actuators()), terms(robot.term_names().size());
  std::vector<double> qpos;
  for (int t = 0; t < steps; ++t) {
    for (int i = 0; i < robot.num_actuators(); ++i)
      action[i] = (!driven || (*driven)[i]) ? scripted_action(t, i) : 0.0;
    robot.step(d.get(), action.data(), terms.data());
    qpos.insert(qpos.end(), d->qpos, d->qpos + robot.model()->nq);
  }
  return qpos;
}

TEST_P(RobotProperties, SizesAndEveryActuatorOwnedByExactlyOneAgent) {
  const auto robot = build();
  const int nu = robot->num_actuators();
  EXPECT_EQ(robot->name(), GetParam().robot);
  ASSERT_GT(nu, 0);
  EXPECT_GT(robot->dt(), 0.0);
  EXPECT_FALSE(robot->term_names().empty());
  EXPECT_GT(robot->full_view().obs_size(), 0);
  std::vector<int> all(nu);
  for (int a = 0; a < nu; ++a) all[a] = a;
  EXPECT_EQ(robot->full_view().actuators, all);
  for (int a = 0; a < nu; ++a) {
    EXPECT_LT(robot->model()->actuator_ctrlrange[2 * a],
              robot->model()->actuator_ctrlrange[2 * a + 1]);
  }

  const JointGraph& graph = robot->joint_graph();
  ASSERT_TRUE(graph.partitions.count(graph.default_partition)) << graph.default_partition;
  if (!GetParam().partition.empty()) EXPECT_EQ(graph.default_partition, GetParam().partition);
  for (const auto& [partition, agents] : graph.partitions) {
    const auto views = factorise(*robot, partition);
    ASSERT_EQ(views.size(), agents.size()) << partition;
    std::vector<int> owners(nu, 0);
    for (const AgentView& v : views) {
      EXPECT_GT(v.obs_size(), 0) << partition;
      EXPECT_GT(v.act_size(), 0) << partition;
      for (int a : v.actuators) ++owners[a];
    }
    EXPECT_EQ(owners, std::vector<int>(nu, 1)) << partition;
  }

  // Descriptor: 1..32 named entries (one mask bit each); feet, if any, name them.
  ASSERT_GE(robot->event_names().size(), 1u);
  EXPECT_LE(robot->event_names().size(), 32u);
  const auto& names = robot->event_names();
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  if (!robot->foot_bodies().empty()) {
    ASSERT_EQ(robot->foot_bodies().size(), names.size());
    for (std::size_t f = 0; f < names.size(); ++f)
      EXPECT_EQ(names[f], mj_id2name(robot->model(), mjOBJ_BODY, robot->foot_bodies()[f]));
  }
}

TEST_P(RobotProperties, ResetIsSeededNoisyAndFinite) {
  const auto robot = build();
  const mjModel* m = robot->model();
  auto a = robot->make_data(), b = robot->make_data();
  auto draw = [&](mjData* d, std::uint64_t seed) {
    Rng rng = Rng::stream(seed, Purpose::kEnvReset, 0, 0);
    robot->reset(d, rng);
    return std::vector<double>(d->qpos, d->qpos + m->nq);
  };
  const auto first = draw(a.get(), 5);
  EXPECT_EQ(first, draw(b.get(), 5));
  EXPECT_EQ(std::vector<double>(a->qvel, a->qvel + m->nv),
            std::vector<double>(b->qvel, b->qvel + m->nv));
  EXPECT_NE(first, draw(b.get(), 6));
  for (double q : first) EXPECT_TRUE(std::isfinite(q));
  EXPECT_EQ(a->time, 0.0);
}

TEST_P(RobotProperties, SameSeedSameTrajectoryBitForBit) {
  const auto robot = build();
  const auto a = trajectory(*robot, 21, 100);
  EXPECT_EQ(a, trajectory(*robot, 21, 100));
  EXPECT_EQ(a, trajectory(*build(), 21, 100));  // a second robot built alike
  EXPECT_NE(a, trajectory(*robot, 22, 100));
}

TEST_P(RobotProperties, NonFiniteActionOrStateDivergesWithoutCrashing) {
  const auto robot = build();
  const mjModel* m = robot->model();
  auto d = robot->make_data();
  std::vector<double> action(robot->num_actuators(), 0.0);
  std::vector<double> terms(robot->term_names().size());
  Rng rng = Rng::stream(9, Purpose::kEnvReset, 0, 0);
  for (double value :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    robot->reset(d.get(), rng);
    action.back() = value;
    std::fill(terms.begin(), terms.end(), 1.0);
    StepResult r = robot->step(d.get(), action.data(), terms.data());
    EXPECT_TRUE(r.diverged);
    EXPECT_TRUE(r.terminated);
    EXPECT_EQ(r.reward, 0.0);
    EXPECT_EQ(terms, std::vector<double>(terms.size(), 0.0));
    action.back() = 0.0;

    robot->reset(d.get(), rng);
    d->qvel[m->nv - 1] = value;
    r = robot->step(d.get(), action.data(), terms.data());
    EXPECT_TRUE(r.diverged);
    EXPECT_TRUE(r.terminated);

    robot->reset(d.get(), rng);
    d->qpos[m->nq - 1] = value;
    EXPECT_TRUE(robot->step(d.get(), action.data(), terms.data()).diverged);
  }
  // The same data is usable after a reset.
  robot->reset(d.get(), rng);
  EXPECT_FALSE(robot->step(d.get(), action.data(), terms.data()).diverged);
}

// Random actions: every step's reward is the sum of its terms, the descriptor events stay in
// the descriptor's bits, and the QD offset keeps each 300-step return non-negative.
TEST_P(RobotProperties, OffsetKeepsRandomEpisodeReturnsNonNegative) {
  const auto robot = build();
  ASSERT_LT(robot->min_reward_per_step(), 0.0);
  auto d = robot->make_data();
  std::vector<double> action(robot->num_actuators()), terms(robot->term_names().size());
  const unsigned valid_bits =
      robot->event_names().size() >= 32 ? ~0u : (1u << robot->event_names().size()) - 1u;
  constexpr int kLength = 300;
  for (int episode = 0; episode < 4; ++episode) {
    Rng reset_rng = Rng::stream(10, Purpose::kEnvReset, 0, episode);
    Rng action_rng = Rng::stream(10, Purpose::kTask, 0, episode);
    robot->reset(d.get(), reset_rng);
    double episode_return = 0.0;
    for (int t = 0; t < kLength; ++t) {
      for (double& a : action) a = action_rng.uniform(-1.0, 1.0);
      const StepResult r = robot->step(d.get(), action.data(), terms.data());
      ASSERT_FALSE(r.diverged) << "episode " << episode << " step " << t;
      double sum = 0.0;
      for (double term : terms) sum += term;
      EXPECT_NEAR(r.reward, sum, 1e-9 * (1.0 + std::abs(sum)));
      EXPECT_EQ(r.event_mask & ~valid_bits, 0u);
      episode_return += r.reward;
      if (r.terminated) break;
    }
    EXPECT_GE(episode_return - kLength * robot->min_reward_per_step(), 0.0) << episode;
  }
}

TEST_P(RobotProperties, ZeroLegStrengthDisablesTheDysfunctionLegOnly) {
  const auto normal = build();
  const auto broken = build(1.0, 0.0);
  ASSERT_FALSE(broken->leg_actuators().empty());
  EXPECT_EQ(broken->leg_actuators(), normal->leg_actuators());
  const int nu = broken->num_actuators();
  std::vector<bool> leg(nu, false);
  for (int a : broken->leg_actuators()) leg[a] = true;
  for (int a = 0; a < nu; ++a) {
    EXPECT_EQ(broken->model()->actuator_gear[6 * a],
              leg[a] ? 0.0 : normal->model()->actuator_gear[6 * a])
        << a;
  }
  // Driving only the dysfunction leg then changes nothing: same bits as zero action.
  const std::vector<bool> none(nu, false);
  EXPECT_EQ(trajectory(*broken, 12, 30, &leg), trajectory(*broken, 12, 30, &none));
  EXPECT_NE(trajectory(*normal, 12, 30, &leg), trajectory(*normal, 12, 30, &none));
}

// True if some degree of freedom moves the centre of mass vertically (at qpos0), i.e. gravity
// can act on the robot; a swimmer confined to the floor plane has none.
bool moves_vertically(const Robot& robot) {
  const mjModel* m = robot.model();
  auto d = robot.make_data();
  mj_resetData(m, d.get());
  mj_forward(m, d.get());
  std::vector<mjtNum> jac(3 * m->nv);
  mj_jacSubtreeCom(m, d.get(), jac.data(), 0);
  for (int i = 0; i < m->nv; ++i) {
    if (jac[2 * m->nv + i] != 0.0) return true;
  }
  return false;
}

TEST_P(RobotProperties, GravityMultiplierScalesGravity) {
  const auto normal = build();
  const auto floating = build(0.0, 1.0);
  const auto heavy = build(2.5, 1.0);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(floating->model()->opt.gravity[k], 0.0);
    EXPECT_EQ(heavy->model()->opt.gravity[k], 2.5 * normal->model()->opt.gravity[k]);
  }
  const int steps = static_cast<int>(std::ceil(0.5 / normal->dt()));  // 0.5 s
  if (moves_vertically(*normal)) {
    // Under gravity the centre of mass sinks (the robots start above or on the floor and
    // settle); without it, internal forces cannot move the centre of mass.
    EXPECT_GT(com_height_drop(*normal, steps), 1e-3);
    EXPECT_NEAR(com_height_drop(*floating, steps), 0.0, 1e-3);
  } else {
    // Planar in the floor plane: gravity does no work, the motion is the same bits.
    EXPECT_EQ(trajectory(*floating, 4, steps), trajectory(*normal, 4, steps));
    EXPECT_EQ(trajectory(*heavy, 4, steps), trajectory(*normal, 4, steps));
  }
}

// The generalisation study's extreme multipliers: every robot builds and steps finitely.
TEST_P(RobotProperties, ExtremePerturbationsBuildAndStayFinite) {
  for (const auto& [gravity, leg] :
       std::vector<std::pair<double, double>>{{0.25, 1.0}, {4.75, 1.0}, {1.0, 0.0}, {1.0, 4.5}}) {
    const auto robot = build(gravity, leg);
    auto d = robot->make_data();
    Rng rng = Rng::stream(3, Purpose::kEnvReset, 0, 0);
    robot->reset(d.get(), rng);
    std::vector<double> action(robot->num_actuators()), terms(robot->term_names().size());
    for (int t = 0; t < 100; ++t) {
      for (double& a : action) a = rng.uniform(-1.0, 1.0);
      const StepResult r = robot->step(d.get(), action.data(), terms.data());
      ASSERT_FALSE(r.diverged) << "gravity " << gravity << " leg " << leg << " step " << t;
      ASSERT_TRUE(std::isfinite(r.reward));
      if (r.terminated) break;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, RobotProperties, ::testing::ValuesIn(registered_robots()),
                         [](const auto& info) { return info.param.label(); });

}  // namespace
}  // namespace mixme
