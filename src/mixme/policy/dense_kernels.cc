// Highway runtime dispatch: this file is compiled once per target (foreach_target.h) and
// HWY_DYNAMIC_DISPATCH picks the best one the CPU supports at run time.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "mixme/policy/dense_kernels.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// Must follow foreach_target.h.
#include "hwy/highway.h"
#include "mixme/policy/dense_kernels.h"

HWY_BEFORE_NAMESPACE();
namespace mixme {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Outputs [o, o + K * N) of one layer: K accumulators stay in registers while the inputs
// stream by; each adds x_i times a contiguous slice of kernel row i.
template <std::size_t K>
HWY_INLINE void DenseBlock(const PackedLayer& layer, const float* HWY_RESTRICT x, std::size_t o,
                           float* HWY_RESTRICT y) {
  const hn::ScalableTag<float> d;
  const std::size_t n = hn::Lanes(d);
  using V = hn::Vec<decltype(d)>;
  V acc[K];
  for (std::size_t k = 0; k < K; ++k) acc[k] = hn::Load(d, layer.bias + o + k * n);
  const float* HWY_RESTRICT row = layer.kernel + o;
  for (std::size_t i = 0; i < layer.in; ++i, row += layer.padded_out) {
    const V xi = hn::Set(d, x[i]);
    for (std::size_t k = 0; k < K; ++k) acc[k] = hn::MulAdd(xi, hn::Load(d, row + k * n), acc[k]);
  }
  if (layer.relu) {
    const V zero = hn::Zero(d);
    for (std::size_t k = 0; k < K; ++k) acc[k] = hn::Max(acc[k], zero);
  }
  for (std::size_t k = 0; k < K; ++k) hn::Store(acc[k], d, y + o + k * n);
}

void DenseLayer(const PackedLayer& layer, const float* HWY_RESTRICT x, float* HWY_RESTRICT y) {
  const hn::ScalableTag<float> d;
  const std::size_t n = hn::Lanes(d);
  std::size_t o = 0;
  for (; o + 8 * n <= layer.padded_out; o += 8 * n) DenseBlock<8>(layer, x, o, y);
  for (; o + 4 * n <= layer.padded_out; o += 4 * n) DenseBlock<4>(layer, x, o, y);
  for (; o + 2 * n <= layer.padded_out; o += 2 * n) DenseBlock<2>(layer, x, o, y);
  for (; o < layer.padded_out; o += n) DenseBlock<1>(layer, x, o, y);
}

const float* RunPackedLayers(const PackedLayer* layers, std::size_t num_layers, const float* input,
                             float* a, float* b) {
  const float* x = input;
  float* y = a;
  for (std::size_t l = 0; l < num_layers; ++l) {
    DenseLayer(layers[l], x, y);
    x = y;
    y = (y == a) ? b : a;
  }
  return x;
}

std::size_t FloatLanes() { return hn::Lanes(hn::ScalableTag<float>()); }
std::int64_t CurrentTarget() { return HWY_TARGET; }

}  // namespace HWY_NAMESPACE
}  // namespace mixme
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace mixme {

HWY_EXPORT(RunPackedLayers);
HWY_EXPORT(FloatLanes);
HWY_EXPORT(CurrentTarget);

const float* run_packed_layers(const PackedLayer* layers, std::size_t num_layers,
                               const float* input, float* a, float* b) {
  return HWY_DYNAMIC_DISPATCH(RunPackedLayers)(layers, num_layers, input, a, b);
}

std::size_t simd_float_lanes() { return HWY_DYNAMIC_DISPATCH(FloatLanes)(); }

std::string simd_target_name() { return hwy::TargetName(HWY_DYNAMIC_DISPATCH(CurrentTarget)()); }

}  // namespace mixme
#endif  // HWY_ONCE
