#pragma once
// Polynomial mutation (Deb & Agrawal 1999), per gene.

#include <span>

#include "mixme/core/rng.h"
#include "mixme/core/types.h"
#include "mixme/variation/operator.h"
#include "mixme/variation/variation_params.h"

namespace mixme {

// Mutates genes in place. Each gene is selected independently with probability
// params.mutation_rate (every gene of every layer can be selected); unselected genes stay
// bit-identical. A selected gene x moves by dq (hi - lo), with dq from Deb's formula
// (lo = gene_low, hi = gene_high, eta = params.eta):
//   d1 = (x - lo) / (hi - lo), d2 = (hi - x) / (hi - lo), p = 1 / (eta + 1), r ~ U[0, 1)
//   r < 0.5: dq = (2r + (1 - 2r) (1 - d1)^(eta + 1))^p - 1
//   else:    dq = 1 - (2(1 - r) + 2(r - 0.5) (1 - d2)^(eta + 1))^p
// A gene inside [lo, hi] stays inside. A gene outside the bounds (e.g. a large initial
// weight) is never truncated: d1, d2 are taken at its clamped position and dq (hi - lo) is
// added to its own value, so it moves by at most hi - lo, towards the box or not at all.
// Draws: selection by geometric skips (one uniform per selected gene plus one), then one
// uniform per selected gene, all from rng in gene order.
void polynomial_mutation(std::span<Gene> genes, const VariationParams& params, Rng& rng);

// dq for one gene at position x with uniform r (exposed for tests).
double polynomial_delta(double x, double lo, double hi, double eta, double r);

// Table entry "mutation": one parent, copied then mutated with stream kMutation; parameters
// eta, mutation_rate, gene_low, gene_high.
extern const OperatorDef kPolynomialMutationOperator;

}  // namespace mixme
