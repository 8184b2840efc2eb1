#include "mixme/variation/isoline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mixme {
namespace {

TEST(Isoline, LineSigmaZeroIsGaussianAroundX1) {
  const std::size_t n = 200003;  // several internal chunks plus a partial block
  std::vector<Gene> x1(n), x2(n, 3.0f), child(n);
  for (std::size_t i = 0; i < n; ++i) x1[i] = static_cast<Gene>(std::sin(0.01 * i));
  Rng rng = Rng::stream(1, Purpose::kIsoline, 1, 1);
  const double iso = 0.05;
  isoline(x1, x2, child, iso, 0.0, rng);
  double mean = 0, var = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = child[i] - x1[i];
    mean += d;
    var += d * d;
  }
  mean /= n;
  var /= n;
  EXPECT_NEAR(mean, 0.0, 5 * iso / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(var), iso, 0.01 * iso);
}

TEST(Isoline, IsoSigmaZeroLiesOnTheLineWithGaussianPosition) {
  const std::size_t n = 64;
  std::vector<Gene> x1(n), x2(n), child(n);
  for (std::size_t i = 0; i < n; ++i) {
    x1[i] = static_cast<Gene>(0.1 * i - 1.0);
    x2[i] = static_cast<Gene>(1.0 - 0.05 * i);
  }
  const double line = 0.2;
  const int trials = 20000;
  double sum_t = 0, sum_t2 = 0;
  for (int trial = 0; trial < trials; ++trial) {
    Rng rng = Rng::stream(2, Purpose::kIsoline, trial, 0);
    isoline(x1, x2, child, 0.0, line, rng);
    const double t = (child[0] - x1[0]) / (x2[0] - x1[0]);
    for (std::size_t i = 0; i < n; ++i) {
      if (std::fabs(x2[i] - x1[i]) < 1e-3) continue;
      ASSERT_NEAR(child[i], x1[i] + t * (x2[i] - x1[i]), 1e-5);
    }
    sum_t += t;
    sum_t2 += t * t;
  }
  const double mean = sum_t / trials;
  EXPECT_NEAR(mean, 0.0, 5 * line / std::sqrt(trials));
  EXPECT_NEAR(std::sqrt(sum_t2 / trials - mean * mean), line, 0.03 * line);
}

TEST(Isoline, IdenticalParentsOnlyGetIsotropicNoise) {
  std::vector<Gene> x(100, 0.25f), child(100);
  Rng rng(3);
  isoline(x, x, child, 0.0, 1.0, rng);
  EXPECT_EQ(child, x);
}

}  // namespace
}  // namespace mixme
