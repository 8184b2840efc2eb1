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
//   descriptor (Descriptor::kind): feet_contact = entry i = (steps with event i) / steps
//     taken (a diverged step counts as taken, without events); final_xy = the main body's x-y
//     position after the last step that did not diverge (the initial one before any), clipped
//     to [low, high].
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
    if (descriptor_.kind == DescriptorKind::kFeetContact) {
      const std::size_t num_events = event_steps_.size();
      for (std::size_t f = 0; f < num_events; ++f) event_steps_[f] += (result.event_mask >> f) & 1u;
    } else {
      read_position();
    }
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
  void write_descriptor(double* out) const;

 private:
  void read_position() {
    const mjtNum* p = data_->xpos + 3 * descriptor_.body;
    position_[0] = p[0];
    position_[1] = p[1];
  }

  const Robot* robot_;
  Descriptor descriptor_;
  DataPtr data_;
  std::vector<double> step_terms_;
  std::vector<double> episode_terms_;
  std::vector<std::int64_t> event_steps_;  // feet_contact: steps with each event
  double position_[2] = {0.0, 0.0};        // final_xy: the last non-diverged x-y position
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
