#include "mixme/policy/adam.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "mixme/core/error.h"

namespace mixme {
namespace {

// Two steps by hand (lr 0.1, b1 0.9, b2 0.999, eps 1e-8), p0 = (1, -2):
// g1 = (0.5, -1): m = (0.05, -0.1), v = (2.5e-4, 1e-3), m^ = g1, v^ = g1^2,
//   p1 = p0 - 0.1 g1 / (|g1| + eps) = (0.900000002, -1.900000001).
// g2 = (0.1, 0.2): m = (0.055, -0.07), v = (2.5975e-4, 1.039e-3),
//   m^ = m / 0.19, v^ = v / 0.001999, p2 = p1 - 0.1 m^ / (sqrt(v^) + eps)
//   = (0.819695906, -1.848897394).
TEST(AdamTest, TwoStepsByHand) {
  Adam adam(2, AdamConfig{0.1});
  std::vector<Gene> p = {1.0f, -2.0f};
  const std::vector<Gene> g1 = {0.5f, -1.0f}, g2 = {0.1f, 0.2f};
  adam.step(p.data(), g1.data());
  EXPECT_NEAR(p[0], 0.900000002, 1e-6);
  EXPECT_NEAR(p[1], -1.900000001, 1e-6);
  EXPECT_NEAR(adam.first_moment()[0], 0.05, 1e-8);
  EXPECT_NEAR(adam.second_moment()[1], 1e-3, 1e-10);
  adam.step(p.data(), g2.data());
  EXPECT_NEAR(p[0], 0.819695906, 1e-6);
  EXPECT_NEAR(p[1], -1.848897394, 1e-6);
  EXPECT_NEAR(adam.first_moment()[1], -0.07, 1e-8);
  EXPECT_NEAR(adam.second_moment()[0], 2.5975e-4, 1e-10);
  EXPECT_EQ(adam.steps(), 2u);
}

// The vector lanes and the one-lane tail apply the same operations: 37 genes in one optimiser
// equal 37 optimisers of one gene each, bit for bit.
TEST(AdamTest, VectorAndTailAgree) {
  std::vector<Gene> p(37), g(37);
  for (std::size_t i = 0; i < 37; ++i) {
    p[i] = 0.01f * static_cast<float>(i) - 0.2f;
    g[i] = std::sin(static_cast<float>(i));
  }
  std::vector<Gene> q = p;
  Adam all(37, AdamConfig{3e-4});
  std::vector<Adam> one(37, Adam(1, AdamConfig{3e-4}));
  for (int s = 0; s < 3; ++s) {
    all.step(p.data(), g.data());
    for (std::size_t i = 0; i < 37; ++i) one[i].step(&q[i], &g[i]);
  }
  EXPECT_EQ(p, q);
}

TEST(AdamTest, DefaultsAreQDaxs) {
  const AdamConfig c;
  EXPECT_EQ(c.beta1, 0.9);
  EXPECT_EQ(c.beta2, 0.999);
  EXPECT_EQ(c.epsilon, 1e-8);
  EXPECT_EQ(kAdamCriticLearningRate, 3e-4);
  EXPECT_EQ(kAdamPolicyGradientLearningRate, 1e-3);
}

TEST(AdamTest, SaveLoadResumesBitForBit) {
  const std::vector<Gene> g = {0.3f, -0.7f, 1.5f};
  Adam a(3, AdamConfig{3e-4});
  std::vector<Gene> pa = {0.1f, 0.2f, 0.3f};
  a.step(pa.data(), g.data());
  std::stringstream buf;
  a.save(buf);
  Adam b(3);
  b.load(buf);
  EXPECT_TRUE(a == b);
  EXPECT_EQ(b.config().learning_rate, 3e-4);
  std::vector<Gene> pb = pa;
  a.step(pa.data(), g.data());
  b.step(pb.data(), g.data());
  EXPECT_EQ(pa, pb);
  a.reset();
  EXPECT_EQ(a.steps(), 0u);
}

TEST(AdamTest, LoadRejectsBadState) {
  Adam a(3);
  std::stringstream bad("not an adam state at all, no");
  EXPECT_THROW(a.load(bad), InputError);
  std::stringstream other;
  Adam(4).save(other);
  EXPECT_THROW(a.load(other), InputError);
  std::stringstream full;
  Adam(3).save(full);
  std::stringstream truncated(full.str().substr(0, full.str().size() - 1));
  EXPECT_THROW(a.load(truncated), InputError);
  EXPECT_THROW(Adam(3, AdamConfig{0.0}), InputError);
  EXPECT_THROW(Adam(3, AdamConfig{1e-3, 1.0}), InputError);
}

}  // namespace
}  // namespace mixme
