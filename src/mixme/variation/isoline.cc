#include "mixme/variation/isoline.h"

#include <algorithm>
#include <cstddef>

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

MIXME_TARGET_AVX2 void run_avx2(const Gene* x1, const Gene* x2, Gene* child, std::size_t n,
                                float iso, float line_sigma, Rng& rng) {
  run(x1, x2, child, n, iso, line_sigma, rng);
}

}  // namespace

void isoline(std::span<const Gene> x1, std::span<const Gene> x2, std::span<Gene> child,
             double iso_sigma, double line_sigma, Rng& rng) {
  const float iso = static_cast<float>(iso_sigma), line = static_cast<float>(line_sigma);
  if (use_avx2()) {
    run_avx2(x1.data(), x2.data(), child.data(), child.size(), iso, line, rng);
  } else {
    run(x1.data(), x2.data(), child.data(), child.size(), iso, line, rng);
  }
}

}  // namespace mixme
