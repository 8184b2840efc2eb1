#pragma once
// Iso+LineDD variation (Vassiliades & Mouret 2018).

#include <cstddef>
#include <span>

#include "mixme/core/rng.h"
#include "mixme/core/types.h"
#include "mixme/variation/operator.h"

namespace mixme {

// child = x1 + iso_sigma N(0, I) + line_sigma N(0, 1) (x2 - x1), one line scalar per child.
// x1, x2 and child have the same length and must not overlap. Draws: fill_standard_normal,
// in chunks; the first value is the line scalar, the rest the isotropic noise in gene order.
// Computed in float, without FMA, so the result is the same bits on every CPU (see
// cpu_dispatch.h). Nothing is clipped.
void isoline(std::span<const Gene> x1, std::span<const Gene> x2, std::span<Gene> child,
             double iso_sigma, double line_sigma, Rng& rng);

// isoline({x1[k], n}, {x2[k], n}, {child[k], n}, iso_sigma, line_sigma, rngs[k]) for every k
// < count: the same children bit for bit and the same rng states afterwards, with the
// generators of up to kLockstepStreams children stepped together (gaussian.h).
void isoline_many(std::size_t count, const Gene* const* x1, const Gene* const* x2,
                  Gene* const* child, std::size_t n, double iso_sigma, double line_sigma,
                  Rng* rngs);

// Table entry "isoline": two parents (x1, x2), stream kIsoline, groups of up to
// kLockstepStreams children through isoline_many; parameters iso_sigma, line_sigma.
extern const OperatorDef kIsolineOperator;

}  // namespace mixme
