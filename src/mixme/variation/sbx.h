#pragma once
// Simulated binary crossover (Deb & Agrawal 1995), unbounded form, as pymoo's SBX with
// prob_var = sbx.rate and prob_bin = 0.5, keeping one of its two children.

#include <span>

#include "mixme/core/rng.h"
#include "mixme/core/types.h"
#include "mixme/variation/operator.h"

namespace mixme {

// child from parents x1, x2 (same length, no overlap). Each gene is crossed independently
// with probability rate, else copied from x1. A crossed gene takes, with probability 1/2
// each, c1 = ((1 + b) x1 + (1 - b) x2) / 2 or c2 = ((1 - b) x1 + (1 + b) x2) / 2 with the
// spread b = sbx_beta(u, eta), u ~ U[0, 1). Computed in double, stored as float. Draws per
// gene in gene order: one uniform for the selection (none when rate = 1), and for a crossed
// gene one for u and one for the choice of child.
void sbx(std::span<const Gene> x1, std::span<const Gene> x2, std::span<Gene> child, double eta,
         double rate, Rng& rng);

// b = (2u)^(1/(eta+1)) for u <= 1/2, else (1 / (2 (1 - u)))^(1/(eta+1)); P(b <= 1) = 1/2, so
// half of the crossed genes land between their parents' values.
double sbx_beta(double u, double eta);

// Table entry "sbx": two parents, stream kSbx; parameters sbx.eta, sbx.rate.
extern const OperatorDef kSbxOperator;

}  // namespace mixme
