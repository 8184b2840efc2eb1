#pragma once
// Hot loops of the operators are compiled twice: for the baseline x86-64 ISA and for AVX2
// (chosen at run time). The AVX2 copy is built without FMA, so each lane performs exactly
// the IEEE operations of the baseline copy: results are bit-identical on every CPU.

namespace mixme {

#if defined(__x86_64__) && defined(__GNUC__)
#define MIXME_AVX2_DISPATCH 1
#define MIXME_TARGET_AVX2 __attribute__((target("avx2,no-fma")))
#else
#define MIXME_AVX2_DISPATCH 0
#define MIXME_TARGET_AVX2
#endif

// True if this CPU runs the AVX2 copies (checked once). MIXME_NO_AVX2=1 forces baseline.
bool use_avx2();

}  // namespace mixme
