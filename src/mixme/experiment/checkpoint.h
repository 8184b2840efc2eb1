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

// Version 2 added /run_id, /metrics_csv, Fletcher32 checksums on every dataset and
// /attributes_digest; version 3 a 512-byte user block with the size and FNV-1a digest of the
// rest of the file, checked before HDF5 parses anything. Versions 1 and 2 are still read.
inline constexpr int kCheckpointVersion = 3;

struct Checkpoint {
  int version = kCheckpointVersion;  // of the file read (writes are always the newest)
  std::string run_id;                // the run folder's identity; "" in version 1
  std::string metrics_rows;          // metrics.csv rows 0..iteration ("row\n" each); "" in v1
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
  // A gradient method's learned state (GradientLearner::save: replay buffer, critic, greedy
  // actor, optimisers); dataset /gradient_state, present only when non-empty.
  std::string gradient_state;
};

// Copies the archive's content into checkpoint fields (archive_type .. agents).
void capture_archive(const Archive& archive, Checkpoint* ckpt);
// Writes the checkpoint's cells into archive (cleared first) in insertion order. Throws
// InputError if the archive's cells, descriptor size, layout or centroids differ.
void restore_archive(const Checkpoint& ckpt, Archive* archive);

// The bytes of the checkpoint's HDF5 file, built in memory (HDF5 never touches the disk, so
// a full disk cannot leave the library with a half-written open file).
std::string encode_checkpoint(const Checkpoint& ckpt);
// Writes path atomically: path.tmp, fsync, rename over path, fsync the folder. Throws
// std::runtime_error (path untouched, no path.tmp left) if a write fails.
void write_checkpoint(const std::string& path, const Checkpoint& ckpt);
// The same, consuming ckpt: each agent's genes are freed once the in-memory HDF5 image holds
// them, so writing costs about two copies of the archive's genes (the image and the sealed
// file bytes, docs/RELIABILITY.md) rather than three.
void write_checkpoint(const std::string& path, Checkpoint&& ckpt);
// Reads and checks a checkpoint. Throws InputError for a missing, truncated, corrupt or
// foreign file (one without /format = mixme-checkpoint), an unsupported version, a version 3
// file whose bytes do not match its digest (checked before HDF5 sees them), a dataset that
// fails its checksum or attributes that do not match their digest.
Checkpoint read_checkpoint(const std::string& path);

}  // namespace mixme
