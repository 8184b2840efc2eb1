#include "mixme/variation/isoline.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "mixme/variation/gaussian.h"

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

namespace mixme {
namespace {

TEST(Isoline, ManyChildrenMatchOneAtATimeBitForBit) {
  const std::size_t count = 11;  // a group of 8 and a rest
  for (std::size_t n : {1u, 2u, 6u, 7u, 8u, 9u, 15u, 16u, 17u, 100u, 255u, 256u, 257u, 600u}) {
    std::vector<std::vector<Gene>> x1(count, std::vector<Gene>(n)), x2 = x1, one = x1, many = x1;
    std::vector<const Gene*> p1, p2;
    std::vector<Gene*> out;
    std::vector<Rng> rngs_one, rngs_many;
    for (std::size_t k = 0; k < count; ++k) {
      for (std::size_t i = 0; i < n; ++i) {
        x1[k][i] = static_cast<Gene>(std::sin(0.1 * i + k));
        x2[k][i] = static_cast<Gene>(std::cos(0.3 * i - k));
      }
      p1.push_back(x1[k].data());
      p2.push_back(x2[k].data());
      out.push_back(many[k].data());
      rngs_one.push_back(Rng::stream(2, Purpose::kIsoline, n, k));
      rngs_many.push_back(rngs_one.back());
      isoline(x1[k], x2[k], one[k], 0.1, 0.2, rngs_one[k]);
    }
    isoline_many(count, p1.data(), p2.data(), out.data(), n, 0.1, 0.2, rngs_many.data());
    for (std::size_t k = 0; k < count; ++k) {
      EXPECT_EQ(std::memcmp(one[k].data(), many[k].data(), n * sizeof(Gene)), 0) << n << k;
      EXPECT_EQ(rngs_one[k].next(), rngs_many[k].next());
    }
  }
}

}  // namespace
}  // namespace mixme

namespace mixme {
namespace {

// isoline_many against the definition on the baseline normals, for children of one chunk
// (the AVX2 copy combines those as the normals are made): child = x1 + iso z[i + 1] +
// (line_sigma z[0]) (x2 - x1) in float, z the n + 1 normals of the child's stream.
TEST(Isoline, ManyChildrenMatchTheDefinitionOnBaselineNormals) {
  const std::size_t count = 13;  // a group of 8 and a rest of 5
  const float iso = static_cast<float>(0.1), line_sigma = static_cast<float>(0.2);
  for (std::size_t n : {1u, 5u, 7u, 8u, 9u, 23u, 100u, 127u, 128u, 129u, 250u, 256u}) {
    std::vector<std::vector<Gene>> x1(count, std::vector<Gene>(n)), x2 = x1, many = x1;
    std::vector<const Gene*> p1, p2;
    std::vector<Gene*> out;
    std::vector<Rng> rngs;
    for (std::size_t k = 0; k < count; ++k) {
      for (std::size_t i = 0; i < n; ++i) {
        x1[k][i] = static_cast<Gene>(std::sin(0.7 * i + k));
        x2[k][i] = static_cast<Gene>(3.0 * std::cos(0.2 * i - k));
      }
      p1.push_back(x1[k].data());
      p2.push_back(x2[k].data());
      out.push_back(many[k].data());
      rngs.push_back(Rng::stream(5, Purpose::kIsoline, n, k));
    }
    std::vector<Rng> rngs_many = rngs;
    isoline_many(count, p1.data(), p2.data(), out.data(), n, 0.1, 0.2, rngs_many.data());
    for (std::size_t k = 0; k < count; ++k) {
      std::vector<float> z(n + 1);
      detail::fill_standard_normal_baseline(rngs[k], z.data(), n + 1);
      const float line = line_sigma * z[0];
      for (std::size_t i = 0; i < n; ++i) {
        const Gene want = x1[k][i] + iso * z[i + 1] + line * (x2[k][i] - x1[k][i]);
        ASSERT_EQ(std::bit_cast<std::uint32_t>(many[k][i]), std::bit_cast<std::uint32_t>(want))
            << "n " << n << " child " << k << " gene " << i;
      }
      EXPECT_EQ(rngs[k].next(), rngs_many[k].next());
    }
  }
}

}  // namespace
}  // namespace mixme
