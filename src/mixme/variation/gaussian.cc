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

using BoxMuller = void (*)(const std::uint32_t*, const std::uint32_t*, std::size_t, float*, float*);

inline __attribute__((always_inline)) void box_muller_generic(
    const std::uint32_t* __restrict radius_bits, const std::uint32_t* __restrict angle_bits,
    std::size_t count, float* __restrict cos_out, float* __restrict sin_out) {
  box_muller(radius_bits, angle_bits, count, cos_out, sin_out);
}

#if MIXME_AVX2_DISPATCH
// box_muller in AVX2 intrinsics: each lane performs the float operations of box_muller above
// in the same order (float + and * commute bit for bit, so only the grouping has to match),
// or operations proven to give the same bits (below; the test
// BoxMuller.Avx2CopyMatchesBaselineOnEveryRadiusAndAngle checks every radius and every angle
// word), and the branch-free selects become blends on the sign bit of a shifted angle word.
// The rest of `count` (below 8) goes through box_muller itself.
MIXME_TARGET_AVX2 inline __m256 f32(float v) { return _mm256_set1_ps(v); }
MIXME_TARGET_AVX2 inline __m256i i32(std::uint32_t v) {
  return _mm256_set1_epi32(static_cast<int>(v));
}

// fast_log's split of u = m 2^e in integer operations. u = (float(hi >> 9) + 0.5) 2^-23 is
// (2 (hi >> 9) + 1) 2^-24 exactly, K = (hi >> 8) | 1 that odd integer (< 2^24, so float(K) is
// exact) and u's bits are float(K)'s minus 24 << 23. fast_log takes mantissa M and exponent E
// of u and, if M > kSqrt2Mantissa (m > 1.41421356f), halves m and adds 1 to e. Adding
// 2^23 - (kSqrt2Mantissa + 1) to the bits carries into the exponent exactly then: the
// exponent field becomes E + high and the mantissa field M + 2^23 - (kSqrt2Mantissa + 1)
// - 2^23 high, so m's bits are that field + 0x3f000000 + kSqrt2Mantissa + 1 (0x3f800000 | M,
// or 0x3f000000 | M = m / 2).
constexpr std::uint32_t kSqrt2Mantissa = 0x3504f3u;  // 1.41421356f = 0x3fb504f3
static_assert(std::bit_cast<std::uint32_t>(1.41421356f) == (0x3f800000u | kSqrt2Mantissa));
constexpr std::uint32_t kLogCarry = 0x800000u - (kSqrt2Mantissa + 1) - (24u << 23);
constexpr std::uint32_t kLogMantissa = 0x3f000000u + kSqrt2Mantissa + 1;

// The angles of J vectors of 8 pairs, interleaved as in box_muller_avx2_step, into the normals
// r cos and r sin.
template <int J>
MIXME_TARGET_AVX2 inline __attribute__((always_inline)) void box_muller_avx2_angles(
    const std::uint32_t* __restrict angle_bits, const __m256* r, float* __restrict cos_out,
    float* __restrict sin_out) {
  __m256i lo[J];
  __m256 a[J], a2[J], sine[J], cosine[J];
#pragma GCC unroll 8
  for (int j = 0; j < J; ++j) {
    lo[j] = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(angle_bits + 8 * j));
    // The angle inside its quadrant: box_muller's f = (float(k) + 0.5) 2^-23 - 0.5, k the 23
    // bits (lo >> 7) & 0x7fffff, is (float(k - 2^22) + 0.5) 2^-23 exactly (the subtraction of
    // 0.5 is exact), and x = f 1.57079633f is fl((k - 2^22 + 0.5) 2^-23 1.57079633f) =
    // (float(k - 2^22) + 0.5) (1.57079633f 2^-23) bit for bit (one rounding of the same
    // product). k - 2^22: the top bit of k flipped, read as a signed 23-bit number.
    const __m256i centred =
        _mm256_srai_epi32(_mm256_xor_si256(_mm256_slli_epi32(lo[j], 2), i32(0x80000000u)), 9);
    a[j] = _mm256_mul_ps(_mm256_add_ps(_mm256_cvtepi32_ps(centred), f32(0.5f)),
                         f32(1.57079633f * 0x1.0p-23f));
    a2[j] = _mm256_mul_ps(a[j], a[j]);
  }
  // Horner steps c - a2 p, every other one computed negated as a2 p - c: the constant is
  // then the memory operand (c - y needs c in a register, and 16 ymm registers do not hold
  // them all), and the next step c' - a2 (-q) = c' + a2 q. In round-to-nearest
  // fl(c - y) = -fl(y - c) unless c == y, and no step here is 0 (|a2| <= (pi/4)^2, every c
  // is far above a2 p), so each step gives the bits of box_muller's.
#pragma GCC unroll 8
  for (int j = 0; j < J; ++j) {
    const __m256 ns1 =
        _mm256_sub_ps(_mm256_mul_ps(a2[j], f32(1.0f / 362880.0f)), f32(1.0f / 5040.0f));
    const __m256 nc1 =
        _mm256_sub_ps(_mm256_mul_ps(a2[j], f32(1.0f / 3628800.0f)), f32(1.0f / 40320.0f));
    const __m256 ps2 = _mm256_add_ps(f32(1.0f / 120.0f), _mm256_mul_ps(a2[j], ns1));
    const __m256 pc2 = _mm256_add_ps(f32(1.0f / 720.0f), _mm256_mul_ps(a2[j], nc1));
    const __m256 ns3 = _mm256_sub_ps(_mm256_mul_ps(a2[j], ps2), f32(1.0f / 6.0f));
    const __m256 nc3 = _mm256_sub_ps(_mm256_mul_ps(a2[j], pc2), f32(1.0f / 24.0f));
    const __m256 ps4 = _mm256_add_ps(f32(1.0f), _mm256_mul_ps(a2[j], ns3));
    const __m256 pc4 = _mm256_add_ps(f32(0.5f), _mm256_mul_ps(a2[j], nc3));
    sine[j] = _mm256_mul_ps(a[j], ps4);
    cosine[j] = _mm256_sub_ps(f32(1.0f), _mm256_mul_ps(a2[j], pc4));
  }
#pragma GCC unroll 8
  for (int j = 0; j < J; ++j) {
    // Quadrant q = lo >> 30: q odd (bit 30, the sign of lo << 1) swaps; the cosine's sign
    // flips for q in {1, 2} (bit 30 xor bit 31), the sine's for q in {2, 3} (bit 31).
    const __m256 odd = _mm256_castsi256_ps(_mm256_slli_epi32(lo[j], 1));
    const __m256 ca = _mm256_blendv_ps(cosine[j], sine[j], odd);
    const __m256 sb = _mm256_blendv_ps(sine[j], cosine[j], odd);
    const __m256i sign = i32(0x80000000u);
    const __m256i cos_sign =
        _mm256_and_si256(_mm256_xor_si256(_mm256_castps_si256(odd), lo[j]), sign);
    const __m256i sin_sign = _mm256_and_si256(lo[j], sign);
    _mm256_storeu_ps(cos_out + 8 * j,
                     _mm256_mul_ps(r[j], _mm256_xor_ps(ca, _mm256_castsi256_ps(cos_sign))));
    _mm256_storeu_ps(sin_out + 8 * j,
                     _mm256_mul_ps(r[j], _mm256_xor_ps(sb, _mm256_castsi256_ps(sin_sign))));
  }
}

// Angles four vectors at a time: their chains (about 20 dependent operations) are shorter than
// the radius's, and 8 at once spill more registers for no gain (docs/PERFORMANCE.md).
constexpr int kAngleGroup = 4;

// K vectors of 8 pairs at once, every step written for all K before the next: the steps of one
// vector form a chain of about 60 dependent operations (the division, the series, three Newton
// steps), and interleaving K independent chains lets the core overlap them (one chain after
// another, it overlaps them only as far as its out-of-order window reaches).
template <int K>
MIXME_TARGET_AVX2 inline __attribute__((always_inline)) void box_muller_avx2_step(
    const std::uint32_t* __restrict radius_bits, const std::uint32_t* __restrict angle_bits,
    float* __restrict cos_out, float* __restrict sin_out) {
  __m256 log_u[K], t[K], t2[K], series[K], m[K], ef[K];
  for (int j = 0; j < K; ++j) {
    const __m256i hi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(radius_bits + 8 * j));
    const __m256 k_odd = _mm256_cvtepi32_ps(_mm256_or_si256(_mm256_srli_epi32(hi, 8), i32(1)));
    const __m256i b = _mm256_add_epi32(_mm256_castps_si256(k_odd), i32(kLogCarry));
    ef[j] = _mm256_cvtepi32_ps(_mm256_sub_epi32(_mm256_srli_epi32(b, 23), i32(127)));
    m[j] = _mm256_castsi256_ps(
        _mm256_add_epi32(_mm256_and_si256(b, i32(0x007fffffu)), i32(kLogMantissa)));
  }
  for (int j = 0; j < K; ++j) {
    t[j] = _mm256_div_ps(_mm256_sub_ps(m[j], f32(1.0f)), _mm256_add_ps(m[j], f32(1.0f)));
  }
  for (int j = 0; j < K; ++j) t2[j] = _mm256_mul_ps(t[j], t[j]);
  for (int j = 0; j < K; ++j) {
    series[j] = _mm256_add_ps(f32(1.0f / 7.0f), _mm256_mul_ps(t2[j], f32(1.0f / 9.0f)));
  }
  for (int j = 0; j < K; ++j) {
    series[j] = _mm256_add_ps(f32(1.0f / 5.0f), _mm256_mul_ps(t2[j], series[j]));
  }
  for (int j = 0; j < K; ++j) {
    series[j] = _mm256_add_ps(f32(1.0f / 3.0f), _mm256_mul_ps(t2[j], series[j]));
  }
  for (int j = 0; j < K; ++j) {
    series[j] = _mm256_add_ps(f32(1.0f), _mm256_mul_ps(t2[j], series[j]));
  }
  for (int j = 0; j < K; ++j) {
    log_u[j] = _mm256_add_ps(_mm256_mul_ps(ef[j], f32(0.693147180f)),
                             _mm256_mul_ps(_mm256_mul_ps(f32(2.0f), t[j]), series[j]));
  }
  // r = sqrt_positive(x), x = -2 log u. Its 0.5 x is -log u exactly (scaling by powers of 2),
  // and in round-to-nearest fl(-a y) = -fl(a y) and fl(1.5 - (-w)) = fl(1.5 + w), so each
  // Newton step y (1.5 - (0.5 x y) y) is y (1.5 + (log u y) y) bit for bit.
  __m256 x[K], y[K];
  for (int j = 0; j < K; ++j) {
    x[j] = _mm256_mul_ps(f32(-2.0f), log_u[j]);
    y[j] = _mm256_castsi256_ps(
        _mm256_sub_epi32(i32(0x5f375a86u), _mm256_srli_epi32(_mm256_castps_si256(x[j]), 1)));
  }
  for (int step = 0; step < 3; ++step) {
    for (int j = 0; j < K; ++j) {
      y[j] = _mm256_mul_ps(
          y[j], _mm256_add_ps(f32(1.5f), _mm256_mul_ps(_mm256_mul_ps(log_u[j], y[j]), y[j])));
    }
  }
  __m256 r[K];
  for (int j = 0; j < K; ++j) r[j] = _mm256_mul_ps(x[j], y[j]);
  constexpr int kJ = K < kAngleGroup ? K : kAngleGroup;
  static_assert(K % kJ == 0);
  for (int j = 0; j < K; j += kJ) {
    box_muller_avx2_angles<kJ>(angle_bits + 8 * j, r + j, cos_out + 8 * j, sin_out + 8 * j);
  }
}

// Eight vectors (64 pairs) per step: on this VM's core (docs/PERFORMANCE.md) 1, 2, 4, 6 and 8
// interleaved vectors (angles one vector at a time) ran the sphere loop at 4.8, 5.0, 5.2, 5.35
// and 5.45 M evaluations per CPU second (4.6 M before), with the angles four at a time 4 and 8
// vectors 5.4 and 5.75 M; eight spill some registers (16 ymm), which costs less than it hides.
// A round's count (8 streams x a multiple of 8 pairs) is a multiple of 64.
MIXME_TARGET_AVX2 inline void box_muller_avx2(const std::uint32_t* __restrict radius_bits,
                                              const std::uint32_t* __restrict angle_bits,
                                              std::size_t count, float* __restrict cos_out,
                                              float* __restrict sin_out) {
  constexpr int kK = 8;
  std::size_t k = 0;
  for (; k + 8 * kK <= count; k += 8 * kK) {
    box_muller_avx2_step<kK>(radius_bits + k, angle_bits + k, cos_out + k, sin_out + k);
  }
  for (; k + 8 <= count; k += 8) {
    box_muller_avx2_step<1>(radius_bits + k, angle_bits + k, cos_out + k, sin_out + k);
  }
  if (k < count) box_muller(radius_bits + k, angle_bits + k, count - k, cos_out + k, sin_out + k);
}
#else
inline void box_muller_avx2(const std::uint32_t* radius_bits, const std::uint32_t* angle_bits,
                            std::size_t count, float* cos_out, float* sin_out) {
  box_muller(radius_bits, angle_bits, count, cos_out, sin_out);
}
#endif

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
template <BoxMuller pairs_to_normals>
inline __attribute__((always_inline)) void round_normals(const std::uint32_t* halves,
                                                         std::size_t pairs, std::size_t left,
                                                         float* out) {
  if (left >= 2 * pairs) {
    pairs_to_normals(halves, halves + pairs, pairs, out, out + pairs);
  } else {
    float tail[2 * kMaxPairs];
    pairs_to_normals(halves, halves + pairs, pairs, tail, tail + pairs);
    std::memcpy(out, tail, left * sizeof(float));
  }
}

template <BoxMuller pairs_to_normals>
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
    round_normals<pairs_to_normals>(halves, pairs, left, out + done);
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

// Writes word w of stream s, for w < count, as the 64-bit word at index w * kLockstepStreams + s
// of `words` (an array of uint64_t, or of twice as many uint32_t halves, low half first).
template <std::size_t W>
inline __attribute__((always_inline)) void lockstep_words(LockstepState& st, std::size_t count,
                                                          void* __restrict words) {
  auto* bytes = static_cast<unsigned char*>(words);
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
      std::memcpy(bytes + (w * kLockstepStreams + g * W) * sizeof(std::uint64_t), &result,
                  sizeof(result));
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

// Up to kLockstepStreams fills of n normals each, every round's words made in lockstep
// (W lanes per register) and split into stream-major halves.
template <std::size_t W>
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
    split_words(words, streams, pairs, radius, angle);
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

#if MIXME_AVX2_DISPATCH
// The AVX2 fill_group: no split into stream-major halves and no copy out. Box-Muller runs on
// the round's words where lockstep_words left them (word-major: pair 2w + h of stream s is
// half h of word w * kLockstepStreams + s, radius from the first P/2 words, angle from the
// next P/2), which pairs the same radius and angle halves as fill_group, and the cosines and
// sines go from that order straight to each stream's output by 4 x 4 transposes of float
// pairs. The same IEEE operations per pair, the same normals in the same places.

// The normals of 8 consecutive indices [q, q + 8) of the streams b..b + 3 of a round:
// c[j] = stream b + j's floats at pairs [p, p + 8) of src (word-major float pairs, as above),
// a 4 x 4 transpose of float pairs. p < P, so the rows read are rows of the round.
MIXME_TARGET_AVX2 inline void transpose_pairs_avx2(const float* __restrict src, std::size_t p,
                                                   std::size_t b, __m256 c[4]) {
  constexpr std::size_t kRow = 2 * kLockstepStreams;  // floats per word-major row
  const float* q = src + (p / 2) * kRow + 2 * b;
  const __m256d r0 = _mm256_load_pd(reinterpret_cast<const double*>(q));
  const __m256d r1 = _mm256_load_pd(reinterpret_cast<const double*>(q + kRow));
  const __m256d r2 = _mm256_load_pd(reinterpret_cast<const double*>(q + 2 * kRow));
  const __m256d r3 = _mm256_load_pd(reinterpret_cast<const double*>(q + 3 * kRow));
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1);  // pairs of streams b, b + 2
  const __m256d t1 = _mm256_unpackhi_pd(r0, r1);  // b + 1, b + 3
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3);
  const __m256d t3 = _mm256_unpackhi_pd(r2, r3);
  c[0] = _mm256_castpd_ps(_mm256_permute2f128_pd(t0, t2, 0x20));
  c[1] = _mm256_castpd_ps(_mm256_permute2f128_pd(t1, t3, 0x20));
  c[2] = _mm256_castpd_ps(_mm256_permute2f128_pd(t0, t2, 0x31));
  c[3] = _mm256_castpd_ps(_mm256_permute2f128_pd(t1, t3, 0x31));
}

// Lanes [0, k) of a mask, k in [0, 8], from a sliding window.
alignas(64) constexpr std::int32_t kLaneWindow[16] = {-1, -1, -1, -1, -1, -1, -1, -1,
                                                      0,  0,  0,  0,  0,  0,  0,  0};
MIXME_TARGET_AVX2 inline __m256i first_lanes(std::size_t k) {
  return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kLaneWindow + 8 - k));
}

// Hands the normals [base, base + count) of every stream (count <= P, a round's cosines or
// sines, base a multiple of 8) to the sink in blocks of 8: sink.put(s, q, z, full, mask) for
// block [q, q + 8) of stream s, full if all 8 are below sink.normals (the stream's normals in
// all), else mask = the lanes below it. A sink with kFirstSpecial gets block 0 through
// put_first(s, z) instead.
template <class Sink>
MIXME_TARGET_AVX2 inline void scatter_pairs_avx2(const float* __restrict src, std::size_t count,
                                                 std::size_t base, Sink& sink) {
  std::size_t p = 0;
  if constexpr (Sink::kFirstSpecial) {
    if (base == 0 && count > 0) {
      for (std::size_t b = 0; b < kLockstepStreams; b += 4) {
        __m256 c[4];
        transpose_pairs_avx2(src, 0, b, c);
        for (std::size_t j = 0; j < 4; ++j) sink.put_first(b + j, c[j]);
      }
      p = 8;
    }
  }
  for (; p < count; p += 8) {
    const std::size_t q = base + p;
    const bool full = q + 8 <= sink.normals;
    const __m256i mask = first_lanes(full ? 8 : sink.normals - q);
    for (std::size_t b = 0; b < kLockstepStreams; b += 4) {
      __m256 c[4];
      transpose_pairs_avx2(src, p, b, c);
      for (std::size_t j = 0; j < 4; ++j) sink.put(b + j, q, c[j], full, mask);
    }
  }
}

// The sink of fill_standard_normal_many: block [q, q + 8) of stream s into out[s] (scratch
// for an unused stream, rebased every round so it needs only a round's normals).
struct NormalSink {
  static constexpr bool kFirstSpecial = false;
  float* const* out;
  std::size_t streams;
  std::size_t normals;
  float* scratch;                     // 2 * kMaxPairs floats
  float* dst[kLockstepStreams] = {};  // normal `round` of the stream
  std::size_t round = 0;
  MIXME_TARGET_AVX2 void begin_round(std::size_t done) {
    round = done;
    for (std::size_t s = 0; s < kLockstepStreams; ++s)
      dst[s] = s < streams ? out[s] + done : scratch;
  }
  MIXME_TARGET_AVX2 void put(std::size_t s, std::size_t q, __m256 z, bool full,
                             __m256i mask) const {
    float* at = dst[s] + (q - round);
    if (full) {
      _mm256_storeu_ps(at, z);
    } else {
      _mm256_maskstore_ps(at, mask, z);  // writes only [q, normals)
    }
  }
  MIXME_TARGET_AVX2 void put_first(std::size_t, __m256) const {}
};

// The sink of the isoline (detail::isoline_group_avx2): normal 0 of stream s is its line
// scalar, normal i + 1 the noise of gene i, so block [q, q + 8) makes genes [q - 1, q + 7):
// child = x1 + iso z + line (x2 - x1) in the grouping of isoline.cc's combine, float + and *
// commuting bit for bit.
struct IsolineSink {
  static constexpr bool kFirstSpecial = true;
  const Gene* x1[kLockstepStreams];
  const Gene* x2[kLockstepStreams];
  Gene* child[kLockstepStreams];
  std::size_t normals;  // genes + 1
  __m256 iso;
  float line_sigma;
  __m256 line[kLockstepStreams];
  MIXME_TARGET_AVX2 __m256 combine(std::size_t s, __m256 a, __m256 b, __m256 z) const {
    return _mm256_add_ps(_mm256_add_ps(a, _mm256_mul_ps(iso, z)),
                         _mm256_mul_ps(line[s], _mm256_sub_ps(b, a)));
  }
  // Block 0: the line scalar, then genes [0, min(7, genes)) from lanes 1..7.
  MIXME_TARGET_AVX2 void put_first(std::size_t s, __m256 z) {
    line[s] = _mm256_set1_ps(line_sigma * _mm256_cvtss_f32(z));
    const __m256 shifted = _mm256_permutevar8x32_ps(z, _mm256_setr_epi32(1, 2, 3, 4, 5, 6, 7, 7));
    const __m256i mask = first_lanes(std::min<std::size_t>(normals, 8) - 1);
    const __m256 a = _mm256_maskload_ps(x1[s], mask);
    const __m256 b = _mm256_maskload_ps(x2[s], mask);
    _mm256_maskstore_ps(child[s], mask, combine(s, a, b, shifted));
  }
  // q >= 8: genes [q - 1, q + 7), those below normals - 1 if not full.
  MIXME_TARGET_AVX2 void put(std::size_t s, std::size_t q, __m256 z, bool full,
                             __m256i mask) const {
    const Gene* a_at = x1[s] + (q - 1);
    const Gene* b_at = x2[s] + (q - 1);
    Gene* out_at = child[s] + (q - 1);
    if (full) {
      _mm256_storeu_ps(out_at, combine(s, _mm256_loadu_ps(a_at), _mm256_loadu_ps(b_at), z));
    } else {
      _mm256_maskstore_ps(
          out_at, mask,
          combine(s, _mm256_maskload_ps(a_at, mask), _mm256_maskload_ps(b_at, mask), z));
    }
  }
};

// fill_group for AVX2: the round's words stay word-major, Box-Muller runs on them in place,
// and each round's cosines, then sines, go to the sink (block [q, q + 8) of a stream is its
// normals q..q + 7, counted from the first normal of the fill).
template <class Sink>
MIXME_TARGET_AVX2 inline void fill_group_avx2_to(Rng* rngs, std::size_t streams, std::size_t n,
                                                 Sink& sink) {
  LockstepState st{};  // unused lanes step an all-zero state, which stays zero
  for (std::size_t s = 0; s < streams; ++s) {
    std::uint64_t state[4];
    rngs[s].get_state(state);
    for (std::size_t k = 0; k < 4; ++k) st.s[k][s] = state[k];
  }
  alignas(64) std::uint32_t halves[2 * kMaxPairs * kLockstepStreams];
  alignas(64) float cosines[kMaxPairs * kLockstepStreams];
  alignas(64) float sines[kMaxPairs * kLockstepStreams];
  std::size_t done = 0;
  while (done < n) {
    const std::size_t left = n - done;
    const std::size_t pairs = round_pairs(left);  // a multiple of kNormalBlock / 2 = 8
    lockstep_words<4>(st, pairs, halves);
    // Radius halves: words [0, 4P) of the round, angle halves: words [4P, 8P).
    box_muller_avx2(halves, halves + pairs * kLockstepStreams, pairs * kLockstepStreams, cosines,
                    sines);
    const std::size_t made = std::min(left, 2 * pairs);
    if constexpr (requires { sink.begin_round(done); }) sink.begin_round(done);
    scatter_pairs_avx2(cosines, std::min(made, pairs), done, sink);
    if (made > pairs) scatter_pairs_avx2(sines, made - pairs, done + pairs, sink);
    done += made;
  }
  for (std::size_t s = 0; s < streams; ++s) {
    const std::uint64_t state[4] = {st.s[0][s], st.s[1][s], st.s[2][s], st.s[3][s]};
    rngs[s].set_state(state);
  }
}

MIXME_TARGET_AVX2 void fill_group_avx2(Rng* rngs, float* const* out, std::size_t streams,
                                       std::size_t n) {
  alignas(32) float scratch[2 * kMaxPairs];
  NormalSink sink{out, streams, n, scratch};
  fill_group_avx2_to(rngs, streams, n, sink);
}

// detail::isoline_group_avx2 for one group of up to kLockstepStreams children.
MIXME_TARGET_AVX2 void isoline_group_avx2_impl(std::size_t count, const Gene* const* x1,
                                               const Gene* const* x2, Gene* const* child,
                                               std::size_t n, float iso, float line_sigma,
                                               Rng* rngs) {
  // Unused lanes read zeros and write scratch (genes [q - 1, q + 7) for q < n + 1).
  alignas(32) static constexpr Gene kZeros[detail::kIsolineGroupMaxGenes + 8] = {};
  alignas(32) Gene scratch[detail::kIsolineGroupMaxGenes + 8];
  IsolineSink sink;
  for (std::size_t k = 0; k < kLockstepStreams; ++k) {
    sink.x1[k] = k < count ? x1[k] : kZeros;
    sink.x2[k] = k < count ? x2[k] : kZeros;
    sink.child[k] = k < count ? child[k] : scratch;
  }
  sink.normals = n + 1;
  sink.iso = _mm256_set1_ps(iso);
  sink.line_sigma = line_sigma;
  fill_group_avx2_to(rngs, count, n + 1, sink);
}
#else
inline void fill_group_avx2(Rng* rngs, float* const* out, std::size_t streams, std::size_t n) {
  fill_group<4>(rngs, out, streams, n);
}
#endif

using FillGroup = void (*)(Rng*, float* const*, std::size_t, std::size_t);

template <FillGroup group>
inline __attribute__((always_inline)) void fill_many(Rng* rngs, float* const* out,
                                                     std::size_t streams, std::size_t n) {
  for (std::size_t first = 0; first < streams; first += kLockstepStreams) {
    group(rngs + first, out + first, std::min(kLockstepStreams, streams - first), n);
  }
}

MIXME_TARGET_AVX2 void box_muller_avx2_entry(const std::uint32_t* radius_bits,
                                             const std::uint32_t* angle_bits, std::size_t count,
                                             float* cos_out, float* sin_out) {
  box_muller_avx2(radius_bits, angle_bits, count, cos_out, sin_out);
}
MIXME_TARGET_AVX2 void fill_avx2(Rng& rng, float* out, std::size_t n) {
  fill<box_muller_avx2>(rng, out, n);
}
MIXME_TARGET_AVX512 void fill_avx512(Rng& rng, float* out, std::size_t n) {
  fill<box_muller_generic>(rng, out, n);
}
MIXME_TARGET_AVX2 void fill_many_avx2(Rng* rngs, float* const* out, std::size_t streams,
                                      std::size_t n) {
  fill_many<fill_group_avx2>(rngs, out, streams, n);
}
MIXME_TARGET_AVX512 void fill_many_avx512(Rng* rngs, float* const* out, std::size_t streams,
                                          std::size_t n) {
  fill_many<fill_group<8>>(rngs, out, streams, n);
}

}  // namespace

namespace detail {
void fill_standard_normal_baseline(Rng& rng, float* out, std::size_t n) {
  fill<box_muller_generic>(rng, out, n);
}
void fill_standard_normal_many_baseline(Rng* rngs, float* const* out, std::size_t streams,
                                        std::size_t n) {
  fill_many<fill_group<2>>(rngs, out, streams, n);
}
void box_muller_baseline(const std::uint32_t* radius, const std::uint32_t* angle, std::size_t count,
                         float* cos_out, float* sin_out) {
  box_muller_generic(radius, angle, count, cos_out, sin_out);
}
void box_muller_avx2(const std::uint32_t* radius, const std::uint32_t* angle, std::size_t count,
                     float* cos_out, float* sin_out) {
  if (use_avx2()) {
    box_muller_avx2_entry(radius, angle, count, cos_out, sin_out);
  } else {
    box_muller_generic(radius, angle, count, cos_out, sin_out);
  }
}
}  // namespace detail

namespace detail {
void isoline_group_avx2(std::size_t count, const Gene* const* x1, const Gene* const* x2,
                        Gene* const* child, std::size_t n, float iso, float line_sigma, Rng* rngs) {
#if MIXME_AVX2_DISPATCH
  if (n > 0) isoline_group_avx2_impl(count, x1, x2, child, n, iso, line_sigma, rngs);
#else
  (void)count, (void)x1, (void)x2, (void)child, (void)n, (void)iso, (void)line_sigma, (void)rngs;
#endif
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
      fill<box_muller_generic>(rng, out, n);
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
      fill_many<fill_group<2>>(rngs, out, streams, n);
      break;
  }
}

}  // namespace mixme
