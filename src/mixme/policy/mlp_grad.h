#pragma once
// Differentiable MLPs: a batched forward pass that keeps its activations and the matching
// backward pass, for the engine's MLP (layout and ReLU hidden layers as in mlp_shape.h).
//
// The output head is tanh (a policy: y = tanh(pre) in [-1, 1]; Mlp::forward then maps it
// affinely onto the actuator range, which the caller folds into its upstream gradient) or
// linear (a critic's Q head: y = pre). Everything is float32 and batch-major: row b of the
// input is transition b. Parameters and their gradients are in the gene layout of
// mlp_shape.h, so a gradient step is a plain loop over the genes (adam.h).
//
// Forward/backward run on grad_gemm (grad_kernels.h, Highway runtime dispatch); the workspace
// grows to the largest batch seen and is reused, so a training loop allocates
// nothing after its first step. Results are deterministic: every sum has a fixed order
// (fused multiply-adds in increasing index order), so on FMA targets they are identical
// for every vector width. Not thread-safe: one MlpGrad per thread.

#include <cstddef>
#include <vector>

#include "hwy/aligned_allocator.h"
#include "mixme/core/types.h"
#include "mixme/policy/mlp_shape.h"

namespace mixme {

enum class MlpHead { kTanh, kLinear };

class MlpGrad {
 public:
  // Throws InputError for an invalid shape.
  MlpGrad(MlpShape shape, MlpHead head);

  const MlpShape& shape() const { return shape_; }
  MlpHead head() const { return head_; }

  // Runs the MLP with parameters `params` (shape().parameter_count() genes) on `batch`
  // inputs (input: batch x shape().input floats, row-major) and writes the outputs (batch x
  // shape().output floats). Keeps the parameters (packed) and every activation for
  // backward(). The hidden layers equal Mlp's ReLU layers; the output is pre-tanh accumulated
  // in the same order, so tanh(output) matches mlp_forward_reference's preactivation.
  void forward(const Gene* params, const float* input, std::size_t batch, float* output);

  // After forward(): given d(loss)/d(outputs) (batch x shape().output floats, the batch of
  // the last forward), writes d(loss)/d(params) into grad_params (parameter_count() genes,
  // overwritten; nullptr skips the parameter gradient) and, if grad_input is not nullptr,
  // d(loss)/d(inputs) into it (batch x shape().input floats). The loss is whatever the
  // upstream gradient says: for a mean over the batch, scale grad_output by 1 / batch.
  // Throws std::logic_error before the first forward().
  void backward(const float* grad_output, Gene* grad_params, float* grad_input);

  std::size_t batch() const { return batch_; }

 private:
  void reserve(std::size_t batch);

  MlpShape shape_;
  MlpHead head_;
  std::size_t unit_ = 16;
  std::vector<std::size_t> width_;   // per activation (0 = input, l + 1 = layer l's output)
  std::vector<std::size_t> padded_;  // width_ rounded up to unit_
  // Packed parameters: per layer the kernel [in x padded(out)], its transpose
  // [out x padded(in)] and the bias [padded(out)]; padding zero.
  hwy::AlignedFreeUniquePtr<float[]> params_;
  std::vector<float*> kernel_, kernel_t_, bias_;
  // Per activation a: batch x padded_[a] floats (activation 0 is the input, copied).
  std::size_t capacity_ = 0, batch_ = 0;
  std::vector<hwy::AlignedFreeUniquePtr<float[]>> act_;
  // Backward scratch: two gradient buffers of the widest padded width, the transpose of one
  // activation (widest x batch), and one layer's kernel gradient.
  hwy::AlignedFreeUniquePtr<float[]> grad_a_, grad_b_, act_t_, grad_kernel_;
  bool have_forward_ = false;
};

}  // namespace mixme
