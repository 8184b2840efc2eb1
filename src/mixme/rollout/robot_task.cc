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

std::unique_ptr<Robot> build_robot(const RobotTaskOptions& options) {
  if (options.hidden.empty()) {
    throw InputError("policy.hidden must list at least one hidden layer size, e.g. [64, 64]");
  }
  return make_robot(options.robot, with_partition(options.robot_options, options.partition));
}

// The spec and views of the task on this robot (built by build_robot from the same options).
RobotTaskShape describe(const RobotTaskOptions& options, const Robot& robot) {
  RobotTaskShape shape;
  shape.views = agent_views(robot, options.single_agent, options.partition);
  const Descriptor descriptor = make_descriptor(robot, options.descriptor);
  const std::string method = options.single_agent        ? "single"
                             : options.partition.empty() ? robot.joint_graph().default_partition
                                                         : options.partition;
  TaskSpec& spec = shape.spec;
  spec.name = robot.name() + "/" + method;
  spec.layout = team_policy_layout(shape.views, options.hidden);
  spec.descriptor_dim = descriptor.dim();
  spec.descriptor_low = descriptor.low;
  spec.descriptor_high = descriptor.high;
  spec.qd_offset = options.episode_length * std::max(0.0, -robot.min_reward_per_step());
  return shape;
}

}  // namespace

RobotTask::RobotTask(const RobotTaskOptions& options, const Perturbation& perturbation)
    : RobotTask(with_perturbation(options, perturbation)) {}

RobotTaskShape robot_task_shape(const RobotTaskOptions& options) {
  const std::unique_ptr<Robot> robot = build_robot(options);
  RobotTaskShape shape = describe(options, *robot);
  shape.thread_bytes = rollout_thread_bytes(*robot, shape.views, options.hidden);
  shape.transitions = robot_transition_layout(*robot, shape.views);
  return shape;
}

TransitionLayout robot_transition_layout(const Robot& robot, const std::vector<AgentView>& views) {
  TransitionLayout layout;
  layout.shape.state = robot.full_view().observation.size();
  layout.shape.action = static_cast<std::size_t>(robot.num_actuators());
  for (const AgentView& view : views) {
    TransitionAgent agent;
    agent.obs_offset = layout.shape.obs;
    agent.obs_size = view.observation.size();
    for (int a : view.actuators) agent.actions.push_back(static_cast<std::size_t>(a));
    layout.shape.obs += agent.obs_size;
    layout.agents.push_back(std::move(agent));
  }
  return layout;
}

TransitionLayout RobotTask::transition_layout() const {
  return robot_transition_layout(*robot_, evaluator_->views());
}

RobotTask::RobotTask(const RobotTaskOptions& options) : options_(options) {
  robot_ = build_robot(options_);
  RobotTaskShape shape = describe(options_, *robot_);
  const RolloutOptions rollout{.episode_length = options_.episode_length,
                               .hidden = options_.hidden,
                               .threads = options_.threads,
                               .episodes = options_.episodes,
                               .descriptor = options_.descriptor,
                               .reset_states = options_.reset_states};
  evaluator_ = std::make_unique<RolloutEvaluator>(robot_, std::move(shape.views), rollout);
  spec_ = std::move(shape.spec);
}

void RobotTask::initialise(TeamBatch* teams, std::uint64_t seed) const {
  if (!(teams->layout() == spec_.layout)) {
    throw InputError("task " + spec_.name + ": the batch's team layout does not match");
  }
  std::vector<MlpShape> shapes;
  for (const AgentView& view : evaluator_->views()) {
    shapes.push_back(agent_mlp_shape(view, options_.hidden));
  }
  lecun_uniform_teams(shapes, seed, teams);
}

EpisodeResults RobotTask::evaluate_episodes(const TeamBatch& teams,
                                            const std::vector<std::uint64_t>& cells,
                                            std::uint64_t seed, int episodes,
                                            std::uint64_t first_episode) {
  EpisodeResults results;
  evaluator_->evaluate_episodes(teams, cells, seed, episodes, &results, first_episode);
  return results;
}

EpisodeResults RobotTask::evaluate_episodes(const Gene* team_genes, std::uint64_t cell,
                                            std::uint64_t seed, int episodes) {
  TeamBatch one(spec_.layout, 1);
  std::copy(team_genes, team_genes + spec_.layout.total(), one.team(0));
  return evaluate_episodes(one, {cell}, seed, episodes);
}

}  // namespace mixme
