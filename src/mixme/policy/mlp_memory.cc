#include "mixme/policy/mlp_memory.h"

#include <algorithm>

#include "mixme/core/system_memory.h"

namespace mixme {
namespace {

// Float lanes of the widest SIMD target (AVX-512): the MLP pads every layer to this.
constexpr std::uint64_t kMaxLanes = 16;

std::uint64_t round_up(std::uint64_t n, std::uint64_t m) {
  return saturating_mul(saturating_add(n, m - 1) / m, m);
}

}  // namespace

MlpCost mlp_cost(std::uint64_t input, const std::vector<std::uint64_t>& hidden,
                 std::uint64_t output) {
  MlpCost cost;
  std::uint64_t in = input, packed = 0, widest = 0;
  for (std::size_t l = 0; l <= hidden.size(); ++l) {
    const std::uint64_t out = l < hidden.size() ? hidden[l] : output;
    cost.genes = saturating_add(cost.genes, saturating_mul(saturating_add(in, 1), out));
    const std::uint64_t padded = round_up(out, kMaxLanes);
    packed = saturating_add(packed, saturating_mul(saturating_add(in, 1), padded));
    widest = std::max(widest, padded);
    in = out;
  }
  cost.packed_bytes =
      saturating_mul(saturating_add(packed, saturating_mul(2, widest)), sizeof(float));
  return cost;
}

}  // namespace mixme
