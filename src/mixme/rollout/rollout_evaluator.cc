#include "mixme/rollout/rollout_evaluator.h"

#include <algorithm>
#include <atomic>
#include <limits>
#include <string>
#include <thread>

#include "mixme/core/error.h"
#include "mixme/core/rng.h"
#include "mixme/core/system_memory.h"
#include "mixme/core/worker_pool.h"
#include "mixme/policy/mlp_memory.h"
#include "mixme/policy/observation_gather.h"
#include "mixme/policy/team_policy.h"
#include "mixme/rollout/episode_runner.h"

namespace mixme {

namespace {

// What one thread owns: its episode runner (simulation state and sums), its policy (bound to
// that state) and its action buffer, all sized once.
struct Worker {
  Worker(const Robot& robot, const Descriptor& descriptor, const std::vector<AgentView>& views,
         const std::vector<std::size_t>& hidden)
      : runner(robot, descriptor),
        policy(robot.model(), views, hidden),
        action(robot.num_actuators(), 0.0),
        episode_descriptor(descriptor.dim(), 0.0),
        state_gather({robot.full_view()}),
        obs_gather(views) {
    policy.bind(runner.data());
    state_gather.bind(runner.data());
    obs_gather.bind(runner.data());
    const mjModel* m = robot.model();
    for (int a = 0; a < m->nu; ++a) {
      const bool limited = m->actuator_ctrllimited[a] != 0;
      action_low.push_back(limited ? m->actuator_ctrlrange[2 * a] : -1.0);
      action_high.push_back(limited ? m->actuator_ctrlrange[2 * a + 1] : 1.0);
    }
    shape.state = state_gather.size();
    shape.obs = obs_gather.size();
    shape.action = static_cast<std::size_t>(m->nu);
    current.assign(shape.state + shape.obs, 0.0f);
  }
  EpisodeRunner runner;
  TeamPolicy policy;
  std::vector<double> action;
  std::vector<double> episode_descriptor;
  // Transition recording (Evaluations::record_transitions): the global state and the agents'
  // observations before the step, and each actuator's range (to map actions back to [-1, 1]).
  ObservationGather state_gather, obs_gather;
  std::vector<double> action_low, action_high;
  TransitionShape shape;
  std::vector<float> current;  // state, then obs, of the step about to be taken
};

// The same episode, every non-diverged step appended to *out as a transition row.
EpisodeOutcome play_recorded(Worker& w, Rng& reset_rng, int episode_length, Transitions* out) {
  w.runner.reset(reset_rng);
  out->shape = w.shape;
  const TransitionShape& sh = w.shape;
  out->rows.reserve(out->rows.size() + static_cast<std::size_t>(episode_length) * sh.row());
  w.state_gather.gather(w.current.data());
  w.obs_gather.gather(w.current.data() + sh.state);
  const EpisodeOutcome outcome = run_episode(
      w.runner, w.policy, w.action.data(), episode_length, [&](const StepResult& result) {
        if (result.diverged) return;
        const std::size_t at = out->rows.size();
        out->rows.resize(at + sh.row());
        float* row = out->rows.data() + at;
        std::copy(w.current.begin(), w.current.end(), row);
        for (std::size_t a = 0; a < sh.action; ++a) {
          const double low = w.action_low[a], high = w.action_high[a];
          row[sh.action_at() + a] = static_cast<float>(
              std::clamp(2.0 * (w.action[a] - low) / (high - low) - 1.0, -1.0, 1.0));
        }
        row[sh.reward_at()] = static_cast<float>(result.reward);
        w.state_gather.gather(row + sh.next_state_at());
        w.obs_gather.gather(row + sh.next_obs_at());
        row[sh.done_at()] = result.terminated ? 1.0f : 0.0f;
        row[sh.truncated_at()] =
            !result.terminated && w.runner.steps() >= episode_length ? 1.0f : 0.0f;
        std::copy(row + sh.next_state_at(), row + sh.next_state_at() + sh.state + sh.obs,
                  w.current.begin());
      });
  w.runner.write_descriptor(w.episode_descriptor.data());
  return outcome;
}

// One episode of the team loaded in w.policy; fills w.episode_descriptor.
EpisodeOutcome play(Worker& w, Rng& reset_rng, int episode_length) {
  w.runner.reset(reset_rng);
  const EpisodeOutcome outcome = run_episode(w.runner, w.policy, w.action.data(), episode_length);
  w.runner.write_descriptor(w.episode_descriptor.data());
  return outcome;
}

}  // namespace

// One Worker per thread (core/worker_pool.h).
class RolloutEvaluator::Pool : public WorkerPool<Worker> {
 public:
  using WorkerPool<Worker>::WorkerPool;

  // run(), then EvaluationCancelled if the cancel flag stopped it.
  void run_cancellable(std::size_t items, const Job& job) {
    run(items, job);
    if (cancelled()) throw EvaluationCancelled();
  }
};

std::size_t EpisodeResults::start(const TeamBatch& teams, const TeamLayout& layout,
                                  const std::vector<std::uint64_t>& cells, int episodes_per_team,
                                  std::size_t dim, std::int32_t episode_length,
                                  const std::string& who) {
  if (!(teams.layout() == layout)) {
    throw InputError(who + ": the teams' layout does not match the task's");
  }
  if (cells.size() != teams.size()) {
    throw std::invalid_argument(who + ": one cell id per team expected");
  }
  if (episodes_per_team < 1) {
    throw InputError("episodes must be >= 1, got " + std::to_string(episodes_per_team));
  }
  num_teams = teams.size();
  episodes = static_cast<std::size_t>(episodes_per_team);
  descriptor_dim = dim;
  const std::size_t items = num_teams * episodes;
  fitness.assign(items, 0.0);
  descriptors.assign(items * dim, 0.0);
  length.assign(items, episode_length);
  return items;
}

std::uint64_t rollout_thread_bytes(const Robot& robot, const std::vector<AgentView>& views,
                                   const std::vector<std::size_t>& hidden) {
  const std::vector<std::uint64_t> sizes(hidden.begin(), hidden.end());
  std::uint64_t bytes = 0;
  for (const AgentView& view : views) {
    bytes = saturating_add(
        bytes, mlp_cost(view.observation.size(), sizes, view.actuators.size()).packed_bytes);
  }
  // MuJoCo's mjData: its arrays (nbuffer bytes) and its stack (nstack mjtNums; 1.28 M for
  // hopper, about 10 MiB: it dominates).
  const mjModel* m = robot.model();
  const std::uint64_t data =
      saturating_add(static_cast<std::uint64_t>(m->nbuffer),
                     saturating_mul(static_cast<std::uint64_t>(m->nstack), sizeof(mjtNum)));
  return saturating_add(bytes, data);
}

void check_thread_memory(const Robot& robot, const std::vector<AgentView>& views,
                         const std::vector<std::size_t>& hidden, int threads) {
  const auto memory = machine_memory();
  if (!memory) return;
  const std::uint64_t need = saturating_mul(rollout_thread_bytes(robot, views, hidden),
                                            static_cast<std::uint64_t>(threads));
  if (need > *memory) {
    throw InputError("the evaluator's " + std::to_string(threads) + " threads need about " +
                     std::to_string(need >> 20) +
                     " MiB (each its own policies and simulation data) but the machine has " +
                     std::to_string(*memory >> 20) + " MiB: lower threads or the hidden sizes");
  }
}

RolloutEvaluator::RolloutEvaluator(std::shared_ptr<const Robot> robot, std::vector<AgentView> views,
                                   RolloutOptions options)
    : robot_(std::move(robot)), views_(std::move(views)), options_(std::move(options)) {
  if (!robot_) throw std::invalid_argument("rollout: no robot");
  if (options_.episode_length < 1) {
    throw InputError("episode_length must be >= 1, got " + std::to_string(options_.episode_length));
  }
  if (options_.episodes < 1) {
    throw InputError("episodes must be >= 1, got " + std::to_string(options_.episodes));
  }
  if (options_.threads < 0) {
    throw InputError("threads must be >= 0 (0 = all cores), got " +
                     std::to_string(options_.threads));
  }
  if (options_.threads > kMaxRolloutThreads) {
    throw InputError("threads must be at most " + std::to_string(kMaxRolloutThreads) + ", got " +
                     std::to_string(options_.threads));
  }
  descriptor_ = make_descriptor(*robot_, options_.descriptor);
  layout_ = team_policy_layout(views_, options_.hidden);
  threads_ = options_.threads;
  if (threads_ == 0) threads_ = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  check_thread_memory(*robot_, views_, options_.hidden, threads_);
  pool_ = std::make_unique<Pool>(threads_, [this] {
    return std::make_unique<Worker>(*robot_, descriptor_, views_, options_.hidden);
  });
}

RolloutEvaluator::~RolloutEvaluator() = default;

void RolloutEvaluator::set_cancel_flag(const std::atomic<bool>* flag) { pool_->set_cancel(flag); }

void RolloutEvaluator::evaluate(const TeamBatch& teams, const EvaluationKey& key,
                                Evaluations* out) {
  if (!(teams.layout() == layout_)) {
    throw InputError("rollout: the batch's team layout does not match the task's (" +
                     std::to_string(teams.layout().total()) + " vs " +
                     std::to_string(layout_.total()) + " genes per team)");
  }
  const std::size_t batch = teams.size();
  const std::size_t dim = descriptor_dim();
  const std::size_t num_terms = robot_->term_names().size();
  const int episodes = options_.episodes;
  out->term_names = robot_->term_names();
  out->resize(batch, dim);
  std::vector<std::int64_t> steps(batch, 0);
  const int episode_length = options_.episode_length;
  const std::uint64_t reset_iteration =
      options_.reset_states == ResetStates::kPerSlot ? 0 : key.iteration;
  const bool record = out->record_transitions;
  pool_->run_cancellable(batch, [&](Worker& w, std::size_t b) {
    w.policy.set_team(teams.team(b));
    double fitness = 0.0;
    double* descriptor = out->descriptor(b);
    double* terms = out->terms.data() + b * num_terms;
    for (int e = 0; e < episodes; ++e) {
      Rng rng = Rng::stream(key.seed, Purpose::kEnvReset, reset_iteration,
                            (key.first_index + b) * episodes + e);
      const EpisodeOutcome outcome =
          record ? play_recorded(w, rng, episode_length, &out->transitions[b])
                 : play(w, rng, episode_length);
      fitness += outcome.fitness;
      steps[b] += outcome.length;
      for (std::size_t f = 0; f < dim; ++f) descriptor[f] += w.episode_descriptor[f];
      const std::vector<double>& episode_terms = w.runner.episode_terms();
      for (std::size_t t = 0; t < num_terms; ++t) terms[t] += episode_terms[t];
    }
    if (episodes > 1) {
      fitness /= episodes;
      for (std::size_t f = 0; f < dim; ++f) descriptor[f] /= episodes;
      for (std::size_t t = 0; t < num_terms; ++t) terms[t] /= episodes;
    }
    out->fitness[b] = fitness;
    out->length[b] = static_cast<std::int32_t>(steps[b] / episodes);
  });
  std::uint64_t env_steps = 0;
  for (std::int64_t s : steps) env_steps += static_cast<std::uint64_t>(s);
  out->env_steps = env_steps;
}

void RolloutEvaluator::evaluate_episodes(const TeamBatch& teams,
                                         const std::vector<std::uint64_t>& cells,
                                         std::uint64_t seed, int episodes, EpisodeResults* out,
                                         std::uint64_t first_episode) {
  const std::size_t dim = descriptor_dim();
  const std::size_t items = out->start(teams, layout_, cells, episodes, dim, 0, "rollout");
  const std::size_t per_team = out->episodes;
  const int episode_length = options_.episode_length;
  pool_->run_cancellable(items, [&](Worker& w, std::size_t item) {
    const std::size_t t = item / per_team, e = item % per_team;
    w.policy.set_team(teams.team(t));
    Rng rng = Rng::stream(seed, Purpose::kEvaluation, cells[t], first_episode + e);
    const EpisodeOutcome outcome = play(w, rng, episode_length);
    out->fitness[item] = outcome.fitness;
    out->length[item] = outcome.length;
    std::copy(w.episode_descriptor.begin(), w.episode_descriptor.end(),
              out->descriptors.begin() + item * dim);
  });
  std::uint64_t env_steps = 0;
  for (std::int32_t l : out->length) env_steps += static_cast<std::uint64_t>(l);
  out->env_steps = env_steps;
}

}  // namespace mixme
