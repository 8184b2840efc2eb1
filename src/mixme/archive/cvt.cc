#include "mixme/archive/cvt.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "mixme/core/rng.h"

namespace mixme {

namespace {

std::vector<double> finite_or_throw(std::vector<double> centroids) {
  for (double v : centroids) {
    if (!std::isfinite(v)) throw std::invalid_argument("CvtTessellation: non-finite centroid");
  }
  return centroids;
}

}  // namespace

CvtTessellation::CvtTessellation(std::vector<double> centroids, std::size_t dim,
                                 NearestSearch method)
    : index_(finite_or_throw(std::move(centroids)), dim, method) {}

void CvtTessellation::cells_of(const double* descriptors, std::size_t n, CellIndex* cells) const {
  index_.nearest(descriptors, n, cells);
}

std::vector<double> compute_cvt_centroids(std::size_t num_cells, std::size_t dim,
                                          const std::vector<double>& low,
                                          const std::vector<double>& high, std::size_t num_samples,
                                          std::uint64_t seed, const KMeansOptions& options,
                                          KMeansReport* report) {
  if (num_cells == 0 || dim == 0) {
    throw std::invalid_argument("compute_cvt_centroids: need num_cells > 0 and dim > 0");
  }
  if (low.size() != dim || high.size() != dim) {
    throw std::invalid_argument("compute_cvt_centroids: low and high need dim entries");
  }
  for (std::size_t d = 0; d < dim; ++d) {
    if (!(std::isfinite(low[d]) && std::isfinite(high[d]) && low[d] < high[d])) {
      throw std::invalid_argument("compute_cvt_centroids: need finite low < high");
    }
  }
  if (num_samples < num_cells) {
    throw std::invalid_argument("compute_cvt_centroids: need num_samples >= num_cells");
  }

  std::vector<double> samples(num_samples * dim);
  Rng rng = Rng::stream(seed, Purpose::kCentroids, 0, 0);
  for (std::size_t s = 0; s < num_samples; ++s) {
    for (std::size_t d = 0; d < dim; ++d) samples[s * dim + d] = rng.uniform(low[d], high[d]);
  }

  std::vector<double> centroids(samples.begin(), samples.begin() + num_cells * dim);
  std::vector<CellIndex> assignment(num_samples, -1);
  std::vector<double> distance(num_samples);
  std::vector<double> sums(num_cells * dim);
  std::vector<std::size_t> counts(num_cells);
  std::vector<std::size_t> farthest;  // sample order for relocating empty clusters
  KMeansReport local;

  for (std::size_t iteration = 0; iteration < options.max_iterations; ++iteration) {
    // Assignment: each sample's nearest centroid (independent per sample, so the result
    // does not depend on evaluation order).
    const NearestCentroid index(centroids, dim);
    std::size_t changed = 0;
    for (std::size_t s = 0; s < num_samples; ++s) {
      const CellIndex c = index.nearest(samples.data() + s * dim, &distance[s]);
      changed += c != assignment[s];
      assignment[s] = c;
    }
    local.iterations = iteration + 1;
    if (changed == 0) {
      local.converged = true;
      break;
    }
    // Update: mean of each cluster, summed in sample order.
    std::fill(sums.begin(), sums.end(), 0.0);
    std::fill(counts.begin(), counts.end(), 0);
    for (std::size_t s = 0; s < num_samples; ++s) {
      const auto c = static_cast<std::size_t>(assignment[s]);
      ++counts[c];
      for (std::size_t d = 0; d < dim; ++d) sums[c * dim + d] += samples[s * dim + d];
    }
    std::size_t next_far = 0;
    for (std::size_t c = 0; c < num_cells; ++c) {
      if (counts[c] > 0) {
        for (std::size_t d = 0; d < dim; ++d) {
          centroids[c * dim + d] = sums[c * dim + d] / static_cast<double>(counts[c]);
        }
        continue;
      }
      if (farthest.empty()) {
        farthest.resize(num_samples);
        std::iota(farthest.begin(), farthest.end(), std::size_t{0});
        std::sort(farthest.begin(), farthest.end(), [&](std::size_t a, std::size_t b) {
          return distance[a] != distance[b] ? distance[a] > distance[b] : a < b;
        });
      }
      const std::size_t s = farthest[next_far++];
      std::copy_n(samples.begin() + s * dim, dim, centroids.begin() + c * dim);
      ++local.relocated_empty_clusters;
    }
    farthest.clear();
  }
  if (report) *report = local;
  return centroids;
}

}  // namespace mixme
