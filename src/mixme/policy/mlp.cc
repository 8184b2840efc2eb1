#include "mixme/policy/mlp.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "mixme/core/error.h"

namespace mixme {

namespace {

std::size_t round_up(std::size_t n, std::size_t unit) { return (n + unit - 1) / unit * unit; }

}  // namespace

Mlp::Mlp(MlpShape shape, std::vector<double> action_low, std::vector<double> action_high)
    : shape_(std::move(shape)), low_(std::move(action_low)), high_(std::move(action_high)) {
  shape_.validate();
  if (low_.size() != shape_.output || high_.size() != shape_.output) {
    throw InputError("policy: " + std::to_string(shape_.output) + " outputs but " +
                     std::to_string(low_.size()) + " lower and " + std::to_string(high_.size()) +
                     " upper action bounds");
  }
  for (std::size_t o = 0; o < shape_.output; ++o) {
    if (!(low_[o] < high_[o])) {
      throw InputError("policy: action bounds of output " + std::to_string(o) +
                       " are not an interval (low " + std::to_string(low_[o]) + ", high " +
                       std::to_string(high_[o]) + ")");
    }
  }
  // Every block starts on a vector boundary because every size is a multiple of the lanes.
  const std::size_t lanes = simd_float_lanes();
  std::size_t total = 0, widest = 0;
  std::vector<std::size_t> offsets;
  for (std::size_t l = 0; l < shape_.num_layers(); ++l) {
    const std::size_t padded = round_up(shape_.layer_outputs(l), lanes);
    offsets.push_back(total);
    total += (shape_.layer_inputs(l) + 1) * padded;
    widest = std::max(widest, padded);
  }
  packed_ = hwy::AllocateAligned<float>(total);
  std::fill(packed_.get(), packed_.get() + total, 0.0f);
  activation_ = hwy::AllocateAligned<float>(2 * widest);
  std::fill(activation_.get(), activation_.get() + 2 * widest, 0.0f);
  buffer_a_ = activation_.get();
  buffer_b_ = activation_.get() + widest;
  for (std::size_t l = 0; l < shape_.num_layers(); ++l) {
    PackedLayer layer;
    layer.in = shape_.layer_inputs(l);
    layer.padded_out = round_up(shape_.layer_outputs(l), lanes);
    layer.kernel = packed_.get() + offsets[l];
    layer.bias = layer.kernel + layer.in * layer.padded_out;
    layer.relu = l + 1 < shape_.num_layers();
    layers_.push_back(layer);
  }
}

void Mlp::set_parameters(const Gene* params) {
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    const std::size_t in = shape_.layer_inputs(l);
    const std::size_t out = shape_.layer_outputs(l);
    const std::size_t padded = layers_[l].padded_out;
    float* kernel = const_cast<float*>(layers_[l].kernel);
    float* bias = const_cast<float*>(layers_[l].bias);
    const Gene* src_kernel = params + shape_.kernel_offset(l);
    for (std::size_t i = 0; i < in; ++i) {
      std::copy(src_kernel + i * out, src_kernel + (i + 1) * out, kernel + i * padded);
    }
    const Gene* src_bias = params + shape_.bias_offset(l);
    std::copy(src_bias, src_bias + out, bias);
  }
}

void Mlp::forward(const float* input, double* action) {
  const float* pre = run_packed_layers(layers_.data(), layers_.size(), input, buffer_a_, buffer_b_);
  for (std::size_t o = 0; o < shape_.output; ++o) {
    action[o] = scale_action(pre[o], low_[o], high_[o]);
  }
}

void mlp_forward_reference(const MlpShape& shape, const Gene* params, const float* input,
                           const double* action_low, const double* action_high, double* action) {
  std::vector<float> x(input, input + shape.input), y;
  for (std::size_t l = 0; l < shape.num_layers(); ++l) {
    const std::size_t in = shape.layer_inputs(l);
    const std::size_t out = shape.layer_outputs(l);
    const Gene* kernel = params + shape.kernel_offset(l);
    const Gene* bias = params + shape.bias_offset(l);
    y.assign(out, 0.0f);
    for (std::size_t o = 0; o < out; ++o) {
      float acc = bias[o];
      for (std::size_t i = 0; i < in; ++i) acc = std::fma(x[i], kernel[i * out + o], acc);
      const bool hidden = l + 1 < shape.num_layers();
      y[o] = hidden ? std::max(0.0f, acc) : acc;  // ReLU as the SIMD Max: NaN -> 0
    }
    x.swap(y);
  }
  for (std::size_t o = 0; o < shape.output; ++o) {
    action[o] = scale_action(x[o], action_low[o], action_high[o]);
  }
}

std::string mlp_simd_target() { return simd_target_name(); }
std::size_t mlp_simd_lanes() { return simd_float_lanes(); }

}  // namespace mixme
