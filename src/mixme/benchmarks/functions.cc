#include "mixme/benchmarks/functions.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numbers>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace mixme {
namespace {

// Four interleaved partial sums: a fixed summation order (so results repeat bit for bit)
// that still pipelines.
template <typename F>
double sum_terms(const Gene* x, std::size_t begin, std::size_t end, F term) {
  double acc[4] = {0.0, 0.0, 0.0, 0.0};
  std::size_t i = begin;
  for (; i + 4 <= end; i += 4) {
    for (std::size_t k = 0; k < 4; ++k) acc[k] += term(static_cast<double>(x[i + k]));
  }
  for (; i < end; ++i) acc[0] += term(static_cast<double>(x[i]));
  return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

double rastrigin_term(double x) {
  const double y = x - kOptimumShift;
  return y * y - 10.0 * std::cos(2.0 * std::numbers::pi * y) + 10.0;
}

double clamp_angle(Gene a) {
  return std::clamp(static_cast<double>(a), -std::numbers::pi, std::numbers::pi);
}

}  // namespace

// sphere_worst_cost, inline for the lane passes below.
inline double sphere_worst_cost_inline(std::size_t n) {
  const double y = -kProjectionBound - kOptimumShift;
  return static_cast<double>(n) * y * y;
}

double sphere_cost(const Gene* x, std::size_t n) {
  return sum_terms(x, 0, n, [](double v) {
    const double y = v - kOptimumShift;
    return y * y;
  });
}

double rastrigin_cost(const Gene* x, std::size_t n) { return sum_terms(x, 0, n, rastrigin_term); }

double sphere_worst_cost(std::size_t n) { return sphere_worst_cost_inline(n); }

double rastrigin_worst_cost(std::size_t n) {
  return static_cast<double>(n) * rastrigin_term(-kProjectionBound);
}

void linear_projection(const Gene* x, std::size_t n, double* descriptor) {
  const std::size_t half = n / 2;
  descriptor[0] = sum_terms(x, 0, half, fold_gene);
  descriptor[1] = sum_terms(x, half, n, fold_gene);
}

double linear_projection_bound(std::size_t n) {
  const std::size_t second_half = n - n / 2;  // the larger half's genes (linear_projection)
  return kProjectionBound * static_cast<double>(second_half);
}

namespace {

constexpr std::size_t kLanes = 8;

// Adds sum (x - 2.048)^2 and the sum of in-domain genes over [begin, end) to lane
// accumulators; returns whether a gene lies outside the domain (|x| > 5.12). Lane k sees genes
// begin + k, begin + k + 8, ...: the same operations in the same order whatever the vector
// width, so the SSE2 and AVX2 copies give the same bits.
// One gene into lane accumulators. |x| <= 5.12 is tested on the bits of the double (sign
// cleared, so a signed integer compare orders them; NaN and inf compare as outside): float
// comparisons may trap on NaN, which keeps GCC from vectorising them.
// `valid` is all ones, or zero for a padding lane of the last partial vector, which then adds
// exactly +0.0 to cost and fold: both are never -0.0 (cost sums squares from +0.0; fold starts
// at +0.0 and a round-to-nearest sum is -0.0 only if every term is), so x + 0.0 == x and the
// padded vector gives the bits of the scalar tail it replaces.
inline __attribute__((always_inline)) void sphere_gene(Gene g, std::int64_t valid, double& cost,
                                                       double& fold, std::int64_t& outside) {
  constexpr std::int64_t kBoundBits = std::bit_cast<std::int64_t>(kProjectionBound);
  const double v = g;
  const double y = v - kOptimumShift;
  cost += std::bit_cast<double>(std::bit_cast<std::int64_t>(y * y) & valid);
  const std::int64_t bits = std::bit_cast<std::int64_t>(v);
  const std::int64_t keep = -static_cast<std::int64_t>((bits & INT64_MAX) <= kBoundBits);
  fold += std::bit_cast<double>(bits & keep & valid);
  outside |= ~keep & valid;
}

// Lane sums over [begin, end) into cost_out / fold_out (kLanes each, overwritten); returns
// whether a gene lies outside the domain. Local accumulators, so nothing aliases the genes.
// The last partial vector is padded (see sphere_gene), so the whole pass stays in vectors.
inline __attribute__((always_inline)) bool sphere_lanes(const Gene* __restrict x, std::size_t begin,
                                                        std::size_t end, double* cost_out,
                                                        double* fold_out) {
  double cost[kLanes] = {}, fold[kLanes] = {};
  std::int64_t outside[kLanes] = {};
  std::size_t i = begin;
  for (; i + kLanes <= end; i += kLanes) {
    for (std::size_t k = 0; k < kLanes; ++k) {
      sphere_gene(x[i + k], -1, cost[k], fold[k], outside[k]);
    }
  }
  if (i < end) {
    Gene tail[kLanes] = {};
    std::int64_t valid[kLanes];
    for (std::size_t k = 0; k < kLanes; ++k) {
      valid[k] = -static_cast<std::int64_t>(i + k < end);
      if (i + k < end) tail[k] = x[i + k];
    }
    for (std::size_t k = 0; k < kLanes; ++k) {
      sphere_gene(tail[k], valid[k], cost[k], fold[k], outside[k]);
    }
  }
  std::int64_t any = 0;
  for (std::size_t k = 0; k < kLanes; ++k) {
    cost_out[k] = cost[k];
    fold_out[k] = fold[k];
    any |= outside[k];
  }
  return any != 0;
}

// Sum of 5.12 / x over the genes of [begin, end) outside the domain; only run when the
// vector pass saw one, so the common case has no division. Lane-wise and branch-free.
inline __attribute__((always_inline)) double folded_outside(const Gene* __restrict x,
                                                            std::size_t begin, std::size_t end) {
  constexpr std::int64_t kBoundBits = std::bit_cast<std::int64_t>(kProjectionBound);
  double sum[kLanes] = {};
  auto add = [&](Gene g, double& acc) {
    const double v = g;
    const std::int64_t bits = std::bit_cast<std::int64_t>(v);
    const std::int64_t outside = -static_cast<std::int64_t>((bits & INT64_MAX) > kBoundBits);
    acc += std::bit_cast<double>(std::bit_cast<std::int64_t>(kProjectionBound / v) & outside);
  };
  std::size_t i = begin;
  for (; i + kLanes <= end; i += kLanes) {
    for (std::size_t k = 0; k < kLanes; ++k) add(x[i + k], sum[k]);
  }
  for (std::size_t k = 0; i < end; ++i, ++k) add(x[i], sum[k]);
  double total = 0.0;
  for (std::size_t k = 0; k < kLanes; ++k) total += sum[k];
  return total;
}

// 0.0 + acc[0] + ... + acc[7] in this order. The first addition is left out: a lane sum from
// a pass is never -0.0 (see sphere_gene), so 0.0 + acc[0] is acc[0] bit for bit.
inline double lane_sum(const double* acc) {
  double s = acc[0];
  for (std::size_t k = 1; k < kLanes; ++k) s += acc[k];
  return s;
}

using LanePass = bool (*)(const Gene*, std::size_t, std::size_t, double*, double*);
using FoldPass = double (*)(const Gene*, std::size_t, std::size_t);
// The four lane sums of a team: descriptor[0], [1] from the fold lanes of the two halves,
// *cost = the sum of the two halves' cost lane sums.
using LaneSums = void (*)(const double*, const double*, const double*, const double*, double*,
                          double*);

inline void lane_sums_generic(const double* first, const double* second, const double* cost_first,
                              const double* cost_second, double* descriptor, double* cost) {
  descriptor[0] = lane_sum(first);
  descriptor[1] = lane_sum(second);
  *cost = lane_sum(cost_first) + lane_sum(cost_second);
}

inline double folded_outside_generic(const Gene* x, std::size_t begin, std::size_t end) {
  return folded_outside(x, begin, end);
}

// The sphere and its projection from a lane pass (sphere_lanes or a SIMD copy of it), lane
// sums in a fixed order.
template <LanePass lanes, FoldPass folded = folded_outside_generic,
          LaneSums sums = lane_sums_generic>
inline __attribute__((always_inline)) double sphere_fused_with(const Gene* x, std::size_t n,
                                                               double* descriptor) {
  double cost_first[kLanes], cost_second[kLanes], first[kLanes], second[kLanes];
  const std::size_t half = n / 2;
  const bool outside_first = lanes(x, 0, half, cost_first, first);
  const bool outside_second = lanes(x, half, n, cost_second, second);
  double cost;
  sums(first, second, cost_first, cost_second, descriptor, &cost);
  if (outside_first) descriptor[0] += folded(x, 0, half);
  if (outside_second) descriptor[1] += folded(x, half, n);
  return normalised_objective(cost, sphere_worst_cost_inline(n));
}

// sphere_fused_with for `count` teams of n genes one after another (a TeamBatch), in one
// call per batch: fitness[b] and descriptors[2b, 2b + 2) as sphere_fused_with gives them.
template <LanePass lanes, FoldPass folded = folded_outside_generic,
          LaneSums sums = lane_sums_generic>
inline __attribute__((always_inline)) void sphere_many_with(const Gene* x, std::size_t n,
                                                            std::size_t count, double* fitness,
                                                            double* descriptors) {
  for (std::size_t b = 0; b < count; ++b) {
    fitness[b] = sphere_fused_with<lanes, folded, sums>(x + b * n, n, descriptors + 2 * b);
  }
}

inline __attribute__((always_inline)) double sphere_fused(const Gene* x, std::size_t n,
                                                          double* descriptor) {
  return sphere_fused_with<sphere_lanes>(x, n, descriptor);
}

#if defined(__x86_64__) && defined(__GNUC__)
#define MIXME_AVX2 __attribute__((target("avx2,no-fma")))

// Masks of the lanes [0, k) of a last partial vector, k in [1, 8]: 8 int32 from lane_window(k).
alignas(64) constexpr std::int32_t kLaneWindow[2 * kLanes] = {-1, -1, -1, -1, -1, -1, -1, -1,
                                                              0,  0,  0,  0,  0,  0,  0,  0};
inline const std::int32_t* lane_window(std::size_t k) { return kLaneWindow + kLanes - k; }

#define MIXME_AVX512 __attribute__((target("avx512f,avx512vl,avx512dq,avx512bw,avx2,no-fma")))

// sphere_lanes in one zmm register per accumulator: the same IEEE operations per lane in the
// same order (convert, subtract, multiply, add; masked-out terms are +0.0 as in sphere_gene),
// so the bits equal the baseline copy's. GCC's auto-vectorised copy kept 256-bit halves and
// spilled the lanes to the stack; this one is about twice as fast (docs/PERFORMANCE.md).
MIXME_AVX512 inline bool sphere_lanes_avx512(const Gene* __restrict x, std::size_t begin,
                                             std::size_t end, double* cost_out, double* fold_out) {
  constexpr std::int64_t kBoundBits = std::bit_cast<std::int64_t>(kProjectionBound);
  const __m512d shift = _mm512_set1_pd(kOptimumShift);
  const __m512i magnitude = _mm512_set1_epi64(INT64_MAX);
  const __m512i bound = _mm512_set1_epi64(kBoundBits);
  __m512d cost = _mm512_setzero_pd(), fold = _mm512_setzero_pd();
  __mmask8 outside = 0;
  auto add = [&](__m512d v, __mmask8 valid) MIXME_AVX512 {
    const __m512d y = _mm512_sub_pd(v, shift);
    cost = _mm512_add_pd(cost, _mm512_maskz_mov_pd(valid, _mm512_mul_pd(y, y)));
    const __mmask8 keep =
        _mm512_cmple_epi64_mask(_mm512_and_si512(_mm512_castpd_si512(v), magnitude), bound);
    fold = _mm512_add_pd(fold, _mm512_maskz_mov_pd(keep & valid, v));
    outside |= static_cast<__mmask8>(~keep & valid);
  };
  std::size_t i = begin;
  for (; i + kLanes <= end; i += kLanes)
    add(_mm512_maskz_cvtps_pd(0xff, _mm256_loadu_ps(x + i)), 0xff);
  if (i < end) {
    const auto valid = static_cast<__mmask8>((1u << (end - i)) - 1u);
    add(_mm512_maskz_cvtps_pd(valid, _mm256_maskz_loadu_ps(valid, x + i)), valid);
  }
  _mm512_storeu_pd(cost_out, cost);
  _mm512_storeu_pd(fold_out, fold);
  return outside != 0;
}

// AVX-512, also without FMA; the library is built with -ffp-contract=off, so no a*b+c is
// fused here either.
MIXME_AVX512 double sphere_fused_avx512(const Gene* x, std::size_t n, double* descriptor) {
  return sphere_fused_with<sphere_lanes_avx512>(x, n, descriptor);
}
#undef MIXME_AVX512

// folded_outside in two ymm registers (lanes 0-3, 4-7): per lane the same operations in the
// same order (convert, 5.12 / v masked to the genes outside the domain, add); the lanes of a
// last partial vector past `end` load +0.0, which is inside the domain and adds +0.0, and a
// lane sum is never -0.0 (it starts at +0.0), so they change nothing. GCC left the batch
// loop's copy of folded_outside scalar.
MIXME_AVX2 inline double folded_outside_avx2(const Gene* __restrict x, std::size_t begin,
                                             std::size_t end) {
  constexpr std::int64_t kBoundBits = std::bit_cast<std::int64_t>(kProjectionBound);
  const __m256d bound_value = _mm256_set1_pd(kProjectionBound);
  const __m256i magnitude = _mm256_set1_epi64x(INT64_MAX);
  const __m256i bound = _mm256_set1_epi64x(kBoundBits);
  __m256d lo = _mm256_setzero_pd(), hi = _mm256_setzero_pd();
  auto add = [&](__m128 g, __m256d& acc) MIXME_AVX2 {
    const __m256d v = _mm256_cvtps_pd(g);
    const __m256i out =
        _mm256_cmpgt_epi64(_mm256_and_si256(_mm256_castpd_si256(v), magnitude), bound);
    acc =
        _mm256_add_pd(acc, _mm256_and_pd(_mm256_div_pd(bound_value, v), _mm256_castsi256_pd(out)));
  };
  std::size_t i = begin;
  for (; i + kLanes <= end; i += kLanes) {
    add(_mm_loadu_ps(x + i), lo);
    add(_mm_loadu_ps(x + i + 4), hi);
  }
  if (i < end) {
    const std::int32_t* window = lane_window(end - i);
    add(_mm_maskload_ps(x + i, _mm_loadu_si128(reinterpret_cast<const __m128i*>(window))), lo);
    add(_mm_maskload_ps(x + i + 4, _mm_loadu_si128(reinterpret_cast<const __m128i*>(window + 4))),
        hi);
  }
  alignas(32) double sum[kLanes];
  _mm256_store_pd(sum, lo);
  _mm256_store_pd(sum + 4, hi);
  double total = 0.0;
  for (std::size_t k = 0; k < kLanes; ++k) total += sum[k];
  return total;
}

// lane_sums_generic with the four sums side by side in one ymm register: the accumulators
// transposed (two 4 x 4 transposes), then lanes 0..7 added in order, so each sum performs the
// additions of lane_sum in its order.
MIXME_AVX2 inline void lane_sums_avx2(const double* first, const double* second,
                                      const double* cost_first, const double* cost_second,
                                      double* descriptor, double* cost) {
  __m256d col[kLanes];
  for (std::size_t h = 0; h < kLanes; h += 4) {
    const __m256d a = _mm256_loadu_pd(first + h), b = _mm256_loadu_pd(second + h);
    const __m256d c = _mm256_loadu_pd(cost_first + h), d = _mm256_loadu_pd(cost_second + h);
    const __m256d t0 = _mm256_unpacklo_pd(a, b), t1 = _mm256_unpackhi_pd(a, b);
    const __m256d t2 = _mm256_unpacklo_pd(c, d), t3 = _mm256_unpackhi_pd(c, d);
    col[h] = _mm256_permute2f128_pd(t0, t2, 0x20);  // lane h of a, b, c, d
    col[h + 1] = _mm256_permute2f128_pd(t1, t3, 0x20);
    col[h + 2] = _mm256_permute2f128_pd(t0, t2, 0x31);
    col[h + 3] = _mm256_permute2f128_pd(t1, t3, 0x31);
  }
  __m256d sum = col[0];
  for (std::size_t k = 1; k < kLanes; ++k) sum = _mm256_add_pd(sum, col[k]);
  _mm_storeu_pd(descriptor, _mm256_castpd256_pd128(sum));
  const __m128d costs = _mm256_extractf128_pd(sum, 1);
  *cost = _mm_cvtsd_f64(_mm_add_sd(costs, _mm_unpackhi_pd(costs, costs)));
}

// sphere_lanes over both halves of a team at once, in two ymm registers per accumulator (lanes
// 0-3 and 4-7): per lane the same IEEE operations in the same order as the baseline copy
// (convert, subtract, multiply, add; a masked-out term is +0.0 as in sphere_gene), so the bits
// are the baseline's. The halves' accumulators are independent chains, interleaved gene vector
// by gene vector so that the core overlaps them. A last partial vector is read by a masked
// load, which gives +0.0 in the lanes past the end: inside the domain and adding +0.0 to the
// fold, so only its cost terms need the mask. Returns whether each half has a gene outside the
// domain (|x| > 5.12, inf or NaN, as in sphere_gene).
struct HalfLanes {
  __m256d cost_lo, cost_hi, fold_lo, fold_hi;
  __m256i outside;
};

MIXME_AVX2 inline void sphere_halves_avx2(const Gene* __restrict x, std::size_t n, HalfLanes& a,
                                          HalfLanes& b) {
  constexpr std::int64_t kBoundBits = std::bit_cast<std::int64_t>(kProjectionBound);
  const __m256d shift = _mm256_set1_pd(kOptimumShift);
  const __m256i magnitude = _mm256_set1_epi64x(INT64_MAX);
  const __m256i bound = _mm256_set1_epi64x(kBoundBits);
  a = {_mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd(), _mm256_setzero_pd(),
       _mm256_setzero_si256()};
  b = a;
  // 4 genes into one accumulator set; valid masks the cost terms of a partial vector.
  auto add4 = [&](__m256d v, __m256d& cost, __m256d& fold, __m256i& outside,
                  const __m256d* valid) MIXME_AVX2 {
    const __m256d y = _mm256_sub_pd(v, shift);
    const __m256d term = _mm256_mul_pd(y, y);
    cost = _mm256_add_pd(cost, valid ? _mm256_and_pd(term, *valid) : term);
    const __m256i out =
        _mm256_cmpgt_epi64(_mm256_and_si256(_mm256_castpd_si256(v), magnitude), bound);
    fold = _mm256_add_pd(fold, _mm256_andnot_pd(_mm256_castsi256_pd(out), v));
    outside = _mm256_or_si256(outside, out);
  };
  auto full = [&](const Gene* p, HalfLanes& h) MIXME_AVX2 {
    add4(_mm256_cvtps_pd(_mm_loadu_ps(p)), h.cost_lo, h.fold_lo, h.outside, nullptr);
    add4(_mm256_cvtps_pd(_mm_loadu_ps(p + 4)), h.cost_hi, h.fold_hi, h.outside, nullptr);
  };
  // The last left (0 to 7) genes; an upper half with no valid lane would only add +0.0 (see
  // sphere_gene), so it is skipped.
  auto tail = [&](const Gene* p, std::size_t left, HalfLanes& h) MIXME_AVX2 {
    if (left == 0) return;
    const std::int32_t* window = lane_window(left);
    const __m128i m_lo = _mm_loadu_si128(reinterpret_cast<const __m128i*>(window));
    const __m256d valid_lo = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(m_lo));
    add4(_mm256_cvtps_pd(_mm_maskload_ps(p, m_lo)), h.cost_lo, h.fold_lo, h.outside, &valid_lo);
    if (left <= 4) return;
    const __m128i m_hi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(window + 4));
    const __m256d valid_hi = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(m_hi));
    add4(_mm256_cvtps_pd(_mm_maskload_ps(p + 4, m_hi)), h.cost_hi, h.fold_hi, h.outside, &valid_hi);
  };
  const std::size_t half = n / 2;
  const Gene* second = x + half;
  std::size_t i = 0;
  for (; i + kLanes <= half; i += kLanes) {
    full(x + i, a);
    full(second + i, b);
  }
  tail(x + i, half - i, a);
  if (i + kLanes <= n - half) {  // the second half has one gene more: maybe one vector more
    full(second + i, b);
    i += kLanes;
  }
  tail(second + i, n - half - i, b);
}

// The sphere and its projection of one team from sphere_halves_avx2: the lane sums, then the
// folded genes of a half that has any.
MIXME_AVX2 inline double sphere_team_avx2(const Gene* x, std::size_t n, double worst,
                                          double* descriptor) {
  HalfLanes a, b;
  sphere_halves_avx2(x, n, a, b);
  alignas(32) double cost_first[kLanes], cost_second[kLanes], first[kLanes], second[kLanes];
  _mm256_store_pd(cost_first, a.cost_lo);
  _mm256_store_pd(cost_first + 4, a.cost_hi);
  _mm256_store_pd(first, a.fold_lo);
  _mm256_store_pd(first + 4, a.fold_hi);
  _mm256_store_pd(cost_second, b.cost_lo);
  _mm256_store_pd(cost_second + 4, b.cost_hi);
  _mm256_store_pd(second, b.fold_lo);
  _mm256_store_pd(second + 4, b.fold_hi);
  double cost;
  lane_sums_avx2(first, second, cost_first, cost_second, descriptor, &cost);
  const std::size_t half = n / 2;
  if (!_mm256_testz_si256(a.outside, a.outside)) descriptor[0] += folded_outside_avx2(x, 0, half);
  if (!_mm256_testz_si256(b.outside, b.outside)) descriptor[1] += folded_outside_avx2(x, half, n);
  return normalised_objective(cost, worst);
}

// AVX2 without FMA: bit-identical to the baseline copy (see above). The per-team entry, and the
// batch loop (its dispatch and prologue once per batch).
MIXME_AVX2 double sphere_fused_avx2(const Gene* x, std::size_t n, double* descriptor) {
  return sphere_team_avx2(x, n, sphere_worst_cost_inline(n), descriptor);
}
MIXME_AVX2 void sphere_many_avx2(const Gene* x, std::size_t n, std::size_t count, double* fitness,
                                 double* descriptors) {
  const double worst = sphere_worst_cost_inline(n);
  for (std::size_t b = 0; b < count; ++b) {
    fitness[b] = sphere_team_avx2(x + b * n, n, worst, descriptors + 2 * b);
  }
}
#undef MIXME_AVX2

bool env_set(const char* name) {
  const char* value = std::getenv(name);
  return value && value[0] == '1';
}

// 0 baseline, 1 AVX2, 2 AVX-512; MIXME_NO_AVX2=1 / MIXME_NO_AVX512=1 as for the operators.
int cpu_level() {
  static const int level = [] {
    __builtin_cpu_init();
    if (env_set("MIXME_NO_AVX2") || !__builtin_cpu_supports("avx2")) return 0;
    if (env_set("MIXME_NO_AVX512")) return 1;
    const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                        __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
    return avx512 ? 2 : 1;
  }();
  return level;
}
#endif

}  // namespace

double sphere_objective_and_projection(const Gene* x, std::size_t n, double* descriptor) {
#if defined(__x86_64__) && defined(__GNUC__)
  const int level = cpu_level();
  if (level == 2) return sphere_fused_avx512(x, n, descriptor);
  if (level == 1) return sphere_fused_avx2(x, n, descriptor);
#endif
  return sphere_fused(x, n, descriptor);
}

void sphere_objective_and_projection_many(const Gene* x, std::size_t n, std::size_t count,
                                          double* fitness, double* descriptors) {
#if defined(__x86_64__) && defined(__GNUC__)
  const int level = cpu_level();
  if (level == 2) {  // per team: the batch loop made GCC's AVX-512 copy no faster
    for (std::size_t b = 0; b < count; ++b) {
      fitness[b] = sphere_fused_avx512(x + b * n, n, descriptors + 2 * b);
    }
    return;
  }
  if (level == 1) return sphere_many_avx2(x, n, count, fitness, descriptors);
#endif
  sphere_many_with<sphere_lanes>(x, n, count, fitness, descriptors);
}

double arm_fitness(const Gene* angles, std::size_t n) {
  double mean = 0.0;
  for (std::size_t j = 0; j < n; ++j) mean += clamp_angle(angles[j]);
  mean /= static_cast<double>(n);
  double var = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double d = clamp_angle(angles[j]) - mean;
    var += d * d;
  }
  return -var / static_cast<double>(n);
}

void arm_end_effector(const Gene* angles, std::size_t n, double link_length, double* xy) {
  double theta = 0.0, x = 0.0, y = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    theta += clamp_angle(angles[j]);
    x += link_length * std::cos(theta);
    y += link_length * std::sin(theta);
  }
  xy[0] = x;
  xy[1] = y;
}

}  // namespace mixme
