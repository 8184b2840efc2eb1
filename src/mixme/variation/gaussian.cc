#include "mixme/variation/gaussian.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

#include "mixme/variation/cpu_dispatch.h"

namespace mixme {
namespace {

constexpr std::size_t kPairs = kNormalBlock / 2;

// pick ? a : b through bit masks (pick is 0 or 1), which the vectoriser accepts.
inline float select(std::uint32_t pick, float a, float b) {
  const std::uint32_t mask = 0u - pick;
  return std::bit_cast<float>((std::bit_cast<std::uint32_t>(a) & mask) |
                              (std::bit_cast<std::uint32_t>(b) & ~mask));
}

// Natural log of u in (0, 1]: u = m 2^e with m in [sqrt(1/2), sqrt(2)), then
// ln m = 2 atanh(t), t = (m - 1) / (m + 1), |t| < 0.172 (series to t^9, error < 1e-9).
inline float fast_log(float u) {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(u);
  std::int32_t e = static_cast<std::int32_t>(bits >> 23) - 127;
  float m = std::bit_cast<float>((bits & 0x007fffffu) | 0x3f800000u);
  const std::int32_t high = m > 1.41421356f;
  m = select(static_cast<std::uint32_t>(high), m * 0.5f, m);
  e += high;
  const float t = (m - 1.0f) / (m + 1.0f);
  const float t2 = t * t;
  const float series =
      1.0f + t2 * (1.0f / 3.0f + t2 * (1.0f / 5.0f + t2 * (1.0f / 7.0f + t2 * (1.0f / 9.0f))));
  return static_cast<float>(e) * 0.693147180f + 2.0f * t * series;
}

// sqrt(x) for normal x > 0 as x / sqrt(x), with 1 / sqrt(x) from the bit-level estimate
// and three Newton steps (relative error a few ulp). Used instead of sqrtf, whose errno
// path keeps GCC from vectorising the block loop.
inline float sqrt_positive(float x) {
  float y = std::bit_cast<float>(0x5f375a86u - (std::bit_cast<std::uint32_t>(x) >> 1));
  const float half_x = 0.5f * x;
  y = y * (1.5f - half_x * y * y);
  y = y * (1.5f - half_x * y * y);
  y = y * (1.5f - half_x * y * y);
  return x * y;
}

// Box-Muller on `count` pairs: pair p takes its radius from radius_bits[p] (top 23 bits)
// and its angle from angle_bits[p] (2 bits of quadrant, 23 bits of position inside it).
// One flat loop, so the vectorised iterations are independent and overlap in the core.
inline __attribute__((always_inline)) void box_muller(const std::uint32_t* __restrict radius_bits,
                                                      const std::uint32_t* __restrict angle_bits,
                                                      std::size_t count, float* __restrict cos_out,
                                                      float* __restrict sin_out) {
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t hi = radius_bits[k];
    const std::uint32_t lo = angle_bits[k];
    // u in [2^-24, 1 - 2^-24]: never 0 or 1, so r2 is finite and > 0.
    const float u = (static_cast<float>(static_cast<std::int32_t>(hi >> 9)) + 0.5f) * 0x1.0p-23f;
    const float r = sqrt_positive(-2.0f * fast_log(u));
    // Angle = quadrant * pi/2 + x with x uniform in (-pi/4, pi/4): uniform on the circle.
    const float f =
        (static_cast<float>(static_cast<std::int32_t>((lo >> 7) & 0x7fffffu)) + 0.5f) * 0x1.0p-23f -
        0.5f;
    const float x = f * 1.57079633f;
    const float x2 = x * x;
    const float s =
        x * (1.0f - x2 * (1.0f / 6.0f -
                          x2 * (1.0f / 120.0f - x2 * (1.0f / 5040.0f - x2 * (1.0f / 362880.0f)))));
    const float c =
        1.0f -
        x2 * (0.5f - x2 * (1.0f / 24.0f - x2 * (1.0f / 720.0f - x2 * (1.0f / 40320.0f -
                                                                      x2 * (1.0f / 3628800.0f)))));
    // Rotate (c, s) by q quarter turns: q odd swaps, q in {1, 2} negates the cosine,
    // q in {2, 3} negates the sine. Branch-free (sign-bit xor) so it vectorises.
    const std::uint32_t q = lo >> 30;
    const float a = select(q & 1u, s, c);
    const float b = select(q & 1u, c, s);
    const std::uint32_t cos_sign = ((q ^ (q >> 1)) & 1u) << 31;
    const std::uint32_t sin_sign = (q >> 1) << 31;
    cos_out[k] = r * std::bit_cast<float>(std::bit_cast<std::uint32_t>(a) ^ cos_sign);
    sin_out[k] = r * std::bit_cast<float>(std::bit_cast<std::uint32_t>(b) ^ sin_sign);
  }
}

// The fill loop, instantiated once per target (see cpu_dispatch.h). Each round makes P pairs
// (P a multiple of kNormalBlock / 2, at most kMaxPairs, just enough for what is left) from P
// rng words: of their 2P 32-bit halves in memory order the first P give the radii, the next
// P the angles. The round's 2P normals are its P cosines, then its P sines.
constexpr std::size_t kMaxPairs = 128;

inline __attribute__((always_inline)) void fill(Rng& rng, float* out, std::size_t n) {
  std::uint64_t words[kMaxPairs];
  std::uint32_t halves[2 * kMaxPairs];
  std::size_t done = 0;
  while (done < n) {
    const std::size_t left = n - done;
    const std::size_t blocks = (left + kNormalBlock - 1) / kNormalBlock;
    const std::size_t pairs = std::min(kMaxPairs, blocks * kPairs);
    for (std::size_t w = 0; w < pairs; ++w) words[w] = rng.next();
    std::memcpy(halves, words, pairs * sizeof(std::uint64_t));
    if (left >= 2 * pairs) {
      box_muller(halves, halves + pairs, pairs, out + done, out + done + pairs);
      done += 2 * pairs;
    } else {
      float tail[2 * kMaxPairs];
      box_muller(halves, halves + pairs, pairs, tail, tail + pairs);
      std::memcpy(out + done, tail, left * sizeof(float));
      done = n;
    }
  }
}

MIXME_TARGET_AVX2 void fill_avx2(Rng& rng, float* out, std::size_t n) { fill(rng, out, n); }

}  // namespace

namespace detail {
void fill_standard_normal_baseline(Rng& rng, float* out, std::size_t n) { fill(rng, out, n); }
}  // namespace detail

void fill_standard_normal(Rng& rng, float* out, std::size_t n) {
  if (use_avx2()) {
    fill_avx2(rng, out, n);
  } else {
    fill(rng, out, n);
  }
}

}  // namespace mixme
