#pragma once
// `mixme bench --robot simple_spread`: team-steps per second of the particle engine against
// the policy-only bound, per core, and its thread scaling.
//   (a) policy only: the same MLPs on one thread, loading each team and running its N forward
//       passes per step (one over N observations for single) on a fixed observation: no
//       physics, no observation building, no rewards;
//   (b) the engine on one thread: ParticleTask's evaluator scoring batches of random teams
//       (25-step episodes: reset, observations, MLPs, actions, contacts, rewards, descriptor);
//   (c) the engine on `threads` threads.
// b/a is the share of the bound the engine reaches; scaling = c / (b x threads). Rates are the
// best of `rounds` interleaved rounds of `seconds` each (wall clock), so a shared machine's
// noise lowers a rate rather than raising it.

#include <cstddef>
#include <string>
#include <vector>

#include "mixme/particles/particle_task.h"

namespace mixme {

struct SpreadThroughputOptions {
  ParticleTaskOptions task;  // agents, actions, single_agent, hidden, episode_length
  double seconds = 1.0;      // per measurement and round
  int rounds = 3;
  int threads = 0;           // for (c); 0 = all cores
  std::size_t batch = 0;     // teams per evaluate call; 0 = 8 per thread
};

struct SpreadThroughputResult {
  std::size_t agents = 0;
  bool single_agent = false;
  std::string actions;
  int threads = 1;
  double policy_steps_per_second = 0.0;   // (a) team-steps/s
  double engine_steps_per_second = 0.0;   // (b)
  double threads_steps_per_second = 0.0;  // (c), all threads together
  double vs_policy() const { return engine_steps_per_second / policy_steps_per_second; }
  double scaling() const { return threads_steps_per_second / (engine_steps_per_second * threads); }
};

SpreadThroughputResult measure_spread_throughput(const SpreadThroughputOptions& options);
std::string format_spread_throughput_table(const std::vector<SpreadThroughputResult>& results);

}  // namespace mixme
