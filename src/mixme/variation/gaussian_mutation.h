#pragma once
// Gaussian mutation: pyribs' GaussianEmitter and QDax's isotropic Gaussian variation
// (isoline with line_sigma = 0).

#include <cstddef>
#include <span>

#include "mixme/core/rng.h"
#include "mixme/core/types.h"
#include "mixme/variation/operator.h"

namespace mixme {

// child = parent + sigma N(0, I), every gene. parent and child have the same length and
// must not overlap. Draws: fill_standard_normal in chunks, one normal per gene in gene
// order. Computed in float without FMA, so the result is the same bits on every CPU
// (cpu_dispatch.h). Nothing is clipped (pyribs clips only to explicit bounds; Mix-ME genes
// are unbounded network weights).
void gaussian_mutation(std::span<const Gene> parent, std::span<Gene> child, double sigma, Rng& rng);

// gaussian_mutation({parent[k], n}, {child[k], n}, sigma, rngs[k]) for every k < count: the
// same children bit for bit and the same rng states afterwards, with up to kLockstepStreams
// generators stepped together.
void gaussian_mutation_many(std::size_t count, const Gene* const* parent, Gene* const* child,
                            std::size_t n, double sigma, Rng* rngs);

// Table entry "gaussian": one parent, stream kGaussian, groups of up to kLockstepStreams;
// parameter gaussian.sigma.
extern const OperatorDef kGaussianMutationOperator;

}  // namespace mixme
