#include "mixme/render/episode_player.h"

#include <string>

#include "mixme/core/error.h"
#include "mixme/core/rng.h"
#include "mixme/rollout/episode_runner.h"

namespace mixme {

EpisodeSummary play_episode(const Robot& robot, const Descriptor& descriptor, TeamPolicy& policy,
                            const Gene* team, const EpisodeOptions& options,
                            const FrameCallback& on_frame) {
  if (options.length < 1) {
    throw InputError("episode length must be at least 1, got " + std::to_string(options.length));
  }
  EpisodeRunner runner(robot, descriptor);
  policy.bind(runner.data());
  policy.set_team(team);
  Rng rng = Rng::stream(options.seed, Purpose::kEvaluation, options.cell, options.episode);
  runner.reset(rng);
  if (on_frame) on_frame(runner.data(), 0);
  std::vector<double> action(robot.num_actuators(), 0.0);
  int step = 0;
  const EpisodeOutcome outcome =
      run_episode(runner, policy, action.data(), options.length, [&](const StepResult&) {
        if (on_frame) on_frame(runner.data(), ++step);
      });

  EpisodeSummary summary;
  summary.steps = outcome.length;
  summary.total_reward = outcome.fitness;
  summary.terminated = outcome.terminated;
  summary.diverged = outcome.diverged;
  summary.terms = runner.episode_terms();
  summary.descriptor.assign(descriptor.dim(), 0.0);
  runner.write_descriptor(summary.descriptor.data());
  return summary;
}

}  // namespace mixme
