#include "mixme/rollout/rollout_evaluator.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include "mixme/core/error.h"
#include "mixme/core/rng.h"
#include "mixme/core/system_memory.h"
#include "mixme/policy/mlp_memory.h"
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
        episode_descriptor(descriptor.dim(), 0.0) {
    policy.bind(runner.data());
  }
  EpisodeRunner runner;
  TeamPolicy policy;
  std::vector<double> action;
  std::vector<double> episode_descriptor;
};

// One episode of the team loaded in w.policy; fills w.episode_descriptor.
EpisodeOutcome play(Worker& w, Rng& reset_rng, int episode_length) {
  w.runner.reset(reset_rng);
  const EpisodeOutcome outcome = run_episode(w.runner, w.policy, w.action.data(), episode_length);
  w.runner.write_descriptor(w.episode_descriptor.data());
  return outcome;
}

}  // namespace

// Persistent threads that share out the items of one job at a time; the calling thread works
// too (as worker 0), so a pool of one thread runs everything inline.
class RolloutEvaluator::Pool {
 public:
  using Task = std::function<void(Worker&, std::size_t)>;

  // Each helper thread builds its own Worker, so that worker's memory comes from that
  // thread's malloc arena: no cache line is shared between two threads' step-loop data.
  Pool(int threads, const Robot& robot, const Descriptor& descriptor,
       const std::vector<AgentView>& views, const std::vector<std::size_t>& hidden)
      : workers_(threads) {
    workers_[0] = std::make_unique<Worker>(robot, descriptor, views, hidden);
    for (int t = 1; t < threads; ++t) {
      helpers_.emplace_back([this, t, &robot, &descriptor, &views, &hidden] {
        try {
          auto worker = std::make_unique<Worker>(robot, descriptor, views, hidden);
          std::lock_guard<std::mutex> lock(mutex_);
          workers_[t] = std::move(worker);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (!error_) error_ = std::current_exception();
        }
        {
          std::lock_guard<std::mutex> lock(mutex_);
          ++constructed_;
        }
        done_.notify_all();
        helper_loop(t);
      });
    }
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return constructed_ == threads - 1; });
    if (error_) {
      const std::exception_ptr error = error_;
      stop_ = true;
      lock.unlock();
      start_.notify_all();
      for (std::thread& thread : helpers_) thread.join();
      std::rethrow_exception(error);
    }
  }

  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    start_.notify_all();
    for (std::thread& thread : helpers_) thread.join();
  }

  // Runs task(worker, item) for every item in [0, items), then rethrows the first exception.
  void run(std::size_t items, const Task& task) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      task_ = &task;
      items_ = items;
      next_.store(0);
      error_ = nullptr;
      running_ = static_cast<int>(helpers_.size());
      ++generation_;
    }
    start_.notify_all();
    drain(*workers_[0]);
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return running_ == 0; });
    task_ = nullptr;
    if (error_) std::rethrow_exception(error_);
    if (cancelled()) throw EvaluationCancelled();
  }

  void set_cancel(const std::atomic<bool>* flag) { cancel_ = flag; }

 private:
  void helper_loop(int index) {
    std::uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        start_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
      }
      drain(*workers_[index]);
      std::lock_guard<std::mutex> lock(mutex_);
      if (--running_ == 0) done_.notify_one();
    }
  }

  bool cancelled() const { return cancel_ != nullptr && cancel_->load(std::memory_order_relaxed); }

  void drain(Worker& worker) {
    for (;;) {
      if (cancelled()) return;
      const std::size_t item = next_.fetch_add(1);
      if (item >= items_) return;
      try {
        (*task_)(worker, item);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!error_) error_ = std::current_exception();
        next_.store(items_);
      }
    }
  }

  std::vector<std::unique_ptr<Worker>> workers_;
  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  int running_ = 0;
  int constructed_ = 0;  // helper threads done building their Worker
  const Task* task_ = nullptr;
  std::size_t items_ = 0;
  std::atomic<std::size_t> next_{0};
  std::exception_ptr error_;
  const std::atomic<bool>* cancel_ = nullptr;  // set_cancel_flag
};

std::uint64_t rollout_thread_bytes(const Robot& robot, const std::vector<AgentView>& views,
                                   const std::vector<std::size_t>& hidden) {
  const std::vector<std::uint64_t> sizes(hidden.begin(), hidden.end());
  std::uint64_t bytes = 0;
  for (const AgentView& view : views) {
    bytes = saturating_add(bytes,
                           mlp_cost(view.observation.size(), sizes, view.actuators.size()).packed_bytes);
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
  const std::uint64_t need =
      saturating_mul(rollout_thread_bytes(robot, views, hidden), static_cast<std::uint64_t>(threads));
  if (need > *memory) {
    throw InputError("the evaluator's " + std::to_string(threads) +
                     " threads need about " + std::to_string(need >> 20) +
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
  pool_ = std::make_unique<Pool>(threads_, *robot_, descriptor_, views_, options_.hidden);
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
  pool_->run(batch, [&](Worker& w, std::size_t b) {
    w.policy.set_team(teams.team(b));
    double fitness = 0.0;
    double* descriptor = out->descriptor(b);
    double* terms = out->terms.data() + b * num_terms;
    for (int e = 0; e < episodes; ++e) {
      Rng rng = Rng::stream(key.seed, Purpose::kEnvReset, reset_iteration,
                            (key.first_index + b) * episodes + e);
      const EpisodeOutcome outcome = play(w, rng, episode_length);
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
  if (!(teams.layout() == layout_)) {
    throw InputError("rollout: the teams' layout does not match the task's");
  }
  if (cells.size() != teams.size()) {
    throw std::invalid_argument("rollout: one cell id per team expected");
  }
  if (episodes < 1) throw InputError("episodes must be >= 1, got " + std::to_string(episodes));
  const std::size_t num_teams = teams.size();
  const std::size_t per_team = static_cast<std::size_t>(episodes);
  const std::size_t dim = descriptor_dim();
  out->num_teams = num_teams;
  out->episodes = per_team;
  out->descriptor_dim = dim;
  out->fitness.assign(num_teams * per_team, 0.0);
  out->descriptors.assign(num_teams * per_team * dim, 0.0);
  out->length.assign(num_teams * per_team, 0);
  const int episode_length = options_.episode_length;
  pool_->run(num_teams * per_team, [&](Worker& w, std::size_t item) {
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
