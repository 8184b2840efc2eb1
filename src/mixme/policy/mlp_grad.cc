#include "mixme/policy/mlp_grad.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "mixme/policy/grad_kernels.h"

namespace mixme {

namespace {

std::size_t round_up(std::size_t n, std::size_t unit) { return (n + unit - 1) / unit * unit; }

hwy::AlignedFreeUniquePtr<float[]> zeros(std::size_t n) {
  auto p = hwy::AllocateAligned<float>(std::max<std::size_t>(n, 1));
  std::fill(p.get(), p.get() + std::max<std::size_t>(n, 1), 0.0f);
  return p;
}

}  // namespace

MlpGrad::MlpGrad(MlpShape shape, MlpHead head) : shape_(std::move(shape)), head_(head) {
  shape_.validate();
  unit_ = grad_pad_unit();
  const std::size_t layers = shape_.num_layers();
  width_.push_back(shape_.input);
  for (std::size_t l = 0; l < layers; ++l) width_.push_back(shape_.layer_outputs(l));
  for (std::size_t w : width_) padded_.push_back(round_up(w, unit_));
  std::size_t total = 0;
  std::vector<std::size_t> offsets;
  for (std::size_t l = 0; l < layers; ++l) {
    offsets.push_back(total);
    total += width_[l] * padded_[l + 1] + width_[l + 1] * padded_[l] + padded_[l + 1];
  }
  params_ = zeros(total);
  for (std::size_t l = 0; l < layers; ++l) {
    float* base = params_.get() + offsets[l];
    kernel_.push_back(base);
    kernel_t_.push_back(base + width_[l] * padded_[l + 1]);
    bias_.push_back(base + width_[l] * padded_[l + 1] + width_[l + 1] * padded_[l]);
  }
  std::size_t widest_in = 0, widest_out = 0;
  for (std::size_t l = 0; l < layers; ++l) {
    widest_in = std::max(widest_in, width_[l]);
    widest_out = std::max(widest_out, padded_[l + 1]);
  }
  grad_kernel_ = zeros(widest_in * widest_out);
  act_.resize(layers + 1);
}

void MlpGrad::reserve(std::size_t batch) {
  if (batch <= capacity_) return;
  const std::size_t widest = *std::max_element(padded_.begin(), padded_.end());
  for (std::size_t a = 0; a < act_.size(); ++a) act_[a] = zeros(batch * padded_[a]);
  grad_a_ = zeros(batch * widest);
  grad_b_ = zeros(batch * widest);
  act_t_ = zeros(batch * widest);
  capacity_ = batch;
}

void MlpGrad::forward(const Gene* params, const float* input, std::size_t batch, float* output) {
  const std::size_t layers = shape_.num_layers();
  for (std::size_t l = 0; l < layers; ++l) {
    const std::size_t in = width_[l], out = width_[l + 1];
    const Gene* kernel = params + shape_.kernel_offset(l);
    const Gene* bias = params + shape_.bias_offset(l);
    for (std::size_t i = 0; i < in; ++i) {
      std::copy(kernel + i * out, kernel + (i + 1) * out, kernel_[l] + i * padded_[l + 1]);
      for (std::size_t o = 0; o < out; ++o) kernel_t_[l][o * padded_[l] + i] = kernel[i * out + o];
    }
    std::copy(bias, bias + out, bias_[l]);
  }
  reserve(batch);
  batch_ = batch;
  const std::size_t in0 = width_[0], ld0 = padded_[0];
  for (std::size_t b = 0; b < batch; ++b) {
    std::copy(input + b * in0, input + (b + 1) * in0, act_[0].get() + b * ld0);
  }
  for (std::size_t l = 0; l < layers; ++l) {
    grad_gemm(batch, padded_[l + 1], width_[l], act_[l].get(), padded_[l], kernel_[l],
              padded_[l + 1], act_[l + 1].get(), padded_[l + 1], bias_[l],
              /*relu=*/l + 1 < layers, /*accumulate=*/false);
  }
  float* y = act_[layers].get();
  const std::size_t out = width_[layers], ld = padded_[layers];
  for (std::size_t b = 0; b < batch; ++b) {
    float* row = y + b * ld;
    if (head_ == MlpHead::kTanh) {
      for (std::size_t o = 0; o < out; ++o) row[o] = std::tanh(row[o]);
    }
    std::copy(row, row + out, output + b * out);
  }
  have_forward_ = true;
}

void MlpGrad::backward(const float* grad_output, Gene* grad_params, float* grad_input) {
  if (!have_forward_) throw std::logic_error("MlpGrad::backward called before forward");
  const std::size_t layers = shape_.num_layers();
  const std::size_t batch = batch_;
  float* g = grad_a_.get();
  float* next = grad_b_.get();
  {
    const std::size_t out = width_[layers], ld = padded_[layers];
    const float* y = act_[layers].get();
    std::fill(g, g + batch * ld, 0.0f);
    for (std::size_t b = 0; b < batch; ++b) {
      for (std::size_t o = 0; o < out; ++o) {
        const float up = grad_output[b * out + o];
        const float t = y[b * ld + o];
        g[b * ld + o] = head_ == MlpHead::kTanh ? up * (1.0f - t * t) : up;
      }
    }
  }
  for (std::size_t l = layers; l-- > 0;) {
    const std::size_t in = width_[l], out = width_[l + 1];
    const std::size_t ld_in = padded_[l], ld_out = padded_[l + 1];
    if (grad_params != nullptr) {
      // dW = X^T g: X^T (in x batch) is a transposed copy of the layer's input.
      const float* x = act_[l].get();
      float* xt = act_t_.get();
      for (std::size_t b = 0; b < batch; ++b) {
        for (std::size_t i = 0; i < in; ++i) xt[i * batch + b] = x[b * ld_in + i];
      }
      grad_gemm(in, ld_out, batch, xt, batch, g, ld_out, grad_kernel_.get(), ld_out, nullptr, false,
                false);
      Gene* dk = grad_params + shape_.kernel_offset(l);
      for (std::size_t i = 0; i < in; ++i) {
        std::copy(grad_kernel_.get() + i * ld_out, grad_kernel_.get() + i * ld_out + out,
                  dk + i * out);
      }
      Gene* db = grad_params + shape_.bias_offset(l);
      std::fill(db, db + out, 0.0f);
      for (std::size_t b = 0; b < batch; ++b) {
        const float* row = g + b * ld_out;
        for (std::size_t o = 0; o < out; ++o) db[o] += row[o];
      }
    }
    if (l == 0 && grad_input == nullptr) break;
    // d(loss)/d(layer input) = g W^T, through the transposed kernel (out x padded(in)).
    grad_gemm(batch, ld_in, out, g, ld_out, kernel_t_[l], ld_in, next, ld_in, nullptr, false,
              false);
    if (l > 0) {
      // Through the ReLU of the layer below: its output is 0 exactly where it was clamped.
      const float* h = act_[l].get();
      for (std::size_t e = 0; e < batch * ld_in; ++e) next[e] = h[e] > 0.0f ? next[e] : 0.0f;
    } else {
      for (std::size_t b = 0; b < batch; ++b) {
        std::copy(next + b * ld_in, next + b * ld_in + in, grad_input + b * in);
      }
    }
    std::swap(g, next);
  }
}

}  // namespace mixme
