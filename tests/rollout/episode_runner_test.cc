// The episode runner: the one episode loop of the evaluator, the throughput harness, render's
// player and the Python env; the descriptor it computes; the contact-force rule inside
// Robot::reset / Robot::step.

#include "mixme/rollout/episode_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "mixme/core/error.h"
#include "mixme/core/rng.h"
#include "mixme/policy/team_policy.h"
#include "mixme/robots/registry.h"
#include "mixme/rollout/robot_task.h"

namespace mixme {
namespace {

RobotTaskOptions ant_options(DescriptorKind descriptor, bool contact_forces) {
  RobotTaskOptions o;
  o.robot = "ant";
  o.single_agent = contact_forces;  // the single-agent view reads cfrc_ext when observed
  o.episode_length = 60;
  o.hidden = {8};
  o.threads = 2;
  o.descriptor = descriptor;
  o.robot_options.contact_forces = contact_forces;
  return o;
}

void expect_same(double a, double b, const std::string& what) {
  if (std::isnan(a)) {
    EXPECT_TRUE(std::isnan(b)) << what;
  } else {
    EXPECT_EQ(a, b) << what;
  }
}

// evaluate_episodes equals the runner driven by hand, bit for bit, for every descriptor.
TEST(EpisodeRunnerTest, EvaluatorResultsAreTheRunnersBitForBit) {
  for (DescriptorKind kind : descriptor_table()) {
    for (bool contact_forces : {false, true}) {
      RobotTask task(ant_options(kind, contact_forces));
      TeamBatch teams(task.spec().layout, 3);
      task.initialise(&teams, 5);
      const std::vector<std::uint64_t> cells = {4, 9, 11};
      const EpisodeResults results = task.evaluate_episodes(teams, cells, 7, 2);

      EpisodeRunner runner(task.robot(), task.descriptor());
      TeamPolicy policy(task.robot().model(), task.views(), task.options().hidden);
      policy.bind(runner.data());
      std::vector<double> action(task.robot().num_actuators());
      std::vector<double> descriptor(task.descriptor().dim());
      for (std::size_t t = 0; t < 3; ++t) {
        policy.set_team(teams.team(t));
        for (int e = 0; e < 2; ++e) {
          Rng rng = Rng::stream(7, Purpose::kEvaluation, cells[t], e);
          runner.reset(rng);
          const EpisodeOutcome outcome = run_episode(runner, policy, action.data(), 60);
          runner.write_descriptor(descriptor.data());
          const std::string what = std::string(descriptor_kind_name(kind)) +
                                   (contact_forces ? " +forces" : "") + " team " +
                                   std::to_string(t) + " episode " + std::to_string(e);
          expect_same(results.episode_fitness(t, e), outcome.fitness, what);
          EXPECT_EQ(results.length[t * 2 + e], outcome.length) << what;
          for (std::size_t k = 0; k < descriptor.size(); ++k) {
            EXPECT_EQ(results.episode_descriptor(t, e)[k], descriptor[k]) << what;
          }
        }
      }
    }
  }
}

// Robot::reset leaves cfrc_ext as mj_rnePostConstraint computes it for the reset state when
// the observation reads it, so every caller's first observation is training's.
TEST(EpisodeRunnerTest, ResetLeavesContactForcesValidWhenObserved) {
  RobotOptions options;
  options.contact_forces = true;
  const auto ant = make_robot("ant", options);
  ASSERT_TRUE(ant->full_view().needs_contact_forces());
  EpisodeRunner runner(*ant, make_descriptor(*ant, parse_descriptor_kind("feet_contact")));
  const mjModel* m = ant->model();
  std::vector<double> after_reset(6 * m->nbody), recomputed(6 * m->nbody);
  bool any_force = false;
  for (int e = 0; e < 8; ++e) {
    // A state with the feet on the floor first, so stale forces would show.
    Rng warm = Rng::stream(1, Purpose::kEvaluation, 0, e);
    runner.reset(warm);
    std::vector<double> zero(ant->num_actuators(), 0.0);
    for (int t = 0; t < 20; ++t) runner.step(zero.data());
    Rng rng = Rng::stream(2, Purpose::kEvaluation, 0, e);
    runner.reset(rng);
    mjData* d = runner.data();
    std::copy(d->cfrc_ext, d->cfrc_ext + 6 * m->nbody, after_reset.begin());
    mj_rnePostConstraint(m, d);
    std::copy(d->cfrc_ext, d->cfrc_ext + 6 * m->nbody, recomputed.begin());
    EXPECT_EQ(after_reset, recomputed) << "episode " << e;
    any_force |= std::any_of(recomputed.begin(), recomputed.end(), [](double f) { return f != 0; });
  }
  EXPECT_TRUE(any_force) << "no reset state had a contact force: the check is vacuous";
}

// final_xy = the torso's x-y position after the last step, clipped to [-30, 30].
TEST(EpisodeRunnerTest, FinalXyIsTheTorsoAfterTheLastStepClipped) {
  const auto ant = make_robot("ant");
  EpisodeRunner runner(*ant, make_descriptor(*ant, parse_descriptor_kind("final_xy")));
  Rng rng = Rng::stream(4, Purpose::kEvaluation, 0, 0);
  runner.reset(rng);
  std::vector<double> action(ant->num_actuators());
  double xy[2];
  for (int t = 0; t < 25; ++t) {
    for (std::size_t i = 0; i < action.size(); ++i) action[i] = 0.9 * std::sin(0.4 * t + i);
    runner.step(action.data());
    runner.write_descriptor(xy);
    EXPECT_EQ(xy[0], runner.data()->xpos[3 * ant->main_body()]);
    EXPECT_EQ(xy[1], runner.data()->xpos[3 * ant->main_body() + 1]);
  }
  // Far away: clipped to QDax's bounds.
  mjData* d = runner.data();
  d->qpos[0] = 100.0;
  d->qpos[1] = -100.0;
  mj_forward(ant->model(), d);
  runner.step(action.data());
  runner.write_descriptor(xy);
  EXPECT_EQ(xy[0], 30.0);
  EXPECT_EQ(xy[1], -30.0);
}

// feet_contact = fraction of the steps taken with each event; before any step, zeros.
TEST(EpisodeRunnerTest, FeetContactCountsEventsPerStepTaken) {
  const auto ant = make_robot("ant");
  EpisodeRunner runner(*ant, make_descriptor(*ant, parse_descriptor_kind("feet_contact")));
  Rng rng = Rng::stream(4, Purpose::kEvaluation, 0, 0);
  runner.reset(rng);
  std::vector<double> descriptor(4, -1.0), zero(ant->num_actuators(), 0.0);
  runner.write_descriptor(descriptor.data());
  EXPECT_EQ(descriptor, std::vector<double>(4, 0.0));
  std::vector<int> counts(4, 0);
  double fitness = 0.0;
  std::vector<double> terms(ant->term_names().size(), 0.0);
  for (int t = 0; t < 30; ++t) {
    const StepResult r = runner.step(zero.data());
    fitness += r.reward;
    for (std::size_t k = 0; k < terms.size(); ++k) terms[k] += runner.step_terms()[k];
    for (int f = 0; f < 4; ++f) counts[f] += (r.event_mask >> f) & 1u;
  }
  runner.write_descriptor(descriptor.data());
  for (int f = 0; f < 4; ++f) EXPECT_EQ(descriptor[f], counts[f] / 30.0);
  EXPECT_EQ(runner.fitness(), fitness);
  EXPECT_EQ(runner.episode_terms(), terms);
  EXPECT_EQ(runner.steps(), 30);
}

// The task's spec follows the descriptor and the reward.
TEST(EpisodeRunnerTest, TaskSpecHasTheDescriptorBoundsAndTheRewardsOffset) {
  RobotTaskOptions o = ant_options(parse_descriptor_kind("final_xy"), false);
  o.episode_length = 300;
  o.threads = 1;
  o.robot_options.reward = parse_reward_kind("omni");
  RobotTask omni(o);
  EXPECT_EQ(omni.spec().descriptor_dim, 2u);
  EXPECT_EQ(omni.spec().descriptor_low, std::vector<double>(2, -30.0));
  EXPECT_EQ(omni.spec().descriptor_high, std::vector<double>(2, 30.0));
  EXPECT_EQ(omni.spec().qd_offset, 300 * -omni.robot().min_reward_per_step());
  EXPECT_NEAR(omni.spec().qd_offset, 300 * (4.0 + 5e-4 * 6 * 13), 1e-9);
  o.descriptor = parse_descriptor_kind("feet_contact");
  o.robot_options.reward = parse_reward_kind("forward");
  RobotTask forward(o);
  EXPECT_EQ(forward.spec().descriptor_dim, 4u);
  EXPECT_NEAR(forward.spec().qd_offset, 300 * (2.0 + 4.0 + 5e-4 * 6 * 13), 1e-9);

  RobotTaskOptions planar;
  planar.robot = "hopper";
  planar.threads = 1;
  planar.descriptor = parse_descriptor_kind("final_xy");
  EXPECT_THROW(RobotTask{planar}, InputError);
}

}  // namespace
}  // namespace mixme
