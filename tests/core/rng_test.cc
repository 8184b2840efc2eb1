#include "mixme/core/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

namespace mixme {
namespace {

TEST(RngTest, SameStreamNameRepeatsBitForBit) {
  Rng a = Rng::stream(42, Purpose::kMutation, 7, 3);
  Rng b = Rng::stream(42, Purpose::kMutation, 7, 3);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next(), b.next());
}

TEST(RngTest, DistinctStreamNamesDiffer) {
  std::set<std::uint64_t> first;
  for (std::uint64_t seed : {0, 1}) {
    for (Purpose p : {Purpose::kMutation, Purpose::kIsoline}) {
      for (std::uint64_t a = 0; a < 4; ++a) {
        for (std::uint64_t b = 0; b < 4; ++b) first.insert(Rng::stream(seed, p, a, b).next());
      }
    }
  }
  EXPECT_EQ(first.size(), 2u * 2u * 4u * 4u);
  // Swapping a and b names another stream.
  EXPECT_NE(Rng::stream(1, Purpose::kParents, 2, 5).next(),
            Rng::stream(1, Purpose::kParents, 5, 2).next());
}

TEST(RngTest, UniformMomentsAndRange) {
  Rng rng(123);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_NEAR(sum2 / n - mean * mean, 1.0 / 12.0, 0.002);
}

TEST(RngTest, BelowCoversRangeUniformly) {
  Rng rng(9);
  std::vector<int> counts(7, 0);
  const int n = 70000;
  for (int i = 0; i < n; ++i) {
    const auto k = rng.below(7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  for (int c : counts) EXPECT_NEAR(c, n / 7.0, 5 * std::sqrt(n / 7.0));
}

TEST(RngTest, NormalMoments) {
  Rng rng(5);
  const int n = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = rng.normal();
    sum += z;
    sum2 += z * z;
    sum4 += z * z * z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.02);
  EXPECT_NEAR(sum4 / n, 3.0, 0.1);  // Gaussian kurtosis
}

}  // namespace
}  // namespace mixme

namespace mixme {
namespace {

TEST(RngTest, StreamAtAPrefixIsTheNamedStream) {
  for (std::uint64_t b : {0ull, 1ull, 554ull, 1ull << 40}) {
    Rng named = Rng::stream(9, Purpose::kIsoline, 77, b);
    Rng split = Rng::stream_at(Rng::stream_prefix(9, Purpose::kIsoline, 77), b);
    for (int i = 0; i < 10; ++i) EXPECT_EQ(named.next(), split.next()) << b;
  }
}

TEST(RngTest, SetStateContinuesTheStream) {
  Rng a = Rng::stream(3, Purpose::kParents, 1, 2);
  Rng b(0);
  a.next();
  std::uint64_t state[4];
  a.get_state(state);
  b.set_state(state);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.next(), b.next());
}

}  // namespace
}  // namespace mixme
