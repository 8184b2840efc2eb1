#include "mixme/archive/nearest_centroid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nanoflann.hpp>
#include <stdexcept>

namespace mixme {
namespace {

// Points for nanoflann: a view of the row-major buffer owned by NearestCentroid (a vector's
// buffer survives moves of the vector, so the view stays valid for the object's lifetime).
struct PointsView {
  const double* data;
  std::size_t count;
  std::size_t dim;
  std::size_t kdtree_get_point_count() const { return count; }
  double kdtree_get_pt(std::uint32_t i, std::size_t d) const { return data[i * dim + d]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

// Squared distance summed dimension by dimension from 0, exactly as nanoflann's
// L2_Simple_Adaptor::evalMetric does, so that both paths see bit-identical distances.
template <int kDim>
inline double squared_distance_fixed(const double* a, const double* b) {
  double result = 0.0;
  for (int i = 0; i < kDim; ++i) {
    const double diff = a[i] - b[i];
    result += diff * diff;
  }
  return result;
}

inline double squared_distance(const double* a, const double* b, std::size_t dim) {
  double result = 0.0;
  for (std::size_t i = 0; i < dim; ++i) {
    const double diff = a[i] - b[i];
    result += diff * diff;
  }
  return result;
}

template <int kDim>
CellIndex scan_fixed(const double* points, std::size_t n, const double* q, double* best_out) {
  double best = std::numeric_limits<double>::infinity();
  CellIndex best_index = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = squared_distance_fixed<kDim>(q, points + i * kDim);
    if (d < best) {  // strict: the lowest index keeps a tie
      best = d;
      best_index = static_cast<CellIndex>(i);
    }
  }
  *best_out = best;
  return best_index;
}

CellIndex scan(const double* points, std::size_t n, std::size_t dim, const double* q,
               double* best_out) {
  switch (dim) {
    case 1: return scan_fixed<1>(points, n, q, best_out);
    case 2: return scan_fixed<2>(points, n, q, best_out);
    case 3: return scan_fixed<3>(points, n, q, best_out);
    case 4: return scan_fixed<4>(points, n, q, best_out);
    case 5: return scan_fixed<5>(points, n, q, best_out);
    case 6: return scan_fixed<6>(points, n, q, best_out);
    default: break;
  }
  double best = std::numeric_limits<double>::infinity();
  CellIndex best_index = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = squared_distance(q, points + i * dim, dim);
    if (d < best) {
      best = d;
      best_index = static_cast<CellIndex>(i);
    }
  }
  *best_out = best;
  return best_index;
}

// Single-nearest result set that keeps the lexicographically smallest (distance, index).
// worstDist() is inflated (relative 1e-9 plus an absolute slack scaled to the point set's
// extent) so that nanoflann, which only offers points strictly closer than worstDist and
// prunes on an incrementally rounded lower bound, still offers points tied with the current
// best; the exact comparison happens in addPoint. The slack only costs a few extra visits.
class NearestResult {
 public:
  using DistanceType = double;
  explicit NearestResult(double absolute_slack) : absolute_slack_(absolute_slack) {}
  bool addPoint(double dist, std::uint32_t index) {
    if (dist < best_ || (dist == best_ && index < index_)) {
      best_ = dist;
      index_ = index;
      slack_ = best_ + best_ * 1e-9 + absolute_slack_;
    }
    return true;
  }
  double worstDist() const { return slack_; }
  bool full() const { return index_ != kNone; }
  std::uint32_t index() const { return index_; }
  double distance() const { return best_; }

 private:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  double absolute_slack_;
  double best_ = std::numeric_limits<double>::infinity();
  double slack_ = std::numeric_limits<double>::max();
  std::uint32_t index_ = kNone;
};

bool all_finite(const double* v, std::size_t dim) {
  for (std::size_t i = 0; i < dim; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace

struct NearestCentroid::KdTree {
  using Metric = nanoflann::L2_Simple_Adaptor<double, PointsView, double, std::uint32_t>;
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<Metric, PointsView, -1, std::uint32_t>;
  // Leaf size 8: measured fastest among 4/8/16/32 for 1,024-10,000 centroids in dims 1-6.
  KdTree(const double* data, std::size_t count, std::size_t dim)
      : view{data, count, dim},
        tree(static_cast<int>(dim), view, nanoflann::KDTreeSingleIndexAdaptorParams(8)) {
    double extent_squared = 0.0;
    for (std::size_t d = 0; d < dim; ++d) {
      double lo = data[d], hi = data[d];
      for (std::size_t i = 1; i < count; ++i) {
        lo = std::min(lo, data[i * dim + d]);
        hi = std::max(hi, data[i * dim + d]);
      }
      extent_squared += (hi - lo) * (hi - lo);
    }
    absolute_slack = 1e-12 * extent_squared + std::numeric_limits<double>::denorm_min();
  }
  PointsView view;
  Tree tree;
  double absolute_slack = 0.0;
};

NearestSearch NearestCentroid::choose(std::size_t num_points, std::size_t dim) {
  // Crossover measured with bench/archive_bench.cc (BM_CellsOf, 4,096 uniform queries):
  // see the table there. The scan wins only for few points; the k-d tree's advantage shrinks
  // as dim grows.
  if (dim <= 2) return num_points <= 32 ? NearestSearch::kBruteForce : NearestSearch::kKdTree;
  if (dim <= 4) return num_points <= 64 ? NearestSearch::kBruteForce : NearestSearch::kKdTree;
  if (dim <= 8) return num_points <= 256 ? NearestSearch::kBruteForce : NearestSearch::kKdTree;
  return NearestSearch::kBruteForce;
}

NearestCentroid::NearestCentroid(std::vector<double> points, std::size_t dim,
                                 NearestSearch method)
    : points_(std::move(points)), dim_(dim) {
  if (dim == 0) throw std::invalid_argument("NearestCentroid: dim must be > 0");
  if (points_.empty() || points_.size() % dim != 0) {
    throw std::invalid_argument("NearestCentroid: points must be a non-empty num_points x dim");
  }
  num_points_ = points_.size() / dim;
  if (num_points_ >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("NearestCentroid: too many points");
  }
  method_ = method == NearestSearch::kAuto ? choose(num_points_, dim_) : method;
  if (method_ == NearestSearch::kKdTree) {
    tree_ = std::make_unique<KdTree>(points_.data(), num_points_, dim_);
  }
}

NearestCentroid::~NearestCentroid() = default;
NearestCentroid::NearestCentroid(NearestCentroid&&) noexcept = default;
NearestCentroid& NearestCentroid::operator=(NearestCentroid&&) noexcept = default;

CellIndex NearestCentroid::brute_force(const double* query, double* squared_distance) const {
  double best;
  const CellIndex index = scan(points_.data(), num_points_, dim_, query, &best);
  if (squared_distance) *squared_distance = best;
  return index;
}

CellIndex NearestCentroid::nearest(const double* query, double* squared_distance) const {
  if (!tree_) return brute_force(query, squared_distance);
  NearestResult result(tree_->absolute_slack);
  tree_->tree.findNeighbors(result, query, nanoflann::SearchParams());
  if (squared_distance) *squared_distance = result.distance();
  return static_cast<CellIndex>(result.index());
}

void NearestCentroid::nearest(const double* queries, std::size_t n, CellIndex* out) const {
  for (std::size_t i = 0; i < n; ++i) {
    const double* q = queries + i * dim_;
    out[i] = all_finite(q, dim_) ? nearest(q) : -1;
  }
}

}  // namespace mixme
