#include "mixme/emitter/emitter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "mixme/core/error.h"
#include "mixme/variation/gaussian.h"
#include "mixme/variation/isoline.h"
#include "mixme/variation/polynomial_mutation.h"
#include "mixme/variation/team_crossover.h"

namespace mixme {
namespace {

std::array<double, kNumOperators> shares(const Proportions& p) {
  return {p.mutation, p.isoline, p.crossover};
}

constexpr const char* kMixFields[kNumOperators] = {"mix.mutation", "mix.isoline", "mix.crossover"};

}  // namespace

const char* operator_name(Operator op) {
  switch (op) {
    case Operator::kMutation:
      return "mutation";
    case Operator::kIsoline:
      return "isoline";
    case Operator::kCrossover:
      return "crossover";
  }
  return "unknown";
}

Emitter::Emitter(VariationParams params, Proportions proportions)
    : params_(params), proportions_(proportions) {
  validate(params_);
  const auto s = shares(proportions_);
  double total = 0.0;
  for (std::size_t k = 0; k < kNumOperators; ++k) {
    if (!std::isfinite(s[k]) || s[k] < 0.0) {
      throw InputError(std::string(kMixFields[k]) + " = " + std::to_string(s[k]) +
                       " is invalid (must be finite and >= 0)");
    }
    total += s[k];
  }
  if (!(total > 0.0)) {
    throw InputError(
        "mix.mutation, mix.isoline, mix.crossover are all 0 (at least one must be > 0)");
  }
}

std::array<std::size_t, kNumOperators> Emitter::split(std::size_t batch_size) const {
  const auto s = shares(proportions_);
  const double total = s[0] + s[1] + s[2];
  std::array<std::size_t, kNumOperators> counts{};
  std::array<double, kNumOperators> remainder{};
  std::size_t assigned = 0;
  for (std::size_t k = 0; k < kNumOperators; ++k) {
    const double quota = static_cast<double>(batch_size) * s[k] / total;
    // Snap quotas that are integers up to rounding (e.g. 3 * (1/3) / 1).
    double whole = std::floor(quota + 1e-9);
    counts[k] = static_cast<std::size_t>(whole);
    remainder[k] = s[k] > 0.0 ? quota - whole : -1.0;
    assigned += counts[k];
  }
  while (assigned < batch_size) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < kNumOperators; ++k) {
      if (remainder[k] > remainder[best] + 1e-9) best = k;
    }
    ++counts[best];
    remainder[best] = -1.0;
    ++assigned;
  }
  while (assigned > batch_size) {  // only possible through the snap above
    for (std::size_t k = kNumOperators; k-- > 0;) {
      if (counts[k] > 0 && assigned > batch_size) {
        --counts[k];
        --assigned;
      }
    }
  }
  return counts;
}

void Emitter::check_layout(const TeamLayout& layout) const {
  if (proportions_.crossover > 0.0 && layout.num_agents() < 2) {
    throw InputError("mix.crossover = " + std::to_string(proportions_.crossover) +
                     " needs a team of at least 2 agents (this task has " +
                     std::to_string(layout.num_agents()) +
                     "); set mix.crossover to 0 or use more agents");
  }
}

void Emitter::ask(const Archive& archive, std::uint64_t seed, std::uint64_t iteration,
                  std::size_t batch_size, TeamBatch* out, std::vector<Operator>* ops) const {
  const TeamLayout& layout = archive.layout();
  check_layout(layout);
  if (archive.num_filled() == 0) throw std::logic_error("Emitter::ask: the archive is empty");
  if (!(out->layout() == layout)) {
    *out = TeamBatch(layout, batch_size);
  } else if (out->size() != batch_size) {
    out->resize(batch_size);
  }
  ops->resize(batch_size);
  const std::size_t genes = layout.total();
  const auto counts = split(batch_size);
  const std::size_t agents = layout.num_agents();
  // Parents per slot: mutation 1, isoline 2, crossover one per agent.
  auto parents_of = [agents](std::size_t k) -> std::size_t {
    return k == 0 ? 1 : k == 1 ? 2 : agents;
  };
  const std::size_t stride = std::max<std::size_t>(2, agents);

  // Pass 1: slot operators and parents (stream kParents, iteration, b).
  parent_cells_.resize(batch_size * stride);
  parent_teams_.resize(agents);
  const std::uint64_t parents_prefix = Rng::stream_prefix(seed, Purpose::kParents, iteration);
  for (std::size_t k = 0, b = 0; k < kNumOperators; ++k) {
    const std::size_t num_parents = parents_of(k);
    for (std::size_t j = 0; j < counts[k]; ++j, ++b) {
      (*ops)[b] = static_cast<Operator>(k);
      Rng rng = Rng::stream_at(parents_prefix, b);
      for (std::size_t p = 0; p < num_parents; ++p) {
        parent_cells_[b * stride + p] = archive.sample(rng);
      }
    }
  }

  // Pass 2: the offspring; the parents of slot b + kLookahead are fetched meanwhile.
  // Consecutive isoline slots are made kLockstepStreams at a time (isoline_many), which gives
  // the same children as one isoline() per slot.
  constexpr std::size_t kLookahead = 4;
  constexpr std::size_t kPrefetchBytes = 1024;  // the hardware prefetcher does the rest
  auto prefetch = [&](std::size_t b) {
    const std::size_t num_parents = parents_of(static_cast<std::size_t>((*ops)[b]));
    for (std::size_t p = 0; p < num_parents; ++p) {
      const auto* team = reinterpret_cast<const char*>(archive.team(parent_cells_[b * stride + p]));
      const std::size_t bytes = std::min(kPrefetchBytes, genes * sizeof(Gene));
      for (std::size_t off = 0; off < bytes; off += 64) __builtin_prefetch(team + off);
    }
  };
  const std::uint64_t mutation_prefix = Rng::stream_prefix(seed, Purpose::kMutation, iteration);
  const std::uint64_t isoline_prefix = Rng::stream_prefix(seed, Purpose::kIsoline, iteration);
  std::size_t prefetched = 0;  // slots [0, prefetched) have been prefetched
  auto prefetch_until = [&](std::size_t end) {
    for (end = std::min(end, batch_size); prefetched < end; ++prefetched) prefetch(prefetched);
  };
  for (std::size_t b = 0; b < batch_size;) {
    const CellIndex* parents = parent_cells_.data() + b * stride;
    switch ((*ops)[b]) {
      case Operator::kMutation: {
        prefetch_until(b + 1 + kLookahead);
        Gene* child = out->team(b);
        const Gene* parent = archive.team(parents[0]);
        std::copy(parent, parent + genes, child);
        Rng rng = Rng::stream_at(mutation_prefix, b);
        polynomial_mutation({child, genes}, params_, rng);
        ++b;
        break;
      }
      case Operator::kIsoline: {
        std::size_t count = 0;
        while (count < kLockstepStreams && b + count < batch_size &&
               (*ops)[b + count] == Operator::kIsoline) {
          ++count;
        }
        prefetch_until(b + count + kLookahead);
        isoline_rngs_.clear();
        const Gene* x1[kLockstepStreams];
        const Gene* x2[kLockstepStreams];
        Gene* children[kLockstepStreams];
        for (std::size_t k = 0; k < count; ++k) {
          isoline_rngs_.push_back(Rng::stream_at(isoline_prefix, b + k));
          x1[k] = archive.team(parent_cells_[(b + k) * stride]);
          x2[k] = archive.team(parent_cells_[(b + k) * stride + 1]);
          children[k] = out->team(b + k);
        }
        isoline_many(count, x1, x2, children, genes, params_.iso_sigma, params_.line_sigma,
                     isoline_rngs_.data());
        b += count;
        break;
      }
      case Operator::kCrossover: {
        prefetch_until(b + 1 + kLookahead);
        for (std::size_t i = 0; i < agents; ++i) parent_teams_[i] = archive.team(parents[i]);
        team_crossover(layout, parent_teams_, out->team(b));
        ++b;
        break;
      }
    }
  }
}

}  // namespace mixme
