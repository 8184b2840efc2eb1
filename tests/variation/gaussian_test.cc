#include "mixme/variation/gaussian.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace mixme {
namespace {

double phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

TEST(FillStandardNormal, MomentsAndQuantilesMatchTheStandardNormal) {
  Rng rng = Rng::stream(7, Purpose::kIsoline, 1, 2);
  const std::size_t n = 1 << 20;
  std::vector<float> z(n);
  fill_standard_normal(rng, z.data(), n);
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  for (float v : z) {
    ASSERT_TRUE(std::isfinite(v));
    m1 += v;
    m2 += double(v) * v;
    m3 += double(v) * v * v;
    m4 += double(v) * v * v * v;
  }
  m1 /= n, m2 /= n, m3 /= n, m4 /= n;
  // Standard errors: mean 1e-3, variance 1.4e-3, skew 2.4e-3, kurtosis 4.7e-3 (x5 here).
  EXPECT_NEAR(m1, 0.0, 5e-3);
  EXPECT_NEAR(m2, 1.0, 7e-3);
  EXPECT_NEAR(m3, 0.0, 1.2e-2);
  EXPECT_NEAR(m4, 3.0, 5e-2);
  // Empirical CDF at several points against Phi (std error <= 5e-4).
  for (double q : {-3.0, -2.0, -1.0, -0.5, 0.0, 0.3, 1.0, 2.0, 3.0}) {
    std::size_t below = 0;
    for (float v : z) below += v < q;
    EXPECT_NEAR(static_cast<double>(below) / n, phi(q), 3e-3) << "q = " << q;
  }
}

TEST(FillStandardNormal, DeterministicAndPrefixStable) {
  Rng a = Rng::stream(1, Purpose::kIsoline, 3, 4);
  Rng b = Rng::stream(1, Purpose::kIsoline, 3, 4);
  std::vector<float> full(kNormalBlock), part(10);
  fill_standard_normal(a, full.data(), full.size());
  fill_standard_normal(b, part.data(), part.size());
  EXPECT_EQ(std::memcmp(full.data(), part.data(), part.size() * sizeof(float)), 0);
  // Both consumed one block, so the streams are still in step.
  EXPECT_EQ(a.next(), b.next());
}

TEST(FillStandardNormal, DistinctStreamsDiffer) {
  Rng a = Rng::stream(1, Purpose::kIsoline, 3, 4);
  Rng b = Rng::stream(1, Purpose::kIsoline, 3, 5);
  std::vector<float> x(100), y(100);
  fill_standard_normal(a, x.data(), x.size());
  fill_standard_normal(b, y.data(), y.size());
  EXPECT_NE(x, y);
}

}  // namespace
}  // namespace mixme

namespace mixme {
namespace {

TEST(FillStandardNormal, DispatchedCopyMatchesBaselineBitForBit) {
  for (std::size_t n : {1u, 15u, 16u, 17u, 100u, 1000u}) {
    Rng a = Rng::stream(5, Purpose::kIsoline, n, 1);
    Rng b = Rng::stream(5, Purpose::kIsoline, n, 1);
    std::vector<float> x(n), y(n);
    fill_standard_normal(a, x.data(), n);
    detail::fill_standard_normal_baseline(b, y.data(), n);
    EXPECT_EQ(std::memcmp(x.data(), y.data(), n * sizeof(float)), 0) << n;
  }
}

}  // namespace
}  // namespace mixme

namespace mixme {
namespace {

// fill_standard_normal_many must be fill_standard_normal stream by stream: the same normals
// and the same generator states afterwards, for any stream count (groups of 8 and a rest).
TEST(FillStandardNormal, ManyStreamsMatchOneStreamAtATimeBitForBit) {
  for (std::size_t streams : {1u, 3u, 8u, 11u}) {
    for (std::size_t n : {1u, 15u, 17u, 101u, 257u, 1000u}) {
      std::vector<Rng> one, many, baseline;
      for (std::size_t s = 0; s < streams; ++s) {
        one.push_back(Rng::stream(6, Purpose::kIsoline, n, s));
        many.push_back(one.back());
        baseline.push_back(one.back());
      }
      std::vector<std::vector<float>> x(streams, std::vector<float>(n)), y = x, z = x;
      std::vector<float*> y_out, z_out;
      for (std::size_t s = 0; s < streams; ++s) {
        fill_standard_normal(one[s], x[s].data(), n);
        y_out.push_back(y[s].data());
        z_out.push_back(z[s].data());
      }
      fill_standard_normal_many(many.data(), y_out.data(), streams, n);
      detail::fill_standard_normal_many_baseline(baseline.data(), z_out.data(), streams, n);
      for (std::size_t s = 0; s < streams; ++s) {
        EXPECT_EQ(std::memcmp(x[s].data(), y[s].data(), n * sizeof(float)), 0) << streams << n;
        EXPECT_EQ(std::memcmp(x[s].data(), z[s].data(), n * sizeof(float)), 0) << streams << n;
        const std::uint64_t next = one[s].next();
        EXPECT_EQ(many[s].next(), next);
        EXPECT_EQ(baseline[s].next(), next);
      }
    }
  }
}

}  // namespace
}  // namespace mixme

namespace mixme {
namespace {

// The AVX2 Box-Muller against the baseline copy on every input that matters: all 2^23 radius
// values (the top 23 bits of the radius word) and all 2^25 angle values (2 bits of quadrant, 23
// of position), the low bits of both words, which neither reads, set to varying junk. The AVX2
// copy computes some steps differently (gaussian.cc says why they give the same bits); this
// checks that for every word, not only for the words of a few fills.
TEST(BoxMuller, Avx2CopyMatchesBaselineOnEveryRadiusAndAngle) {
  constexpr std::size_t kAll = std::size_t{1} << 25, kChunk = std::size_t{1} << 16;
  std::vector<std::uint32_t> radius(kChunk), angle(kChunk);
  std::vector<float> c0(kChunk), s0(kChunk), c1(kChunk), s1(kChunk);
  std::size_t mismatches = 0;
  for (std::size_t first = 0; first < kAll; first += kChunk) {
    for (std::size_t p = 0; p < kChunk; ++p) {
      const auto i = static_cast<std::uint32_t>(first + p);
      // i -> i * odd mod 2^23 is a bijection: each radius value 4 times, each with other angles.
      const std::uint32_t r = (i * 0x9e3779b1u) & 0x7fffffu;
      radius[p] = (r << 9) | (i * 0x85ebca6bu >> 23);
      angle[p] = (i << 7) | (i * 0xc2b2ae35u >> 25);
    }
    // Odd count: the last pairs go through the scalar rest of the AVX2 copy.
    const std::size_t count = first + kChunk == kAll ? kChunk - 3 : kChunk;
    detail::box_muller_baseline(radius.data(), angle.data(), count, c0.data(), s0.data());
    detail::box_muller_avx2(radius.data(), angle.data(), count, c1.data(), s1.data());
    if (std::memcmp(c0.data(), c1.data(), count * sizeof(float)) != 0 ||
        std::memcmp(s0.data(), s1.data(), count * sizeof(float)) != 0) {
      ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0u);
}

}  // namespace
}  // namespace mixme
