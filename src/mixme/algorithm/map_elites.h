#pragma once
// The MAP-Elites loop over teams: ask -> evaluate -> tell, starting with the initial batch.
// The only implementation of the loop: `mixme train` (experiment/train.cc) and the Python
// ask/tell (python/map_elites.cc) drive it. Evaluation is outside this class, so threads,
// MPI, Python or a test double can score the batch. All randomness is derived from (seed,
// iteration, offspring), so the whole state to checkpoint is the archive, the iteration and
// the counters.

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
  // `task` draws the initial teams and must outlive this object. Contracts (the config
  // checks them for users; a violation throws std::invalid_argument): batch_size >= 1, the
  // archive is not null and has the task's layout. Throws InputError (Emitter::check_layout)
  // if the emitter asks for crossover on a one-agent layout.
  MapElites(const Task& task, std::unique_ptr<Archive> archive, Emitter emitter,
            MapElitesOptions options);

  // The batch to evaluate next: until the first tell(), the random initial teams of
  // iteration 0 (task.initialise, initial_batch_size of them); afterwards the offspring of
  // iteration() + 1. Asking again before tell() draws the same batch again.
  const TeamBatch& ask();
  // The key the pending batch is evaluated under: (seed, its iteration, 0).
  EvaluationKey evaluation_key() const;
  // Inserts the evaluations of the pending batch and reports its iteration (0 for the
  // initial batch, which advances nothing). Throws std::logic_error without a pending ask()
  // or if evals.size() differs from the batch.
  IterationMetrics tell(const Evaluations& evals);
  // One iteration: ask, evaluator.evaluate(batch, evaluation_key()), tell. The first step of
  // a fresh loop evaluates the initial batch.
  IterationMetrics step(Evaluator& evaluator);

  // False until the initial batch has been told (or restore()).
  bool initialised() const { return initialised_; }
  // True between ask() and tell().
  bool pending() const { return asked_; }
  // The batch of the last ask() (the one tell() expects while pending()).
  const TeamBatch& batch() const { return batch_; }
  // Iteration of the last tell (0 also before it).
  std::uint64_t iteration() const { return iteration_; }
  const Archive& archive() const { return *archive_; }
  Archive& mutable_archive() { return *archive_; }
  const Emitter& emitter() const { return emitter_; }
  const MapElitesOptions& options() const { return options_; }
  const Counters& counters() const { return counters_; }
  // The archive's outcome for each team of the last tell(), in batch order.
  const std::vector<AddOutcome>& last_outcomes() const { return outcomes_; }
  // For resume: restores iteration and counters (archive restored separately); the loop
  // then counts as initialised.
  void restore(std::uint64_t iteration, const Counters& counters);

  // A gradient method's learned state (PGA-ME; variation/gradient_learner.h), or nullptr.
  // With one, step() asks the evaluator for transitions, tell() hands each evaluated batch
  // to learner->learn before inserting it (so a tell whose evaluations carry no transitions
  // throws its InputError and changes nothing), and ask() gives it to the policy-gradient
  // operator. Set before the first ask().
  void set_gradient_learner(std::unique_ptr<GradientLearner> learner) {
    learner_ = std::move(learner);
  }
  GradientLearner* gradient_learner() const { return learner_.get(); }

 private:
  IterationMetrics record(const Evaluations& evals, const std::vector<AddOutcome>& outcomes,
                          const std::vector<Operator>* ops);

  const Task* task_;
  std::unique_ptr<Archive> archive_;
  Emitter emitter_;
  MapElitesOptions options_;
  std::uint64_t iteration_ = 0;
  Counters counters_;
  TeamBatch batch_;    // the pending batch (initial teams or offspring)
  Evaluations evals_;  // reused by step(), so the loop does not allocate per iteration
  std::vector<Operator> ops_;
  std::vector<AddOutcome> outcomes_;
  bool initialised_ = false;
  bool asked_ = false;
  std::unique_ptr<GradientLearner> learner_;
};

}  // namespace mixme
