#pragma once
// Builds each iteration's batch of offspring from the archive, split across the operators of
// the operator table (variation/operator_table.h) by proportions. The three methods of the
// paper are presets (method.h).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mixme/archive/archive.h"
#include "mixme/core/team.h"
#include "mixme/variation/gradient_learner.h"
#include "mixme/variation/operator_table.h"
#include "mixme/variation/variation_params.h"

namespace mixme {

// Share of the batch per operator (index = Operator, table order); must be >= 0 and sum to
// > 0 (normalised on use). Aggregate: Proportions{0.5, 0.5} gives the later operators 0.
struct Proportions {
  std::array<double, kMaxOperators> share{1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
};

// The operators that get metrics.csv columns: those with always_in_metrics (the paper's
// three, so existing run folders keep their format) and every other one with a share > 0.
std::vector<Operator> reported_operators(const Proportions& proportions);

class Emitter {
 public:
  // Throws InputError naming the key (mix.<name>, or the parameter's key and valid range)
  // for negative or all-zero proportions or an invalid parameter.
  Emitter(VariationParams params, Proportions proportions);

  // Fills `out` (resized to batch_size, layout of the archive) with offspring of iteration
  // `iteration`; ops[b] records the operator that made offspring b. Slot counts per
  // operator are the proportions rounded deterministically. Archive must not be empty.
  // Offspring b depends only on (seed, iteration, b, archive content): its parents come from
  // Rng::stream(seed, kParents, iteration, b) (the operator's number of parents, drawn
  // uniformly), its operator draws from Rng::stream(seed, <operator's purpose>, iteration,
  // b). Throws InputError (check_layout) for an operator the layout has too few agents for.
  // learner: the run's gradient learner, handed to the policy-gradient operator (which
  // needs one when it has slots: std::logic_error otherwise).
  void ask(const Archive& archive, std::uint64_t seed, std::uint64_t iteration,
           std::size_t batch_size, TeamBatch* out, std::vector<Operator>* ops,
           GradientLearner* learner = nullptr) const;

  const VariationParams& params() const { return params_; }
  const Proportions& proportions() const { return proportions_; }
  // Number of slots each operator gets in a batch of batch_size: largest remainder rounding
  // of batch_size * share; equal remainders (within 1e-9) go to the earlier operator. Slots
  // are laid out in table order (mutation, isoline, crossover, gaussian, sbx).
  std::array<std::size_t, kMaxOperators> split(std::size_t batch_size) const;
  // Throws InputError naming mix.<name> if an operator has a share and the layout has fewer
  // agents than it needs (crossover: 2).
  void check_layout(const TeamLayout& layout) const;

 private:
  VariationParams params_;
  Proportions proportions_;
  // Scratch of ask(): the parent teams of every slot, drawn before any offspring is made so
  // that the parents of later slots can be prefetched, and the pointers and streams of one
  // group of slots. ask() is not safe to call concurrently on one Emitter.
  mutable std::vector<const Gene*> parent_teams_;
  mutable std::vector<const Gene*> group_parents_;
  mutable std::vector<Gene*> group_children_;
  mutable std::vector<Rng> group_rngs_;
};

}  // namespace mixme
