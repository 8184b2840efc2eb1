#pragma once
// What the loop reports every iteration (one row of metrics.csv).

#include <array>
#include <cstdint>

#include "mixme/archive/archive_stats.h"
#include "mixme/emitter/emitter.h"

namespace mixme {

// Cumulative counters of a run (checkpointed).
struct Counters {
  std::uint64_t evaluations = 0;  // teams evaluated, including the initial batch
  std::uint64_t env_steps = 0;    // control steps simulated
};

struct IterationMetrics {
  std::uint64_t iteration = 0;
  Counters counters;
  ArchiveStats stats;
  // This iteration, per operator (index = Operator): offspring emitted / entered the archive
  // (new cell or improvement). Zero for the initial batch.
  std::array<std::uint64_t, kMaxOperators> emitted{};
  std::array<std::uint64_t, kMaxOperators> added{};
  std::uint64_t added_total = 0;  // includes the initial batch's additions
};

}  // namespace mixme
