#pragma once
// Iso+LineDD variation (Vassiliades & Mouret 2018).

#include <span>

#include "mixme/core/rng.h"
#include "mixme/core/types.h"

namespace mixme {

// child = x1 + iso_sigma N(0, I) + line_sigma N(0, 1) (x2 - x1), one line scalar per child.
// x1, x2 and child have the same length; child may alias x1 or x2 only if it equals it
// element for element (it is written in one pass). Draws: the line scalar (Rng::normal)
// first, then the isotropic noise (fill_standard_normal, in blocks). Nothing is clipped.
void isoline(std::span<const Gene> x1, std::span<const Gene> x2, std::span<Gene> child,
             double iso_sigma, double line_sigma, Rng& rng);

}  // namespace mixme
