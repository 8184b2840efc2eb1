#pragma once
// Hot loops of the operators are compiled three times: for the baseline x86-64 ISA, for AVX2
// and for AVX-512 (chosen at run time). The vector copies are built without FMA and without
// floating-point contraction (the AVX-512 copies are in files compiled with
// -ffp-contract=off), so each lane performs exactly the IEEE operations of the baseline copy:
// results are bit-identical on every CPU.

namespace mixme {

#if defined(__x86_64__) && defined(__GNUC__)
#define MIXME_AVX2_DISPATCH 1
#define MIXME_TARGET_AVX2 __attribute__((target("avx2,no-fma")))
#define MIXME_TARGET_AVX512 \
  __attribute__((target("avx512f,avx512vl,avx512dq,avx512bw,avx2,no-fma")))
#else
#define MIXME_AVX2_DISPATCH 0
#define MIXME_TARGET_AVX2
#define MIXME_TARGET_AVX512
#endif

// Widest instruction set the vector copies may use on this CPU (checked once).
// MIXME_NO_AVX2=1 forces the baseline, MIXME_NO_AVX512=1 caps it at AVX2.
enum class SimdLevel { kBaseline = 0, kAvx2 = 1, kAvx512 = 2 };
SimdLevel simd_level();
// True if this CPU runs the AVX2 (or wider) copies.
inline bool use_avx2() { return simd_level() >= SimdLevel::kAvx2; }

}  // namespace mixme
