#include "mixme/variation/cpu_dispatch.h"

#include <cstdlib>

namespace mixme {
namespace {

bool env_set(const char* name) {
  const char* value = std::getenv(name);
  return value && value[0] == '1';
}

}  // namespace

SimdLevel simd_level() {
#if MIXME_AVX2_DISPATCH
  static const SimdLevel level = [] {
    if (env_set("MIXME_NO_AVX2")) return SimdLevel::kBaseline;
    __builtin_cpu_init();
    if (!__builtin_cpu_supports("avx2")) return SimdLevel::kBaseline;
    if (env_set("MIXME_NO_AVX512")) return SimdLevel::kAvx2;
    const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                        __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
    return avx512 ? SimdLevel::kAvx512 : SimdLevel::kAvx2;
  }();
  return level;
#else
  return SimdLevel::kBaseline;
#endif
}

}  // namespace mixme
