#pragma once
// Throughput of the rollout engine against the physics limit measured in the same run.
//
// (a) physics limit: one thread replays, through Robot::step, the action sequences a random
//     team produced (same initial states, same terminations), so it simulates exactly the
//     steps of (b) without the policy or the engine;
// (b) the rollout evaluator with that real MLP team (default partition) on one thread;
// (c) the same on `threads` threads.
// Also (a0): the same replay as bare ctrl + mj_step calls, without the robot's own rules.
// Rates are physics steps (mj_step calls) per second = control steps x frame_skip / s.
// The three run interleaved in `rounds` rounds of seconds / rounds each, and each rate is the
// best of its rounds, so a burst of load from other processes hurts one round, not a ratio.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mixme/core/evaluator.h"
#include "mixme/robots/robot.h"
#include "mixme/rollout/robot_task.h"

namespace mixme {

struct ThroughputOptions {
  std::string robot;
  bool single_agent = false;
  std::string partition;  // empty = robot default
  std::vector<std::size_t> hidden = {64, 64};
  int episode_length = 300;
  double seconds = 2.0;  // per measurement (a, b and c)
  int rounds = 5;
  int threads = 0;  // for (c); 0 = all cores
  std::uint64_t seed = 1;
  Integrator integrator = kModelIntegrator;  // robot.integrator
};

struct ThroughputResult {
  std::string robot;
  std::string partition;  // "single" for the single-agent view
  std::size_t agents = 0;
  int frame_skip = 1;
  int threads = 1;
  double mean_episode_length = 0.0;         // control steps, random teams
  double bare_steps_per_second = 0.0;       // (a0): the replay as bare mj_step calls
  double physics_steps_per_second = 0.0;    // (a)
  double rollout_steps_per_second_1 = 0.0;  // (b)
  double rollout_steps_per_second_n = 0.0;  // (c)
  double policy_seconds_per_step = 0.0;     // TeamPolicy::act alone (gather + every MLP)
  // (a) and (b) per second of the measuring thread's CPU time (robust to other load).
  double physics_steps_per_cpu_second = 0.0;
  double bare_steps_per_cpu_second = 0.0;
  double rollout_steps_per_cpu_second_1 = 0.0;

  double engine_efficiency() const { return rollout_steps_per_second_1 / physics_steps_per_second; }
  double engine_efficiency_cpu() const {
    return rollout_steps_per_cpu_second_1 / physics_steps_per_cpu_second;
  }
  double thread_scaling() const {
    return rollout_steps_per_second_n / (physics_steps_per_second * threads);
  }
  // Full-length (episode_length) evaluations per second on all threads.
  double evaluations_per_second(int episode_length) const {
    return rollout_steps_per_second_n / (static_cast<double>(frame_skip) * episode_length);
  }
  // Core-hours of iterations x batch full-length episodes at the one-thread rate (b).
  double core_hours(double iterations, double batch, int episode_length) const {
    return iterations * batch * episode_length * frame_skip / rollout_steps_per_second_1 / 3600.0;
  }
};

// The robot task the measurements run: options' robot, integrator, view, partition, hidden
// layers and episode length, on `threads` threads (0 = all cores).
RobotTaskOptions throughput_task_options(const ThroughputOptions& options, int threads);

// Physics steps per second by wall clock and by the calling thread's CPU time.
struct StepRate {
  double wall = 0.0;
  double cpu = 0.0;
};
// The rate of evaluator over whole batches of `teams` with keys first, then first with
// iteration + 1, + 2, ..., until `seconds` pass (at least one batch); physics steps = control
// steps x frame_skip. scratch holds the evaluations (pass one already sized by a warm-up call).
StepRate evaluation_rate(Evaluator& evaluator, const TeamBatch& teams, EvaluationKey first,
                         int frame_skip, double seconds, Evaluations* scratch);

// Measures (a), (b) and (c) for one robot; about 3 x seconds of wall time.
ThroughputResult measure_throughput(const ThroughputOptions& options);
// (a) alone: physics steps per second of one thread replaying a random team's episodes.
double measure_physics_limit(const ThroughputOptions& options);

// One control step of the team policy (gather + every agent's MLP) on each SIMD target
// compiled in and supported by this CPU, plus the plain scalar reference loops.
struct PolicyCost {
  std::string target;  // Highway target name, or "reference" for mlp_forward_reference
  double seconds_per_step = 0.0;
};
std::vector<PolicyCost> measure_policy_targets(const ThroughputOptions& options);

// The table `mixme bench` prints: one row per result, plus the paper-workload projection
// (1000 iterations x 4096 offspring x episode_length control steps).
std::string format_throughput_table(const std::vector<ThroughputResult>& results,
                                    int episode_length, int rounds = 5);

}  // namespace mixme
