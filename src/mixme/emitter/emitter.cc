#include "mixme/emitter/emitter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "mixme/core/error.h"
#include "mixme/variation/isoline.h"
#include "mixme/variation/polynomial_mutation.h"
#include "mixme/variation/team_crossover.h"

namespace mixme {
namespace {

std::array<double, kNumOperators> shares(const Proportions& p) {
  return {p.mutation, p.isoline, p.crossover};
}

constexpr const char* kMixFields[kNumOperators] = {"mix.mutation", "mix.isoline",
                                                   "mix.crossover"};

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
  std::vector<const Gene*> crossover_parents;
  if (counts[2] > 0) crossover_parents.resize(layout.num_agents());

  std::size_t b = 0;
  for (std::size_t k = 0; k < kNumOperators; ++k) {
    const auto op = static_cast<Operator>(k);
    for (std::size_t j = 0; j < counts[k]; ++j, ++b) {
      (*ops)[b] = op;
      Rng parents = Rng::stream(seed, Purpose::kParents, iteration, b);
      Gene* child = out->team(b);
      switch (op) {
        case Operator::kMutation: {
          const Gene* parent = archive.team(archive.sample(parents));
          std::copy(parent, parent + genes, child);
          Rng rng = Rng::stream(seed, Purpose::kMutation, iteration, b);
          polynomial_mutation({child, genes}, params_, rng);
          break;
        }
        case Operator::kIsoline: {
          const Gene* x1 = archive.team(archive.sample(parents));
          const Gene* x2 = archive.team(archive.sample(parents));
          Rng rng = Rng::stream(seed, Purpose::kIsoline, iteration, b);
          isoline({x1, genes}, {x2, genes}, {child, genes}, params_.iso_sigma,
                  params_.line_sigma, rng);
          break;
        }
        case Operator::kCrossover: {
          for (auto& p : crossover_parents) p = archive.team(archive.sample(parents));
          team_crossover(layout, crossover_parents, child);
          break;
        }
      }
    }
  }
}

}  // namespace mixme
