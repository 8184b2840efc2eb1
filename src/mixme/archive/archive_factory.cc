#include "mixme/archive/archive_factory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mixme/archive/centroid_cache.h"
#include "mixme/archive/cvt.h"
#include "mixme/archive/grid.h"
#include "mixme/core/error.h"

namespace mixme {
namespace {

// Largest archive we accept: cell indices and nanoflann use 32-bit indices.
constexpr std::size_t kMaxCells = std::numeric_limits<std::int32_t>::max();

std::string dims_text(std::size_t dim) {
  return std::to_string(dim) + (dim == 1 ? " value" : " values");
}

std::vector<double> broadcast_bound(const std::vector<double>& values, std::size_t dim,
                                    const char* field) {
  if (values.size() == 1) return std::vector<double>(dim, values[0]);
  if (values.size() != dim) {
    throw InputError(std::string(field) + " has " + std::to_string(values.size()) +
                     " values; give 1 (used for every dimension) or " + dims_text(dim) +
                     " (one per descriptor dimension)");
  }
  for (double v : values) {
    if (!std::isfinite(v)) {
      throw InputError(std::string(field) + " must be finite, got " + std::to_string(v));
    }
  }
  return values;
}

std::vector<std::size_t> default_grid_shape(std::size_t cells, std::size_t dim) {
  const double per_dim = std::round(std::pow(static_cast<double>(cells), 1.0 / dim));
  return std::vector<std::size_t>(dim, static_cast<std::size_t>(std::max(1.0, per_dim)));
}

}  // namespace

const std::vector<std::string>& tessellation_types() {
  static const std::vector<std::string> types = {"grid", "cvt"};
  return types;
}

void validate_archive_config(const ArchiveConfig& config, std::size_t descriptor_dim) {
  if (descriptor_dim == 0) throw std::invalid_argument("archive: descriptor dimension is 0");
  const auto& types = tessellation_types();
  if (std::find(types.begin(), types.end(), config.type) == types.end()) {
    fail_unknown("archive.type", config.type, types);
  }
  const bool grid_shape_given = config.type == "grid" && !config.grid_shape.empty();
  if (!grid_shape_given && config.cells == 0) throw InputError("archive.cells must be > 0");
  if (!grid_shape_given && config.cells > kMaxCells) {
    throw InputError("archive.cells must be at most " + std::to_string(kMaxCells) + ", got " +
                     std::to_string(config.cells));
  }
  if (grid_shape_given) {
    if (config.grid_shape.size() != descriptor_dim) {
      throw InputError("archive.grid_shape has " + std::to_string(config.grid_shape.size()) +
                       " entries; the descriptor has " + std::to_string(descriptor_dim) +
                       " dimensions");
    }
    double product = 1.0;
    for (std::size_t bins : config.grid_shape) {
      if (bins == 0) throw InputError("archive.grid_shape entries must be > 0");
      product *= static_cast<double>(bins);
    }
    if (product > static_cast<double>(kMaxCells)) {
      throw InputError("archive.grid_shape has too many cells (at most " +
                       std::to_string(kMaxCells) + ")");
    }
  }
  if (config.low.empty()) {
    throw InputError("archive.low is empty; give 1 value or " + dims_text(descriptor_dim));
  }
  if (config.high.empty()) {
    throw InputError("archive.high is empty; give 1 value or " + dims_text(descriptor_dim));
  }
  const auto low = broadcast_bound(config.low, descriptor_dim, "archive.low");
  const auto high = broadcast_bound(config.high, descriptor_dim, "archive.high");
  for (std::size_t d = 0; d < descriptor_dim; ++d) {
    if (!(low[d] < high[d])) {
      throw InputError("archive.low must be < archive.high in every dimension; dimension " +
                       std::to_string(d) + " has low " + std::to_string(low[d]) + ", high " +
                       std::to_string(high[d]));
    }
  }
  if (config.type == "cvt" && config.cvt_samples < config.cells) {
    throw InputError("archive.cvt_samples (" + std::to_string(config.cvt_samples) +
                     ") must be >= archive.cells (" + std::to_string(config.cells) + ")");
  }
}

ArchiveConfig resolve_archive_config(const ArchiveConfig& config, std::size_t descriptor_dim) {
  validate_archive_config(config, descriptor_dim);
  ArchiveConfig resolved = config;
  resolved.low = broadcast_bound(config.low, descriptor_dim, "archive.low");
  resolved.high = broadcast_bound(config.high, descriptor_dim, "archive.high");
  if (resolved.type == "grid") {
    if (resolved.grid_shape.empty()) {
      resolved.grid_shape = default_grid_shape(config.cells, descriptor_dim);
    }
    std::size_t cells = 1;
    for (std::size_t bins : resolved.grid_shape) cells *= bins;
    resolved.cells = cells;
  }
  return resolved;
}

std::unique_ptr<Tessellation> make_tessellation(const ArchiveConfig& config,
                                                std::size_t descriptor_dim) {
  const ArchiveConfig c = resolve_archive_config(config, descriptor_dim);
  if (c.type == "grid") return std::make_unique<GridTessellation>(c.grid_shape, c.low, c.high);
  CvtKey key;
  key.num_cells = c.cells;
  key.dim = descriptor_dim;
  key.low = c.low;
  key.high = c.high;
  key.num_samples = c.cvt_samples;
  key.seed = c.centroid_seed;
  const auto dir = c.use_cache ? default_centroid_cache_dir() : std::nullopt;
  return std::make_unique<CvtTessellation>(cvt_centroids(key, dir), descriptor_dim);
}

std::unique_ptr<Tessellation> tessellation_from_centroids(const ArchiveConfig& config,
                                                          std::size_t descriptor_dim,
                                                          std::vector<double> centroids) {
  const ArchiveConfig c = resolve_archive_config(config, descriptor_dim);
  if (centroids.size() != c.cells * descriptor_dim) {
    throw InputError("stored centroids hold " + std::to_string(centroids.size()) +
                     " values but archive.cells = " + std::to_string(c.cells) + " x " +
                     std::to_string(descriptor_dim) + " dimensions needs " +
                     std::to_string(c.cells * descriptor_dim));
  }
  if (c.type == "grid") {
    auto grid = std::make_unique<GridTessellation>(c.grid_shape, c.low, c.high);
    if (grid->centroids() != centroids) {
      throw InputError(
          "stored cell centres do not match archive.grid_shape / archive.low / archive.high");
    }
    return grid;
  }
  for (double v : centroids) {
    if (!std::isfinite(v)) throw InputError("stored centroids hold a non-finite value");
  }
  return std::make_unique<CvtTessellation>(std::move(centroids), descriptor_dim);
}

}  // namespace mixme
