#pragma once
// The seam between the algorithm and whatever scores teams: in-process benchmark functions,
// the threaded MuJoCo rollout evaluator, the MPI evaluator and test doubles all implement it.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mixme/core/team.h"
#include "mixme/core/transitions.h"

namespace mixme {

// Names the random streams an evaluation may use: team b of the batch is offspring
// first_index + b of iteration `iteration` in the run seeded `seed`. A sub-batch (MPI rank,
// thread chunk) passes its own first_index, so results do not depend on how a batch is split.
struct EvaluationKey {
  std::uint64_t seed = 0;
  std::uint64_t iteration = 0;
  std::uint64_t first_index = 0;
};

// Results for a batch of B teams, struct-of-arrays.
struct Evaluations {
  std::size_t descriptor_dim = 0;
  std::vector<double> fitness;          // [B]; non-finite = failed evaluation (never archived)
  std::vector<double> descriptors;      // [B x descriptor_dim], row-major
  std::vector<std::int32_t> length;     // [B] control steps taken (0 for non-episodic tasks)
  std::vector<std::string> term_names;  // names of the reward terms, e.g. "forward"
  std::vector<double> terms;            // [B x term_names.size()], summed over the episode
  std::uint64_t env_steps = 0;          // control steps simulated for the whole batch
  // Asked by the caller before evaluate() (the gradient methods): an evaluator that can
  // (the rollout evaluator) then fills transitions[b] with every step of team b's episodes
  // (core/transitions.h); others leave it empty. Off by default: recording costs nothing
  // unless asked. resize() keeps the flag.
  bool record_transitions = false;
  std::vector<Transitions> transitions;  // [B] when recorded

  std::size_t size() const { return fitness.size(); }
  const double* descriptor(std::size_t b) const { return descriptors.data() + b * descriptor_dim; }
  double* descriptor(std::size_t b) { return descriptors.data() + b * descriptor_dim; }
  // Sizes every array for `batch` results; keeps term_names.
  void resize(std::size_t batch, std::size_t dim);
};

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // Scores every team of `teams`; out is resized and fully overwritten. Deterministic in
  // (teams, key): thread or rank count never changes the result.
  virtual void evaluate(const TeamBatch& teams, const EvaluationKey& key, Evaluations* out) = 0;
  // How many teams it scores at once (its threads); a distributor sizes its chunks by it.
  virtual int parallelism() const { return 1; }
};

}  // namespace mixme
