#include "mixme/rollout/robot_task.h"

#include <algorithm>
#include <utility>

#include "mixme/core/error.h"
#include "mixme/policy/mlp_shape.h"
#include "mixme/policy/team_policy.h"
#include "mixme/robots/factorisation.h"
#include "mixme/robots/registry.h"

namespace mixme {

namespace {

RobotTaskOptions with_perturbation(RobotTaskOptions options, const Perturbation& perturbation) {
  options.robot_options.perturbation = perturbation;
  return options;
}

// A many-agent robot builds the body the task's partition names.
RobotOptions with_partition(RobotOptions options, const std::string& partition) {
  options.partition = partition;
  return options;
}

}  // namespace

RobotTask::RobotTask(const RobotTaskOptions& options, const Perturbation& perturbation)
    : RobotTask(with_perturbation(options, perturbation)) {}

RobotTask::RobotTask(const RobotTaskOptions& options) : options_(options) {
  if (options_.hidden.empty()) {
    throw InputError("policy.hidden must list at least one hidden layer size, e.g. [64, 64]");
  }
  robot_ = make_robot(options_.robot, with_partition(options_.robot_options, options_.partition));
  std::vector<AgentView> views = agent_views(*robot_, options_.single_agent, options_.partition);
  RolloutOptions rollout;
  rollout.episode_length = options_.episode_length;
  rollout.hidden = options_.hidden;
  rollout.threads = options_.threads;
  rollout.episodes = options_.episodes;
  rollout.descriptor = options_.descriptor;
  evaluator_ = std::make_unique<RolloutEvaluator>(robot_, std::move(views), rollout);

  const std::string method = options_.single_agent        ? "single"
                             : options_.partition.empty() ? robot_->joint_graph().default_partition
                                                          : options_.partition;
  spec_.name = robot_->name() + "/" + method;
  spec_.layout = evaluator_->layout();
  spec_.descriptor_dim = evaluator_->descriptor().dim();
  spec_.descriptor_low = evaluator_->descriptor().low;
  spec_.descriptor_high = evaluator_->descriptor().high;
  spec_.qd_offset = options_.episode_length * std::max(0.0, -robot_->min_reward_per_step());
}

void RobotTask::initialise(TeamBatch* teams, std::uint64_t seed) const {
  if (!(teams->layout() == spec_.layout)) {
    throw InputError("task " + spec_.name + ": the batch's team layout does not match");
  }
  std::vector<MlpShape> shapes;
  for (const AgentView& view : evaluator_->views()) {
    shapes.push_back(agent_mlp_shape(view, options_.hidden));
  }
  for (std::size_t b = 0; b < teams->size(); ++b) {
    Rng rng = Rng::stream(seed, Purpose::kInitialTeams, 0, b);
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      lecun_uniform_init(shapes[i], rng, teams->agent(b, i));
    }
  }
}

EpisodeResults RobotTask::evaluate_episodes(const TeamBatch& teams,
                                            const std::vector<std::uint64_t>& cells,
                                            std::uint64_t seed, int episodes) {
  EpisodeResults results;
  evaluator_->evaluate_episodes(teams, cells, seed, episodes, &results);
  return results;
}

EpisodeResults RobotTask::evaluate_episodes(const Gene* team_genes, std::uint64_t cell,
                                            std::uint64_t seed, int episodes) {
  TeamBatch one(spec_.layout, 1);
  std::copy(team_genes, team_genes + spec_.layout.total(), one.team(0));
  return evaluate_episodes(one, {cell}, seed, episodes);
}

}  // namespace mixme
