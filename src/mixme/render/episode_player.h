#pragma once
// Plays one episode of a team through the engine's episode runner (rollout/episode_runner.h:
// the rollout's reset, step and stopping rules) and shows every state to a callback: the
// initial state, then the state after each control step.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mixme/core/types.h"
#include "mixme/policy/team_policy.h"
#include "mixme/robots/descriptor.h"
#include "mixme/robots/robot.h"

namespace mixme {

struct EpisodeOptions {
  int length = 300;  // control steps at most, >= 1
  // The initial state comes from Rng::stream(seed, Purpose::kEvaluation, cell, episode), the
  // stream RolloutEvaluator::evaluate_episodes uses for episode `episode` of cell `cell`.
  std::uint64_t seed = 0;
  std::uint64_t cell = 0;
  std::uint64_t episode = 0;
};

struct EpisodeSummary {
  int steps = 0;              // control steps taken
  double total_reward = 0.0;  // fitness: rewards summed up to and including the terminal step
  bool terminated = false;
  bool diverged = false;
  std::vector<double> terms;       // each reward term summed (robot.term_names() order)
  std::vector<double> descriptor;  // the episode's descriptor (descriptor.dim() entries)
};

using FrameCallback = std::function<void(const mjData* d, int step)>;

// policy must be built on robot.model(); team holds policy.layout().total() genes. The
// summary equals RolloutEvaluator::evaluate_episodes' result for the same team, cell and
// episode (total_reward is NaN if the episode diverged). Throws InputError for a length < 1.
EpisodeSummary play_episode(const Robot& robot, const Descriptor& descriptor, TeamPolicy& policy,
                            const Gene* team, const EpisodeOptions& options,
                            const FrameCallback& on_frame);

}  // namespace mixme
