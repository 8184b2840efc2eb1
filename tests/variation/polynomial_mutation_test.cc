#include "mixme/variation/polynomial_mutation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

namespace mixme {
namespace {

std::vector<Gene> uniform_genes(std::size_t n, double lo, double hi, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Gene> x(n);
  for (auto& g : x) g = static_cast<Gene>(rng.uniform(lo, hi));
  return x;
}

bool same_bits(Gene a, Gene b) { return std::memcmp(&a, &b, sizeof(Gene)) == 0; }

TEST(PolynomialDelta, MatchesHandComputedValues) {
  // x at the centre of [-0.5, 0.5]: d1 = d2 = 0.5; eta = 1 so p = 1/2.
  // r = 0.25: val = 0.5 + 0.5 * 0.5^2 = 0.625, dq = sqrt(0.625) - 1.
  EXPECT_NEAR(polynomial_delta(0.0, -0.5, 0.5, 1.0, 0.25), std::sqrt(0.625) - 1.0, 1e-15);
  // r = 0.75: val = 0.5 + 0.5 * 0.25 = 0.625, dq = 1 - sqrt(0.625).
  EXPECT_NEAR(polynomial_delta(0.0, -0.5, 0.5, 1.0, 0.75), 1.0 - std::sqrt(0.625), 1e-15);
  // At the lower bound a downward draw cannot move the gene; r -> 0 reaches exactly lo.
  EXPECT_DOUBLE_EQ(polynomial_delta(-0.5, -0.5, 0.5, 10.0, 0.3), 0.0);
  EXPECT_NEAR(0.2 + polynomial_delta(0.2, -0.5, 0.5, 10.0, 0.0), -0.5, 1e-12);
  EXPECT_NEAR(0.2 + polynomial_delta(0.2, -0.5, 0.5, 10.0, 1.0 - 1e-16), 0.5, 1e-9);
}

TEST(PolynomialMutation, InBoundsGenesStayInBounds) {
  VariationParams p;
  p.mutation_rate = 0.5;
  p.eta = 2.0;  // wide spread: many draws reach the bounds
  for (std::uint64_t trial = 0; trial < 200; ++trial) {
    auto x = uniform_genes(1000, p.gene_low, p.gene_high, trial);
    Rng rng = Rng::stream(1, Purpose::kMutation, trial, 0);
    polynomial_mutation(x, p, rng);
    for (Gene g : x) {
      ASSERT_GE(g, p.gene_low);
      ASSERT_LE(g, p.gene_high);
    }
  }
}

TEST(PolynomialMutation, ChangesAboutMutationRateOfTheGenesAndLeavesTheRestBitIdentical) {
  for (double rate : {0.02, 0.1, 0.5}) {
    VariationParams p;
    p.mutation_rate = rate;
    const std::size_t n = 100000;
    const auto parent = uniform_genes(n, p.gene_low, p.gene_high, 3);
    auto child = parent;
    Rng rng = Rng::stream(5, Purpose::kMutation, 1, 2);
    polynomial_mutation(child, p, rng);
    std::size_t changed = 0;
    for (std::size_t i = 0; i < n; ++i) changed += !same_bits(parent[i], child[i]);
    const double sd = std::sqrt(n * rate * (1 - rate));
    EXPECT_NEAR(static_cast<double>(changed), n * rate, 5 * sd) << "rate " << rate;
  }
}

TEST(PolynomialMutation, EveryPositionCanBeMutatedIncludingTheLast) {
  // Flaw 3 of the public code: whole rows were picked, so short layers never mutated.
  VariationParams p;
  p.mutation_rate = 0.1;
  const std::size_t n = 7;
  std::vector<int> hits(n, 0);
  for (std::uint64_t t = 0; t < 2000; ++t) {
    std::vector<Gene> x(n, 0.1f);
    Rng rng = Rng::stream(9, Purpose::kMutation, t, 0);
    polynomial_mutation(x, p, rng);
    for (std::size_t i = 0; i < n; ++i) hits[i] += x[i] != 0.1f;
  }
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(hits[i], 200, 60) << "gene " << i;
}

TEST(PolynomialMutation, RateZeroChangesNothingRateOneChangesEverything) {
  VariationParams p;
  const auto parent = uniform_genes(500, p.gene_low, p.gene_high, 4);
  auto child = parent;
  p.mutation_rate = 0.0;
  Rng rng(1);
  polynomial_mutation(child, p, rng);
  EXPECT_EQ(child, parent);
  p.mutation_rate = 1.0;
  polynomial_mutation(child, p, rng);
  std::size_t changed = 0;
  for (std::size_t i = 0; i < child.size(); ++i) changed += child[i] != parent[i];
  EXPECT_GE(changed, 495u);  // a draw may leave a gene in place (dq rounds to 0)
}

TEST(PolynomialMutation, LargerEtaGivesSmallerChanges) {
  double previous = 1e9;
  for (double eta : {2.0, 10.0, 50.0, 250.0}) {
    VariationParams p;
    p.mutation_rate = 1.0;
    p.eta = eta;
    const std::size_t n = 50000;
    std::vector<Gene> x(n, 0.0f);
    Rng rng = Rng::stream(2, Purpose::kMutation, 0, 0);
    polynomial_mutation(x, p, rng);
    double mean_abs = 0;
    for (Gene g : x) mean_abs += std::fabs(g);
    mean_abs /= n;
    EXPECT_LT(mean_abs, 0.7 * previous) << "eta " << eta;
    previous = mean_abs;
  }
}

TEST(PolynomialMutation, OutOfBoundsGenesAreNotTruncated) {
  VariationParams p;  // bounds [-0.5, 0.5]
  p.mutation_rate = 1.0;
  std::vector<Gene> x(2000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = i % 2 ? 2.0f : -2.0f;
  Rng rng(11);
  polynomial_mutation(x, p, rng);
  std::size_t moved = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (i % 2) {
      // Above the box: moves down by at most hi - lo, never onto the bound.
      EXPECT_LE(x[i], 2.0f);
      EXPECT_GE(x[i], 1.0f);
      moved += x[i] != 2.0f;
    } else {
      EXPECT_GE(x[i], -2.0f);
      EXPECT_LE(x[i], -1.0f);
    }
  }
  EXPECT_GT(moved, 300u);  // about half the draws move it
}

TEST(PolynomialMutation, DeterministicInTheStream) {
  VariationParams p;
  auto a = uniform_genes(3000, -1, 1, 8);
  auto b = a;
  Rng ra = Rng::stream(3, Purpose::kMutation, 4, 5);
  Rng rb = Rng::stream(3, Purpose::kMutation, 4, 5);
  polynomial_mutation(a, p, ra);
  polynomial_mutation(b, p, rb);
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(Gene)));
}

}  // namespace
}  // namespace mixme
