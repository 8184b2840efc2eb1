// Highway runtime dispatch: this file is compiled once per target (foreach_target.h) and
// HWY_DYNAMIC_DISPATCH picks the best one the CPU supports at run time.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "mixme/policy/grad_kernels.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// Must follow foreach_target.h.
#include "hwy/highway.h"
#include "mixme/policy/grad_kernels.h"

HWY_BEFORE_NAMESPACE();
namespace mixme {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Rows [r, r + MR) x columns [c, c + NR * lanes) of C: MR * NR accumulators stay in
// registers while k streams by; each step broadcasts MR entries of A and loads NR vectors of
// one row of B.
template <std::size_t MR, std::size_t NR>
HWY_INLINE void GemmBlock(std::size_t k, const float* HWY_RESTRICT a, std::size_t lda,
                          const float* HWY_RESTRICT b, std::size_t ldb, float* HWY_RESTRICT c,
                          std::size_t ldc, const float* HWY_RESTRICT bias, bool relu,
                          bool accumulate) {
  const hn::ScalableTag<float> d;
  const std::size_t n = hn::Lanes(d);
  using V = hn::Vec<decltype(d)>;
  V acc[MR][NR];
  for (std::size_t r = 0; r < MR; ++r) {
    for (std::size_t j = 0; j < NR; ++j) {
      if (accumulate) {
        acc[r][j] = hn::Load(d, c + r * ldc + j * n);
      } else if (bias != nullptr) {
        acc[r][j] = hn::Load(d, bias + j * n);
      } else {
        acc[r][j] = hn::Zero(d);
      }
    }
  }
  for (std::size_t i = 0; i < k; ++i) {
    V bv[NR];
    for (std::size_t j = 0; j < NR; ++j) bv[j] = hn::Load(d, b + i * ldb + j * n);
    for (std::size_t r = 0; r < MR; ++r) {
      const V av = hn::Set(d, a[r * lda + i]);
      for (std::size_t j = 0; j < NR; ++j) acc[r][j] = hn::MulAdd(av, bv[j], acc[r][j]);
    }
  }
  if (relu) {
    const V zero = hn::Zero(d);
    for (std::size_t r = 0; r < MR; ++r) {
      for (std::size_t j = 0; j < NR; ++j) acc[r][j] = hn::Max(acc[r][j], zero);
    }
  }
  for (std::size_t r = 0; r < MR; ++r) {
    for (std::size_t j = 0; j < NR; ++j) hn::Store(acc[r][j], d, c + r * ldc + j * n);
  }
}

template <std::size_t NR>
HWY_INLINE void GemmColumns(std::size_t m, std::size_t k, const float* a, std::size_t lda,
                            const float* b, std::size_t ldb, float* c, std::size_t ldc,
                            const float* bias, bool relu, bool accumulate) {
  constexpr std::size_t kRows = 4;
  std::size_t r = 0;
  for (; r + kRows <= m; r += kRows) {
    GemmBlock<kRows, NR>(k, a + r * lda, lda, b, ldb, c + r * ldc, ldc, bias, relu, accumulate);
  }
  for (; r < m; ++r) {
    GemmBlock<1, NR>(k, a + r * lda, lda, b, ldb, c + r * ldc, ldc, bias, relu, accumulate);
  }
}

void GradGemm(std::size_t m, std::size_t n, std::size_t k, const float* a, std::size_t lda,
              const float* b, std::size_t ldb, float* c, std::size_t ldc, const float* bias,
              bool relu, bool accumulate) {
  const hn::ScalableTag<float> d;
  const std::size_t lanes = hn::Lanes(d);
  // 4 x 4 vectors of accumulators need 32 registers' room (AVX-512, SVE, NEON); 4 x 2 fit 16.
#if HWY_TARGET <= HWY_AVX3 || HWY_ARCH_ARM
  constexpr std::size_t kWide = 4;
#else
  constexpr std::size_t kWide = 2;
#endif
  std::size_t col = 0;
  const auto bias_at = [&](std::size_t j) { return bias == nullptr ? nullptr : bias + j; };
  for (; col + kWide * lanes <= n; col += kWide * lanes) {
    GemmColumns<kWide>(m, k, a, lda, b + col, ldb, c + col, ldc, bias_at(col), relu, accumulate);
  }
  for (; col < n; col += lanes) {
    GemmColumns<1>(m, k, a, lda, b + col, ldb, c + col, ldc, bias_at(col), relu, accumulate);
  }
}

// Lanes [i, i + Lanes(d)) of one Adam step; d is the full vector or one lane for the tail, so
// every gene goes through the same operations.
template <class D>
HWY_INLINE void AdamLanes(D d, std::size_t i, float* HWY_RESTRICT params,
                          const float* HWY_RESTRICT grad, float* HWY_RESTRICT m,
                          float* HWY_RESTRICT v, float b1, float a1, float b2, float a2, float c1,
                          float c2, float lr, float eps) {
  const auto g = hn::LoadU(d, grad + i);
  const auto mi = hn::Add(hn::Mul(hn::Set(d, b1), hn::LoadU(d, m + i)), hn::Mul(hn::Set(d, a1), g));
  const auto vi =
      hn::Add(hn::Mul(hn::Set(d, b2), hn::LoadU(d, v + i)), hn::Mul(hn::Set(d, a2), hn::Mul(g, g)));
  hn::StoreU(mi, d, m + i);
  hn::StoreU(vi, d, v + i);
  const auto den = hn::Add(hn::Sqrt(hn::Mul(vi, hn::Set(d, c2))), hn::Set(d, eps));
  const auto step = hn::Div(hn::Mul(hn::Set(d, lr), hn::Mul(mi, hn::Set(d, c1))), den);
  hn::StoreU(hn::Sub(hn::LoadU(d, params + i), step), d, params + i);
}

void GradAdamStep(std::size_t n, float* HWY_RESTRICT params, const float* HWY_RESTRICT grad,
                  float* HWY_RESTRICT m, float* HWY_RESTRICT v, float b1, float a1, float b2,
                  float a2, float c1, float c2, float lr, float eps) {
  const hn::ScalableTag<float> d;
  const hn::CappedTag<float, 1> d1;
  const std::size_t lanes = hn::Lanes(d);
  std::size_t i = 0;
  for (; i + lanes <= n; i += lanes) {
    AdamLanes(d, i, params, grad, m, v, b1, a1, b2, a2, c1, c2, lr, eps);
  }
  for (; i < n; ++i) AdamLanes(d1, i, params, grad, m, v, b1, a1, b2, a2, c1, c2, lr, eps);
}

std::size_t GradFloatLanes() { return hn::Lanes(hn::ScalableTag<float>()); }

}  // namespace HWY_NAMESPACE
}  // namespace mixme
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace mixme {

HWY_EXPORT(GradGemm);
HWY_EXPORT(GradFloatLanes);
HWY_EXPORT(GradAdamStep);

void grad_adam_step(std::size_t n, float* params, const float* grad, float* m, float* v, float b1,
                    float a1, float b2, float a2, float c1, float c2, float lr, float eps) {
  HWY_DYNAMIC_DISPATCH(GradAdamStep)(n, params, grad, m, v, b1, a1, b2, a2, c1, c2, lr, eps);
}

void grad_gemm(std::size_t m, std::size_t n, std::size_t k, const float* a, std::size_t lda,
               const float* b, std::size_t ldb, float* c, std::size_t ldc, const float* bias,
               bool relu, bool accumulate) {
  HWY_DYNAMIC_DISPATCH(GradGemm)(m, n, k, a, lda, b, ldb, c, ldc, bias, relu, accumulate);
}

std::size_t grad_pad_unit() {
  // Lanes are powers of two: 16 floats (AVX-512) or a wider SVE vector covers every target.
  const std::size_t lanes = HWY_DYNAMIC_DISPATCH(GradFloatLanes)();
  return lanes > 16 ? lanes : 16;
}

}  // namespace mixme
#endif  // HWY_ONCE
