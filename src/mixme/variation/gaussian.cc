#include "mixme/variation/gaussian.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

#include "mixme/variation/cpu_dispatch.h"

#if MIXME_AVX2_DISPATCH
#include <immintrin.h>
#endif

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

// P for a round with `left` normals still to make.
inline std::size_t round_pairs(std::size_t left) {
  const std::size_t blocks = (left + kNormalBlock - 1) / kNormalBlock;
  return std::min(kMaxPairs, blocks * kPairs);
}

// One round from its P words (as 2P halves): min(left, 2P) normals into out.
inline __attribute__((always_inline)) void round_normals(const std::uint32_t* halves,
                                                         std::size_t pairs, std::size_t left,
                                                         float* out) {
  if (left >= 2 * pairs) {
    box_muller(halves, halves + pairs, pairs, out, out + pairs);
  } else {
    float tail[2 * kMaxPairs];
    box_muller(halves, halves + pairs, pairs, tail, tail + pairs);
    std::memcpy(out, tail, left * sizeof(float));
  }
}

inline __attribute__((always_inline)) void fill(Rng& rng, float* out, std::size_t n) {
  alignas(64) std::uint32_t halves[2 * kMaxPairs];
  std::size_t done = 0;
  while (done < n) {
    const std::size_t left = n - done;
    const std::size_t pairs = round_pairs(left);
    for (std::size_t w = 0; w < pairs; ++w) {
      const std::uint64_t word = rng.next();
      std::memcpy(halves + 2 * w, &word, sizeof(word));  // low half first, as in memory
    }
    round_normals(halves, pairs, left, out + done);
    done += std::min(left, 2 * pairs);
  }
}

// xoshiro256++ (Rng::next) on kLockstepStreams states at once, lane s = stream s, in GCC
// vector types of W 64-bit lanes (the target's register: W = 8 is one zmm per state word with
// AVX-512, W = 4 one ymm with AVX2, W = 2 one xmm for the baseline), kLockstepStreams / W
// registers per state word. A vector type wider than the target's registers is split by GCC
// through the stack (the AVX2 copy of a 64-byte type cost about 135 instructions per step
// instead of about 32), so each copy uses its own width.
struct LockstepState {
  std::uint64_t s[4][kLockstepStreams];  // s[k][stream] = state word k of the stream
};

// The vector type of W 64-bit lanes (spelled out: GCC drops vector_size on a dependent alias).
template <std::size_t W>
struct LaneVector;
template <>
struct LaneVector<2> {
  typedef std::uint64_t type __attribute__((vector_size(16)));
};
template <>
struct LaneVector<4> {
  typedef std::uint64_t type __attribute__((vector_size(32)));
};
template <>
struct LaneVector<8> {
  typedef std::uint64_t type __attribute__((vector_size(64)));
};

// Writes words[w * kLockstepStreams + s], word w of stream s, for w < count.
template <std::size_t W>
inline __attribute__((always_inline)) void lockstep_words(LockstepState& st, std::size_t count,
                                                          std::uint64_t* __restrict words) {
  using Lanes = typename LaneVector<W>::type;
  static_assert(sizeof(Lanes) == 8 * W);
  constexpr std::size_t kGroups = kLockstepStreams / W;
  static_assert(kGroups * W == kLockstepStreams);
  Lanes s0[kGroups], s1[kGroups], s2[kGroups], s3[kGroups];
  for (std::size_t g = 0; g < kGroups; ++g) {
    std::memcpy(&s0[g], st.s[0] + g * W, sizeof(Lanes));
    std::memcpy(&s1[g], st.s[1] + g * W, sizeof(Lanes));
    std::memcpy(&s2[g], st.s[2] + g * W, sizeof(Lanes));
    std::memcpy(&s3[g], st.s[3] + g * W, sizeof(Lanes));
  }
  for (std::size_t w = 0; w < count; ++w) {
#pragma GCC unroll 8
    for (std::size_t g = 0; g < kGroups; ++g) {
      const Lanes sum = s0[g] + s3[g];
      const Lanes result = ((sum << 23) | (sum >> 41)) + s0[g];
      const Lanes t = s1[g] << 17;
      s2[g] ^= s0[g];
      s3[g] ^= s1[g];
      s1[g] ^= s2[g];
      s0[g] ^= s3[g];
      s2[g] ^= t;
      s3[g] = (s3[g] << 45) | (s3[g] >> 19);
      std::memcpy(words + w * kLockstepStreams + g * W, &result, sizeof(result));
    }
  }
  for (std::size_t g = 0; g < kGroups; ++g) {
    std::memcpy(st.s[0] + g * W, &s0[g], sizeof(Lanes));
    std::memcpy(st.s[1] + g * W, &s1[g], sizeof(Lanes));
    std::memcpy(st.s[2] + g * W, &s2[g], sizeof(Lanes));
    std::memcpy(st.s[3] + g * W, &s3[g], sizeof(Lanes));
  }
}

// Stream s's P words of a round as 2P halves in memory order: the first P/2 words (the radius
// halves) into radius[s * P, (s + 1) * P), the next P/2 (the angle halves) into angle[...].
// A transpose of the word-major rows words[w * kLockstepStreams + s]. Plain loops (the AVX-512
// copy is vectorised by GCC with vpermt2q).
inline __attribute__((always_inline)) void split_words(const std::uint64_t* __restrict words,
                                                       std::size_t streams, std::size_t pairs,
                                                       std::uint32_t* __restrict radius,
                                                       std::uint32_t* __restrict angle) {
  const std::uint64_t* angle_words = words + (pairs / 2) * kLockstepStreams;
  for (std::size_t s = 0; s < streams; ++s) {
    std::uint32_t* r = radius + s * pairs;
    std::uint32_t* a = angle + s * pairs;
    for (std::size_t w = 0; w < pairs / 2; ++w) {
      const std::uint64_t rw = words[w * kLockstepStreams + s];
      const std::uint64_t aw = angle_words[w * kLockstepStreams + s];
      r[2 * w] = static_cast<std::uint32_t>(rw);  // low half first, as in memory
      r[2 * w + 1] = static_cast<std::uint32_t>(rw >> 32);
      a[2 * w] = static_cast<std::uint32_t>(aw);
      a[2 * w + 1] = static_cast<std::uint32_t>(aw >> 32);
    }
  }
}

#if MIXME_AVX2_DISPATCH
// split_words in 4 x 4 blocks of 64-bit words (GCC leaves the strided loop above scalar for
// AVX2): rows w..w+3 of streams b..b+3 in, one 32-byte column per stream out. A word stored
// whole keeps its low half first, as r[2w], r[2w + 1] above. All 8 streams' rows are written
// (radius and angle have room for kLockstepStreams * P halves); only the first `streams` are read.
MIXME_TARGET_AVX2 inline void transpose_words_avx2(const std::uint64_t* __restrict rows,
                                                   std::size_t words_per_stream,
                                                   std::uint32_t* __restrict out,
                                                   std::size_t out_stride) {
  for (std::size_t b = 0; b < kLockstepStreams; b += 4) {
    for (std::size_t w = 0; w < words_per_stream; w += 4) {
      const std::uint64_t* p = rows + w * kLockstepStreams + b;
      const __m256i r0 = _mm256_load_si256(reinterpret_cast<const __m256i*>(p));
      const __m256i r1 = _mm256_load_si256(reinterpret_cast<const __m256i*>(p + kLockstepStreams));
      const __m256i r2 =
          _mm256_load_si256(reinterpret_cast<const __m256i*>(p + 2 * kLockstepStreams));
      const __m256i r3 =
          _mm256_load_si256(reinterpret_cast<const __m256i*>(p + 3 * kLockstepStreams));
      const __m256i t0 = _mm256_unpacklo_epi64(r0, r1);  // r0[0] r1[0] r0[2] r1[2]
      const __m256i t1 = _mm256_unpackhi_epi64(r0, r1);  // r0[1] r1[1] r0[3] r1[3]
      const __m256i t2 = _mm256_unpacklo_epi64(r2, r3);
      const __m256i t3 = _mm256_unpackhi_epi64(r2, r3);
      std::uint32_t* o = out + b * out_stride + 2 * w;
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(o), _mm256_permute2x128_si256(t0, t2, 0x20));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(o + out_stride),
                          _mm256_permute2x128_si256(t1, t3, 0x20));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(o + 2 * out_stride),
                          _mm256_permute2x128_si256(t0, t2, 0x31));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(o + 3 * out_stride),
                          _mm256_permute2x128_si256(t1, t3, 0x31));
    }
  }
}

MIXME_TARGET_AVX2 inline void split_words_avx2(const std::uint64_t* __restrict words,
                                               std::size_t /*streams*/, std::size_t pairs,
                                               std::uint32_t* __restrict radius,
                                               std::uint32_t* __restrict angle) {
  // pairs is a multiple of kNormalBlock / 2 = 8, so pairs / 2 words is a multiple of 4.
  transpose_words_avx2(words, pairs / 2, radius, pairs);
  transpose_words_avx2(words + (pairs / 2) * kLockstepStreams, pairs / 2, angle, pairs);
}
#else
inline void split_words_avx2(const std::uint64_t* words, std::size_t streams, std::size_t pairs,
                             std::uint32_t* radius, std::uint32_t* angle) {
  split_words(words, streams, pairs, radius, angle);
}
#endif

using SplitWords = void (*)(const std::uint64_t*, std::size_t, std::size_t, std::uint32_t*,
                            std::uint32_t*);

// Up to kLockstepStreams fills of n normals each, every round's words made in lockstep
// (W lanes per register) and split by `split`.
template <std::size_t W, SplitWords split>
inline __attribute__((always_inline)) void fill_group(Rng* rngs, float* const* out,
                                                      std::size_t streams, std::size_t n) {
  LockstepState st{};  // unused lanes step an all-zero state, which stays zero
  for (std::size_t s = 0; s < streams; ++s) {
    std::uint64_t state[4];
    rngs[s].get_state(state);
    for (std::size_t k = 0; k < 4; ++k) st.s[k][s] = state[k];
  }
  alignas(64) std::uint64_t words[kMaxPairs * kLockstepStreams];
  // One flat Box-Muller pass over the pairs of every stream: stream s's pairs are
  // [s * P, (s + 1) * P) of radius/angle (its halves [0, P) and [P, 2P)) and of cosines/sines.
  alignas(64) std::uint32_t radius[kMaxPairs * kLockstepStreams];
  alignas(64) std::uint32_t angle[kMaxPairs * kLockstepStreams];
  alignas(64) float cosines[kMaxPairs * kLockstepStreams];
  alignas(64) float sines[kMaxPairs * kLockstepStreams];
  std::size_t done = 0;
  while (done < n) {
    const std::size_t left = n - done;
    const std::size_t pairs = round_pairs(left);  // even: a multiple of kNormalBlock / 2
    lockstep_words<W>(st, pairs, words);
    split(words, streams, pairs, radius, angle);
    box_muller(radius, angle, streams * pairs, cosines, sines);
    const std::size_t made = std::min(left, 2 * pairs);
    for (std::size_t s = 0; s < streams; ++s) {
      float* o = out[s] + done;
      std::memcpy(o, cosines + s * pairs, std::min(made, pairs) * sizeof(float));
      if (made > pairs) std::memcpy(o + pairs, sines + s * pairs, (made - pairs) * sizeof(float));
    }
    done += made;
  }
  for (std::size_t s = 0; s < streams; ++s) {
    const std::uint64_t state[4] = {st.s[0][s], st.s[1][s], st.s[2][s], st.s[3][s]};
    rngs[s].set_state(state);
  }
}

template <std::size_t W, SplitWords split>
inline __attribute__((always_inline)) void fill_many(Rng* rngs, float* const* out,
                                                     std::size_t streams, std::size_t n) {
  for (std::size_t first = 0; first < streams; first += kLockstepStreams) {
    fill_group<W, split>(rngs + first, out + first, std::min(kLockstepStreams, streams - first),
                         n);
  }
}

MIXME_TARGET_AVX2 void fill_avx2(Rng& rng, float* out, std::size_t n) { fill(rng, out, n); }
MIXME_TARGET_AVX512 void fill_avx512(Rng& rng, float* out, std::size_t n) { fill(rng, out, n); }
MIXME_TARGET_AVX2 void fill_many_avx2(Rng* rngs, float* const* out, std::size_t streams,
                                      std::size_t n) {
  fill_many<4, split_words_avx2>(rngs, out, streams, n);
}
MIXME_TARGET_AVX512 void fill_many_avx512(Rng* rngs, float* const* out, std::size_t streams,
                                          std::size_t n) {
  fill_many<8, split_words>(rngs, out, streams, n);
}

}  // namespace

namespace detail {
void fill_standard_normal_baseline(Rng& rng, float* out, std::size_t n) { fill(rng, out, n); }
void fill_standard_normal_many_baseline(Rng* rngs, float* const* out, std::size_t streams,
                                        std::size_t n) {
  fill_many<2, split_words>(rngs, out, streams, n);
}
}  // namespace detail

void fill_standard_normal(Rng& rng, float* out, std::size_t n) {
  switch (simd_level()) {
    case SimdLevel::kAvx512:
      fill_avx512(rng, out, n);
      break;
    case SimdLevel::kAvx2:
      fill_avx2(rng, out, n);
      break;
    case SimdLevel::kBaseline:
      fill(rng, out, n);
      break;
  }
}

void fill_standard_normal_many(Rng* rngs, float* const* out, std::size_t streams, std::size_t n) {
  switch (simd_level()) {
    case SimdLevel::kAvx512:
      fill_many_avx512(rngs, out, streams, n);
      break;
    case SimdLevel::kAvx2:
      fill_many_avx2(rngs, out, streams, n);
      break;
    case SimdLevel::kBaseline:
      fill_many<2, split_words>(rngs, out, streams, n);
      break;
  }
}

}  // namespace mixme
