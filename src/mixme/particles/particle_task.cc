#include "mixme/particles/particle_task.h"

#include <algorithm>
#include <cmath>
#include <thread>
#include <utility>

#include "hwy/aligned_allocator.h"
#include "mixme/core/enum_names.h"
#include "mixme/core/error.h"
#include "mixme/core/worker_pool.h"
#include "mixme/policy/mlp.h"
#include "mixme/policy/mlp_memory.h"
#include "mixme/policy/mlp_shape.h"

namespace mixme {

namespace {

using C = SpreadConstants;

constexpr double kSqrt2 = 1.4142135623730951;

std::vector<MlpShape> agent_shapes(const ParticleTaskOptions& o) {
  const std::size_t obs = spread_observation_size(o.agents);
  if (o.single_agent) {
    return {MlpShape{o.agents * obs, o.hidden, o.agents * C::kActionSize}};
  }
  return std::vector<MlpShape>(o.agents, MlpShape{obs, o.hidden, C::kActionSize});
}

void check_options(const ParticleTaskOptions& o) {
  if (!is_particle_task(o.task)) fail_unknown("particle task", o.task, particle_task_names());
  // Building the world throws InputError for a bad agents or local_ratio.
  [[maybe_unused]] const SpreadWorld check(o.agents, o.local_ratio);
  if (o.hidden.empty()) {
    throw InputError("policy.hidden must list at least one hidden layer size, e.g. [64, 64]");
  }
  if (o.episode_length < 1) {
    throw InputError("episode_length must be >= 1, got " + std::to_string(o.episode_length));
  }
  if (o.episodes < 1) throw InputError("episodes must be >= 1, got " + std::to_string(o.episodes));
  if (o.threads < 0) {
    throw InputError("threads must be >= 0 (0 = all cores), got " + std::to_string(o.threads));
  }
  for (const MlpShape& s : agent_shapes(o)) s.validate();
}

std::size_t descriptor_dim(const ParticleTaskOptions& o) {
  return o.descriptor == SpreadDescriptor::kLandmarkDistance ? o.agents : 2;
}

}  // namespace

std::vector<std::string> particle_task_names() { return {"simple_spread"}; }

bool is_particle_task(const std::string& name) {
  for (const std::string& n : particle_task_names()) {
    if (n == name) return true;
  }
  return false;
}

constexpr EnumName<SpreadDescriptor> kSpreadDescriptorNames[] = {
    {SpreadDescriptor::kLandmarkDistance, "landmark_distance"},
    {SpreadDescriptor::kSpreadCollisions, "spread_collisions"},
};

std::vector<std::string> spread_descriptor_names() { return enum_names(kSpreadDescriptorNames); }

const char* spread_descriptor_name(SpreadDescriptor value) {
  return enum_name(kSpreadDescriptorNames, value);
}

SpreadDescriptor parse_spread_descriptor(const std::string& name) {
  return parse_enum(kSpreadDescriptorNames, "particles.descriptor", name);
}

double spread_min_team_reward(std::size_t agents, double local_ratio) {
  const double n = static_cast<double>(agents);
  return -(n * (1.0 - local_ratio) * n * 2.0 * kSqrt2 + local_ratio * n * (n - 1.0));
}

TaskSpec particle_task_spec(const ParticleTaskOptions& options) {
  check_options(options);
  TaskSpec spec;
  spec.name =
      options.task + "/" +
      (options.single_agent ? std::string("single") : std::to_string(options.agents) + "x1");
  std::vector<std::size_t> sizes;
  for (const MlpShape& s : agent_shapes(options)) sizes.push_back(s.parameter_count());
  spec.layout = TeamLayout(std::move(sizes));
  spec.descriptor_dim = descriptor_dim(options);
  spec.descriptor_low.assign(spec.descriptor_dim, 0.0);
  spec.descriptor_high.assign(spec.descriptor_dim, 1.0);
  spec.qd_offset =
      options.episode_length * -spread_min_team_reward(options.agents, options.local_ratio);
  return spec;
}

TransitionLayout particle_transition_layout(const ParticleTaskOptions& options) {
  check_options(options);
  TransitionLayout layout;
  if (options.actions != SpreadActions::kContinuous) return layout;
  const std::size_t n = options.agents;
  const std::size_t obs = spread_observation_size(n);
  layout.shape.state = 6 * n;
  layout.shape.obs = n * obs;
  layout.shape.action = n * C::kActionSize;
  const std::size_t agents = options.single_agent ? 1 : n;
  for (std::size_t i = 0; i < agents; ++i) {
    TransitionAgent agent;
    agent.obs_offset = i * obs;
    agent.obs_size = layout.shape.obs / agents;
    const std::size_t actions = layout.shape.action / agents;
    for (std::size_t a = 0; a < actions; ++a) agent.actions.push_back(i * actions + a);
    layout.agents.push_back(std::move(agent));
  }
  return layout;
}

std::uint64_t particle_thread_bytes(const ParticleTaskOptions& options) {
  const std::vector<std::uint64_t> hidden(options.hidden.begin(), options.hidden.end());
  std::uint64_t bytes = 0;
  for (const MlpShape& s : agent_shapes(options)) {
    bytes += mlp_cost(s.input, hidden, s.output).packed_bytes;
  }
  const std::uint64_t n = options.agents;
  // observations (float), actions, positions, velocities, landmarks, forces, rewards (double)
  bytes += n * spread_observation_size(n) * sizeof(float) + n * 20 * sizeof(double);
  return bytes;
}

// ---- SpreadEpisodeRunner ----

struct SpreadEpisodeRunner::Impl {
  std::vector<Mlp> mlps;
  std::vector<std::size_t> sizes;
  hwy::AlignedFreeUniquePtr<float[]> obs_f;  // every agent's observation, agent-major
  std::vector<double> actions;               // [N x 5]
  std::vector<double> sums;                  // descriptor accumulators
  TransitionShape rows;                      // particle_transition_layout's (empty: discrete)
};

SpreadEpisodeRunner::SpreadEpisodeRunner(const ParticleTaskOptions& options)
    : impl_(std::make_unique<Impl>()),
      options_(options),
      world_(options.agents, options.local_ratio) {
  check_options(options_);
  const bool continuous = options_.actions == SpreadActions::kContinuous;
  for (const MlpShape& s : agent_shapes(options_)) {
    impl_->mlps.emplace_back(s, std::vector<double>(s.output, continuous ? 0.0 : -1.0),
                             std::vector<double>(s.output, 1.0));
    impl_->sizes.push_back(s.parameter_count());
  }
  const std::size_t obs = spread_observation_size(options_.agents);
  impl_->obs_f = hwy::AllocateAligned<float>(options_.agents * obs);
  // The communication entries are always zero: written once here, never by act().
  std::fill(impl_->obs_f.get(), impl_->obs_f.get() + options_.agents * obs, 0.0f);
  impl_->actions.assign(options_.agents * C::kActionSize, 0.0);
  impl_->sums.assign(options_.agents, 0.0);
  impl_->rows = particle_transition_layout(options_).shape;
}

SpreadEpisodeRunner::~SpreadEpisodeRunner() = default;

void SpreadEpisodeRunner::set_team(const Gene* team) {
  std::size_t offset = 0;
  for (std::size_t i = 0; i < impl_->mlps.size(); ++i) {
    impl_->mlps[i].set_parameters(team + offset);
    offset += impl_->sizes[i];
  }
}

void SpreadEpisodeRunner::act(double* actions) {
  const std::size_t n = options_.agents;
  const std::size_t obs = spread_observation_size(n);
  float* obs_f = impl_->obs_f.get();
  for (std::size_t i = 0; i < n; ++i) world_.observe_moving_part(i, obs_f + i * obs);
  if (options_.single_agent) {
    impl_->mlps[0].forward(obs_f, actions);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      impl_->mlps[i].forward(obs_f + i * obs, actions + i * C::kActionSize);
    }
  }
}

namespace {

// The global state of a transition row: positions, velocities, landmarks (floats).
void write_spread_state(const SpreadWorld& world, float* out) {
  const std::size_t n2 = 2 * world.num_agents();
  for (std::size_t k = 0; k < n2; ++k) {
    out[k] = static_cast<float>(world.agent_pos()[k]);
    out[n2 + k] = static_cast<float>(world.agent_vel()[k]);
    out[2 * n2 + k] = static_cast<float>(world.landmark_pos()[k]);
  }
}

void write_spread_observations(const SpreadWorld& world, float* out) {
  const std::size_t n = world.num_agents();
  for (std::size_t i = 0; i < n; ++i) world.observe(i, out + i * world.observation_size());
}

}  // namespace

double SpreadEpisodeRunner::play(Rng& rng, double* descriptor, double terms[2],
                                 const std::function<void()>& on_state, Transitions* record) {
  const std::size_t n = options_.agents;
  const int steps = options_.episode_length;
  const double nd = static_cast<double>(n);
  const double lr = options_.local_ratio;
  world_.reset(rng);
  if (on_state) on_state();
  std::vector<double>& sums = impl_->sums;
  std::fill(sums.begin(), sums.end(), 0.0);
  double spread = 0.0, colliding = 0.0;
  double fitness = 0.0, distance_term = 0.0, collision_term = 0.0;
  const std::vector<double>& p = world_.agent_pos();
  const TransitionShape& sh = impl_->rows;
  if (record != nullptr) {
    if (sh.state == 0) throw InputError("simple_spread: discrete actions record no transitions");
    record->shape = sh;
    record->rows.reserve(record->rows.size() + static_cast<std::size_t>(steps) * sh.row());
  }
  for (int t = 0; t < steps; ++t) {
    float* row = nullptr;
    if (record != nullptr) {
      record->rows.resize(record->rows.size() + sh.row());
      row = record->rows.data() + record->rows.size() - sh.row();
      write_spread_state(world_, row);
    }
    act(impl_->actions.data());
    if (row != nullptr) {
      std::copy(impl_->obs_f.get(), impl_->obs_f.get() + sh.obs, row + sh.obs_at());
      for (std::size_t a = 0; a < sh.action; ++a) {
        row[sh.action_at() + a] =
            static_cast<float>(std::clamp(2.0 * impl_->actions[a] - 1.0, -1.0, 1.0));
      }
    }
    world_.step_actions(options_.actions, impl_->actions.data());
    const SpreadRewards& r = world_.rewards();
    if (row != nullptr) {
      row[sh.reward_at()] = static_cast<float>(r.team);
      write_spread_state(world_, row + sh.next_state_at());
      write_spread_observations(world_, row + sh.next_obs_at());
      row[sh.done_at()] = 0.0f;
      row[sh.truncated_at()] = t + 1 == steps ? 1.0f : 0.0f;
    }
    fitness += r.team;
    distance_term += nd * (r.global * (1.0 - lr));
    double local = 0.0;
    std::size_t in_collision = 0;
    for (std::size_t i = 0; i < n; ++i) {
      local += r.local[i] * lr;
      if (r.local[i] < 0.0) ++in_collision;
    }
    collision_term += local;
    if (options_.descriptor == SpreadDescriptor::kLandmarkDistance) {
      for (std::size_t i = 0; i < n; ++i) sums[i] += world_.nearest_landmark_distance(i);
    } else {
      double total = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = i + 1; j < n; ++j) {
          const double dx = p[2 * i] - p[2 * j], dy = p[2 * i + 1] - p[2 * j + 1];
          total += std::sqrt(dx * dx + dy * dy);
        }
      }
      spread += total / (nd * (nd - 1.0) / 2.0);
      colliding += static_cast<double>(in_collision) / nd;
    }
    if (on_state) on_state();
  }
  const double ts = static_cast<double>(steps);
  if (options_.descriptor == SpreadDescriptor::kLandmarkDistance) {
    for (std::size_t i = 0; i < n; ++i) descriptor[i] = std::fmin(sums[i] / ts / kSqrt2, 1.0);
  } else {
    descriptor[0] = std::fmin(spread / ts / (2.0 * kSqrt2), 1.0);
    descriptor[1] = colliding / ts;
  }
  terms[0] = distance_term;
  terms[1] = collision_term;
  return std::fmax(fitness, ts * spread_min_team_reward(n, lr));
}

// ---- the evaluator: persistent threads, one runner each ----

class ParticleTask::Evaluation : public Evaluator {
 public:
  Evaluation(const ParticleTaskOptions& options, TeamLayout layout)
      : options_(options),
        layout_(std::move(layout)),
        pool_(options.threads > 0
                  ? options.threads
                  : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())),
              [this] { return std::make_unique<SpreadEpisodeRunner>(options_); }) {}

  int parallelism() const override { return pool_.threads(); }
  int threads() const { return pool_.threads(); }

  void evaluate(const TeamBatch& teams, const EvaluationKey& key, Evaluations* out) override {
    if (!(teams.layout() == layout_)) {
      throw InputError("simple_spread: the batch's team layout does not match the task's (" +
                       std::to_string(teams.layout().total()) + " vs " +
                       std::to_string(layout_.total()) + " genes per team)");
    }
    const std::size_t batch = teams.size();
    const std::size_t dim = descriptor_dim(options_);
    const int episodes = options_.episodes;
    out->term_names = {"distance", "collision"};
    out->resize(batch, dim);
    const std::uint64_t reset_iteration =
        options_.reset_states == ResetStates::kPerSlot ? 0 : key.iteration;
    const bool record = out->record_transitions;
    pool_.run(batch, [&](SpreadEpisodeRunner& runner, std::size_t b) {
      runner.set_team(teams.team(b));
      std::vector<double> d(dim, 0.0);
      double* descriptor = out->descriptor(b);
      double* terms = out->terms.data() + b * 2;
      double fitness = 0.0;
      for (int e = 0; e < episodes; ++e) {
        Rng rng = Rng::stream(key.seed, Purpose::kEnvReset, reset_iteration,
                              (key.first_index + b) * episodes + e);
        double t[2];
        fitness += runner.play(rng, d.data(), t, nullptr, record ? &out->transitions[b] : nullptr);
        for (std::size_t f = 0; f < dim; ++f) descriptor[f] += d[f];
        terms[0] += t[0];
        terms[1] += t[1];
      }
      if (episodes > 1) {
        fitness /= episodes;
        for (std::size_t f = 0; f < dim; ++f) descriptor[f] /= episodes;
        terms[0] /= episodes;
        terms[1] /= episodes;
      }
      out->fitness[b] = fitness;
      out->length[b] = options_.episode_length;
    });
    out->env_steps = static_cast<std::uint64_t>(batch) * episodes * options_.episode_length;
  }

  void evaluate_episodes(const TeamBatch& teams, const std::vector<std::uint64_t>& cells,
                         std::uint64_t seed, int episodes, std::uint64_t first_episode,
                         EpisodeResults* out) {
    const std::size_t dim = descriptor_dim(options_);
    const std::size_t items =
        out->start(teams, layout_, cells, episodes, dim, options_.episode_length, "simple_spread");
    const std::size_t per_team = out->episodes;
    pool_.run(items, [&](SpreadEpisodeRunner& runner, std::size_t item) {
      const std::size_t t = item / per_team, e = item % per_team;
      runner.set_team(teams.team(t));
      Rng rng = Rng::stream(seed, Purpose::kEvaluation, cells[t], first_episode + e);
      double terms[2];
      out->fitness[item] = runner.play(rng, out->descriptors.data() + item * dim, terms);
    });
    out->env_steps = static_cast<std::uint64_t>(items) * options_.episode_length;
  }

 private:
  ParticleTaskOptions options_;
  TeamLayout layout_;
  WorkerPool<SpreadEpisodeRunner> pool_;  // one runner per thread
};

// ---- ParticleTask ----

ParticleTask::ParticleTask(const ParticleTaskOptions& options)
    : options_(options), spec_(particle_task_spec(options)) {
  evaluation_ = std::make_unique<Evaluation>(options_, spec_.layout);
}

ParticleTask::~ParticleTask() = default;

Evaluator& ParticleTask::evaluator() { return *evaluation_; }

TransitionLayout ParticleTask::transition_layout() const {
  return particle_transition_layout(options_);
}

int ParticleTask::threads() const { return evaluation_->threads(); }

void ParticleTask::initialise(TeamBatch* teams, std::uint64_t seed) const {
  if (!(teams->layout() == spec_.layout)) {
    throw InputError("task " + spec_.name + ": the batch's team layout does not match");
  }
  lecun_uniform_teams(agent_shapes(options_), seed, teams);
}

EpisodeResults ParticleTask::evaluate_episodes(const TeamBatch& teams,
                                               const std::vector<std::uint64_t>& cells,
                                               std::uint64_t seed, int episodes,
                                               std::uint64_t first_episode) {
  EpisodeResults out;
  evaluation_->evaluate_episodes(teams, cells, seed, episodes, first_episode, &out);
  return out;
}

}  // namespace mixme
