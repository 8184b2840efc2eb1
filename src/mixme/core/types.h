#pragma once
// Scalar types shared by every component.

#include <cstdint>

namespace mixme {

// One parameter of a policy or a benchmark genotype. float: policies run in single precision
// (SIMD width), and archives of 1024 teams x 10^4 genes stay small.
using Gene = float;

// Index of an archive cell; -1 for "no cell" (e.g. a non-finite descriptor).
using CellIndex = std::int64_t;

}  // namespace mixme
