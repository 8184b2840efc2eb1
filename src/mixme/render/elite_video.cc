#include "mixme/render/elite_video.h"

#include <vector>

#include "mixme/core/error.h"
#include "mixme/experiment/experiment.h"
#include "mixme/policy/team_policy.h"
#include "mixme/robots/registry.h"
#include "mixme/rollout/robot_task.h"

namespace mixme {

EliteVideo render_stored_elite(const StoredRun& run, const EliteVideoRequest& request) {
  const ExperimentConfig& cfg = run.config;
  if (!cfg.is_robot()) {
    throw InputError("run '" + run.dir + "' optimised the benchmark task '" + cfg.task +
                     "'; only robot runs can be rendered (env: " + join_choices(robot_names()) +
                     ")");
  }
  const Checkpoint& ckpt = run.checkpoint;
  EliteVideo out;
  out.cell = request.cell >= 0 ? request.cell : best_stored_elite(ckpt);
  if (out.cell < 0) throw InputError("the archive of '" + run.dir + "' is empty");
  const TeamBatch teams = stored_teams(ckpt, {out.cell});  // checks the cell holds an elite
  out.archived_fitness = ckpt.fitness[out.cell];

  RobotTaskOptions options = robot_task_options(cfg);
  options.threads = 1;  // one episode: no thread pool
  const RobotTask task(options, request.perturbation);
  if (!(task.spec().layout == teams.layout())) {
    throw InputError("run " + run.dir + ": the stored teams do not fit " + cfg.target() +
                     " as this build defines it (agent parameter counts differ)");
  }
  TeamPolicy policy(task.robot().model(), task.views(), options.hidden);
  EpisodeOptions episode;
  episode.length = request.length > 0 ? request.length : options.episode_length;
  episode.seed = ckpt.seed;
  episode.cell = static_cast<std::uint64_t>(out.cell);
  episode.episode = request.episode;
  out.summary = render_episode(task.robot(), task.descriptor(), policy, teams.team(0), episode,
                               request.video);
  return out;
}

}  // namespace mixme
