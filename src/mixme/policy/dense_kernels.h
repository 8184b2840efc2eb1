#pragma once
// The SIMD kernels behind Mlp::forward (dense_kernels.cc, Highway runtime dispatch).

#include <cstddef>
#include <cstdint>
#include <string>

namespace mixme {

// One dense layer in packed form. kernel: [in x padded_out] row-major (row i = the weights
// from input i), padded columns zero; bias: [padded_out], padding zero. Both aligned to the
// vector size; padded_out is a multiple of simd_float_lanes().
struct PackedLayer {
  const float* kernel = nullptr;
  const float* bias = nullptr;
  std::size_t in = 0;
  std::size_t padded_out = 0;
  bool relu = false;
};

// Runs the layers in order from `input` (layers[0].in floats, any alignment), ping-ponging
// between the aligned buffers a and b (each >= every padded_out floats); returns the buffer
// holding the last layer's pre-activations (padding entries are 0).
const float* run_packed_layers(const PackedLayer* layers, std::size_t num_layers,
                               const float* input, float* a, float* b);

// Float lanes of the dispatched target's vector.
std::size_t simd_float_lanes();
// Name of the dispatched Highway target.
std::string simd_target_name();

}  // namespace mixme
