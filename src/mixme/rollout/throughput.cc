#include "mixme/rollout/throughput.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include "hwy/targets.h"
#include "mixme/core/rng.h"
#include "mixme/policy/mlp.h"
#include "mixme/policy/team_policy.h"
#include "mixme/rollout/episode_runner.h"
#include "mixme/rollout/robot_task.h"

namespace mixme {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// CPU time of the calling thread: unaffected by time slices given to other processes.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The rate of calling `run` (which returns the control steps it took) until `seconds` pass.
StepRate timed_rate(double seconds, int frame_skip, const std::function<std::uint64_t()>& run) {
  std::uint64_t steps = 0;
  const Clock::time_point start = Clock::now();
  const double cpu_start = thread_cpu_seconds();
  double elapsed = 0.0;
  do {
    steps += run();
    elapsed = seconds_since(start);
  } while (elapsed < seconds);
  const double physics_steps = static_cast<double>(steps) * frame_skip;
  return {physics_steps / elapsed, physics_steps / (thread_cpu_seconds() - cpu_start)};
}

// Teams per evaluate() call for (a) and (b).
constexpr std::size_t kTeamsPerThread = 16;
// (c) uses more teams per thread, so the wait for the last episode of a batch (at most one
// episode per thread) stays small, as it is in a 4096-team batch.
constexpr std::size_t kTeamsPerThreadAllThreads = 64;

// Physics steps per second of task.evaluator() on `teams`, new iteration each call.
StepRate rollout_rate(RobotTask& task, const TeamBatch& teams, std::uint64_t seed, double seconds) {
  Evaluations out;
  task.evaluator().evaluate(teams, {seed, 0, 0}, &out);  // warm-up, same as iteration 0
  return evaluation_rate(task.evaluator(), teams, {seed, 0, 0}, task.robot().frame_skip(), seconds,
                         &out);
}

// The actions a team policy took in each episode of iteration 0 (the first rollout call).
struct Recording {
  std::vector<std::vector<double>> actions;  // per episode: length x nu
  std::uint64_t steps = 0;
};

Recording record_actions(RobotTask& task, const TeamBatch& teams, std::uint64_t seed) {
  const Robot& robot = task.robot();
  EpisodeRunner runner(robot, task.descriptor());
  TeamPolicy policy(robot.model(), task.views(), task.options().hidden);
  policy.bind(runner.data());
  std::vector<double> action(robot.num_actuators(), 0.0);
  Recording recording;
  for (std::size_t b = 0; b < teams.size(); ++b) {
    policy.set_team(teams.team(b));
    Rng rng = Rng::stream(seed, Purpose::kEnvReset, 0, b);
    std::vector<double>& episode = recording.actions.emplace_back();
    runner.reset(rng);
    const EpisodeOutcome outcome = run_episode(
        runner, policy, action.data(), task.options().episode_length,
        [&](const StepResult&) { episode.insert(episode.end(), action.begin(), action.end()); });
    recording.steps += static_cast<std::uint64_t>(outcome.length);
  }
  return recording;
}

// (a): the recorded episodes replayed through Robot::step, cycling until `seconds` pass.
// bare: through ctrl + frame_skip x mj_step only (same states: the robot's rules do not
// change the trajectory), without the robot's reward, contact and termination code.
StepRate replay_rate(const RobotTask& task, const Recording& recording, std::uint64_t seed,
                     double seconds, bool bare = false) {
  const Robot& robot = task.robot();
  const int nu = robot.num_actuators();
  DataPtr data = robot.make_data();
  mjData* d = data.get();
  std::vector<double> terms(robot.term_names().size());
  return timed_rate(seconds, robot.frame_skip(), [&] {
    std::uint64_t steps = 0;
    for (std::size_t b = 0; b < recording.actions.size(); ++b) {
      Rng rng = Rng::stream(seed, Purpose::kEnvReset, 0, b);
      robot.reset(d, rng);
      const std::vector<double>& episode = recording.actions[b];
      const std::size_t length = episode.size() / nu;
      if (bare) {
        const mjModel* m = robot.model();
        const int substeps = robot.frame_skip();
        for (std::size_t t = 0; t < length; ++t) {
          std::copy_n(episode.data() + t * nu, nu, d->ctrl);
          for (int s = 0; s < substeps; ++s) mj_step(m, d);
        }
      } else {
        for (std::size_t t = 0; t < length; ++t) {
          robot.step(d, episode.data() + t * nu, terms.data());
        }
      }
      steps += length;
    }
    return steps;
  });
}

// Thread CPU seconds per TeamPolicy::act on a fixed state, best of a few repeats.
double policy_step_time(const RobotTask& task, const TeamBatch& teams) {
  const Robot& robot = task.robot();
  TeamPolicy policy(robot.model(), task.views(), task.options().hidden);
  DataPtr data = robot.make_data();
  Rng rng = Rng::stream(0, Purpose::kEnvReset, 0, 0);
  robot.reset(data.get(), rng);
  policy.bind(data.get());
  policy.set_team(teams.team(0));
  std::vector<double> action(robot.num_actuators());
  constexpr int kCalls = 20000;
  double best = 1e9;
  for (int repeat = 0; repeat < 5; ++repeat) {
    const double start = thread_cpu_seconds();
    for (int i = 0; i < kCalls; ++i) {
      policy.act(action.data());
      // Feed the output back so the calls cannot be elided or overlapped.
      data->qvel[0] = action[0] * 1e-3;
    }
    best = std::min(best, (thread_cpu_seconds() - start) / kCalls);
  }
  return best;
}

}  // namespace

RobotTaskOptions throughput_task_options(const ThroughputOptions& options, int threads) {
  RobotTaskOptions task_options;
  task_options.robot = options.robot;
  task_options.robot_options.integrator = options.integrator;
  task_options.single_agent = options.single_agent;
  task_options.partition = options.partition;
  task_options.hidden = options.hidden;
  task_options.episode_length = options.episode_length;
  task_options.threads = threads;
  return task_options;
}

StepRate evaluation_rate(Evaluator& evaluator, const TeamBatch& teams, EvaluationKey first,
                         int frame_skip, double seconds, Evaluations* scratch) {
  EvaluationKey key = first;
  return timed_rate(seconds, frame_skip, [&] {
    evaluator.evaluate(teams, key, scratch);
    ++key.iteration;
    return scratch->env_steps;
  });
}

ThroughputResult measure_throughput(const ThroughputOptions& options) {
  RobotTask one_thread(throughput_task_options(options, 1));
  RobotTask all_threads(throughput_task_options(options, options.threads));

  ThroughputResult result;
  result.robot = one_thread.robot().name();
  result.partition = options.single_agent ? "single"
                     : options.partition.empty()
                         ? one_thread.robot().joint_graph().default_partition
                         : options.partition;
  result.agents = one_thread.spec().layout.num_agents();
  result.frame_skip = one_thread.robot().frame_skip();
  result.threads = all_threads.rollout().threads();

  TeamBatch teams(one_thread.spec().layout, kTeamsPerThreadAllThreads * result.threads);
  one_thread.initialise(&teams, options.seed);
  TeamBatch first(one_thread.spec().layout, kTeamsPerThread);
  std::copy_n(teams.team(0), first.data().size(), first.team(0));

  const Recording recording = record_actions(one_thread, first, options.seed);
  Evaluations check;
  one_thread.evaluator().evaluate(first, {options.seed, 0, 0}, &check);
  if (check.env_steps != recording.steps) {
    throw std::logic_error("throughput: the replay does not reproduce the rollout");
  }
  result.mean_episode_length = static_cast<double>(recording.steps) / first.size();

  const int rounds = std::max(1, options.rounds);
  const double slice = options.seconds / rounds;
  for (int round = 0; round < rounds; ++round) {
    const StepRate a = replay_rate(one_thread, recording, options.seed, slice);
    const StepRate a0 = replay_rate(one_thread, recording, options.seed, slice, true);
    result.bare_steps_per_second = std::max(result.bare_steps_per_second, a0.wall);
    result.bare_steps_per_cpu_second = std::max(result.bare_steps_per_cpu_second, a0.cpu);
    const StepRate b = rollout_rate(one_thread, first, options.seed, slice);
    const StepRate c = rollout_rate(all_threads, teams, options.seed, slice);
    result.physics_steps_per_second = std::max(result.physics_steps_per_second, a.wall);
    result.rollout_steps_per_second_1 = std::max(result.rollout_steps_per_second_1, b.wall);
    result.rollout_steps_per_second_n = std::max(result.rollout_steps_per_second_n, c.wall);
    result.physics_steps_per_cpu_second = std::max(result.physics_steps_per_cpu_second, a.cpu);
    result.rollout_steps_per_cpu_second_1 = std::max(result.rollout_steps_per_cpu_second_1, b.cpu);
  }
  result.policy_seconds_per_step = policy_step_time(one_thread, first);
  return result;
}

double measure_physics_limit(const ThroughputOptions& options) {
  RobotTask task(throughput_task_options(options, 1));
  TeamBatch teams(task.spec().layout, kTeamsPerThread);
  task.initialise(&teams, options.seed);
  return replay_rate(task, record_actions(task, teams, options.seed), options.seed, options.seconds)
      .wall;
}

std::vector<PolicyCost> measure_policy_targets(const ThroughputOptions& options) {
  RobotTask task(throughput_task_options(options, 1));
  TeamBatch teams(task.spec().layout, 1);
  task.initialise(&teams, options.seed);
  std::vector<PolicyCost> costs;
  for (std::int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    costs.push_back({hwy::TargetName(target), policy_step_time(task, teams)});
  }
  hwy::SetSupportedTargetsForTest(0);

  // The scalar reference on observations gathered once (so this is the MLPs alone).
  const mjModel* m = task.robot().model();
  const std::vector<AgentView>& views = task.views();
  std::vector<std::vector<float>> inputs;
  std::vector<std::vector<double>> low, high;
  for (const AgentView& view : views) {
    inputs.emplace_back(view.observation.size(), 0.1f);
    low.emplace_back();
    high.emplace_back();
    for (int a : view.actuators) {
      low.back().push_back(m->actuator_ctrlrange[2 * a]);
      high.back().push_back(m->actuator_ctrlrange[2 * a + 1]);
    }
  }
  std::vector<double> out(m->nu);
  constexpr int kCalls = 2000;
  double best = 1e9;
  for (int repeat = 0; repeat < 3; ++repeat) {
    const double start = thread_cpu_seconds();
    for (int i = 0; i < kCalls; ++i) {
      for (std::size_t k = 0; k < views.size(); ++k) {
        mlp_forward_reference(agent_mlp_shape(views[k], options.hidden), teams.agent(0, k),
                              inputs[k].data(), low[k].data(), high[k].data(), out.data());
        inputs[k][0] = static_cast<float>(out[0] * 1e-3);
      }
    }
    best = std::min(best, (thread_cpu_seconds() - start) / kCalls);
  }
  costs.push_back({"reference", best});
  return costs;
}

std::string format_throughput_table(const std::vector<ThroughputResult>& results,
                                    int episode_length, int rounds) {
  std::string out;
  char line[1024];
  std::snprintf(line, sizeof(line),
                "%-12s %-9s %6s %4s %4s %7s %12s %12s %12s %6s %7s %7s %12s %8s %9s %9s %9s %11s\n",
                "robot", "partition", "agents", "skip", "thr", "ep_len", "(a0) bare/s",
                "(a) phys/s", "(b) 1thr/s", "b/a", "b/a cpu", "b/a0 cpu", "(c) all/s", "c/(a*T)",
                "evals/s", "core-h", "policy_us", "a0 cpu/s");
  out += line;
  for (const ThroughputResult& r : results) {
    std::snprintf(line, sizeof(line),
                  "%-12s %-9s %6zu %4d %4d %7.1f %12.0f %12.0f %12.0f %6.3f %7.3f %7.3f %12.0f "
                  "%8.3f %9.1f %9.0f %9.2f %11.0f\n",
                  r.robot.c_str(), r.partition.c_str(), r.agents, r.frame_skip, r.threads,
                  r.mean_episode_length, r.bare_steps_per_second, r.physics_steps_per_second,
                  r.rollout_steps_per_second_1, r.engine_efficiency(), r.engine_efficiency_cpu(),
                  r.rollout_steps_per_cpu_second_1 / r.bare_steps_per_cpu_second,
                  r.rollout_steps_per_second_n, r.thread_scaling(),
                  r.evaluations_per_second(episode_length),
                  r.core_hours(1000, 4096, episode_length), r.policy_seconds_per_step * 1e6,
                  r.bare_steps_per_cpu_second);
    out += line;
  }
  std::snprintf(
      line, sizeof(line),
      "rates in physics steps (mj_step) per second (wall clock, best of %d rounds); a0 = bare "
      "mj_step replay, a = replay through Robot::step;\nb/a cpu, b/a0 cpu = the ratios by thread "
      "CPU time; evals/s = full %d-step episodes per "
      "second on all threads;\ncore-h = core-hours of 1000 iterations x 4096 offspring x "
      "%d control steps at the one-thread rate (b); policy_us = one control step of the team "
      "policy alone;\na0 cpu/s = (a0) per second of thread CPU time (compare integrators with "
      "it)\n",
      rounds, episode_length, episode_length);
  out += line;
  return out;
}

}  // namespace mixme
