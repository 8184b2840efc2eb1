#pragma once
// `mixme bench --robot simple_spread`: team-steps per second of the particle engine against
// the policy-only bound, per core, and its thread scaling.
//   (a) policy only: the same MLPs on one thread, loading each team and running its N forward
//       passes per step (one over N observations for single) on a fixed observation: no
//       physics, no observation building, no rewards;
//   (b) the engine on one thread: ParticleTask's evaluator scoring batches of random teams
//       (25-step episodes: reset, observations, MLPs, actions, contacts, rewards, descriptor);
//   (c) the engine on `threads` threads.
// (a) and (b) are counted per CPU-second of the measuring thread (a shared machine's other
// processes do not lower them), b/a is the share of the bound the engine reaches per core;
// (c) per wall-clock second, scaling = c / (b x threads) on wall clock, and the CPU efficiency
// = (c per process CPU-second) / (b per thread CPU-second). Rates are the best of `rounds`
// interleaved rounds of `seconds` (wall clock) each.

#include <cstddef>
#include <string>
#include <vector>

#include "mixme/particles/particle_task.h"

namespace mixme {

struct SpreadThroughputOptions {
  ParticleTaskOptions task;  // agents, actions, single_agent, hidden, episode_length
  double seconds = 1.0;      // per measurement and round
  int rounds = 3;
  int threads = 0;        // for (c); 0 = all cores
  std::size_t batch = 0;  // teams per evaluate call; 0 = 8 per thread
};

struct SpreadThroughputResult {
  std::size_t agents = 0;
  bool single_agent = false;
  std::string actions;
  int threads = 1;
  double policy_steps_per_second = 0.0;         // (a) team-steps per thread CPU-second
  double engine_steps_per_second = 0.0;         // (b) team-steps per thread CPU-second
  double threads_steps_per_second = 0.0;        // (c) team-steps per wall-clock second, all threads
  double policy_wall = 0.0, engine_wall = 0.0;  // (a), (b) per wall-clock second
  double threads_cpu = 0.0;                     // (c) team-steps per process CPU-second
  double vs_policy() const { return engine_steps_per_second / policy_steps_per_second; }
  double scaling() const { return threads_steps_per_second / (engine_wall * threads); }
  double cpu_efficiency() const { return threads_cpu / engine_steps_per_second; }
};

SpreadThroughputResult measure_spread_throughput(const SpreadThroughputOptions& options);
std::string format_spread_throughput_table(const std::vector<SpreadThroughputResult>& results);

}  // namespace mixme
