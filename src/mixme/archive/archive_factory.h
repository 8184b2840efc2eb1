#pragma once
// Builds the tessellation an archive config asks for, validating it (InputError names the
// config field), and rebuilds one from stored centroids for checkpoint restore.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mixme/archive/tessellation.h"

namespace mixme {

struct ArchiveConfig {
  std::string type = "cvt";             // grid or cvt
  std::size_t cells = 1024;             // cvt: centroids; grid: used if grid_shape is empty
  std::vector<std::size_t> grid_shape;  // grid: bins per dimension (product = cells)
  std::vector<double> low, high;        // descriptor box: dim values, or one broadcast
  std::size_t cvt_samples = 50000;      // uniform samples for k-means, >= cells
  std::uint64_t centroid_seed = 0;      // seed of the k-means samples
  bool use_cache = true;                // read/write centroids in the on-disk cache
};

// The valid values of archive.type.
const std::vector<std::string>& tessellation_types();

// Throws InputError naming the first invalid field (archive.type, archive.cells,
// archive.grid_shape, archive.low, archive.high, archive.cvt_samples).
void validate_archive_config(const ArchiveConfig& config, std::size_t descriptor_dim);

// low/high broadcast to descriptor_dim values; grid_shape filled from cells when empty
// (round(cells^(1/dim)) bins per dimension). Validates first.
ArchiveConfig resolve_archive_config(const ArchiveConfig& config, std::size_t descriptor_dim);

// A grid or CVT tessellation; CVT centroids come from the cache (config.use_cache, directory
// default_centroid_cache_dir()) or k-means.
std::unique_ptr<Tessellation> make_tessellation(const ArchiveConfig& config,
                                                std::size_t descriptor_dim);

// Checkpoint restore: the tessellation config describes, with stored centroids
// (num_cells x dim). CVT: built from the centroids alone (lookups identical to the original).
// Grid: rebuilt from config; throws InputError if its centres differ from the stored ones.
std::unique_ptr<Tessellation> tessellation_from_centroids(const ArchiveConfig& config,
                                                          std::size_t descriptor_dim,
                                                          std::vector<double> centroids);

}  // namespace mixme
