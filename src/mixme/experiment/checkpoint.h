#pragma once
// The HDF5 checkpoint of a run (layout in docs/FORMATS.md): the resolved config, the
// counters and the whole archive. Because every random stream derives from (seed,
// iteration, offspring), this is all the state a resume needs to continue bit for bit.

#include <cstdint>
#include <string>
#include <vector>

#include "mixme/algorithm/iteration_metrics.h"
#include "mixme/archive/archive.h"
#include "mixme/core/types.h"

namespace mixme {

inline constexpr int kCheckpointVersion = 1;

struct Checkpoint {
  std::string config_yaml;
  std::uint64_t iteration = 0;  // last completed iteration
  std::uint64_t seed = 0;
  Counters counters;
  double wall_time = 0.0;
  double qd_offset = 0.0;

  std::string archive_type;
  std::size_t num_cells = 0;
  std::size_t descriptor_dim = 0;
  std::vector<double> centroids;          // [cells x dim]
  std::vector<std::uint8_t> filled;       // [cells]
  std::vector<double> fitness;            // [cells], NaN where empty
  std::vector<double> descriptors;        // [cells x dim], NaN where empty
  std::vector<std::int64_t> fill_order;   // filled cells in the archive's insertion order
  std::vector<std::size_t> agent_sizes;   // [agents]
  std::vector<std::vector<Gene>> agents;  // [agent][cells x agent_size], 0 where empty
};

// Copies the archive's content into checkpoint fields (archive_type .. agents).
void capture_archive(const Archive& archive, Checkpoint* ckpt);
// Writes the checkpoint's cells into archive (cleared first) in insertion order. Throws
// InputError if the archive's cells, descriptor size, layout or centroids differ.
void restore_archive(const Checkpoint& ckpt, Archive* archive);

// Writes path atomically: path.tmp, fsync, rename over path, fsync the folder.
void write_checkpoint(const std::string& path, const Checkpoint& ckpt);
// Reads and checks a checkpoint. Throws InputError for a missing, truncated, corrupt or
// foreign file (one without /format = mixme-checkpoint) or an unsupported version.
Checkpoint read_checkpoint(const std::string& path);

}  // namespace mixme
