#include "mixme/variation/gaussian_mutation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

namespace mixme {
namespace {

std::vector<Gene> team(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Gene> x(n);
  for (auto& g : x) g = static_cast<Gene>(rng.uniform(-1.0, 1.0));
  return x;
}

TEST(GaussianMutation, PerturbationHasMeanZeroAndVarianceSigmaSquared) {
  // 200 children of 1,000 genes: 2e5 perturbations, so the sample mean has standard error
  // sigma / 447 and the sample variance relative standard error sqrt(2 / 2e5) = 0.3%.
  const double sigma = 0.05;
  const std::size_t n = 1000, children = 200;
  const auto parent = team(n, 1);
  std::vector<Gene> child(n);
  double sum = 0.0, sum_sq = 0.0;
  for (std::size_t c = 0; c < children; ++c) {
    Rng rng = Rng::stream(3, Purpose::kGaussian, 1, c);
    gaussian_mutation(parent, child, sigma, rng);
    for (std::size_t i = 0; i < n; ++i) {
      const double d = double(child[i]) - double(parent[i]);
      sum += d;
      sum_sq += d * d;
    }
  }
  const double count = double(n * children);
  const double mean = sum / count;
  const double var = sum_sq / count - mean * mean;
  EXPECT_LT(std::abs(mean), 4.0 * sigma / std::sqrt(count));
  EXPECT_NEAR(var / (sigma * sigma), 1.0, 0.015);
}

TEST(GaussianMutation, EveryGeneMovesIndependently) {
  const auto parent = team(500, 2);
  std::vector<Gene> child(500);
  Rng rng(7);
  gaussian_mutation(parent, child, 0.1, rng);
  std::size_t moved = 0;
  double lag_product = 0.0, sq = 0.0;
  for (std::size_t i = 0; i < 500; ++i) {
    moved += child[i] != parent[i];
    const double d = child[i] - parent[i];
    sq += d * d;
    if (i > 0) lag_product += d * (child[i - 1] - parent[i - 1]);
  }
  EXPECT_EQ(moved, 500u);
  EXPECT_LT(std::abs(lag_product / sq), 0.2);  // neighbouring perturbations uncorrelated
}

TEST(GaussianMutation, SigmaZeroCopiesTheParent) {
  const auto parent = team(300, 3);
  std::vector<Gene> child(300);
  Rng rng(1);
  gaussian_mutation(parent, child, 0.0, rng);
  EXPECT_EQ(child, parent);
}

TEST(GaussianMutation, LockstepGroupsGiveTheSameChildrenAndStreams) {
  // Every group size, including a partial last group and more than kLockstepStreams.
  const std::size_t n = 777;
  for (std::size_t count : {1u, 3u, 8u, 11u}) {
    std::vector<std::vector<Gene>> parents, one, many;
    std::vector<Rng> rngs_one, rngs_many;
    for (std::size_t k = 0; k < count; ++k) {
      parents.push_back(team(n, 10 + k));
      one.emplace_back(n);
      many.emplace_back(n);
      rngs_one.push_back(Rng::stream(4, Purpose::kGaussian, 2, k));
      rngs_many.push_back(Rng::stream(4, Purpose::kGaussian, 2, k));
    }
    std::vector<const Gene*> x;
    std::vector<Gene*> out;
    for (std::size_t k = 0; k < count; ++k) {
      gaussian_mutation(parents[k], one[k], 0.02, rngs_one[k]);
      x.push_back(parents[k].data());
      out.push_back(many[k].data());
    }
    gaussian_mutation_many(count, x.data(), out.data(), n, 0.02, rngs_many.data());
    for (std::size_t k = 0; k < count; ++k) {
      EXPECT_EQ(0, std::memcmp(one[k].data(), many[k].data(), n * sizeof(Gene))) << count;
      EXPECT_EQ(rngs_one[k].next(), rngs_many[k].next()) << count;
    }
  }
}

TEST(GaussianMutation, DeterministicInTheStream) {
  const auto parent = team(100, 5);
  std::vector<Gene> a(100), b(100);
  Rng ra = Rng::stream(1, Purpose::kGaussian, 4, 9), rb = Rng::stream(1, Purpose::kGaussian, 4, 9);
  gaussian_mutation(parent, a, 0.3, ra);
  gaussian_mutation(parent, b, 0.3, rb);
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace mixme
