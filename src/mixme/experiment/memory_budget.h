#pragma once
// The memory a training run will allocate, computed from its config before anything is
// allocated, and the check that refuses a run that cannot fit (instead of a bad_alloc or a
// crash deep inside the policy constructor).

#include <cstdint>
#include <optional>
#include <string>

#include "mixme/core/system_memory.h"
#include "mixme/experiment/config.h"

namespace mixme {
struct TaskShape;  // experiment.h
}  // namespace mixme

namespace mixme {

// Bytes of the largest allocations of a run. Figures saturate at UINT64_MAX instead of
// wrapping, so an absurd config still yields a (huge) figure.
struct MemoryEstimate {
  std::uint64_t genes_per_team = 0;
  std::uint64_t cells = 0;
  std::uint64_t archive = 0;     // cells x (genes x 4 + descriptor + fitness)
  std::uint64_t checkpoint = 0;  // writing a checkpoint: its HDF5 image and file bytes (2 copies)
  std::uint64_t batch = 0;       // the largest offspring batch (initial or per iteration)
  std::uint64_t centroids = 0;   // CVT k-means samples and centroids
  std::uint64_t policies = 0;    // per evaluation thread: packed MLP weights, activations, mjData
  std::uint64_t threads = 0;     // evaluation threads the policies are counted for
  std::uint64_t gradients = 0;   // mix.pg: the full replay buffer (td3.buffer) and its two
                                 // checkpoint copies, the critic and the actor
  std::uint64_t total() const;
  // "archive 1.2 GiB + checkpoint writing ... = total"
  std::string breakdown() const;
};

// cfg must be validated (validate_config). Builds the robot model (cheap) to learn the agents'
// observation and action sizes, but no policy, batch or archive.
MemoryEstimate estimate_memory(const ExperimentConfig& cfg);
// The same for a task of this shape (a task not built from cfg: an external problem's).
MemoryEstimate estimate_memory(const ExperimentConfig& cfg, const TaskShape& shape);

// "512M", "4G", "1.5GiB", "1048576" (bytes): binary units K/M/G/T with optional "i"/"iB"/"B".
// Throws InputError naming origin if text is not such a size.
std::uint64_t parse_memory_size(const std::string& text, const std::string& origin);
// "3.2 GiB"
std::string format_bytes(std::uint64_t bytes);

// machine_memory(): core/system_memory.h.

// The limit a run must fit in: the machine's memory, lowered by cfg.memory_limit (unless
// "auto") or else by $MIXME_MEMORY_LIMIT. limit_source names where it came from.
std::uint64_t memory_limit(const ExperimentConfig& cfg, std::string* limit_source = nullptr);

// Throws InputError with the estimate, the limit and what to change when the run does not fit.
void check_memory_budget(const ExperimentConfig& cfg);
void check_memory_budget(const ExperimentConfig& cfg, const TaskShape& shape);

}  // namespace mixme
