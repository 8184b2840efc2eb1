#include "mixme/variation/cpu_dispatch.h"

#include <cstdlib>

namespace mixme {

bool use_avx2() {
#if MIXME_AVX2_DISPATCH
  static const bool avx2 = [] {
    const char* off = std::getenv("MIXME_NO_AVX2");
    if (off && off[0] == '1') return false;
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return avx2;
#else
  return false;
#endif
}

}  // namespace mixme
