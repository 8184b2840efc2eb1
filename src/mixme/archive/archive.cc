#include "mixme/archive/archive.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace mixme {

Archive::Archive(std::unique_ptr<Tessellation> tessellation, TeamLayout layout)
    : tessellation_(std::move(tessellation)), layout_(std::move(layout)) {
  if (!tessellation_) throw std::invalid_argument("Archive: null tessellation");
  if (layout_.total() == 0) throw std::invalid_argument("Archive: empty team layout");
  const std::size_t cells = tessellation_->num_cells();
  fitness_.assign(cells, -std::numeric_limits<double>::infinity());
  descriptors_.assign(cells * tessellation_->dim(), 0.0);
  genes_.assign(cells * layout_.total(), Gene{0});
  filled_.assign(cells, 0);
  filled_cells_.reserve(cells);
  scratch_best_.assign(cells, -1);
}

std::size_t Archive::num_cells() const { return tessellation_->num_cells(); }
std::size_t Archive::descriptor_dim() const { return tessellation_->dim(); }

const double* Archive::descriptor(CellIndex c) const {
  return descriptors_.data() + static_cast<std::size_t>(c) * descriptor_dim();
}

void Archive::add(const TeamBatch& teams, const Evaluations& evals,
                  std::vector<AddOutcome>* outcomes) {
  const std::size_t n = teams.size();
  const std::size_t dim = descriptor_dim();
  if (evals.size() != n) throw std::invalid_argument("Archive::add: batch and results differ");
  if (n > 0 && evals.descriptor_dim != dim) {
    throw std::invalid_argument("Archive::add: descriptor dimension differs from the archive");
  }
  if (!(teams.layout() == layout_)) {
    throw std::invalid_argument("Archive::add: team layout differs from the archive");
  }
  outcomes->resize(n);
  if (n == 0) return;

  scratch_cells_.resize(n);
  tessellation_->cells_of(evals.descriptors.data(), n, scratch_cells_.data());

  // Pass 1: the best offspring of the batch per cell (strictly better replaces, so the
  // earliest offspring keeps a tie). scratch_best_ is all -1 between calls.
  for (std::size_t b = 0; b < n; ++b) {
    const CellIndex c = scratch_cells_[b];
    if (c < 0 || !std::isfinite(evals.fitness[b])) continue;
    std::int64_t& best = scratch_best_[c];
    if (best < 0 || evals.fitness[b] > evals.fitness[best]) best = static_cast<std::int64_t>(b);
  }

  // Pass 2: each cell's batch winner against the incumbent; resets scratch_best_.
  const std::size_t genes = layout_.total();
  for (std::size_t b = 0; b < n; ++b) {
    AddOutcome& out = (*outcomes)[b];
    // A non-finite fitness reports cell -1 as a non-finite descriptor does (AddOutcome).
    const CellIndex c = std::isfinite(evals.fitness[b]) ? scratch_cells_[b] : -1;
    out.cell = c;
    out.status = AddStatus::kDiscarded;
    if (c < 0 || scratch_best_[c] != static_cast<std::int64_t>(b)) continue;
    scratch_best_[c] = -1;
    const double f = evals.fitness[b];
    const bool was_filled = filled_[c] != 0;
    if (was_filled && !(f > fitness_[c])) continue;
    fitness_[c] = f;
    std::memcpy(descriptors_.data() + static_cast<std::size_t>(c) * dim, evals.descriptor(b),
                dim * sizeof(double));
    std::memcpy(genes_.data() + static_cast<std::size_t>(c) * genes, teams.team(b),
                genes * sizeof(Gene));
    if (was_filled) {
      out.status = AddStatus::kImproved;
    } else {
      filled_[c] = 1;
      filled_cells_.push_back(c);
      out.status = AddStatus::kNew;
    }
  }
}

void Archive::set_cell(CellIndex c, double fitness, const double* descriptor, const Gene* genes) {
  if (c < 0 || static_cast<std::size_t>(c) >= num_cells()) {
    throw std::out_of_range("Archive::set_cell: cell out of range");
  }
  if (!std::isfinite(fitness)) throw std::invalid_argument("Archive::set_cell: non-finite fitness");
  const std::size_t dim = descriptor_dim();
  fitness_[c] = fitness;
  std::memcpy(descriptors_.data() + static_cast<std::size_t>(c) * dim, descriptor,
              dim * sizeof(double));
  std::memcpy(genes_.data() + static_cast<std::size_t>(c) * layout_.total(), genes,
              layout_.total() * sizeof(Gene));
  if (!filled_[c]) {
    filled_[c] = 1;
    filled_cells_.push_back(c);
  }
}

void Archive::clear() {
  std::fill(filled_.begin(), filled_.end(), 0);
  std::fill(fitness_.begin(), fitness_.end(), -std::numeric_limits<double>::infinity());
  filled_cells_.clear();
}

ArchiveStats Archive::stats(double qd_offset) const {
  ArchiveStats s;
  s.num_elites = filled_cells_.size();
  s.coverage = static_cast<double>(s.num_elites) / static_cast<double>(num_cells());
  if (s.num_elites == 0) return s;
  double max_fitness = -std::numeric_limits<double>::infinity();
  const CellIndex* cells = filled_cells_.data();
  const double* fitness = fitness_.data();
  const std::size_t n = filled_cells_.size();
  if (qd_offset == 0.0) {
    // f + 0.0 is f except that -0.0 becomes +0.0, and adding either zero to a sum that started
    // at +0.0 (never -0.0 in round-to-nearest) gives the same sum: the QD score is the raw sum.
    // Four cells per step, summed in insertion order as below (called every iteration on
    // every elite).
    double raw = 0.0;
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4) {
      const double f0 = fitness[cells[i]], f1 = fitness[cells[i + 1]];
      const double f2 = fitness[cells[i + 2]], f3 = fitness[cells[i + 3]];
      raw += f0;
      raw += f1;
      raw += f2;
      raw += f3;
      max_fitness = std::max(std::max(std::max(std::max(max_fitness, f0), f1), f2), f3);
    }
    for (; i < n; ++i) {
      const double f = fitness[cells[i]];
      raw += f;
      max_fitness = std::max(max_fitness, f);
    }
    s.qd_score_raw = raw;
    s.qd_score = raw;
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const double f = fitness[cells[i]];
      s.qd_score_raw += f;
      s.qd_score += f + qd_offset;
      max_fitness = std::max(max_fitness, f);
    }
  }
  s.max_fitness = max_fitness;
  s.mean_fitness = s.qd_score_raw / static_cast<double>(s.num_elites);
  return s;
}

}  // namespace mixme
