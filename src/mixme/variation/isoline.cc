#include "mixme/variation/isoline.h"

#include <algorithm>
#include <cstddef>
#include <limits>

#include "mixme/variation/cpu_dispatch.h"
#include "mixme/variation/gaussian.h"

namespace mixme {
namespace {

constexpr std::size_t kChunk = 16 * kNormalBlock;

inline __attribute__((always_inline)) void combine(const Gene* __restrict a,
                                                   const Gene* __restrict b,
                                                   const float* __restrict noise, float iso,
                                                   float line, std::size_t n,
                                                   Gene* __restrict out) {
  for (std::size_t i = 0; i < n; ++i) out[i] = a[i] + iso * noise[i] + line * (b[i] - a[i]);
}

// The whole operator per target (cpu_dispatch.h); noise is drawn in chunks so the stack
// buffer stays small. The first draw of the first chunk is the line scalar.
inline __attribute__((always_inline)) void run(const Gene* x1, const Gene* x2, Gene* child,
                                               std::size_t n, float iso, float line_sigma,
                                               Rng& rng) {
  if (n == 0) return;
  float noise[kChunk + 1];
  float line = 0.0f;
  for (std::size_t start = 0; start < n; start += kChunk) {
    const std::size_t len = std::min(kChunk, n - start);
    const float* z = noise;
    if (start == 0) {
      fill_standard_normal(rng, noise, len + 1);
      line = line_sigma * noise[0];
      z = noise + 1;
    } else {
      fill_standard_normal(rng, noise, len);
    }
    combine(x1 + start, x2 + start, z, iso, line, len, child + start);
  }
}

// run() for up to kLockstepStreams children at once.
inline __attribute__((always_inline)) void run_group(std::size_t count, const Gene* const* x1,
                                                     const Gene* const* x2, Gene* const* child,
                                                     std::size_t n, float iso, float line_sigma,
                                                     Rng* rngs) {
  if (n == 0) return;
  alignas(64) float noise[kLockstepStreams][kChunk + 16];
  float* outs[kLockstepStreams];
  for (std::size_t k = 0; k < count; ++k) outs[k] = noise[k];
  float line[kLockstepStreams] = {};
  for (std::size_t start = 0; start < n; start += kChunk) {
    const std::size_t len = std::min(kChunk, n - start);
    const std::size_t first = start == 0 ? 1 : 0;
    fill_standard_normal_many(rngs, outs, count, len + first);
    for (std::size_t k = 0; k < count; ++k) {
      if (start == 0) line[k] = line_sigma * noise[k][0];
      combine(x1[k] + start, x2[k] + start, noise[k] + first, iso, line[k], len, child[k] + start);
    }
  }
}

inline __attribute__((always_inline)) void run_many(std::size_t count, const Gene* const* x1,
                                                    const Gene* const* x2, Gene* const* child,
                                                    std::size_t n, float iso, float line_sigma,
                                                    Rng* rngs) {
  for (std::size_t k = 0; k < count; k += kLockstepStreams) {
    run_group(std::min(kLockstepStreams, count - k), x1 + k, x2 + k, child + k, n, iso, line_sigma,
              rngs + k);
  }
}

MIXME_TARGET_AVX2 void run_avx2(const Gene* x1, const Gene* x2, Gene* child, std::size_t n,
                                float iso, float line_sigma, Rng& rng) {
  run(x1, x2, child, n, iso, line_sigma, rng);
}
MIXME_TARGET_AVX512 void run_avx512(const Gene* x1, const Gene* x2, Gene* child, std::size_t n,
                                    float iso, float line_sigma, Rng& rng) {
  run(x1, x2, child, n, iso, line_sigma, rng);
}
// AVX2: a child of at most one chunk is combined as its normals are made
// (detail::isoline_group_avx2: the same normals, the same operations per gene, no noise
// buffer); longer children go chunk by chunk as above.
MIXME_TARGET_AVX2 void run_many_avx2(std::size_t count, const Gene* const* x1,
                                     const Gene* const* x2, Gene* const* child, std::size_t n,
                                     float iso, float line_sigma, Rng* rngs) {
  static_assert(kChunk <= detail::kIsolineGroupMaxGenes);
  if (n > kChunk) {
    run_many(count, x1, x2, child, n, iso, line_sigma, rngs);
    return;
  }
  for (std::size_t k = 0; k < count; k += kLockstepStreams) {
    detail::isoline_group_avx2(std::min(kLockstepStreams, count - k), x1 + k, x2 + k, child + k, n,
                               iso, line_sigma, rngs + k);
  }
}
MIXME_TARGET_AVX512 void run_many_avx512(std::size_t count, const Gene* const* x1,
                                         const Gene* const* x2, Gene* const* child, std::size_t n,
                                         float iso, float line_sigma, Rng* rngs) {
  run_many(count, x1, x2, child, n, iso, line_sigma, rngs);
}

}  // namespace

void isoline(std::span<const Gene> x1, std::span<const Gene> x2, std::span<Gene> child,
             double iso_sigma, double line_sigma, Rng& rng) {
  const float iso = static_cast<float>(iso_sigma), line = static_cast<float>(line_sigma);
  switch (simd_level()) {
    case SimdLevel::kAvx512:
      run_avx512(x1.data(), x2.data(), child.data(), child.size(), iso, line, rng);
      break;
    case SimdLevel::kAvx2:
      run_avx2(x1.data(), x2.data(), child.data(), child.size(), iso, line, rng);
      break;
    case SimdLevel::kBaseline:
      run(x1.data(), x2.data(), child.data(), child.size(), iso, line, rng);
      break;
  }
}

void isoline_many(std::size_t count, const Gene* const* x1, const Gene* const* x2,
                  Gene* const* child, std::size_t n, double iso_sigma, double line_sigma,
                  Rng* rngs) {
  const float iso = static_cast<float>(iso_sigma), line = static_cast<float>(line_sigma);
  switch (simd_level()) {
    case SimdLevel::kAvx512:
      run_many_avx512(count, x1, x2, child, n, iso, line, rngs);
      break;
    case SimdLevel::kAvx2:
      run_many_avx2(count, x1, x2, child, n, iso, line, rngs);
      break;
    case SimdLevel::kBaseline:
      run_many(count, x1, x2, child, n, iso, line, rngs);
      break;
  }
}

namespace {

void make(const OperatorCall& call) {
  const Gene* x1[kLockstepStreams];
  const Gene* x2[kLockstepStreams];
  for (std::size_t k = 0; k < call.count; ++k) {
    x1[k] = call.parents[2 * k];
    x2[k] = call.parents[2 * k + 1];
  }
  isoline_many(call.count, x1, x2, call.children, call.layout->total(), call.params->iso_sigma,
               call.params->line_sigma, call.rngs);
}

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr OperatorParam kParams[] = {
    {"iso_sigma", "isoline: isotropic Gaussian sigma", &VariationParams::iso_sigma, 0.0, kInf},
    {"line_sigma", "isoline: sigma along the line between parents", &VariationParams::line_sigma,
     0.0, kInf},
};

}  // namespace

constinit const OperatorDef kIsolineOperator = {
    .name = "isoline",
    .help = "batch share of isoline (default: method)",
    .parents = 2,
    .purpose = Purpose::kIsoline,
    .max_group = kLockstepStreams,
    .make = make,
    .params = kParams,
    .always_in_metrics = true,
};

}  // namespace mixme
