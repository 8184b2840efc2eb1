#include "mixme/particles/particle_throughput.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include "hwy/aligned_allocator.h"
#include "mixme/core/error.h"
#include "mixme/policy/mlp.h"

namespace mixme {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// (a): the team's MLPs alone, on one thread.
class PolicyOnly {
 public:
  PolicyOnly(const ParticleTaskOptions& o, const TeamBatch& teams) : o_(o), teams_(teams) {
    const std::size_t obs = spread_observation_size(o.agents);
    const std::size_t agents = o.single_agent ? 1 : o.agents;
    const std::size_t in = o.single_agent ? o.agents * obs : obs;
    const std::size_t out = o.single_agent ? o.agents * 5 : 5;
    for (std::size_t i = 0; i < agents; ++i) {
      mlps_.emplace_back(MlpShape{in, o.hidden, out}, std::vector<double>(out, 0.0),
                         std::vector<double>(out, 1.0));
    }
    // A fixed observation: a reset state's.
    SpreadWorld world(o.agents, o.local_ratio);
    Rng rng(1);
    world.reset(rng);
    std::vector<double> d(obs);
    obs_ = hwy::AllocateAligned<float>(o.agents * obs);
    for (std::size_t i = 0; i < o.agents; ++i) {
      world.observe(i, d.data());
      for (std::size_t k = 0; k < obs; ++k) obs_[i * obs + k] = static_cast<float>(d[k]);
    }
    actions_.assign(o.agents * 5, 0.0);
  }

  // Every team of the batch for one episode; returns team-steps.
  std::size_t run() {
    const std::size_t obs = spread_observation_size(o_.agents);
    for (std::size_t b = 0; b < teams_.size(); ++b) {
      for (std::size_t i = 0; i < mlps_.size(); ++i) mlps_[i].set_parameters(teams_.agent(b, i));
      for (int t = 0; t < o_.episode_length; ++t) {
        for (std::size_t i = 0; i < mlps_.size(); ++i) {
          mlps_[i].forward(obs_.get() + i * obs, actions_.data() + i * 5);
        }
        sink_ += actions_[t % actions_.size()];
      }
    }
    return teams_.size() * static_cast<std::size_t>(o_.episode_length);
  }
  double sink() const { return sink_; }

 private:
  ParticleTaskOptions o_;
  const TeamBatch& teams_;
  std::vector<Mlp> mlps_;
  hwy::AlignedFreeUniquePtr<float[]> obs_;
  std::vector<double> actions_;
  double sink_ = 0.0;
};

double cpu_seconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Rate {
  double wall = 0.0;  // steps per wall-clock second
  double cpu = 0.0;   // steps per CPU second of `clock`
};

// Runs once() until `seconds` of wall clock have passed.
template <typename F>
Rate rate(double seconds, clockid_t clock, F&& once) {
  const Clock::time_point start = Clock::now();
  const double cpu_start = cpu_seconds(clock);
  std::size_t steps = 0;
  double elapsed = 0.0;
  do {
    steps += once();
    elapsed = seconds_since(start);
  } while (elapsed < seconds);
  const double cpu = cpu_seconds(clock) - cpu_start;
  return {static_cast<double>(steps) / elapsed, static_cast<double>(steps) / cpu};
}

void keep_best(const Rate& r, double* wall, double* cpu) {
  *wall = std::max(*wall, r.wall);
  *cpu = std::max(*cpu, r.cpu);
}

}  // namespace

SpreadThroughputResult measure_spread_throughput(const SpreadThroughputOptions& options) {
  if (!(options.seconds > 0.0)) throw InputError("--seconds must be > 0");
  if (options.rounds < 1) throw InputError("--rounds must be >= 1");
  SpreadThroughputResult r;
  r.agents = options.task.agents;
  r.single_agent = options.task.single_agent;
  r.actions = spread_actions_name(options.task.actions);
  r.threads = options.threads > 0
                  ? options.threads
                  : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::size_t batch =
      options.batch > 0 ? options.batch : static_cast<std::size_t>(8 * r.threads);
  ParticleTaskOptions one = options.task, many = options.task;
  one.threads = 1;
  many.threads = r.threads;
  one.episodes = many.episodes = 1;
  ParticleTask engine1(one), engine_n(many);
  TeamBatch teams(engine1.spec().layout, batch);
  engine1.initialise(&teams, 7);
  PolicyOnly policy(one, teams);
  Evaluations ev;
  std::uint64_t iteration = 0;
  auto evaluate = [&](ParticleTask& task) {
    task.evaluator().evaluate(teams, {1, ++iteration, 0}, &ev);
    return static_cast<std::size_t>(ev.env_steps);
  };
  for (int round = 0; round < options.rounds; ++round) {
    keep_best(rate(options.seconds, CLOCK_THREAD_CPUTIME_ID, [&] { return policy.run(); }),
              &r.policy_wall, &r.policy_steps_per_second);
    keep_best(rate(options.seconds, CLOCK_THREAD_CPUTIME_ID, [&] { return evaluate(engine1); }),
              &r.engine_wall, &r.engine_steps_per_second);
    keep_best(rate(options.seconds, CLOCK_PROCESS_CPUTIME_ID, [&] { return evaluate(engine_n); }),
              &r.threads_steps_per_second, &r.threads_cpu);
  }
  volatile double keep = policy.sink();  // the forward passes' results are used
  (void)keep;
  return r;
}

std::string format_spread_throughput_table(const std::vector<SpreadThroughputResult>& results) {
  std::string out;
  char line[320];
  std::snprintf(line, sizeof line, "%-14s %6s %-10s %-6s %13s %13s %7s %7s %13s %8s %8s\n", "task",
                "agents", "actions", "method", "(a) policy/s", "(b) engine/s", "b/a", "threads",
                "(c) thr/s", "scaling", "cpu-eff");
  out += line;
  for (const SpreadThroughputResult& r : results) {
    std::snprintf(line, sizeof line,
                  "%-14s %6zu %-10s %-6s %13.0f %13.0f %7.3f %7d %13.0f %8.3f %8.3f\n",
                  "simple_spread", r.agents, r.actions.c_str(), r.single_agent ? "single" : "multi",
                  r.policy_steps_per_second, r.engine_steps_per_second, r.vs_policy(), r.threads,
                  r.threads_steps_per_second, r.scaling(), r.cpu_efficiency());
    out += line;
  }
  out +=
      "team-steps (one step of every agent) per CPU-second of the measuring thread: (a) the "
      "same MLPs alone (no physics), (b) the engine on one thread; b/a = share of the "
      "policy-only bound per core.\n"
      "(c) = the engine on all threads, per wall-clock second; scaling = c / (b x threads), both "
      "wall clock (a loaded machine lowers it); cpu-eff = c per process CPU-second / b per "
      "thread CPU-second (the threads' own overhead). Best of the rounds.\n";
  return out;
}

}  // namespace mixme
