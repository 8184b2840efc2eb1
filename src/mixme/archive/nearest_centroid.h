#pragma once
// Nearest-point lookup over a fixed set of points (the CVT centroids): squared Euclidean
// distance, ties broken by the lowest point index. The k-d tree (nanoflann) and the
// brute-force scan compute every distance with the same arithmetic, so both return the same
// index for every query.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "mixme/core/types.h"

namespace mixme {

enum class NearestSearch { kAuto, kKdTree, kBruteForce };

class NearestCentroid {
 public:
  // points: num_points x dim, row-major; num_points > 0, dim > 0. kAuto picks the faster
  // method for (num_points, dim) as measured by bench/archive_bench.cc.
  NearestCentroid(std::vector<double> points, std::size_t dim,
                  NearestSearch method = NearestSearch::kAuto);
  ~NearestCentroid();
  // The k-d tree behind kKdTree (defined in the .cc).
  struct KdTree;
  NearestCentroid(NearestCentroid&&) noexcept;
  NearestCentroid& operator=(NearestCentroid&&) noexcept;

  // The method kAuto resolves to for num_points points of dimension dim.
  static NearestSearch choose(std::size_t num_points, std::size_t dim);

  std::size_t size() const { return num_points_; }
  std::size_t dim() const { return dim_; }
  NearestSearch method() const { return method_; }
  const std::vector<double>& points() const { return points_; }

  // Index of the point nearest to query (dim values, all finite); writes the squared
  // distance to *squared_distance if non-null (+inf if it overflows; the index is then still
  // the nearest point, found in rescaled coordinates).
  CellIndex nearest(const double* query, double* squared_distance = nullptr) const;
  // Nearest point of each of n queries (n x dim); -1 for a query with a non-finite value.
  void nearest(const double* queries, std::size_t n, CellIndex* out) const;

 private:
  CellIndex brute_force(const double* query, double* squared_distance) const;

  std::vector<double> points_;
  std::size_t num_points_ = 0;
  std::size_t dim_ = 0;
  NearestSearch method_ = NearestSearch::kAuto;
  std::unique_ptr<KdTree> tree_;  // null for brute force
};

}  // namespace mixme
