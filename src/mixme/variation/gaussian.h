#pragma once
// Fast standard-normal fill for the variation operators. Rng::normal (polar method) costs
// tens of ns per draw; the operators need ~10^9 draws per run, so they use this instead.

#include <cstddef>
#include <cstdint>

#include "mixme/core/rng.h"
#include "mixme/core/types.h"

namespace mixme {

// Fills out[0, n) with independent standard normals drawn from rng. Deterministic in (rng
// state, n) and portable: plain IEEE float arithmetic (Box-Muller with polynomial log, sqrt
// and sin/cos, relative error ~1e-7), no libm calls, vectorised by the compiler. Normals
// come in rounds of up to 256 from one rng.next() per two normals, rounded up to whole
// blocks of kNormalBlock (so a fill of 1 consumes kNormalBlock / 2 words). Tails are cut at
// |z| < 5.8 (uniforms have 23 bits).
inline constexpr std::size_t kNormalBlock = 16;
// Runs the AVX-512 or AVX2 copy where the CPU has it; the result is the same bits either way.
void fill_standard_normal(Rng& rng, float* out, std::size_t n);

// fill_standard_normal(rngs[s], out[s], n) for s in [0, streams), any streams: the same
// normals and the same rng states afterwards, but up to kLockstepStreams generators are
// stepped together in vector registers.
inline constexpr std::size_t kLockstepStreams = 8;
void fill_standard_normal_many(Rng* rngs, float* const* out, std::size_t streams, std::size_t n);

namespace detail {
// The baseline-ISA copies, for the tests that every copy agrees bit for bit.
void fill_standard_normal_baseline(Rng& rng, float* out, std::size_t n);
void fill_standard_normal_many_baseline(Rng* rngs, float* const* out, std::size_t streams,
                                        std::size_t n);

// Box-Muller on `count` pairs of 32-bit words (pair p: radius word radius[p], angle word
// angle[p]) into cos_out / sin_out, by the baseline copy or, where the CPU has AVX2 (else the
// baseline again), the AVX2 copy: for the tests that both give the same bits for every word.
void box_muller_baseline(const std::uint32_t* radius, const std::uint32_t* angle, std::size_t count,
                         float* cos_out, float* sin_out);
void box_muller_avx2(const std::uint32_t* radius, const std::uint32_t* angle, std::size_t count,
                     float* cos_out, float* sin_out);

// The isoline (isoline.h) of count <= kLockstepStreams children of n <= kIsolineGroupMaxGenes
// genes, for the AVX2 copy of isoline_many: the n + 1 normals of each child are those of
// fill_standard_normal_many(rngs, z, count, n + 1), normal 0 the line scalar, and each block
// of 8 is combined into the child as the fill transposes it (no noise buffer). Only on a CPU
// with AVX2 (the caller checks simd_level()); a no-op where AVX2 copies are not built.
inline constexpr std::size_t kIsolineGroupMaxGenes = 256;
void isoline_group_avx2(std::size_t count, const Gene* const* x1, const Gene* const* x2,
                        Gene* const* child, std::size_t n, float iso, float line_sigma, Rng* rngs);
}  // namespace detail

}  // namespace mixme
