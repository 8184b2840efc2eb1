#include "mixme/archive/cvt.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <vector>

#include "../support/unique_temp_dir.h"
#include "mixme/archive/centroid_cache.h"
#include "mixme/archive/nearest_centroid.h"
#include "mixme/core/rng.h"

namespace mixme {
namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(CvtCentroidsTest, SameSeedSameBitsOtherSeedDiffers) {
  const std::vector<double> low = {0.0, -1.0}, high = {1.0, 1.0};
  KMeansReport report;
  const auto a = compute_cvt_centroids(64, 2, low, high, 2000, 11, {}, &report);
  const auto b = compute_cvt_centroids(64, 2, low, high, 2000, 11);
  const auto c = compute_cvt_centroids(64, 2, low, high, 2000, 12);
  ASSERT_EQ(a.size(), 128u);
  EXPECT_TRUE(same_bits(a, b));
  EXPECT_FALSE(same_bits(a, c));
  EXPECT_GT(report.iterations, 1u);
  for (std::size_t i = 0; i < a.size(); i += 2) {
    EXPECT_GE(a[i], 0.0);
    EXPECT_LT(a[i], 1.0);
    EXPECT_GE(a[i + 1], -1.0);
    EXPECT_LT(a[i + 1], 1.0);
  }
}

TEST(CvtCentroidsTest, LloydConvergesToSpreadOutCentroids) {
  // 1-D, 10 cells on [0, 1): the CVT of a uniform density has centroids near (i + 0.5) / 10.
  KMeansOptions options;
  options.max_iterations = 1000;
  KMeansReport report;
  auto centroids = compute_cvt_centroids(10, 1, {0.0}, {1.0}, 20000, 3, options, &report);
  EXPECT_TRUE(report.converged);
  std::sort(centroids.begin(), centroids.end());
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(centroids[i], (i + 0.5) / 10.0, 0.01) << i;
}

TEST(CvtCentroidsTest, DuplicateSamplesLeaveNoEmptyCellBehind) {
  // 5 cells from 5 samples: every centroid is a sample and k-means stops at once.
  const auto centroids = compute_cvt_centroids(5, 3, {0, 0, 0}, {1, 1, 1}, 5, 1);
  const CvtTessellation cvt(centroids, 3);
  std::vector<CellIndex> cells(5);
  cvt.cells_of(centroids.data(), 5, cells.data());
  for (CellIndex c = 0; c < 5; ++c) EXPECT_EQ(cells[c], c);
}

TEST(CvtCentroidsTest, RejectsInconsistentArguments) {
  EXPECT_THROW(compute_cvt_centroids(10, 1, {0.0}, {1.0}, 5, 0), std::invalid_argument);
  EXPECT_THROW(compute_cvt_centroids(10, 2, {0.0}, {1.0}, 50, 0), std::invalid_argument);
  EXPECT_THROW(compute_cvt_centroids(10, 1, {1.0}, {1.0}, 50, 0), std::invalid_argument);
}

std::vector<double> uniform_points(std::size_t n, std::size_t dim, std::uint64_t seed, double lo,
                                   double hi) {
  Rng rng = Rng::stream(seed, Purpose::kTask, 0, 0);
  std::vector<double> p(n * dim);
  for (double& v : p) v = rng.uniform(lo, hi);
  return p;
}

TEST(NearestCentroidTest, KdTreeEqualsBruteForceOnRandomQueries) {
  for (std::size_t dim : {1u, 2u, 4u, 13u}) {  // 13: the run-time-dimension tree
    const auto centroids = uniform_points(1000, dim, 100 + dim, 0.0, 1.0);
    const NearestCentroid tree(centroids, dim, NearestSearch::kKdTree);
    const NearestCentroid scan(centroids, dim, NearestSearch::kBruteForce);
    // Queries partly outside the centroids' box.
    const auto queries = uniform_points(10000, dim, 200 + dim, -0.2, 1.2);
    std::vector<CellIndex> a(10000), b(10000);
    tree.nearest(queries.data(), 10000, a.data());
    scan.nearest(queries.data(), 10000, b.data());
    EXPECT_EQ(a, b) << "dim " << dim;
  }
}

TEST(NearestCentroidTest, AutoPicksScanForFewPointsAndTreeForMany) {
  EXPECT_EQ(NearestCentroid::choose(16, 2), NearestSearch::kBruteForce);
  EXPECT_EQ(NearestCentroid::choose(1024, 2), NearestSearch::kKdTree);
  EXPECT_EQ(NearestCentroid::choose(10000, 4), NearestSearch::kKdTree);
  EXPECT_EQ(NearestCentroid::choose(10000, 32), NearestSearch::kBruteForce);
  const NearestCentroid automatic(uniform_points(1024, 4, 1, 0.0, 1.0), 4);
  EXPECT_EQ(automatic.method(), NearestSearch::kKdTree);
}

TEST(NearestCentroidTest, TiesGoToLowestIndex) {
  // Lattice points with duplicates; queries at lattice points and midpoints tie exactly.
  std::vector<double> points;
  for (int rep = 0; rep < 3; ++rep) {
    for (int x = 0; x < 8; ++x) {
      for (int y = 0; y < 8; ++y) {
        points.push_back(x * 0.25);
        points.push_back(y * 0.25);
      }
    }
  }
  const NearestCentroid tree(points, 2, NearestSearch::kKdTree);
  const NearestCentroid scan(points, 2, NearestSearch::kBruteForce);
  std::vector<double> queries;
  for (int x = 0; x < 16; ++x) {
    for (int y = 0; y < 16; ++y) {
      queries.push_back(x * 0.125);
      queries.push_back(y * 0.125);
    }
  }
  const std::size_t n = queries.size() / 2;
  std::vector<CellIndex> a(n), b(n);
  tree.nearest(queries.data(), n, a.data());
  scan.nearest(queries.data(), n, b.data());
  EXPECT_EQ(a, b);
  for (std::size_t q = 0; q < n; ++q) {
    // Brute force reference with an explicit lowest-index rule.
    double best = std::numeric_limits<double>::infinity();
    CellIndex best_index = -1;
    for (std::size_t i = 0; i < points.size() / 2; ++i) {
      const double dx = queries[2 * q] - points[2 * i], dy = queries[2 * q + 1] - points[2 * i + 1];
      const double d = dx * dx + dy * dy;
      if (d < best) {
        best = d;
        best_index = static_cast<CellIndex>(i);
      }
    }
    EXPECT_EQ(a[q], best_index) << q;
    EXPECT_LT(a[q], 64);  // the first copy of the lattice
  }
}

TEST(NearestCentroidTest, NonFiniteQueryGivesMinusOne) {
  const NearestCentroid tree({0.0, 1.0, 2.0}, 1, NearestSearch::kKdTree);
  const double q[3] = {1.1, std::numeric_limits<double>::quiet_NaN(), -5.0};
  CellIndex out[3];
  tree.nearest(q, 3, out);
  EXPECT_EQ(out[0], 1);
  EXPECT_EQ(out[1], -1);
  EXPECT_EQ(out[2], 0);
}

TEST(NearestCentroidTest, FarAwayQueriesStillFindTheNearestPoint) {
  // Squared distances overflow to +inf here; both methods must still pick the right point.
  const std::vector<double> points = {0.0, 0.0, 1.0, 1.0, -1.0, 2.0};
  for (NearestSearch method : {NearestSearch::kKdTree, NearestSearch::kBruteForce}) {
    const NearestCentroid index(points, 2, method);
    const double q[6] = {1e300, 1e300, -1e300, 1e300, -1e300, -1e300};
    CellIndex out[3];
    index.nearest(q, 3, out);
    EXPECT_EQ(out[0], 1);
    EXPECT_EQ(out[1], 2);
    EXPECT_EQ(out[2], 0);
  }
}

TEST(CvtTessellationTest, RestoredFromCentroidsGivesIdenticalLookups) {
  const auto centroids = compute_cvt_centroids(200, 4, {0, 0, 0, 0}, {1, 1, 1, 1}, 4000, 5);
  const CvtTessellation original(centroids, 4);
  std::vector<double> stored = original.centroids();
  const CvtTessellation restored(stored, 4);
  const auto queries = uniform_points(5000, 4, 9, 0.0, 1.0);
  std::vector<CellIndex> a(5000), b(5000);
  original.cells_of(queries.data(), 5000, a.data());
  restored.cells_of(queries.data(), 5000, b.data());
  EXPECT_EQ(a, b);
  EXPECT_EQ(restored.num_cells(), 200u);
  EXPECT_EQ(restored.type(), "cvt");
}

TEST(CvtCentroidsTest, PaperSizeKMeansIsQuickAndTreeMatchesScan) {
  if (std::getenv("MIXME_LONG_TESTS") == nullptr ||
      std::string(std::getenv("MIXME_LONG_TESTS")) != "1") {
    GTEST_SKIP() << "set MIXME_LONG_TESTS=1";
  }
  for (std::size_t dim : {2u, 4u}) {
    KMeansReport report;
    const auto centroids =
        compute_cvt_centroids(10000, dim, std::vector<double>(dim, 0.0),
                              std::vector<double>(dim, 1.0), 50000, 0, {}, &report);
    EXPECT_TRUE(report.converged) << dim;
    const NearestCentroid tree(centroids, dim, NearestSearch::kKdTree);
    const NearestCentroid scan(centroids, dim, NearestSearch::kBruteForce);
    const auto queries = uniform_points(10000, dim, 300 + dim, 0.0, 1.0);
    std::vector<CellIndex> a(10000), b(10000);
    tree.nearest(queries.data(), 10000, a.data());
    scan.nearest(queries.data(), 10000, b.data());
    EXPECT_EQ(a, b) << dim;
  }
}

class CentroidCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = std::make_unique<test_support::UniqueTempDir>("archive_cache_test");
    dir_ = scratch_->path() / "cache";
  }
  void TearDown() override { scratch_.reset(); }
  static CvtKey key() {
    CvtKey k;
    k.num_cells = 50;
    k.dim = 2;
    k.low = {0.0, 0.0};
    k.high = {1.0, 2.0};
    k.num_samples = 1000;
    k.seed = 4;
    return k;
  }
  std::unique_ptr<test_support::UniqueTempDir> scratch_;
  std::filesystem::path dir_;
};

TEST_F(CentroidCacheTest, HitReturnsIdenticalCentroids) {
  bool hit = true;
  const auto first = cvt_centroids(key(), dir_, &hit);
  EXPECT_FALSE(hit);
  EXPECT_TRUE(std::filesystem::exists(centroid_cache_file(dir_, key())));
  const auto second = cvt_centroids(key(), dir_, &hit);
  EXPECT_TRUE(hit);
  EXPECT_TRUE(same_bits(first, second));
  EXPECT_TRUE(same_bits(first, compute_cvt_centroids(50, 2, {0.0, 0.0}, {1.0, 2.0}, 1000, 4)));
  // No temporary files left behind.
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1u);
}

TEST_F(CentroidCacheTest, DifferentKeyMisses) {
  bool hit = false;
  cvt_centroids(key(), dir_, &hit);
  CvtKey other = key();
  other.high[1] = 3.0;
  EXPECT_NE(centroid_cache_file(dir_, key()), centroid_cache_file(dir_, other));
  EXPECT_FALSE(read_cached_centroids(dir_, other).has_value());
  other = key();
  other.seed = 5;
  EXPECT_FALSE(read_cached_centroids(dir_, other).has_value());
}

TEST_F(CentroidCacheTest, CorruptFileIsIgnoredAndRecomputed) {
  const auto good = cvt_centroids(key(), dir_);
  const auto file = centroid_cache_file(dir_, key());
  {
    // Flip a byte inside the centroid data.
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(200);
    char c;
    f.read(&c, 1);
    f.seekp(200);
    c = static_cast<char>(c ^ 0x5a);
    f.write(&c, 1);
  }
  EXPECT_FALSE(read_cached_centroids(dir_, key()).has_value());
  bool hit = true;
  const auto again = cvt_centroids(key(), dir_, &hit);
  EXPECT_FALSE(hit);
  EXPECT_TRUE(same_bits(good, again));
  EXPECT_TRUE(read_cached_centroids(dir_, key()).has_value());  // rewritten
  // A truncated file is ignored too.
  std::filesystem::resize_file(file, 100);
  EXPECT_FALSE(read_cached_centroids(dir_, key()).has_value());
  std::ofstream(file, std::ios::binary | std::ios::trunc) << "garbage";
  EXPECT_FALSE(read_cached_centroids(dir_, key()).has_value());
}

TEST_F(CentroidCacheTest, UnwritableDirectoryStillComputes) {
  std::ofstream(dir_.string()) << "a file, not a directory";
  bool hit = true;
  const auto centroids = cvt_centroids(key(), dir_ / "sub", &hit);
  EXPECT_FALSE(hit);
  EXPECT_EQ(centroids.size(), 100u);
  std::filesystem::remove(dir_);
}

TEST(CentroidCacheDirTest, EnvironmentOrder) {
  const char* saved_names[] = {"MIXME_CACHE_DIR", "XDG_CACHE_HOME", "HOME"};
  std::vector<std::optional<std::string>> saved;
  for (const char* name : saved_names) {
    const char* v = std::getenv(name);
    saved.push_back(v ? std::optional<std::string>(v) : std::nullopt);
  }
  ::setenv("MIXME_CACHE_DIR", "/tmp/a", 1);
  ::setenv("XDG_CACHE_HOME", "/tmp/b", 1);
  ::setenv("HOME", "/tmp/c", 1);
  EXPECT_EQ(default_centroid_cache_dir(), std::filesystem::path("/tmp/a"));
  ::unsetenv("MIXME_CACHE_DIR");
  EXPECT_EQ(default_centroid_cache_dir(), std::filesystem::path("/tmp/b/mixme"));
  ::unsetenv("XDG_CACHE_HOME");
  EXPECT_EQ(default_centroid_cache_dir(), std::filesystem::path("/tmp/c/.cache/mixme"));
  ::unsetenv("HOME");
  EXPECT_FALSE(default_centroid_cache_dir().has_value());
  for (std::size_t i = 0; i < 3; ++i) {
    if (saved[i]) {
      ::setenv(saved_names[i], saved[i]->c_str(), 1);
    } else {
      ::unsetenv(saved_names[i]);
    }
  }
}

}  // namespace
}  // namespace mixme
