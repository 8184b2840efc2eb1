#pragma once
// The threaded MuJoCo rollout evaluator: each team of a batch drives a robot for up to
// episode_length control steps with its team policy (one MLP per agent view).
//
// Per team, each episode runs through EpisodeRunner (episode_runner.h): fitness = sum of the
// rewards up to and including the terminal step; descriptor = the chosen descriptor
// (RolloutOptions::descriptor; feet contact fractions by default, descriptor.h); length =
// control steps taken; terms = each reward term summed. With episodes K > 1 these are means
// over the K episodes (length: the integer mean). A diverged episode makes the fitness NaN.
//
// Episode e of team b of a batch starts from the state Robot::reset draws from
// Rng::stream(key.seed, Purpose::kEnvReset, key.iteration, (key.first_index + b) * K + e),
// so every offspring of every iteration gets fresh initial states (ResetStates::kPerEpisode,
// the default), or from Rng::stream(key.seed, Purpose::kEnvReset, 0, (key.first_index + b) *
// K + e) (ResetStates::kPerSlot, the paper's code: the reset states are drawn once per batch
// slot and reused by every iteration of the run). Either way the results do not depend on the
// thread count or on how a batch is split.
//
// A persistent pool of threads (the caller's thread is one of them) takes teams from an
// atomic counter; each thread owns its mjData and policy, reused across episodes. The step
// loop allocates nothing, and a terminated episode costs nothing further.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "mixme/core/evaluator.h"
#include "mixme/core/team.h"
#include "mixme/robots/descriptor.h"
#include "mixme/robots/observation.h"
#include "mixme/robots/robot.h"
#include "mixme/rollout/reset_states.h"

namespace mixme {

struct RolloutOptions {
  int episode_length = 300;                    // control steps per episode, >= 1
  std::vector<std::size_t> hidden = {64, 64};  // hidden layers of every agent's MLP
  int threads = 0;                             // 0 = std::thread::hardware_concurrency()
  int episodes = 1;                            // episodes per team in evaluate(), >= 1
  DescriptorKind descriptor = default_descriptor_kind();
  ResetStates reset_states = ResetStates::kPerEpisode;
};

// Every episode of a set of teams (the generalisation study), row-major [team x episode].
struct EpisodeResults {
  std::size_t num_teams = 0;
  std::size_t episodes = 0;
  std::size_t descriptor_dim = 0;
  std::vector<double> fitness;       // [teams x episodes]; NaN for a diverged episode
  std::vector<double> descriptors;   // [teams x episodes x descriptor_dim]
  std::vector<std::int32_t> length;  // [teams x episodes]
  std::uint64_t env_steps = 0;

  double episode_fitness(std::size_t team, std::size_t episode) const {
    return fitness[team * episodes + episode];
  }
  const double* episode_descriptor(std::size_t team, std::size_t episode) const {
    return descriptors.data() + (team * episodes + episode) * descriptor_dim;
  }

  // The start of an evaluate_episodes call by the evaluator `who` ("rollout"): checks its
  // arguments (teams of `layout`, one cell per team: std::invalid_argument; episodes >= 1:
  // InputError) and sizes every array for teams x episodes x dim, fitness and descriptors 0,
  // every length `length`. Returns the number of episodes.
  std::size_t start(const TeamBatch& teams, const TeamLayout& layout,
                    const std::vector<std::uint64_t>& cells, int episodes, std::size_t dim,
                    std::int32_t length, const std::string& who);
};

// Thrown by a RolloutEvaluator whose cancel flag was raised during a call (set_cancel_flag).
class EvaluationCancelled : public std::runtime_error {
 public:
  EvaluationCancelled() : std::runtime_error("rollout: evaluation cancelled") {}
};

// Evaluation threads a RolloutEvaluator accepts.
inline constexpr int kMaxRolloutThreads = 4096;
// Bytes one evaluation thread allocates: its team's packed MLPs and its mjData (estimate).
std::uint64_t rollout_thread_bytes(const Robot& robot, const std::vector<AgentView>& views,
                                   const std::vector<std::size_t>& hidden);
// Throws InputError when threads x rollout_thread_bytes exceeds the machine's memory: every
// entry point (the CLI's memory check, Python's Evaluator and MapElites) is refused before
// the threads allocate, instead of crashing (issue 26).
void check_thread_memory(const Robot& robot, const std::vector<AgentView>& views,
                         const std::vector<std::size_t>& hidden, int threads);

class RolloutEvaluator : public Evaluator {
 public:
  // views: agent_views(*robot, ...); throws InputError for invalid options or views, or a
  // descriptor the robot cannot provide.
  RolloutEvaluator(std::shared_ptr<const Robot> robot, std::vector<AgentView> views,
                   RolloutOptions options);
  ~RolloutEvaluator() override;
  RolloutEvaluator(const RolloutEvaluator&) = delete;
  RolloutEvaluator& operator=(const RolloutEvaluator&) = delete;

  const Robot& robot() const { return *robot_; }
  const std::vector<AgentView>& views() const { return views_; }
  const RolloutOptions& options() const { return options_; }
  // Per-agent parameter counts of the teams this evaluator scores.
  const TeamLayout& layout() const { return layout_; }
  int threads() const { return threads_; }
  const Descriptor& descriptor() const { return descriptor_; }
  std::size_t descriptor_dim() const { return descriptor_.dim(); }

  void evaluate(const TeamBatch& teams, const EvaluationKey& key, Evaluations* out) override;
  int parallelism() const override { return threads_; }

  // Team t of `teams` for `episodes` episodes; episode e starts from the state drawn from
  // Rng::stream(seed, Purpose::kEvaluation, cells[t], first_episode + e). Episodes run in
  // parallel. (first_episode lets a caller add episodes to ones it already has.)
  void evaluate_episodes(const TeamBatch& teams, const std::vector<std::uint64_t>& cells,
                         std::uint64_t seed, int episodes, EpisodeResults* out,
                         std::uint64_t first_episode = 0);

  // Cancellation (Ctrl-C in Python): once *flag reads true, no further item of the running
  // call starts (a team in evaluate(), an episode in evaluate_episodes()); the items already
  // running finish their episode and the call throws EvaluationCancelled, its output
  // undefined. nullptr (the default) = never cancelled. Results are unchanged otherwise.
  void set_cancel_flag(const std::atomic<bool>* flag);

 private:
  class Pool;
  std::shared_ptr<const Robot> robot_;
  std::vector<AgentView> views_;
  RolloutOptions options_;
  Descriptor descriptor_;
  TeamLayout layout_;
  int threads_ = 1;
  std::unique_ptr<Pool> pool_;
};

}  // namespace mixme
