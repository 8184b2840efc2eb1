#include "mixme/archive/nearest_centroid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nanoflann.hpp>
#include <stdexcept>
#include <utility>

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

using ScanFn = CellIndex (*)(const double* points, std::size_t n, const double* q,
                             double* best_out);

// scan_fixed<1> .. scan_fixed<kMaxFixedDim>, indexed by dim - 1.
constexpr int kMaxFixedDim = 6;
template <int... kDims>
constexpr std::array<ScanFn, sizeof...(kDims)> fixed_scans(std::integer_sequence<int, kDims...>) {
  return {&scan_fixed<kDims + 1>...};
}
constexpr auto kFixedScans = fixed_scans(std::make_integer_sequence<int, kMaxFixedDim>{});

CellIndex scan(const double* points, std::size_t n, std::size_t dim, const double* q,
               double* best_out) {
  if (dim >= 1 && dim <= kFixedScans.size()) return kFixedScans[dim - 1](points, n, q, best_out);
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

// Leaf sizes: the fastest of 4/8/16/32 in BM_CellsOf (128-10,000 points): 4 in dim 1,
// 8 in dim 2 (4 and 16 within noise), 16 in dims >= 3.
std::size_t leaf_size(std::size_t dim) { return dim == 1 ? 4 : (dim == 2 ? 8 : 16); }

// 1e-12 of the squared extent of the points: far above the rounding of nanoflann's bound,
// far below any real distance gap that matters.
double absolute_slack(const double* data, std::size_t count, std::size_t dim) {
  double extent_squared = 0.0;
  for (std::size_t d = 0; d < dim; ++d) {
    double lo = data[d], hi = data[d];
    for (std::size_t i = 1; i < count; ++i) {
      lo = std::min(lo, data[i * dim + d]);
      hi = std::max(hi, data[i * dim + d]);
    }
    extent_squared += (hi - lo) * (hi - lo);
  }
  return 1e-12 * extent_squared + std::numeric_limits<double>::denorm_min();
}

}  // namespace

// A nanoflann tree; kDim > 0 fixes the dimension at compile time, which also keeps
// findNeighbors from allocating its per-query distance vector (it does for kDim = -1).
struct NearestCentroid::KdTree {
  virtual ~KdTree() = default;
  virtual CellIndex nearest(const double* query, double* squared_distance) const = 0;
};

namespace {

template <int kDim>
class FixedKdTree : public NearestCentroid::KdTree {
 public:
  FixedKdTree(const double* data, std::size_t count, std::size_t dim)
      : view_{data, count, dim},
        tree_(static_cast<int>(dim), view_,
              nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size(dim))),
        absolute_slack_(absolute_slack(data, count, dim)) {}

  CellIndex nearest(const double* query, double* squared_distance) const override {
    NearestResult result(absolute_slack_);
    tree_.findNeighbors(result, query, nanoflann::SearchParams());
    if (squared_distance) *squared_distance = result.distance();
    return static_cast<CellIndex>(result.index());
  }

 private:
  using Metric = nanoflann::L2_Simple_Adaptor<double, PointsView, double, std::uint32_t>;
  PointsView view_;
  nanoflann::KDTreeSingleIndexAdaptor<Metric, PointsView, kDim, std::uint32_t> tree_;
  double absolute_slack_;
};

template <int kDim>
std::unique_ptr<NearestCentroid::KdTree> make_tree_up_to(const double* data, std::size_t count,
                                                         std::size_t dim) {
  if constexpr (kDim == 0) {
    return std::make_unique<FixedKdTree<-1>>(data, count, dim);
  } else {
    if (dim == kDim) return std::make_unique<FixedKdTree<kDim>>(data, count, dim);
    return make_tree_up_to<kDim - 1>(data, count, dim);
  }
}

}  // namespace

NearestSearch NearestCentroid::choose(std::size_t num_points, std::size_t dim) {
  // Crossover measured with BM_CellsOf in bench/archive_bench.cc (4,096 uniform queries,
  // uniform points, CPU ns per query, g++ 12 -O3, x86-64 baseline):
  //   dim 1-4:  brute faster up to 64 points (dim 4: 64 -> 99 vs 152, 128 -> 197 vs 176)
  //   dim 6-8:  up to 128 (dim 6: 128 -> 283 vs 331, 256 -> 571 vs 444; dim 8 ties at 256)
  //   dim 12:   up to 1,024 (1,024 -> 3.6 vs 4.6 us; 10,000 -> 60 vs 22 us)
  //   dim 16:   always (10,000 -> 48 vs 78 us)
  // At 10,000 points in dim 2 / 4 the tree is 46x / 27x faster (263 / 569 ns per query).
  std::size_t brute_up_to;
  if (dim <= 4) {
    brute_up_to = 64;
  } else if (dim <= 8) {
    brute_up_to = 128;
  } else if (dim <= 12) {
    brute_up_to = 1024;
  } else {
    return NearestSearch::kBruteForce;
  }
  return num_points <= brute_up_to ? NearestSearch::kBruteForce : NearestSearch::kKdTree;
}

NearestCentroid::NearestCentroid(std::vector<double> points, std::size_t dim, NearestSearch method)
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
    tree_ = make_tree_up_to<12>(points_.data(), num_points_, dim_);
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
  double best;
  const CellIndex index = tree_ ? tree_->nearest(query, &best) : brute_force(query, &best);
  if (best < std::numeric_limits<double>::infinity()) {
    if (squared_distance) *squared_distance = best;
    return index;
  }
  // The squared distances overflowed (a finite query around 1e154 or beyond). With
  // s = max |q_d| and u = q / s, |q - p|^2 = s * (s |u|^2 - 2 u.p + |p|^2 / s), so the
  // nearest point minimises |p|^2 / s - 2 u.p, which stays finite.
  double scale = 0.0;
  for (std::size_t d = 0; d < dim_; ++d) scale = std::max(scale, std::abs(query[d]));
  const double inverse = 1.0 / scale;
  double best_score = std::numeric_limits<double>::infinity();
  CellIndex best_index = 0;
  for (std::size_t i = 0; i < num_points_; ++i) {
    const double* p = points_.data() + i * dim_;
    double norm = 0.0, dot = 0.0;
    for (std::size_t d = 0; d < dim_; ++d) {
      norm += p[d] * p[d];
      dot += query[d] * inverse * p[d];
    }
    const double score = norm * inverse - 2.0 * dot;
    if (score < best_score) {
      best_score = score;
      best_index = static_cast<CellIndex>(i);
    }
  }
  if (squared_distance) *squared_distance = std::numeric_limits<double>::infinity();
  return best_index;
}

void NearestCentroid::nearest(const double* queries, std::size_t n, CellIndex* out) const {
  for (std::size_t i = 0; i < n; ++i) {
    const double* q = queries + i * dim_;
    out[i] = all_finite(q, dim_) ? nearest(q) : -1;
  }
}

}  // namespace mixme
