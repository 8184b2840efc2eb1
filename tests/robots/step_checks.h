#pragma once
// Episodes the robot tests share: a fixed sinusoidal action sequence, zero action from a seeded
// reset (does the robot fall, settle, come to rest?) or from qpos0 (how far does its centre of mass
// sink?), two robots reset alike to be stepped side by side, and the forward + healthy - control
// terms of Hopper-v5 and Walker2d-v5 recomputed from the state. Each robot's test asserts its own
// numbers on what they return.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "mixme/core/rng.h"
#include "mixme/robots/robot.h"

namespace mixme::testing {

// A fixed, varied action sequence in [-1, 1]: at step t actuator i follows its own sinusoid,
// sin(rate * t + phase * i). Each robot's test picks its own rate and phase.
inline double sine_action(int t, int i, double rate, double phase) {
  return std::sin(rate * t + phase * i);
}
// The sine_action of each of nu actuators at step t.
inline std::vector<double> sine_actions(int t, int nu, double rate, double phase) {
  std::vector<double> action(nu);
  for (int i = 0; i < nu; ++i) action[i] = sine_action(t, i, rate, phase);
  return action;
}

// A robot's data after a reset drawn from stream (seed, kEnvReset, 0, 0).
inline DataPtr reset_data(const Robot& robot, std::uint64_t seed) {
  DataPtr d = robot.make_data();
  Rng rng = Rng::stream(seed, Purpose::kEnvReset, 0, 0);
  robot.reset(d.get(), rng);
  return d;
}

// A state placed by hand: the reset drawn from stream (seed, kEnvReset, 0, 0) with every
// velocity zeroed, then place(d) (sets the qpos, or a qvel, under test), then mj_forward.
inline void place_from_reset(const Robot& robot, mjData* d, std::uint64_t seed,
                             const std::function<void(mjData*)>& place) {
  Rng rng = Rng::stream(seed, Purpose::kEnvReset, 0, 0);
  robot.reset(d, rng);
  mju_zero(d->qvel, robot.model()->nv);
  place(d);
  mj_forward(robot.model(), d);
}

// What `steps` zero-action steps did from the reset drawn from stream (seed, kEnvReset, 0, 0).
struct ZeroActionRun {
  int first_termination = -1;      // the first step that terminated, -1 if none
  int diverged_at = -1;            // the step that diverged (the run stops there), -1 if none
  unsigned late_events = 0;        // the event masks of steps >= late_from, or-ed
  std::vector<double> last_terms;  // the reward terms of the last step
};

// Steps on past a termination (a terminated robot keeps its physics), so a test can see where
// it comes to rest; d holds the final state.
inline ZeroActionRun run_zero_action(const Robot& robot, mjData* d, std::uint64_t seed, int steps,
                                     int late_from) {
  Rng rng = Rng::stream(seed, Purpose::kEnvReset, 0, 0);
  robot.reset(d, rng);
  const std::vector<double> zero(robot.num_actuators(), 0.0);
  std::vector<double> terms(robot.term_names().size());
  ZeroActionRun run;
  for (int t = 0; t < steps; ++t) {
    const StepResult r = robot.step(d, zero.data(), terms.data());
    if (r.diverged) {
      run.diverged_at = t;
      break;
    }
    if (r.terminated && run.first_termination < 0) run.first_termination = t;
    if (t >= late_from) run.late_events |= r.event_mask;
  }
  run.last_terms = terms;
  return run;
}

// A planar robot (Hopper, Walker2d) without actuation: 1500 zero-action steps from the reset of
// seed 5, on past the termination (run_zero_action). It never diverges, the episode ends between
// steps 21 and 299, and it comes to rest on the floor: torso height qpos[1] < height, the event
// mask of the last 100 steps is late_events, every |qvel| < speed.
inline void expect_falls_and_comes_to_rest(const Robot& robot, double height, unsigned late_events,
                                           double speed) {
  auto d = robot.make_data();
  const ZeroActionRun run = run_zero_action(robot, d.get(), 5, 1500, 1400);
  ASSERT_EQ(run.diverged_at, -1);
  EXPECT_GT(run.first_termination, 20);
  EXPECT_LT(run.first_termination, 300);
  EXPECT_LT(d->qpos[1], height);
  EXPECT_EQ(run.late_events, late_events);
  for (int i = 0; i < robot.model()->nv; ++i) {
    EXPECT_LT(std::abs(d->qvel[i]), speed) << "qvel " << i;
  }
}

// Two robots (the same model under other options) reset from the same stream (seed,
// kEnvReset, 0, 0): their data, ready to be stepped side by side.
struct TwinStates {
  DataPtr a;
  DataPtr b;
};
inline TwinStates reset_twins(const Robot& a, const Robot& b, std::uint64_t seed) {
  return {reset_data(a, seed), reset_data(b, seed)};
}

// How far the whole-model centre of mass sinks over `steps` zero-action control steps from
// qpos0 (positive = down).
inline double com_height_drop(const Robot& robot, int steps) {
  auto data = robot.make_data();
  mjData* d = data.get();
  mj_resetData(robot.model(), d);
  mj_forward(robot.model(), d);
  const double z0 = d->subtree_com[2];
  const std::vector<double> zero(robot.num_actuators(), 0.0);
  // One spare term, so that a robot without terms still gets a valid pointer.
  std::vector<double> terms(robot.term_names().size() + 1);
  for (int s = 0; s < steps; ++s) robot.step(d, zero.data(), terms.data());
  mj_forward(robot.model(), d);
  return z0 - d->subtree_com[2];
}

// Up to 200 steps from the reset of stream (3, kEnvReset, 0, 0) with the raw actions
// action(t, i) (they may leave the ctrlrange): the terms are forward = dx/dt of qpos[0],
// healthy = 1 while healthy(d) else 0, control = -1e-3 sum a^2, the reward is their sum and
// the episode terminates when unhealthy. Returns the steps taken before the termination.
inline int expect_forward_healthy_control_terms(
    const Robot& robot, const std::function<double(int t, int i)>& action_at,
    const std::function<bool(const mjData*)>& healthy_rule) {
  auto data = reset_data(robot, 3);
  mjData* d = data.get();
  const int nu = robot.num_actuators();
  std::vector<double> action(nu), terms(3);
  int steps = 0;
  for (; steps < 200; ++steps) {
    for (int i = 0; i < nu; ++i) action[i] = action_at(steps, i);
    const double x_before = d->qpos[0];
    const StepResult r = robot.step(d, action.data(), terms.data());
    EXPECT_FALSE(r.diverged) << "step " << steps;
    if (r.diverged) break;
    const bool healthy = healthy_rule(d);
    double control = 0.0;
    for (double a : action) control += a * a;
    EXPECT_NEAR(terms[0], (d->qpos[0] - x_before) / robot.dt(), 1e-12);
    EXPECT_EQ(terms[1], healthy ? 1.0 : 0.0);
    EXPECT_NEAR(terms[2], -1e-3 * control, 1e-15);
    EXPECT_NEAR(r.reward, terms[0] + terms[1] + terms[2], 1e-12);
    EXPECT_EQ(r.terminated, !healthy);
    if (r.terminated) break;
  }
  return steps;
}

}  // namespace mixme::testing
