#pragma once
// Builds each iteration's batch of offspring from the archive, split across operators by
// proportions. The three methods of the paper are presets (method.h).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mixme/archive/archive.h"
#include "mixme/core/team.h"
#include "mixme/variation/variation_params.h"

namespace mixme {

enum class Operator : std::uint8_t { kMutation = 0, kIsoline = 1, kCrossover = 2 };
inline constexpr std::size_t kNumOperators = 3;
const char* operator_name(Operator op);  // "mutation", "isoline", "crossover"

// Shares of the batch per operator; must be >= 0 and sum to > 0 (normalised on use).
struct Proportions {
  double mutation = 1.0 / 3.0;
  double isoline = 1.0 / 3.0;
  double crossover = 1.0 / 3.0;
};

class Emitter {
 public:
  // Throws InputError naming the field for negative or all-zero proportions, or crossover
  // requested on a one-agent layout.
  Emitter(VariationParams params, Proportions proportions);

  // Fills `out` (resized to batch_size, layout of the archive) with offspring of iteration
  // `iteration`; ops[b] records the operator that made offspring b. Slot counts per
  // operator are the proportions rounded deterministically. Archive must not be empty.
  // Offspring b depends only on (seed, iteration, b, archive content): its parents come from
  // Rng::stream(seed, kParents, iteration, b), its operator draws from
  // Rng::stream(seed, kMutation or kIsoline, iteration, b) (crossover needs no draws beyond
  // its parents). Mutation and isoline vary the whole team vector (every agent).
  void ask(const Archive& archive, std::uint64_t seed, std::uint64_t iteration,
           std::size_t batch_size, TeamBatch* out, std::vector<Operator>* ops) const;

  const VariationParams& params() const { return params_; }
  const Proportions& proportions() const { return proportions_; }
  // Number of slots each operator gets in a batch of batch_size: largest remainder rounding
  // of batch_size * share; equal remainders (within 1e-9) go to the earlier operator. Slots
  // are laid out in Operator order: mutation first, then isoline, then crossover.
  std::array<std::size_t, kNumOperators> split(std::size_t batch_size) const;
  // Throws InputError naming mix.crossover if crossover has a share and layout has one agent.
  void check_layout(const TeamLayout& layout) const;

 private:
  VariationParams params_;
  Proportions proportions_;
  // Scratch of ask(): the parent cells of every slot, drawn before any offspring is made so
  // that the parents of later slots can be prefetched. ask() is not safe to call
  // concurrently on one Emitter.
  mutable std::vector<CellIndex> parent_cells_;
  mutable std::vector<const Gene*> parent_teams_;  // crossover parents of one slot
  mutable std::vector<Rng> isoline_rngs_;          // streams of one group of isoline slots
};

}  // namespace mixme
