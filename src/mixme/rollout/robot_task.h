#pragma once
// A MuJoCo robot as a MAP-Elites task: teams of per-agent MLPs (one per agent view of the
// chosen partition, or one over the full view for the single-agent baseline), descriptor =
// the one options.descriptor names (descriptor.h: feet contact fractions by default, or the
// final x-y position), scored by the threaded rollout evaluator.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mixme/core/task.h"
#include "mixme/robots/perturbation.h"
#include "mixme/robots/robot.h"
#include "mixme/rollout/rollout_evaluator.h"

namespace mixme {

struct RobotTaskOptions {
  std::string robot;
  bool single_agent = false;
  std::string partition;  // empty = robot default; also sizes a many-agent robot's body
  int episode_length = 300;
  std::vector<std::size_t> hidden = {64, 64};
  int threads = 0;  // 0 = all cores
  int episodes = 1;
  DescriptorKind descriptor = default_descriptor_kind();
  ResetStates reset_states = ResetStates::kPerEpisode;  // training evaluation's initial states
  RobotOptions robot_options;                           // robot_options.reward: forward | omni
};

// What a RobotTask of these options is, without building its evaluator (no threads, no
// policies, no simulation data): the spec and the agent views. RobotTask itself is built from
// it, so the memory check, `mixme envs` and the task agree by construction. Throws InputError
// as RobotTask does.
struct RobotTaskShape {
  TaskSpec spec;
  std::vector<AgentView> views;
  std::uint64_t thread_bytes = 0;  // one evaluation thread's allocation (rollout_thread_bytes)
  TransitionLayout transitions;    // robot_transition_layout(robot, views)
};
RobotTaskShape robot_task_shape(const RobotTaskOptions& options);

// The rows the rollout evaluator records for these views: the robot's full observation as the
// global state, the views' observations together, every actuator's action (in [-1, 1]); agent
// i's actions are view i's actuators.
TransitionLayout robot_transition_layout(const Robot& robot, const std::vector<AgentView>& views);

class RobotTask : public Task {
 public:
  // Throws InputError for an unknown robot or partition, or invalid options.
  explicit RobotTask(const RobotTaskOptions& options);
  // The same task on a perturbed robot (replaces options.robot_options.perturbation).
  RobotTask(const RobotTaskOptions& options, const Perturbation& perturbation);

  // name "<robot>/<partition>" or "<robot>/single"; layout = per-agent parameter counts;
  // descriptor_dim and bounds = descriptor()'s ([0, 1] per foot for feet_contact, [-30, 30]^2
  // for final_xy); qd_offset = episode_length * max(0, -robot.min_reward_per_step()), for the
  // robot's reward (forward or omni).
  const TaskSpec& spec() const override { return spec_; }
  // Team b: every agent's MLP lecun-uniform from stream (seed, kInitialTeams, 0, b), agents
  // in order.
  void initialise(TeamBatch* teams, std::uint64_t seed) const override;
  Evaluator& evaluator() override { return *evaluator_; }
  TransitionLayout transition_layout() const override;

  const RobotTaskOptions& options() const { return options_; }
  const Robot& robot() const { return *robot_; }
  const Descriptor& descriptor() const { return evaluator_->descriptor(); }
  const std::vector<AgentView>& views() const { return evaluator_->views(); }
  RolloutEvaluator& rollout() { return *evaluator_; }

  // Every episode of each team for `episodes` fresh initial states, episode e of team t
  // drawn from Rng::stream(seed, Purpose::kEvaluation, cells[t], e) (generalisation study).
  // first_episode: the episodes are first_episode .. first_episode + episodes - 1.
  EpisodeResults evaluate_episodes(const TeamBatch& teams, const std::vector<std::uint64_t>& cells,
                                   std::uint64_t seed, int episodes,
                                   std::uint64_t first_episode = 0);
  // One team (team_genes: spec().layout.total() genes) as archive cell `cell`.
  EpisodeResults evaluate_episodes(const Gene* team_genes, std::uint64_t cell, std::uint64_t seed,
                                   int episodes);

 private:
  RobotTaskOptions options_;
  std::shared_ptr<const Robot> robot_;
  std::unique_ptr<RolloutEvaluator> evaluator_;
  TaskSpec spec_;
};

}  // namespace mixme
