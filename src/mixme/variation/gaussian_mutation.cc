#include "mixme/variation/gaussian_mutation.h"

#include <algorithm>
#include <cstddef>
#include <limits>

#include "mixme/variation/cpu_dispatch.h"
#include "mixme/variation/gaussian.h"

namespace mixme {
namespace {

constexpr std::size_t kChunk = 16 * kNormalBlock;

inline __attribute__((always_inline)) void add_noise(const Gene* __restrict x,
                                                     const float* __restrict noise, float sigma,
                                                     std::size_t n, Gene* __restrict out) {
  for (std::size_t i = 0; i < n; ++i) out[i] = x[i] + sigma * noise[i];
}

// Up to kLockstepStreams children; noise is drawn in chunks so the stack buffer stays small.
inline __attribute__((always_inline)) void run_group(std::size_t count, const Gene* const* x,
                                                     Gene* const* child, std::size_t n, float sigma,
                                                     Rng* rngs) {
  alignas(64) float noise[kLockstepStreams][kChunk];
  float* outs[kLockstepStreams];
  for (std::size_t k = 0; k < count; ++k) outs[k] = noise[k];
  for (std::size_t start = 0; start < n; start += kChunk) {
    const std::size_t len = std::min(kChunk, n - start);
    fill_standard_normal_many(rngs, outs, count, len);
    for (std::size_t k = 0; k < count; ++k) {
      add_noise(x[k] + start, noise[k], sigma, len, child[k] + start);
    }
  }
}

inline __attribute__((always_inline)) void run_many(std::size_t count, const Gene* const* x,
                                                    Gene* const* child, std::size_t n, float sigma,
                                                    Rng* rngs) {
  for (std::size_t k = 0; k < count; k += kLockstepStreams) {
    run_group(std::min(kLockstepStreams, count - k), x + k, child + k, n, sigma, rngs + k);
  }
}

MIXME_TARGET_AVX2 void run_many_avx2(std::size_t count, const Gene* const* x, Gene* const* child,
                                     std::size_t n, float sigma, Rng* rngs) {
  run_many(count, x, child, n, sigma, rngs);
}
MIXME_TARGET_AVX512 void run_many_avx512(std::size_t count, const Gene* const* x,
                                         Gene* const* child, std::size_t n, float sigma,
                                         Rng* rngs) {
  run_many(count, x, child, n, sigma, rngs);
}

void make(const OperatorCall& call) {
  gaussian_mutation_many(call.count, call.parents, call.children, call.layout->total(),
                         call.params->gaussian_sigma, call.rngs);
}

constexpr OperatorParam kParams[] = {
    {"gaussian.sigma", "Gaussian mutation: standard deviation added to every gene",
     &VariationParams::gaussian_sigma, 0.0, std::numeric_limits<double>::infinity()},
};

}  // namespace

void gaussian_mutation(std::span<const Gene> parent, std::span<Gene> child, double sigma,
                       Rng& rng) {
  const Gene* x = parent.data();
  Gene* out = child.data();
  gaussian_mutation_many(1, &x, &out, child.size(), sigma, &rng);
}

void gaussian_mutation_many(std::size_t count, const Gene* const* parent, Gene* const* child,
                            std::size_t n, double sigma, Rng* rngs) {
  if (n == 0) return;
  const float s = static_cast<float>(sigma);
  switch (simd_level()) {
    case SimdLevel::kAvx512:
      run_many_avx512(count, parent, child, n, s, rngs);
      break;
    case SimdLevel::kAvx2:
      run_many_avx2(count, parent, child, n, s, rngs);
      break;
    case SimdLevel::kBaseline:
      run_many(count, parent, child, n, s, rngs);
      break;
  }
}

constinit const OperatorDef kGaussianMutationOperator = {
    .name = "gaussian",
    .help = "batch share of Gaussian mutation (default: 0)",
    .purpose = Purpose::kGaussian,
    .max_group = kLockstepStreams,
    .make = make,
    .params = kParams,
};

}  // namespace mixme
