#pragma once
// On-disk cache of CVT centroids, keyed by every input of compute_cvt_centroids. Only an
// optimisation: a missing, unreadable or corrupt file means "recompute"; checkpoints store
// their own centroids, so no run depends on the cache.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "mixme/archive/cvt.h"

namespace mixme {

struct CvtKey {
  std::size_t num_cells = 0;
  std::size_t dim = 0;
  std::vector<double> low, high;  // [dim]
  std::size_t num_samples = 0;
  std::uint64_t seed = 0;
  KMeansOptions options;
};

// $MIXME_CACHE_DIR, else $XDG_CACHE_HOME/mixme, else $HOME/.cache/mixme; nullopt if none is
// set.
std::optional<std::filesystem::path> default_centroid_cache_dir();

// The file that holds the centroids for key inside dir.
std::filesystem::path centroid_cache_file(const std::filesystem::path& dir, const CvtKey& key);

// The cached centroids for key, or nullopt if the file is missing or does not hold exactly
// this key's data (wrong header, size or checksum).
std::optional<std::vector<double>> read_cached_centroids(const std::filesystem::path& dir,
                                                         const CvtKey& key);

// Writes atomically (temporary file in dir, then rename). Returns false (and leaves no
// partial file) if the directory cannot be created or written.
bool write_cached_centroids(const std::filesystem::path& dir, const CvtKey& key,
                            const std::vector<double>& centroids);

// Centroids for key: read from dir if cached there, else computed and written to dir.
// dir = nullopt computes without the cache. *cache_hit tells which happened.
std::vector<double> cvt_centroids(const CvtKey& key,
                                  const std::optional<std::filesystem::path>& dir,
                                  bool* cache_hit = nullptr);

}  // namespace mixme
