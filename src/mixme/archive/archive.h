#pragma once
// The MAP-Elites archive: one elite team per cell, stored struct-of-arrays.

#include <cstddef>
#include <memory>
#include <vector>

#include "mixme/archive/archive_stats.h"
#include "mixme/archive/tessellation.h"
#include "mixme/core/evaluator.h"
#include "mixme/core/rng.h"
#include "mixme/core/team.h"

namespace mixme {

enum class AddStatus : std::uint8_t { kDiscarded = 0, kImproved = 1, kNew = 2 };

struct AddOutcome {
  CellIndex cell = -1;  // -1 when the descriptor or fitness was not finite
  AddStatus status = AddStatus::kDiscarded;
};

class Archive {
 public:
  Archive(std::unique_ptr<Tessellation> tessellation, TeamLayout layout);

  const Tessellation& tessellation() const { return *tessellation_; }
  const TeamLayout& layout() const { return layout_; }
  std::size_t num_cells() const;
  std::size_t descriptor_dim() const;
  std::size_t num_filled() const { return filled_cells_.size(); }

  bool filled(CellIndex c) const { return filled_[c] != 0; }
  double fitness(CellIndex c) const { return fitness_[c]; }
  const double* descriptor(CellIndex c) const;
  // Inline: the emitter calls it for every parent of every offspring.
  const Gene* team(CellIndex c) const {
    return genes_.data() + static_cast<std::size_t>(c) * layout_.total();
  }
  // Filled cells in insertion order (for uniform parent sampling).
  const std::vector<CellIndex>& filled_cells() const { return filled_cells_; }
  // A filled cell drawn uniformly; archive must not be empty.
  CellIndex sample(Rng& rng) const { return filled_cells_[rng.below(filled_cells_.size())]; }

  // Batch insertion: within the batch only the best offspring per cell competes (earliest
  // wins ties); it replaces the incumbent only if strictly better. Offspring with a
  // non-finite fitness or descriptor are discarded. outcomes is resized to teams.size().
  void add(const TeamBatch& teams, const Evaluations& evals, std::vector<AddOutcome>* outcomes);

  // Writes one cell directly (checkpoint restore, tests). genes has layout().total() values.
  void set_cell(CellIndex c, double fitness, const double* descriptor, const Gene* genes);
  void clear();

  // Metrics of the current content; offset is added to each elite's fitness for the QD score.
  ArchiveStats stats(double qd_offset) const;

 private:
  std::unique_ptr<Tessellation> tessellation_;
  TeamLayout layout_;
  std::vector<double> fitness_;      // [cells]
  std::vector<double> descriptors_;  // [cells x dim]
  std::vector<Gene> genes_;          // [cells x layout.total()]
  std::vector<std::uint8_t> filled_;
  std::vector<CellIndex> filled_cells_;
  // Scratch for add(), reused across calls.
  std::vector<CellIndex> scratch_cells_;
  std::vector<std::int64_t> scratch_best_;
};

}  // namespace mixme
