#pragma once
// What one agent's MLP costs, computed from its sizes before anything is allocated: its genes
// and the bytes of its packed copy (Mlp: per layer (in + 1) x out padded to the widest SIMD
// lanes, plus two activation buffers of the widest padded layer). Saturates, never wraps.

#include <cstdint>
#include <vector>

namespace mixme {

struct MlpCost {
  std::uint64_t genes = 0;
  std::uint64_t packed_bytes = 0;
};
MlpCost mlp_cost(std::uint64_t input, const std::vector<std::uint64_t>& hidden,
                 std::uint64_t output);

}  // namespace mixme
