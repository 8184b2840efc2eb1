#pragma once
// The MAP-Elites loop over teams: initialise, then ask -> evaluate -> tell. Evaluation is
// outside this class, so threads, MPI or a test double can score the batch. All randomness
// is derived from (seed, iteration, offspring), so the whole state to checkpoint is the
// archive, the iteration and the counters.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "mixme/algorithm/iteration_metrics.h"
#include "mixme/archive/archive.h"
#include "mixme/core/task.h"
#include "mixme/emitter/emitter.h"

namespace mixme {

struct MapElitesOptions {
  std::uint64_t seed = 0;
  std::size_t batch_size = 128;
  std::size_t initial_batch_size = 0;  // 0: batch_size
};

class MapElites {
 public:
  // Throws InputError if batch_size is 0, the archive layout differs from spec.layout, or
  // the emitter cannot vary this layout (crossover on one agent).
  MapElites(const TaskSpec& spec, std::unique_ptr<Archive> archive, Emitter emitter,
            MapElitesOptions options);

  // Iteration 0: random initial teams from task.initialise, evaluated and inserted.
  IterationMetrics initialise(Task& task);
  // The same, scored by `evaluator` (e.g. the MPI evaluator spreading the batch over ranks).
  IterationMetrics initialise(Task& task, Evaluator& evaluator);
  // Offspring of the next iteration (iteration() + 1).
  const TeamBatch& ask();
  // Inserts the evaluations of the last ask() and advances the iteration. Throws
  // std::logic_error without a pending ask() or if evals.size() differs from the batch.
  IterationMetrics tell(const Evaluations& evals);
  // ask + task.evaluator().evaluate + tell.
  IterationMetrics step(Task& task);

  std::uint64_t iteration() const { return iteration_; }
  const Archive& archive() const { return *archive_; }
  Archive& mutable_archive() { return *archive_; }
  const Emitter& emitter() const { return emitter_; }
  const MapElitesOptions& options() const { return options_; }
  const Counters& counters() const { return counters_; }
  // For resume: restores iteration and counters (archive restored separately).
  void restore(std::uint64_t iteration, const Counters& counters);

 private:
  IterationMetrics record(const Evaluations& evals, const std::vector<AddOutcome>& outcomes,
                          const std::vector<Operator>* ops);

  TaskSpec spec_;
  std::unique_ptr<Archive> archive_;
  Emitter emitter_;
  MapElitesOptions options_;
  std::uint64_t iteration_ = 0;
  Counters counters_;
  TeamBatch offspring_;
  Evaluations evals_;  // reused by step(), so the loop does not allocate per iteration
  std::vector<Operator> ops_;
  std::vector<AddOutcome> outcomes_;
  bool asked_ = false;
};

}  // namespace mixme
