#pragma once
// A task is what MAP-Elites optimises: the team layout, the descriptor space, how to draw
// random initial teams, and an evaluator that scores teams. Benchmark functions (sphere,
// rastrigin, arm) and the MuJoCo robots (through the rollout engine) implement it.

#include <cstdint>
#include <string>
#include <vector>

#include "mixme/core/evaluator.h"
#include "mixme/core/team.h"
#include "mixme/core/transitions.h"

namespace mixme {

struct TaskSpec {
  std::string name;
  TeamLayout layout;
  std::size_t descriptor_dim = 0;
  std::vector<double> descriptor_low;   // [descriptor_dim]
  std::vector<double> descriptor_high;  // [descriptor_dim]
  // Added to every fitness in the QD score so that it stays non-negative.
  double qd_offset = 0.0;
};

class Task {
 public:
  virtual ~Task() = default;
  virtual const TaskSpec& spec() const = 0;
  // Fills every team of `teams` (size already set, layout == spec().layout) with random
  // initial genes; team b uses stream (seed, kInitialTeams, 0, b).
  virtual void initialise(TeamBatch* teams, std::uint64_t seed) const = 0;
  // The evaluator of this task in this process (threads as configured at construction).
  virtual Evaluator& evaluator() = 0;
  // The transitions its evaluator records when asked (Evaluations::record_transitions), for
  // the gradient methods; empty (the default) if it records none.
  virtual TransitionLayout transition_layout() const { return {}; }
};

}  // namespace mixme
