#pragma once
// The particle world's simple_spread (spread_world.h) as a MAP-Elites task beside the robots:
// teams of per-agent MLPs (one per agent, or one over every agent's observation for the
// single-agent baseline), scored over 25-step episodes (episode_length) by a threaded evaluator.
//
// Policy outputs (every agent's MLP has 5 outputs, tanh): continuous actions map tanh's
// [-1, 1] onto the reference's action box [0, 1]^5 (a = (t + 1) / 2), so u = 5 [a1 - a2,
// a3 - a4] in [-5, 5]^2 and output 0 (the reference's "no action" entry) has no effect;
// discrete actions take the argmax of the 5 outputs (first on ties) as the action index. The
// single-agent MLP has 5N outputs, agent i's being outputs 5i .. 5i + 4.
//
// Fitness = the sum over the episode of the team reward (the sum of the agents' rewards),
// floored at episode_length * spread_min_team_reward() (see there); descriptor: the one
// options.descriptor names (SpreadDescriptor). Reset states are drawn as RolloutEvaluator
// draws them (reset_states.h): episode e of team b from Rng::stream(seed, kEnvReset,
// iteration (0 for per_slot), (first_index + b) * K + e); re-evaluation episodes from
// Rng::stream(seed, kEvaluation, cell, episode). Results do not depend on the thread count.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mixme/core/task.h"
#include "mixme/particles/spread_world.h"
#include "mixme/rollout/reset_states.h"
#include "mixme/rollout/rollout_evaluator.h"

namespace mixme {

// Names of the particle tasks the config's `env` accepts ({"simple_spread"}).
std::vector<std::string> particle_task_names();
bool is_particle_task(const std::string& name);

// The descriptors (config key particles.descriptor), docs/TASKS.md:
//   landmark_distance (default; N entries): agent i's distance to its nearest landmark,
//     averaged over the episode's steps (after each step), divided by sqrt(2) and clipped to 1;
//   spread_collisions (2 entries): the mean pairwise distance of the agents averaged over the
//     steps, divided by 2 sqrt(2) and clipped to 1; the fraction of agents that collide with at
//     least one other agent, averaged over the steps.
enum class SpreadDescriptor { kLandmarkDistance, kSpreadCollisions };
std::vector<std::string> spread_descriptor_names();
const char* spread_descriptor_name(SpreadDescriptor value);
// Throws InputError naming `particles.descriptor` and the valid choices.
SpreadDescriptor parse_spread_descriptor(const std::string& name);

// The floor of one step's team reward the fitness is clipped at (per episode):
// -(N (1 - local_ratio) N 2 sqrt(2) + local_ratio N (N - 1)): every landmark's nearest agent
// a box diagonal away and every pair of agents colliding. Reset states lie in [-1, 1]^2, so
// the floor binds only for a team whose landmark distances average more than the box diagonal
// over the episode (it has left the box). qd_offset = episode_length * -this.
double spread_min_team_reward(std::size_t agents, double local_ratio);

struct ParticleTaskOptions {
  std::string task = "simple_spread";
  std::size_t agents = 3;
  SpreadActions actions = SpreadActions::kContinuous;
  double local_ratio = SpreadConstants::kDefaultLocalRatio;
  bool single_agent = false;
  int episode_length = SpreadConstants::kDefaultEpisodeLength;
  std::vector<std::size_t> hidden = {64, 64};
  int threads = 0;  // 0 = all cores
  int episodes = 1;
  SpreadDescriptor descriptor = SpreadDescriptor::kLandmarkDistance;
  ResetStates reset_states = ResetStates::kPerEpisode;
};

// The spec a ParticleTask of these options has, without threads or policies (memory check,
// `mixme envs`). Throws InputError as ParticleTask does.
TaskSpec particle_task_spec(const ParticleTaskOptions& options);

// The rows the evaluator records for the gradient methods (Evaluations::record_transitions),
// continuous actions only (empty for discrete ones: an argmax has no gradient). Global state:
// agent positions, agent velocities, landmark positions ([N x 2] each, 6N floats); obs: every
// agent's observation (agent-major, 6N each); action: every agent's 5 policy outputs in tanh's
// [-1, 1] (2a - 1 of the action a in [0, 1]^5), agent i's at 5i .. 5i + 4; the single-agent
// baseline is one agent reading all observations and writing all 5N actions. reward: the team
// reward (unfloored); done never (episodes end at their length: truncated on the last step).
TransitionLayout particle_transition_layout(const ParticleTaskOptions& options);

// One evaluation thread's memory, for the memory check: its team's packed MLPs (mlp_memory.h)
// and its world's buffers.
std::uint64_t particle_thread_bytes(const ParticleTaskOptions& options);

// One thread's episode machinery: the world, the team's MLPs and buffers, sized once (not
// copyable: it owns them through its Impl).
class SpreadEpisodeRunner {
 public:
  explicit SpreadEpisodeRunner(const ParticleTaskOptions& options);
  ~SpreadEpisodeRunner();

  // Loads a team (layout of particle_task_spec(options)).
  void set_team(const Gene* team);
  // One episode from the reset state drawn from rng: returns the fitness (floored), writes the
  // descriptor and the terms (distance, collision) of the episode. on_state, if set, is called
  // after the reset and after every step (world() then holds that state: replays). record, if
  // set, gets every step appended as a row of particle_transition_layout(options); recording
  // changes no result.
  double play(Rng& rng, double* descriptor, double terms[2],
              const std::function<void()>& on_state = nullptr, Transitions* record = nullptr);
  // The team's per-agent actions ([N x 5]) for the world's current state (the policy alone).
  void act(double* actions);
  SpreadWorld& world() { return world_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ParticleTaskOptions options_;
  SpreadWorld world_;
};

class ParticleTask : public Task {
 public:
  // Throws InputError for invalid options.
  explicit ParticleTask(const ParticleTaskOptions& options);
  ~ParticleTask() override;

  // name "simple_spread/<N>x1" or "simple_spread/single"; layout: N agents of (obs 6N,
  // hidden, 5) MLPs, or one of (6N^2, hidden, 5N); descriptor bounds [0, 1];
  // qd_offset = episode_length * -spread_min_team_reward(N, local_ratio).
  const TaskSpec& spec() const override { return spec_; }
  // Team b: every agent's MLP lecun-uniform from stream (seed, kInitialTeams, 0, b), in order.
  void initialise(TeamBatch* teams, std::uint64_t seed) const override;
  Evaluator& evaluator() override;
  TransitionLayout transition_layout() const override;
  const ParticleTaskOptions& options() const { return options_; }
  int threads() const;

  // Team t's episodes e = first_episode .. first_episode + episodes - 1 from
  // Rng::stream(seed, kEvaluation, cells[t], e), as RobotTask::evaluate_episodes.
  EpisodeResults evaluate_episodes(const TeamBatch& teams, const std::vector<std::uint64_t>& cells,
                                   std::uint64_t seed, int episodes,
                                   std::uint64_t first_episode = 0);

 private:
  class Evaluation;
  ParticleTaskOptions options_;
  TaskSpec spec_;
  std::unique_ptr<Evaluation> evaluation_;
};

}  // namespace mixme
