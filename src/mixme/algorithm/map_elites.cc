#include "mixme/algorithm/map_elites.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace mixme {

MapElites::MapElites(const Task& task, std::unique_ptr<Archive> archive, Emitter emitter,
                     MapElitesOptions options)
    : task_(&task), archive_(std::move(archive)), emitter_(std::move(emitter)), options_(options) {
  if (options_.batch_size == 0) throw std::invalid_argument("MapElites: batch_size is 0");
  if (!archive_) throw std::invalid_argument("MapElites: archive is null");
  if (!(archive_->layout() == task_->spec().layout)) {
    throw std::invalid_argument("MapElites: archive layout differs from the task layout");
  }
  emitter_.check_layout(task_->spec().layout);  // InputError: crossover on one agent
}

const TeamBatch& MapElites::ask() {
  if (!initialised_) {
    const std::size_t n =
        options_.initial_batch_size > 0 ? options_.initial_batch_size : options_.batch_size;
    batch_ = TeamBatch(task_->spec().layout, n);
    task_->initialise(&batch_, options_.seed);
  } else {
    emitter_.ask(*archive_, options_.seed, iteration_ + 1, options_.batch_size, &batch_, &ops_,
                 learner_.get());
  }
  asked_ = true;
  return batch_;
}

EvaluationKey MapElites::evaluation_key() const {
  return EvaluationKey{options_.seed, initialised_ ? iteration_ + 1 : 0, 0};
}

IterationMetrics MapElites::tell(const Evaluations& evals) {
  if (!asked_) throw std::logic_error("MapElites::tell without a pending ask()");
  if (evals.size() != batch_.size()) {
    throw std::logic_error("MapElites::tell: " + std::to_string(evals.size()) +
                           " evaluations for a batch of " + std::to_string(batch_.size()));
  }
  if (learner_) learner_->learn(batch_, evals, options_.seed, initialised_ ? iteration_ + 1 : 0);
  archive_->add(batch_, evals, &outcomes_);
  asked_ = false;
  if (!initialised_) {
    initialised_ = true;
    iteration_ = 0;
    return record(evals, outcomes_, nullptr);
  }
  ++iteration_;
  return record(evals, outcomes_, &ops_);
}

IterationMetrics MapElites::step(Evaluator& evaluator) {
  ask();
  evals_.record_transitions = learner_ != nullptr;
  evaluator.evaluate(batch_, evaluation_key(), &evals_);
  return tell(evals_);
}

void MapElites::restore(std::uint64_t iteration, const Counters& counters) {
  iteration_ = iteration;
  counters_ = counters;
  initialised_ = true;
  asked_ = false;
}

IterationMetrics MapElites::record(const Evaluations& evals,
                                   const std::vector<AddOutcome>& outcomes,
                                   const std::vector<Operator>* ops) {
  counters_.evaluations += evals.size();
  counters_.env_steps += evals.env_steps;
  IterationMetrics m;
  m.iteration = iteration_;
  m.counters = counters_;
  m.stats = archive_->stats(task_->spec().qd_offset);
  for (std::size_t b = 0; b < outcomes.size(); ++b) {
    const bool added = outcomes[b].status != AddStatus::kDiscarded;
    m.added_total += added ? 1 : 0;
    if (ops) {
      const auto k = static_cast<std::size_t>((*ops)[b]);
      ++m.emitted[k];
      m.added[k] += added ? 1 : 0;
    }
  }
  return m;
}

}  // namespace mixme
