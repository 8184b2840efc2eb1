#pragma once
// One episode of a robot under the engine's rules, the one episode loop every caller uses:
// the rollout evaluator, the throughput harness, render's episode player and the Python env.
//
// reset() draws the initial state (Robot::reset, which leaves every field the views read
// valid, cfrc_ext included); each step() applies one action (Robot::step) and adds its
// reward, terms and descriptor contribution. A diverged step ends the sums: fitness() is NaN
// from then on, and the step adds nothing else. Per episode:
//   fitness = sum of the rewards up to and including the terminal step;
//   terms   = each reward term summed the same way;
//   descriptor = what its table entry (Descriptor::kind, robots/descriptor.h) computes: the
//     runner keeps its state_size doubles, calls its reset() after Robot::reset, its step()
//     after each step that did not diverge and its write() for the value (steps taken, a
//     diverged one included).
// Nothing is allocated after construction.

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "mixme/core/rng.h"
#include "mixme/policy/team_policy.h"
#include "mixme/robots/descriptor.h"
#include "mixme/robots/robot.h"

namespace mixme {

class EpisodeRunner {
 public:
  // robot must outlive the runner; descriptor = make_descriptor(robot, ...). Throws
  // std::runtime_error if MuJoCo cannot allocate the mjData.
  EpisodeRunner(const Robot& robot, Descriptor descriptor);

  const Robot& robot() const { return *robot_; }
  const Descriptor& descriptor() const { return descriptor_; }
  // The simulation state; bind a TeamPolicy to it to drive the episode.
  mjData* data() { return data_.get(); }
  const mjData* data() const { return data_.get(); }

  // A new episode from the initial state drawn from rng; clears the sums.
  void reset(Rng& rng);

  // One control step with action (num_actuators values, ctrl order); step_terms() holds its
  // reward terms. Call after reset().
  StepResult step(const double* action) {
    const StepResult result = robot_->step(data_.get(), action, step_terms_.data());
    ++steps_;
    if (result.diverged) {
      diverged_ = true;
      return result;
    }
    fitness_ += result.reward;
    const std::size_t num_terms = step_terms_.size();
    for (std::size_t t = 0; t < num_terms; ++t) episode_terms_[t] += step_terms_[t];
    descriptor_.kind->step(descriptor_, data_.get(), result, descriptor_state_.data());
    return result;
  }

  int steps() const { return steps_; }
  bool diverged() const { return diverged_; }
  // The summed reward so far; NaN once a step diverged.
  double fitness() const { return diverged_ ? std::numeric_limits<double>::quiet_NaN() : fitness_; }
  const std::vector<double>& step_terms() const { return step_terms_; }
  const std::vector<double>& episode_terms() const { return episode_terms_; }
  // The descriptor of the steps so far into out[0 .. descriptor().dim()) (feet_contact: zeros
  // before the first step).
  void write_descriptor(double* out) const {
    descriptor_.kind->write(descriptor_, descriptor_state_.data(), steps_, out);
  }

 private:
  const Robot* robot_;
  Descriptor descriptor_;
  DataPtr data_;
  std::vector<double> step_terms_;
  std::vector<double> episode_terms_;
  std::vector<double> descriptor_state_;  // the descriptor's state (Descriptor::state_size)
  double fitness_ = 0.0;
  int steps_ = 0;
  bool diverged_ = false;
};

// How an episode ended.
struct EpisodeOutcome {
  double fitness = 0.0;  // NaN if diverged
  std::int32_t length = 0;
  bool terminated = false;  // a terminal step (unhealthy or diverged) ended it
  bool diverged = false;
};

// Plays the episode runner.reset() started: per control step the action of policy (bound to
// runner.data(), its team set) into action (num_actuators values) and runner.step, at most
// `length` steps, stopping after the first terminal step. on_step(result) sees each step's
// result after the runner added it.
template <typename OnStep>
EpisodeOutcome run_episode(EpisodeRunner& runner, TeamPolicy& policy, double* action, int length,
                           OnStep&& on_step) {
  EpisodeOutcome outcome;
  while (outcome.length < length) {
    policy.act(action);
    const StepResult result = runner.step(action);
    ++outcome.length;
    on_step(result);
    if (result.terminated) {
      outcome.terminated = true;
      outcome.diverged = result.diverged;
      break;
    }
  }
  outcome.fitness = runner.fitness();
  return outcome;
}

// The same without a per-step callback.
inline EpisodeOutcome run_episode(EpisodeRunner& runner, TeamPolicy& policy, double* action,
                                  int length) {
  return run_episode(runner, policy, action, length, [](const StepResult&) {});
}

}  // namespace mixme
