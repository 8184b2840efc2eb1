#pragma once
// Centroidal Voronoi tessellation: a descriptor's cell is its nearest centroid (ties: lowest
// index). Centroids come from Lloyd's k-means on uniform samples of the descriptor box.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mixme/archive/nearest_centroid.h"
#include "mixme/archive/tessellation.h"

namespace mixme {

class CvtTessellation : public Tessellation {
 public:
  // centroids: num_cells x dim, row-major, finite. Lookups depend only on these values, so a
  // tessellation rebuilt from stored centroids gives identical cells.
  CvtTessellation(std::vector<double> centroids, std::size_t dim,
                  NearestSearch method = NearestSearch::kAuto);

  std::string type() const override { return "cvt"; }
  std::size_t num_cells() const override { return index_.size(); }
  std::size_t dim() const override { return index_.dim(); }
  void cells_of(const double* descriptors, std::size_t n, CellIndex* cells) const override;
  const std::vector<double>& centroids() const override { return index_.points(); }

  NearestSearch method() const { return index_.method(); }

 private:
  NearestCentroid index_;
};

struct KMeansOptions {
  // Lloyd iterations stop when no sample changes cell, or after this many.
  std::size_t max_iterations = 300;  // sklearn's default; 1,024-10,000 cells converge in < 100
};

// What Lloyd's k-means did (for logs and tests).
struct KMeansReport {
  std::size_t iterations = 0;
  bool converged = false;  // the last iteration changed no assignment
  std::size_t relocated_empty_clusters = 0;
};

// num_cells centroids of dimension dim for the box [low, high) (one entry per dimension):
// num_samples >= num_cells uniform samples drawn in order from Rng::stream(seed,
// Purpose::kCentroids, 0, 0), k-means initialised from the first num_cells samples. An empty
// cluster moves to the sample farthest from its centroid (ties: lowest sample index).
// Deterministic: the same arguments give the same bits. Throws std::invalid_argument on
// inconsistent arguments.
std::vector<double> compute_cvt_centroids(std::size_t num_cells, std::size_t dim,
                                          const std::vector<double>& low,
                                          const std::vector<double>& high, std::size_t num_samples,
                                          std::uint64_t seed, const KMeansOptions& options = {},
                                          KMeansReport* report = nullptr);

}  // namespace mixme
