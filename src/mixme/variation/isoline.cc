#include "mixme/variation/isoline.h"

#include <algorithm>
#include <cstddef>

#include "mixme/variation/gaussian.h"

namespace mixme {

void isoline(std::span<const Gene> x1, std::span<const Gene> x2, std::span<Gene> child,
             double iso_sigma, double line_sigma, Rng& rng) {
  const float line = static_cast<float>(line_sigma * rng.normal());
  const float iso = static_cast<float>(iso_sigma);
  constexpr std::size_t kChunk = 8 * kNormalBlock;
  float noise[kChunk];
  const std::size_t n = child.size();
  for (std::size_t start = 0; start < n; start += kChunk) {
    const std::size_t len = std::min(kChunk, n - start);
    fill_standard_normal(rng, noise, len);
    const Gene* a = x1.data() + start;
    const Gene* b = x2.data() + start;
    Gene* out = child.data() + start;
    for (std::size_t i = 0; i < len; ++i) {
      out[i] = a[i] + iso * noise[i] + line * (b[i] - a[i]);
    }
  }
}

}  // namespace mixme
