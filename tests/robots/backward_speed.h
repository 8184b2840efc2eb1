#pragma once
// Long checks shared by the robot tests: how fast can a robot move backwards? The QD offset
// behind Robot::min_reward_per_step() assumes a bound on that speed; these searches try to
// break it (random episodes, an open-loop search, a periodic-gait search), and the expect_*
// checks compare what they find with a robot's bound. `x` reads the forward position the
// robot's reward uses.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "mixme/core/rng.h"
#include "mixme/robots/robot.h"

namespace mixme::testing {

using ForwardPosition = std::function<double(const mjData*)>;

inline bool long_tests_enabled() {
  const char* v = std::getenv("MIXME_LONG_TESTS");
  return v != nullptr && std::string(v) == "1";
}

// Over 600 random-action episodes of up to 1000 steps (new action every step, one constant
// action, or a new action every 10 steps), the slowest average forward speed (negative when
// moving backwards). Fails the test if an episode diverges.
inline double slowest_random_forward_speed(const Robot& robot, const ForwardPosition& x) {
  auto d = robot.make_data();
  std::vector<double> action(robot.num_actuators()), terms(robot.term_names().size());
  double slowest = 0.0;
  for (int episode = 0; episode < 600; ++episode) {
    Rng reset_rng = Rng::stream(2, Purpose::kEnvReset, 0, episode);
    Rng action_rng = Rng::stream(2, Purpose::kTask, 0, episode);
    robot.reset(d.get(), reset_rng);
    const double x0 = x(d.get());
    const int mode = episode % 3;
    for (double& a : action) a = action_rng.uniform(-1.0, 1.0);
    int steps = 0;
    while (steps < 1000) {
      if (mode == 0 || (mode == 2 && steps % 10 == 0))
        for (double& a : action) a = action_rng.uniform(-1.0, 1.0);
      const StepResult r = robot.step(d.get(), action.data(), terms.data());
      ++steps;
      EXPECT_FALSE(r.diverged);
      if (r.diverged) return slowest;
      if (r.terminated) break;
    }
    slowest = std::min(slowest, (x(d.get()) - x0) / (steps * robot.dt()));
  }
  return slowest;
}

// An open-loop controller a_i(t) = clamp(A_i sin(2 pi f t + phi_i) + b_i, -1, 1).
struct OpenLoop {
  double frequency = 1.0;  // Hz
  std::vector<double> amplitude, phase, bias;
};

// Backward x displacement of one 300-step episode divided by the full 300-step duration
// (what the offset must cover), positive when moving backwards.
inline double backward_speed(const Robot& robot, const ForwardPosition& x, mjData* d,
                             const OpenLoop& c, std::uint64_t episode) {
  constexpr int kLength = 300;
  Rng rng = Rng::stream(13, Purpose::kEnvReset, 0, episode);
  robot.reset(d, rng);
  const double x0 = x(d);
  std::vector<double> action(robot.num_actuators()), terms(robot.term_names().size());
  for (int t = 0; t < kLength; ++t) {
    for (int i = 0; i < robot.num_actuators(); ++i) {
      const double wave = std::sin(2.0 * M_PI * c.frequency * t * robot.dt() + c.phase[i]);
      action[i] = std::clamp(c.amplitude[i] * wave + c.bias[i], -1.0, 1.0);
    }
    if (robot.step(d, action.data(), terms.data()).terminated) break;
  }
  return (x0 - x(d)) / (kLength * robot.dt());
}

struct BackwardSearchResult {
  double best_speed = 0.0;   // fastest backward speed found
  double fresh_speed = 0.0;  // the best controller from 20 other initial states
};

// `random_controllers` random open-loop controllers, then a (1+1)-ES (step 0.1) of
// `es_steps` from the best, searching for the fastest sustained backward motion.
inline BackwardSearchResult search_backward_speed(const Robot& robot, const ForwardPosition& x,
                                                  int random_controllers, int es_steps) {
  const int nu = robot.num_actuators();
  auto d = robot.make_data();
  Rng rng = Rng::stream(13, Purpose::kTask, 0, 0);
  OpenLoop best;
  double best_speed = -1e9;
  auto consider = [&](const OpenLoop& c, std::uint64_t episode) {
    const double speed = backward_speed(robot, x, d.get(), c, episode);
    if (speed > best_speed) {
      best_speed = speed;
      best = c;
    }
  };
  std::uint64_t episode = 0;
  for (int k = 0; k < random_controllers; ++k) {
    OpenLoop c;
    c.frequency = rng.uniform(0.5, 5.0);
    for (int i = 0; i < nu; ++i) {
      c.amplitude.push_back(rng.uniform(0.0, 1.0));
      c.phase.push_back(rng.uniform(0.0, 2.0 * M_PI));
      c.bias.push_back(rng.uniform(-1.0, 1.0));
    }
    consider(c, episode++);
  }
  for (int k = 0; k < es_steps; ++k) {
    OpenLoop c = best;
    c.frequency = std::clamp(c.frequency + 0.1 * 4.5 * rng.normal(), 0.5, 5.0);
    for (int i = 0; i < nu; ++i) {
      c.amplitude[i] = std::clamp(c.amplitude[i] + 0.1 * rng.normal(), 0.0, 1.0);
      c.phase[i] += 0.1 * 2.0 * M_PI * rng.normal();
      c.bias[i] = std::clamp(c.bias[i] + 0.1 * 2.0 * rng.normal(), -1.0, 1.0);
    }
    consider(c, episode++);
  }
  double fresh = 0.0;
  for (int k = 0; k < 20; ++k)
    fresh = std::max(fresh, backward_speed(robot, x, d.get(), best, 100000 + k));
  return {best_speed, fresh};
}

// Long check: slowest_random_forward_speed stays above -bound (m/s); prints it under `label`.
inline void expect_random_episodes_within_bound(const Robot& robot, const ForwardPosition& x,
                                                double bound, const std::string& label) {
  const double slowest = slowest_random_forward_speed(robot, x);
  std::printf("%s: slowest average forward speed %.4f m/s (bound -%.2f)\n", label.c_str(), slowest,
              bound);
  EXPECT_GE(slowest, -bound);
}

// Long check: search_backward_speed (from its best and from fresh states) stays below bound
// (m/s); prints both under `label`.
inline void expect_backward_search_within_bound(const Robot& robot, const ForwardPosition& x,
                                                int random_controllers, int es_steps, double bound,
                                                const std::string& label) {
  const BackwardSearchResult r = search_backward_speed(robot, x, random_controllers, es_steps);
  std::printf(
      "%s: fastest backward speed over 300 steps %.4f m/s, %.4f from fresh states (bound "
      "%.2f)\n",
      label.c_str(), r.best_speed, r.fresh_speed, bound);
  EXPECT_LT(std::max(r.best_speed, r.fresh_speed), bound);
}

// Mean backward speed (m/s, positive = backwards) of an open-loop controller over the steps
// taken before the episode ends (at most 300): actuator i follows
// clamp(amp_i sin(2 pi f t + phase_i) + bias_i, -1, 1); params = (amp, phase, bias) x nu, then f.
inline double periodic_backward_speed(const Robot& robot, const ForwardPosition& x, mjData* d,
                                      const std::vector<double>& params, std::uint64_t seed) {
  Rng rng = Rng::stream(seed, Purpose::kTask, 0, 0);
  robot.reset(d, rng);
  const int nu = robot.num_actuators();
  const double x0 = x(d);
  std::vector<double> action(nu), terms(robot.term_names().size());
  int t = 0;
  while (t < 300) {
    for (int i = 0; i < nu; ++i) {
      const double phase = 2 * M_PI * params[3 * nu] * t * robot.dt() + params[3 * i + 1];
      action[i] = std::clamp(params[3 * i] * std::sin(phase) + params[3 * i + 2], -1.0, 1.0);
    }
    const StepResult result = robot.step(d, action.data(), terms.data());
    ++t;
    if (result.terminated) break;
  }
  return -(x(d) - x0) / (t * robot.dt());
}

// The fastest periodic_backward_speed of `trials` controllers: random ones for the first
// tenth, then a (1+1)-ES from the best.
inline double fastest_periodic_backward_speed(const Robot& robot, const ForwardPosition& x,
                                              int trials) {
  auto d = robot.make_data();
  const int nu = robot.num_actuators();
  Rng rng = Rng::stream(12345, Purpose::kTask, 1, 0);
  std::vector<double> best;
  double best_speed = -1e9;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> params = best;
    if (k < trials / 10) {
      params.assign(3 * nu + 1, 0.0);
      for (int i = 0; i < nu; ++i) {
        params[3 * i] = rng.uniform(0.0, 1.5);
        params[3 * i + 1] = rng.uniform(0.0, 2 * M_PI);
        params[3 * i + 2] = rng.uniform(-1.0, 1.0);
      }
      params[3 * nu] = rng.uniform(0.3, 5.0);
    } else {
      for (double& v : params) v += 0.1 * rng.normal();
      params[3 * nu] = std::clamp(params[3 * nu], 0.1, 8.0);
    }
    const double speed = periodic_backward_speed(robot, x, d.get(), params, k);
    if (speed > best_speed) {
      best_speed = speed;
      best = params;
    }
  }
  return best_speed;
}

// Long check: the fastest backward gait of fastest_periodic_backward_speed (600 trials) is a
// real backward gait (> 0) that stays well inside the bound (< 0.75 x bound, m/s).
inline void expect_periodic_search_inside_bound(const Robot& robot, const ForwardPosition& x,
                                                double bound, const std::string& label) {
  const double speed = fastest_periodic_backward_speed(robot, x, 600);
  std::printf("%s: fastest backward speed found %.3f m/s (bound %.1f)\n", label.c_str(), speed,
              bound);
  EXPECT_GT(speed, 0.0);
  EXPECT_LT(speed, 0.75 * bound);
}

}  // namespace mixme::testing
