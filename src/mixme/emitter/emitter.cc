#include "mixme/emitter/emitter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "mixme/core/error.h"

namespace mixme {
namespace {

std::string mix_key(std::size_t k) { return std::string("mix.") + operator_def(k).name; }

// Parents per offspring of operator k on a team of `agents` agents.
std::size_t parents_of(std::size_t k, std::size_t agents) {
  const std::size_t n = operator_def(k).parents;
  return n == 0 ? agents : n;
}

}  // namespace

std::vector<Operator> reported_operators(const Proportions& proportions) {
  std::vector<Operator> ops;
  for (std::size_t k = 0; k < num_operators(); ++k) {
    if (operator_def(k).always_in_metrics || proportions.share[k] > 0.0) {
      ops.push_back(static_cast<Operator>(k));
    }
  }
  return ops;
}

Emitter::Emitter(VariationParams params, Proportions proportions)
    : params_(params), proportions_(proportions) {
  validate(params_);
  double total = 0.0;
  for (std::size_t k = 0; k < num_operators(); ++k) {
    const double s = proportions_.share[k];
    if (!std::isfinite(s) || s < 0.0) {
      throw InputError(mix_key(k) + " = " + std::to_string(s) +
                       " is invalid (must be finite and >= 0)");
    }
    total += s;
  }
  if (!(total > 0.0)) {
    std::string keys;
    for (std::size_t k = 0; k < num_operators(); ++k) keys += (k ? ", " : "") + mix_key(k);
    throw InputError(keys + " are all 0 (at least one must be > 0)");
  }
}

std::array<std::size_t, kMaxOperators> Emitter::split(std::size_t batch_size) const {
  const auto& s = proportions_.share;
  const std::size_t num_ops = num_operators();
  double total = 0.0;
  for (std::size_t k = 0; k < num_ops; ++k) total += s[k];
  std::array<std::size_t, kMaxOperators> counts{};
  std::array<double, kMaxOperators> remainder{};
  std::size_t assigned = 0;
  for (std::size_t k = 0; k < num_ops; ++k) {
    const double quota = static_cast<double>(batch_size) * s[k] / total;
    // Snap quotas that are integers up to rounding (e.g. 3 * (1/3) / 1).
    double whole = std::floor(quota + 1e-9);
    counts[k] = static_cast<std::size_t>(whole);
    remainder[k] = s[k] > 0.0 ? quota - whole : -1.0;
    assigned += counts[k];
  }
  while (assigned < batch_size) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < num_ops; ++k) {
      if (remainder[k] > remainder[best] + 1e-9) best = k;
    }
    ++counts[best];
    remainder[best] = -1.0;
    ++assigned;
  }
  while (assigned > batch_size) {  // only possible through the snap above
    for (std::size_t k = num_ops; k-- > 0;) {
      if (counts[k] > 0 && assigned > batch_size) {
        --counts[k];
        --assigned;
      }
    }
  }
  return counts;
}

void Emitter::check_layout(const TeamLayout& layout) const {
  for (std::size_t k = 0; k < num_operators(); ++k) {
    const OperatorDef& def = operator_def(k);
    if (proportions_.share[k] > 0.0 && layout.num_agents() < def.min_agents) {
      throw InputError(mix_key(k) + " = " + std::to_string(proportions_.share[k]) +
                       " needs a team of at least " + std::to_string(def.min_agents) +
                       " agents (this task has " + std::to_string(layout.num_agents()) + "); set " +
                       mix_key(k) + " to 0 or use more agents");
    }
  }
}

void Emitter::ask(const Archive& archive, std::uint64_t seed, std::uint64_t iteration,
                  std::size_t batch_size, TeamBatch* out, std::vector<Operator>* ops,
                  GradientLearner* learner) const {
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
  std::array<std::size_t, kMaxOperators> num_parents_of;
  std::size_t stride = 1;       // parent cells kept per slot
  std::size_t group_slots = 1;  // most children of one make() call
  std::size_t group_parents = 1;
  for (std::size_t k = 0; k < num_operators(); ++k) {
    num_parents_of[k] = parents_of(k, agents);
    stride = std::max(stride, num_parents_of[k]);
    const std::size_t group =
        std::min(operator_def(k).max_group, std::max<std::size_t>(batch_size, 1));
    group_slots = std::max(group_slots, group);
    group_parents = std::max(group_parents, group * num_parents_of[k]);
  }
  group_parents_.resize(group_parents);
  group_children_.resize(group_slots);
  group_rngs_.resize(group_slots, Rng(0));

  // Pass 1: slot operators and parents (stream kParents, iteration, b), kept as team pointers.
  parent_teams_.resize(batch_size * stride);
  const std::uint64_t parents_prefix = Rng::stream_prefix(seed, Purpose::kParents, iteration);
  for (std::size_t k = 0, b = 0; k < num_operators(); ++k) {
    const std::size_t num_parents = num_parents_of[k];
    for (std::size_t j = 0; j < counts[k]; ++j, ++b) {
      (*ops)[b] = static_cast<Operator>(k);
      Rng rng = Rng::stream_at(parents_prefix, b);
      for (std::size_t p = 0; p < num_parents; ++p) {
        parent_teams_[b * stride + p] = archive.team(archive.sample(rng));
      }
    }
  }

  // Pass 2: the offspring, in groups of consecutive slots of one operator (up to its
  // max_group); the parents of slot b + kLookahead are fetched meanwhile: the first
  // kPrefetchBytes of each (the hardware prefetcher does the rest), four lines per step.
  constexpr std::size_t kLookahead = 4;
  constexpr std::size_t kPrefetchBytes = 1024;
  constexpr std::size_t kLine = 64;
  const std::size_t lines = (std::min(kPrefetchBytes, genes * sizeof(Gene)) + kLine - 1) / kLine;
  auto prefetch = [&](std::size_t b) {
    const std::size_t num_parents = num_parents_of[(*ops)[b]];
    for (std::size_t p = 0; p < num_parents; ++p) {
      const auto* team = reinterpret_cast<const char*>(parent_teams_[b * stride + p]);
      std::size_t line = 0;
      for (; line + 4 <= lines; line += 4, team += 4 * kLine) {
        __builtin_prefetch(team);
        __builtin_prefetch(team + kLine);
        __builtin_prefetch(team + 2 * kLine);
        __builtin_prefetch(team + 3 * kLine);
      }
      switch (lines - line) {
        case 3:
          __builtin_prefetch(team + 2 * kLine);
          [[fallthrough]];
        case 2:
          __builtin_prefetch(team + kLine);
          [[fallthrough]];
        case 1:
          __builtin_prefetch(team);
          break;
        default:
          break;
      }
    }
  };
  std::array<std::uint64_t, kMaxOperators> prefixes;
  for (std::size_t k = 0; k < num_operators(); ++k) {
    prefixes[k] = Rng::stream_prefix(seed, operator_def(k).purpose, iteration);
  }
  std::size_t prefetched = 0;  // slots [0, prefetched) have been prefetched
  auto prefetch_until = [&](std::size_t end) {
    for (end = std::min(end, batch_size); prefetched < end; ++prefetched) prefetch(prefetched);
  };
  for (std::size_t b = 0; b < batch_size;) {
    const Operator op = (*ops)[b];
    const OperatorDef& def = operator_def(op);
    const std::size_t num_parents = num_parents_of[op];
    std::size_t count = 1;
    while (count < def.max_group && b + count < batch_size && (*ops)[b + count] == op) ++count;
    prefetch_until(b + count + kLookahead);
    for (std::size_t k = 0; k < count; ++k) {
      for (std::size_t p = 0; p < num_parents; ++p) {
        group_parents_[k * num_parents + p] = parent_teams_[(b + k) * stride + p];
      }
      group_children_[k] = out->team(b + k);
      group_rngs_[k] = Rng::stream_at(prefixes[op], b + k);
    }
    def.make({count, num_parents, group_parents_.data(), group_children_.data(), &layout, &params_,
              group_rngs_.data(), learner, seed, iteration});
    b += count;
  }
}

}  // namespace mixme
