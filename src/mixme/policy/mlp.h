#pragma once
// One agent's MLP at run time: hidden layers ReLU, output tanh mapped onto [low, high] per
// output. set_parameters() repacks the genes (layout in mlp_shape.h) once into a padded,
// aligned buffer; forward() then runs a Highway SIMD kernel chosen for the CPU at run time
// and allocates nothing.
//
// Each output is accumulated as bias + sum_i x_i * w_io in increasing i with fused
// multiply-adds, so on FMA targets (AVX2, AVX-512, NEON, SVE) the SIMD result equals the
// scalar reference bit for bit, whatever the vector width.

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "hwy/aligned_allocator.h"
#include "mixme/core/types.h"
#include "mixme/policy/dense_kernels.h"
#include "mixme/policy/mlp_shape.h"

namespace mixme {

class Mlp {
 public:
  // action_low/high: per output, the range that tanh's [-1, 1] is mapped onto.
  // Throws InputError for an invalid shape or bounds of the wrong size.
  Mlp(MlpShape shape, std::vector<double> action_low, std::vector<double> action_high);

  const MlpShape& shape() const { return shape_; }
  const std::vector<double>& action_low() const { return low_; }
  const std::vector<double>& action_high() const { return high_; }

  // Loads shape().parameter_count() genes.
  void set_parameters(const Gene* params);
  // input: shape().input floats; action: shape().output values in [low, high].
  void forward(const float* input, double* action);

 private:
  MlpShape shape_;
  std::vector<double> low_, high_;
  hwy::AlignedFreeUniquePtr<float[]> packed_;      // per layer: kernel, then bias (padded)
  hwy::AlignedFreeUniquePtr<float[]> activation_;  // two buffers of the widest padded layer
  std::vector<PackedLayer> layers_;                // views into packed_
  float* buffer_a_ = nullptr;
  float* buffer_b_ = nullptr;
};

// The plain scalar reference of Mlp::forward, reading the genes in their stored layout.
void mlp_forward_reference(const MlpShape& shape, const Gene* params, const float* input,
                           const double* action_low, const double* action_high, double* action);

// tanh output t in [-1, 1] -> low + (t + 1) / 2 * (high - low); shared by both paths.
inline double scale_action(float preactivation, double low, double high) {
  const double t = std::tanh(static_cast<double>(preactivation));
  return low + 0.5 * (t + 1.0) * (high - low);
}

// The Highway target the forward pass runs on, e.g. "AVX3", "AVX2", "SSE4".
std::string mlp_simd_target();
// Float lanes of that target's vectors (the padding unit of the packed layers).
std::size_t mlp_simd_lanes();

}  // namespace mixme
