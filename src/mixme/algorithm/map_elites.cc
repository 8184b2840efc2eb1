#include "mixme/algorithm/map_elites.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "mixme/core/error.h"

namespace mixme {

MapElites::MapElites(const TaskSpec& spec, std::unique_ptr<Archive> archive, Emitter emitter,
                     MapElitesOptions options)
    : spec_(spec), archive_(std::move(archive)), emitter_(std::move(emitter)), options_(options) {
  if (options_.batch_size == 0) throw InputError("batch_size = 0 is invalid (must be >= 1)");
  if (!archive_) throw std::invalid_argument("MapElites: archive is null");
  if (!(archive_->layout() == spec_.layout)) {
    throw std::invalid_argument("MapElites: archive layout differs from the task layout");
  }
  emitter_.check_layout(spec_.layout);
}

IterationMetrics MapElites::initialise(Task& task) { return initialise(task, task.evaluator()); }

IterationMetrics MapElites::initialise(Task& task, Evaluator& evaluator) {
  const std::size_t n =
      options_.initial_batch_size > 0 ? options_.initial_batch_size : options_.batch_size;
  TeamBatch initial(spec_.layout, n);
  task.initialise(&initial, options_.seed);
  evaluator.evaluate(initial, EvaluationKey{options_.seed, 0, 0}, &evals_);
  archive_->add(initial, evals_, &outcomes_);
  iteration_ = 0;
  asked_ = false;
  return record(evals_, outcomes_, nullptr);
}

const TeamBatch& MapElites::ask() {
  emitter_.ask(*archive_, options_.seed, iteration_ + 1, options_.batch_size, &offspring_, &ops_);
  asked_ = true;
  return offspring_;
}

IterationMetrics MapElites::tell(const Evaluations& evals) {
  if (!asked_) throw std::logic_error("MapElites::tell without a pending ask()");
  if (evals.size() != offspring_.size()) {
    throw std::logic_error("MapElites::tell: " + std::to_string(evals.size()) +
                           " evaluations for a batch of " + std::to_string(offspring_.size()));
  }
  archive_->add(offspring_, evals, &outcomes_);
  asked_ = false;
  ++iteration_;
  return record(evals, outcomes_, &ops_);
}

IterationMetrics MapElites::step(Task& task) {
  ask();
  task.evaluator().evaluate(offspring_, EvaluationKey{options_.seed, iteration_ + 1, 0}, &evals_);
  return tell(evals_);
}

void MapElites::restore(std::uint64_t iteration, const Counters& counters) {
  iteration_ = iteration;
  counters_ = counters;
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
  m.stats = archive_->stats(spec_.qd_offset);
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
