#pragma once
// The SIMD kernels behind MlpGrad (grad_kernels.cc, Highway runtime dispatch): one dense
// matrix product and the elementwise steps of the backward pass.

#include <cstddef>

namespace mixme {

// C[m x n] = A[m x k] * B[k x n] (+ C if accumulate), every matrix row-major with leading
// dimensions lda, ldb, ldc (in floats). n must be a multiple of grad_pad_unit(); B's and C's
// rows must be aligned to the vector size (ldb, ldc multiples of grad_pad_unit(), B and C
// from hwy::AllocateAligned). If bias is given (n floats, aligned), each row of C starts from
// it instead of 0; if relu, C = max(C, 0) at the end. Each entry is accumulated over k in
// increasing order with fused multiply-adds, so on FMA targets the result does not depend on
// the vector width.
void grad_gemm(std::size_t m, std::size_t n, std::size_t k, const float* a, std::size_t lda,
               const float* b, std::size_t ldb, float* c, std::size_t ldc, const float* bias,
               bool relu, bool accumulate);

// One Adam step over n genes (adam.h), in float: m = b1 m + a1 g, v = b2 v + a2 g^2,
// p -= lr * (m c1) / (sqrt(v c2) + eps), with c1 = 1 / (1 - b1^t), c2 = 1 / (1 - b2^t).
// Separate multiplies and adds (no fused ones), and IEEE sqrt and division: the same bits on
// every target. Any alignment.
void grad_adam_step(std::size_t n, float* params, const float* grad, float* m, float* v, float b1,
                    float a1, float b2, float a2, float c1, float c2, float lr, float eps);

// The padding unit (floats) of grad_gemm's n and leading dimensions: a multiple of every
// dispatched target's float lanes.
std::size_t grad_pad_unit();

}  // namespace mixme
