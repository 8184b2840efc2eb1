#pragma once
// The memory of the machine a process runs on, for checks that refuse what cannot fit.

#include <cstdint>
#include <optional>

namespace mixme {

// Physical memory of the machine (or the cgroup limit, if lower); nullopt if unknown.
std::optional<std::uint64_t> machine_memory();

// a + b and a x b, saturating at UINT64_MAX instead of wrapping (memory figures).
std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b);
std::uint64_t saturating_mul(std::uint64_t a, std::uint64_t b);

}  // namespace mixme
