#include "mixme/render/episode_player.h"

#include <string>

#include "mixme/core/error.h"
#include "mixme/core/rng.h"

namespace mixme {

EpisodeSummary play_episode(const Robot& robot, TeamPolicy& policy, const Gene* team,
                            const EpisodeOptions& options, const FrameCallback& on_frame) {
  if (options.length < 1) {
    throw InputError("episode length must be at least 1, got " + std::to_string(options.length));
  }
  DataPtr data = robot.make_data();
  mjData* d = data.get();
  Rng rng = Rng::stream(options.seed, Purpose::kEvaluation, options.cell, options.episode);
  robot.reset(d, rng);
  policy.bind(d);
  policy.set_team(team);

  EpisodeSummary summary;
  summary.terms.assign(robot.term_names().size(), 0.0);
  std::vector<double> action(robot.num_actuators(), 0.0);
  std::vector<double> terms(robot.term_names().size(), 0.0);
  if (on_frame) on_frame(d, 0);
  for (int t = 0; t < options.length; ++t) {
    policy.act(action.data());
    const StepResult result = robot.step(d, action.data(), terms.data());
    ++summary.steps;
    summary.total_reward += result.reward;
    for (std::size_t k = 0; k < terms.size(); ++k) summary.terms[k] += terms[k];
    if (on_frame) on_frame(d, summary.steps);
    if (result.terminated) {
      summary.terminated = true;
      summary.diverged = result.diverged;
      break;
    }
  }
  return summary;
}

}  // namespace mixme
