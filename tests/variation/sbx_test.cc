#include "mixme/variation/sbx.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace mixme {
namespace {

TEST(Sbx, BetaFollowsDebsFormula) {
  EXPECT_DOUBLE_EQ(sbx_beta(0.5, 15.0), 1.0);
  EXPECT_DOUBLE_EQ(sbx_beta(0.0, 2.0), 0.0);
  EXPECT_DOUBLE_EQ(sbx_beta(0.25, 1.0), std::sqrt(0.5));          // (2u)^(1/2)
  EXPECT_DOUBLE_EQ(sbx_beta(0.75, 1.0), std::sqrt(2.0));          // (1 / (2 (1 - u)))^(1/2)
  EXPECT_DOUBLE_EQ(sbx_beta(0.9, 0.0), 1.0 / (2.0 * (1 - 0.9)));  // eta 0: exponent 1
}

TEST(Sbx, ChildrenSpreadAroundTheParentsMidpoint) {
  // rate 1: every gene crossed. x1 = -1, x2 = 1, so a child gene is -b or +b with equal
  // probability: mean 0, half of the genes inside [-1, 1] (P(b <= 1) = 1/2), and a larger
  // eta keeps children closer to the parents (|c| near 1).
  const std::size_t n = 20000;
  std::vector<Gene> x1(n, -1.0f), x2(n, 1.0f), child(n);
  for (double eta : {2.0, 15.0}) {
    Rng rng = Rng::stream(2, Purpose::kSbx, 1, static_cast<std::uint64_t>(eta));
    sbx(x1, x2, child, eta, 1.0, rng);
    double sum = 0.0, spread = 0.0;
    std::size_t inside = 0, positive = 0;
    for (Gene c : child) {
      sum += c;
      spread += std::abs(std::abs(double(c)) - 1.0);
      inside += std::abs(c) <= 1.0f;
      positive += c > 0.0f;
    }
    // Binomial(n, 1/2) counts: standard error sqrt(n) / 2 = 71.
    EXPECT_NEAR(double(inside) / n, 0.5, 0.02) << eta;
    EXPECT_NEAR(double(positive) / n, 0.5, 0.02) << eta;
    EXPECT_LT(std::abs(sum / n), 0.05) << eta;
    if (eta == 15.0) EXPECT_LT(spread / n, 0.1);
    if (eta == 2.0) EXPECT_GT(spread / n, 0.2);
  }
}

TEST(Sbx, RateIsTheFractionOfCrossedGenes) {
  const std::size_t n = 20000;
  std::vector<Gene> x1(n, 0.25f), x2(n, -0.5f), child(n);
  Rng rng(3);
  sbx(x1, x2, child, 15.0, 0.3, rng);
  const auto kept = std::count(child.begin(), child.end(), 0.25f);
  EXPECT_NEAR(double(n - kept) / n, 0.3, 0.02);
  Rng rng0(3);
  sbx(x1, x2, child, 15.0, 0.0, rng0);
  EXPECT_EQ(child, x1);
}

TEST(Sbx, EqualParentsGiveTheParent) {
  std::vector<Gene> x(100, 0.125f), child(100);
  Rng rng(4);
  sbx(x, x, child, 15.0, 1.0, rng);
  EXPECT_EQ(child, x);
}

TEST(Sbx, DeterministicInTheStream) {
  std::vector<Gene> x1(64), x2(64), a(64), b(64);
  for (std::size_t i = 0; i < 64; ++i) {
    x1[i] = 0.01f * i;
    x2[i] = -0.02f * i;
  }
  Rng ra = Rng::stream(5, Purpose::kSbx, 2, 3), rb = Rng::stream(5, Purpose::kSbx, 2, 3);
  sbx(x1, x2, a, 15.0, 0.5, ra);
  sbx(x1, x2, b, 15.0, 0.5, rb);
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace mixme
