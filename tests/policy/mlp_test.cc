#include "mixme/policy/mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "hwy/targets.h"
#include "mixme/core/error.h"
#include "mixme/core/rng.h"
#include "mixme/policy/mlp_shape.h"

namespace mixme {
namespace {

std::vector<float> random_input(std::size_t n, std::uint64_t seed) {
  Rng rng = Rng::stream(seed, Purpose::kTask, 1, 0);
  std::vector<float> x(n);
  for (float& v : x) v = static_cast<float>(rng.uniform(-3.0, 3.0));
  return x;
}

std::vector<Gene> lecun(const MlpShape& shape, std::uint64_t seed) {
  std::vector<Gene> params(shape.parameter_count());
  Rng rng = Rng::stream(seed, Purpose::kInitialTeams, 0, 0);
  lecun_uniform_init(shape, rng, params.data());
  return params;
}

TEST(MlpShapeTest, ParameterCountAndLayout) {
  MlpShape shape{9, {64, 32}, 3};
  EXPECT_EQ(shape.num_layers(), 3u);
  EXPECT_EQ(shape.parameter_count(), 9u * 64 + 64 + 64 * 32 + 32 + 32 * 3 + 3);
  EXPECT_EQ(shape.kernel_offset(0), 0u);
  EXPECT_EQ(shape.bias_offset(0), 9u * 64);
  EXPECT_EQ(shape.kernel_offset(1), 9u * 64 + 64);
  EXPECT_EQ(shape.bias_offset(1), 9u * 64 + 64 + 64 * 32);
  EXPECT_EQ(shape.kernel_offset(2), 9u * 64 + 64 + 64 * 32 + 32);
  EXPECT_EQ(shape.bias_offset(2), shape.parameter_count() - 3);
  MlpShape linear{4, {}, 2};
  EXPECT_EQ(linear.parameter_count(), 4u * 2 + 2);
}

TEST(MlpShapeTest, RejectsEmptyLayers) {
  EXPECT_THROW((MlpShape{0, {64}, 1}.validate()), InputError);
  EXPECT_THROW((MlpShape{3, {64}, 0}.validate()), InputError);
  EXPECT_THROW((MlpShape{3, {64, 0}, 1}.validate()), InputError);
  EXPECT_NO_THROW((MlpShape{3, {}, 1}.validate()));
}

TEST(MlpShapeTest, LecunUniformBoundsAndZeroBiases) {
  MlpShape shape{17, {64, 64}, 6};
  const std::vector<Gene> params = lecun(shape, 3);
  for (std::size_t l = 0; l < shape.num_layers(); ++l) {
    const std::size_t in = shape.layer_inputs(l), out = shape.layer_outputs(l);
    const float limit = static_cast<float>(std::sqrt(3.0 / in));
    float max_abs = 0.0f;
    double sum_sq = 0.0;
    for (std::size_t k = 0; k < in * out; ++k) {
      const float w = params[shape.kernel_offset(l) + k];
      EXPECT_LE(std::abs(w), limit);
      max_abs = std::max(max_abs, std::abs(w));
      sum_sq += double(w) * w;
    }
    // The draws fill the interval: largest near the limit, variance near limit^2 / 3 = 1/in.
    EXPECT_GT(max_abs, 0.9f * limit) << "layer " << l;
    EXPECT_NEAR(sum_sq / (in * out), 1.0 / in, 0.25 / in) << "layer " << l;
    for (std::size_t o = 0; o < out; ++o) EXPECT_EQ(params[shape.bias_offset(l) + o], 0.0f);
  }
}

TEST(MlpShapeTest, InitIsDeterministicPerStream) {
  MlpShape shape{5, {8}, 2};
  EXPECT_EQ(lecun(shape, 1), lecun(shape, 1));
  EXPECT_NE(lecun(shape, 1), lecun(shape, 2));
}

// The stored layout is what the forward pass reads: set one weight and one bias by hand.
TEST(MlpTest, ForwardReadsDocumentedLayout) {
  MlpShape shape{3, {2}, 1};
  std::vector<Gene> params(shape.parameter_count(), 0.0f);
  // hidden_1 = relu(2 * x_2 + 0.5); out = tanh(3 * hidden_1 - 1)
  params[shape.kernel_offset(0) + 2 * 2 + 1] = 2.0f;  // input 2 -> hidden 1 (row-major [in x out])
  params[shape.bias_offset(0) + 1] = 0.5f;
  params[shape.kernel_offset(1) + 1 * 1 + 0] = 3.0f;  // hidden 1 -> output 0
  params[shape.bias_offset(1) + 0] = -1.0f;
  Mlp mlp(shape, {-1.0}, {1.0});
  mlp.set_parameters(params.data());
  const float x[3] = {0.7f, -2.0f, 0.25f};
  double action = 0.0;
  mlp.forward(x, &action);
  EXPECT_NEAR(action, std::tanh(3.0 * (2.0 * 0.25 + 0.5) - 1.0), 1e-6);
  const float negative[3] = {0.0f, 0.0f, -1.0f};  // relu clips the hidden unit to 0
  mlp.forward(negative, &action);
  EXPECT_NEAR(action, std::tanh(-1.0), 1e-6);
}

TEST(MlpTest, OutputsScaledToActionRange) {
  MlpShape shape{4, {16}, 3};
  std::vector<Gene> params = lecun(shape, 5);
  for (Gene& g : params) g *= 40.0f;  // saturate tanh
  const std::vector<double> low = {-0.4, 0.0, -2.0}, high = {0.4, 1.0, 6.0};
  Mlp mlp(shape, low, high);
  mlp.set_parameters(params.data());
  bool hit_low = false, hit_high = false;
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<float> x = random_input(4, trial);
    double a[3];
    mlp.forward(x.data(), a);
    for (int o = 0; o < 3; ++o) {
      EXPECT_GE(a[o], low[o]);
      EXPECT_LE(a[o], high[o]);
      hit_low |= a[o] < low[o] + 1e-3 * (high[o] - low[o]);
      hit_high |= a[o] > high[o] - 1e-3 * (high[o] - low[o]);
    }
  }
  EXPECT_TRUE(hit_low);
  EXPECT_TRUE(hit_high);
  // A zero network outputs tanh(0) = 0: the middle of each range.
  std::vector<Gene> zeros(shape.parameter_count(), 0.0f);
  mlp.set_parameters(zeros.data());
  double a[3];
  const std::vector<float> x = random_input(4, 1);
  mlp.forward(x.data(), a);
  for (int o = 0; o < 3; ++o) EXPECT_DOUBLE_EQ(a[o], 0.5 * (low[o] + high[o]));
}

TEST(MlpTest, RejectsBadBounds) {
  MlpShape shape{4, {16}, 2};
  EXPECT_THROW(Mlp(shape, {-1.0}, {1.0}), InputError);
  EXPECT_THROW(Mlp(shape, {-1.0, 1.0}, {1.0, 1.0}), InputError);
}

// SIMD kernel vs scalar reference over shapes that exercise every block width and padding.
TEST(MlpTest, SimdAgreesWithScalarReference) {
  const bool fma_target = mlp_simd_target() != "SSE4" && mlp_simd_target() != "SSSE3" &&
                          mlp_simd_target() != "EMU128" && mlp_simd_target() != "SCALAR";
  const std::vector<MlpShape> shapes = {{9, {64, 64}, 1}, {17, {64, 64}, 6},   {242, {64, 64}, 9},
                                        {3, {16}, 2},     {11, {256, 256}, 3}, {5, {37, 129}, 17},
                                        {1, {}, 1},       {27, {128, 32}, 8}};
  for (const MlpShape& shape : shapes) {
    const std::vector<Gene> params = lecun(shape, shape.input * 131 + shape.output);
    std::vector<double> low(shape.output, -1.0), high(shape.output, 1.0);
    low[0] = -0.4;
    high[0] = 0.4;
    Mlp mlp(shape, low, high);
    mlp.set_parameters(params.data());
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<float> x = random_input(shape.input, trial);
      std::vector<double> simd(shape.output), scalar(shape.output);
      mlp.forward(x.data(), simd.data());
      mlp_forward_reference(shape, params.data(), x.data(), low.data(), high.data(), scalar.data());
      for (std::size_t o = 0; o < shape.output; ++o) {
        EXPECT_NEAR(simd[o], scalar[o], 1e-5) << "in " << shape.input << " out " << o;
        if (fma_target) EXPECT_EQ(simd[o], scalar[o]) << "target " << mlp_simd_target();
      }
    }
  }
}

// Every target compiled into the binary (SSE4, AVX2, AVX-512, ...) that this CPU runs.
TEST(MlpTest, EveryCompiledTargetAgreesWithScalarReference) {
  const MlpShape shape{17, {64, 64}, 6};
  const std::vector<Gene> params = lecun(shape, 11);
  const std::vector<double> low(6, -1.0), high(6, 1.0);
  const std::vector<float> x = random_input(shape.input, 3);
  std::vector<double> scalar(6);
  mlp_forward_reference(shape, params.data(), x.data(), low.data(), high.data(), scalar.data());
  int tested = 0;
  for (std::int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    EXPECT_EQ(mlp_simd_target(), hwy::TargetName(target));
    Mlp mlp(shape, low, high);
    mlp.set_parameters(params.data());
    std::vector<double> simd(6);
    mlp.forward(x.data(), simd.data());
    const std::string name = hwy::TargetName(target);
    const bool fma = name.rfind("AVX", 0) == 0 || name == "NEON" || name.rfind("SVE", 0) == 0;
    for (int o = 0; o < 6; ++o) {
      EXPECT_NEAR(simd[o], scalar[o], 1e-5) << name;
      if (fma) EXPECT_EQ(simd[o], scalar[o]) << name;  // same FMA sequence per output
    }
    ++tested;
  }
  hwy::SetSupportedTargetsForTest(0);
  EXPECT_GE(tested, 1);
}

TEST(MlpTest, ReportsDispatchedTarget) {
  EXPECT_FALSE(mlp_simd_target().empty());
  EXPECT_GE(mlp_simd_lanes(), 1u);
}

}  // namespace
}  // namespace mixme
