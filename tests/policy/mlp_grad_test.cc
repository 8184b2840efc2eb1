#include "mixme/policy/mlp_grad.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mixme/core/rng.h"
#include "mixme/policy/adam.h"
#include "mixme/policy/mlp.h"
#include "mixme/policy/mlp_shape.h"

namespace mixme {
namespace {

std::vector<float> uniform_floats(std::size_t n, double lo, double hi, std::uint64_t seed) {
  Rng rng = Rng::stream(seed, Purpose::kTask, 7, 0);
  std::vector<float> x(n);
  for (float& v : x) v = static_cast<float>(rng.uniform(lo, hi));
  return x;
}

std::vector<Gene> lecun(const MlpShape& shape, std::uint64_t seed) {
  std::vector<Gene> params(shape.parameter_count());
  Rng rng = Rng::stream(seed, Purpose::kInitialTeams, 0, 0);
  lecun_uniform_init(shape, rng, params.data());
  // Non-zero biases, so their gradients and the ReLU masks are exercised off the origin.
  for (std::size_t l = 0; l < shape.num_layers(); ++l) {
    for (std::size_t o = 0; o < shape.layer_outputs(l); ++o) {
      params[shape.bias_offset(l) + o] = static_cast<Gene>(rng.uniform(-0.2, 0.2));
    }
  }
  return params;
}

// Double-precision reference of the MLP on one input: ReLU hidden layers, tanh or linear head.
std::vector<double> reference(const MlpShape& shape, MlpHead head, const std::vector<double>& p,
                              const double* input) {
  std::vector<double> x(input, input + shape.input), y;
  for (std::size_t l = 0; l < shape.num_layers(); ++l) {
    const std::size_t in = shape.layer_inputs(l), out = shape.layer_outputs(l);
    y.assign(out, 0.0);
    for (std::size_t o = 0; o < out; ++o) {
      double acc = p[shape.bias_offset(l) + o];
      for (std::size_t i = 0; i < in; ++i) acc += x[i] * p[shape.kernel_offset(l) + i * out + o];
      const bool hidden = l + 1 < shape.num_layers();
      y[o] = hidden ? std::max(0.0, acc) : (head == MlpHead::kTanh ? std::tanh(acc) : acc);
    }
    x.swap(y);
  }
  return x;
}

// L = sum_b sum_o c[b, o] * y[b, o] in double: its gradient w.r.t. the outputs is c.
double reference_loss(const MlpShape& shape, MlpHead head, const std::vector<double>& p,
                      const std::vector<double>& inputs, const std::vector<float>& c,
                      std::size_t batch) {
  double loss = 0.0;
  for (std::size_t b = 0; b < batch; ++b) {
    const std::vector<double> y = reference(shape, head, p, inputs.data() + b * shape.input);
    for (std::size_t o = 0; o < shape.output; ++o) loss += c[b * shape.output + o] * y[o];
  }
  return loss;
}

struct GradCase {
  std::string name;
  MlpShape shape;
  MlpHead head;
  std::size_t batch;
  std::size_t stride = 1;  // checks every stride-th gene and input (wide cases: a sample)
};

void PrintTo(const GradCase& c, std::ostream* os) { *os << c.name; }

class MlpGradCheck : public ::testing::TestWithParam<GradCase> {};

// Float32 analytic gradients against central differences of the double reference
// (h = 1e-6: truncation error ~h^2, rounding ~1e-16 / h, both far below the tolerance).
// Tolerance |g - fd| <= 1e-4 + 1e-3 |fd|: each float gradient entry is a sum of at most a few
// hundred O(1) products, each rounded at 2^-24 relative, so its error is ~1e-5 at most;
// 1e-4 leaves a margin and still catches any wrong term (an error of one product, O(1e-2)
// here). A ReLU kink within h of an input would break the difference quotient; with seeded
// random inputs none is.
TEST_P(MlpGradCheck, ParametersAndInputsMatchFiniteDifferences) {
  const GradCase& gc = GetParam();
  const MlpShape& shape = gc.shape;
  const std::size_t batch = gc.batch;
  const std::vector<Gene> params = lecun(shape, 11);
  const std::vector<float> input = uniform_floats(batch * shape.input, -2.0, 2.0, 12);
  const std::vector<float> upstream = uniform_floats(batch * shape.output, -1.0, 1.0, 13);

  MlpGrad net(shape, gc.head);
  std::vector<float> out(batch * shape.output);
  net.forward(params.data(), input.data(), batch, out.data());
  std::vector<Gene> grad(shape.parameter_count(), -7.0f);
  std::vector<float> grad_in(batch * shape.input, -7.0f);
  net.backward(upstream.data(), grad.data(), grad_in.data());

  std::vector<double> p(params.begin(), params.end());
  std::vector<double> x(input.begin(), input.end());
  // The forward outputs themselves.
  for (std::size_t b = 0; b < batch; ++b) {
    const std::vector<double> y = reference(shape, gc.head, p, x.data() + b * shape.input);
    for (std::size_t o = 0; o < shape.output; ++o) {
      EXPECT_NEAR(out[b * shape.output + o], y[o], 1e-5 * (1.0 + std::abs(y[o])));
    }
  }
  const double h = 1e-6;
  const auto tol = [](double fd) { return 1e-4 + 1e-3 * std::abs(fd); };
  // Central differences of the reference loss in every stride-th entry of v (p or x).
  const auto expect_gradient = [&](auto& v, const auto& analytic, const char* what) {
    for (std::size_t j = 0; j < v.size(); j += gc.stride) {
      const auto keep = v[j];
      v[j] = keep + h;
      const double up = reference_loss(shape, gc.head, p, x, upstream, batch);
      v[j] = keep - h;
      const double down = reference_loss(shape, gc.head, p, x, upstream, batch);
      v[j] = keep;
      const double fd = (up - down) / (2 * h);
      ASSERT_NEAR(analytic[j], fd, tol(fd)) << gc.name << " " << what << " " << j;
    }
  };
  expect_gradient(p, grad, "gene");
  expect_gradient(x, grad_in, "input");
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, MlpGradCheck,
    ::testing::Values(GradCase{"h1_tanh_b1", MlpShape{5, {7}, 3}, MlpHead::kTanh, 1},
                      GradCase{"h1_tanh_b17", MlpShape{5, {7}, 3}, MlpHead::kTanh, 17},
                      GradCase{"h1_linear_b1", MlpShape{6, {9}, 1}, MlpHead::kLinear, 1},
                      GradCase{"h1_linear_b17", MlpShape{6, {9}, 1}, MlpHead::kLinear, 17},
                      GradCase{"h2_tanh_b1", MlpShape{7, {8, 5}, 3}, MlpHead::kTanh, 1},
                      GradCase{"h2_tanh_b17", MlpShape{7, {8, 5}, 3}, MlpHead::kTanh, 17},
                      GradCase{"h2_linear_b1", MlpShape{23, {20, 18}, 1}, MlpHead::kLinear, 1},
                      GradCase{"h2_linear_b17", MlpShape{23, {20, 18}, 1}, MlpHead::kLinear, 17},
                      // Widths past 64 floats: the kernel's 4-vector column blocks, their
                      // one-vector remainder and a row remainder (batch 6 = 4 + 2); every 7th
                      // gene (7 is coprime to the 16-float blocks, so all offsets are hit).
                      GradCase{"wide_linear_b17", MlpShape{23, {70, 40}, 1}, MlpHead::kLinear, 17,
                               7},
                      GradCase{"wide_tanh_b6", MlpShape{17, {66, 130}, 6}, MlpHead::kTanh, 6, 7}),
    [](const ::testing::TestParamInfo<GradCase>& info) { return info.param.name; });

// Inputs only (no parameter gradient), as the actor gradient through a fixed critic asks.
TEST(MlpGradTest, InputGradientAloneEqualsTheFullBackward) {
  const MlpShape shape{23, {32, 32}, 1};
  const std::size_t batch = 9;
  const std::vector<Gene> params = lecun(shape, 3);
  const std::vector<float> input = uniform_floats(batch * shape.input, -1.0, 1.0, 4);
  const std::vector<float> ones(batch, 1.0f);
  MlpGrad net(shape, MlpHead::kLinear);
  std::vector<float> q(batch), full(batch * shape.input), alone(batch * shape.input);
  std::vector<Gene> grad(shape.parameter_count());
  net.forward(params.data(), input.data(), batch, q.data());
  net.backward(ones.data(), grad.data(), full.data());
  net.backward(ones.data(), nullptr, alone.data());
  EXPECT_EQ(full, alone);
}

// The tanh head equals the engine's forward pass (Mlp, range [-1, 1]) and the linear head its
// preactivation: same accumulation order, so bit for bit on FMA targets, within float
// rounding of tanh elsewhere.
TEST(MlpGradTest, ForwardMatchesTheEngineMlp) {
  const MlpShape shape{17, {64, 64}, 6};
  const std::size_t batch = 5;
  const std::vector<Gene> params = lecun(shape, 21);
  const std::vector<float> input = uniform_floats(batch * shape.input, -3.0, 3.0, 22);
  const std::vector<double> low(6, -1.0), high(6, 1.0);
  MlpGrad tanh_net(shape, MlpHead::kTanh), linear_net(shape, MlpHead::kLinear);
  std::vector<float> t(batch * 6), pre(batch * 6);
  tanh_net.forward(params.data(), input.data(), batch, t.data());
  linear_net.forward(params.data(), input.data(), batch, pre.data());
  Mlp mlp(shape, low, high);
  mlp.set_parameters(params.data());
  for (std::size_t b = 0; b < batch; ++b) {
    double action[6], ref[6];
    mlp.forward(input.data() + b * shape.input, action);
    mlp_forward_reference(shape, params.data(), input.data() + b * shape.input, low.data(),
                          high.data(), ref);
    for (std::size_t o = 0; o < 6; ++o) {
      EXPECT_NEAR(t[b * 6 + o], action[o], 1e-6);
      EXPECT_NEAR(scale_action(pre[b * 6 + o], -1.0, 1.0), ref[o], 1e-12);
    }
  }
}

TEST(MlpGradTest, BackwardNeedsAForward) {
  MlpGrad net(MlpShape{2, {4}, 1}, MlpHead::kLinear);
  const float up = 1.0f;
  EXPECT_THROW(net.backward(&up, nullptr, nullptr), std::logic_error);
}

TEST(MlpGradTest, BatchRowsAreIndependent) {
  const MlpShape shape{4, {16}, 2};
  const std::vector<Gene> params = lecun(shape, 5);
  const std::vector<float> input = uniform_floats(17 * 4, -1.0, 1.0, 6);
  MlpGrad net(shape, MlpHead::kTanh);
  std::vector<float> all(17 * 2), one(2);
  net.forward(params.data(), input.data(), 17, all.data());
  for (std::size_t b = 0; b < 17; ++b) {
    net.forward(params.data(), input.data() + b * 4, 1, one.data());
    EXPECT_EQ(one[0], all[b * 2]);
    EXPECT_EQ(one[1], all[b * 2 + 1]);
  }
}

// y = sin(x) on [-pi, pi] with a 1-16-1 MLP (linear head), full-batch MSE, Adam lr 1e-2:
// seeded, so the same loss every run; the loss falls at least 10x in 2000 steps.
TEST(MlpGradTest, FitsASineWave) {
  const MlpShape shape{1, {16}, 1};
  const std::size_t batch = 64;
  std::vector<float> x(batch), y(batch);
  for (std::size_t b = 0; b < batch; ++b) {
    x[b] = static_cast<float>(-M_PI + 2.0 * M_PI * b / (batch - 1));
    y[b] = static_cast<float>(std::sin(x[b]));
  }
  std::vector<Gene> params(shape.parameter_count());
  Rng rng = Rng::stream(2026, Purpose::kInitialTeams, 0, 0);
  lecun_uniform_init(shape, rng, params.data());
  MlpGrad net(shape, MlpHead::kLinear);
  Adam adam(params.size(), AdamConfig{1e-2});
  std::vector<float> out(batch), up(batch);
  std::vector<Gene> grad(params.size());
  const auto step = [&]() {
    net.forward(params.data(), x.data(), batch, out.data());
    double loss = 0.0;
    for (std::size_t b = 0; b < batch; ++b) {
      const double e = out[b] - y[b];
      loss += e * e / batch;
      up[b] = static_cast<float>(2.0 * e / batch);
    }
    net.backward(up.data(), grad.data(), nullptr);
    adam.step(params.data(), grad.data());
    return loss;
  };
  const double first = step();
  double last = first;
  for (int i = 1; i < 2000; ++i) last = step();
  EXPECT_LT(last, first / 10.0) << "first " << first << " last " << last;
}

}  // namespace
}  // namespace mixme
