#include "mixme/variation/sbx.h"

#include <cmath>
#include <cstddef>
#include <limits>

namespace mixme {

double sbx_beta(double u, double eta) {
  const double p = 1.0 / (eta + 1.0);
  return u <= 0.5 ? std::pow(2.0 * u, p) : std::pow(1.0 / (2.0 * (1.0 - u)), p);
}

void sbx(std::span<const Gene> x1, std::span<const Gene> x2, std::span<Gene> child, double eta,
         double rate, Rng& rng) {
  for (std::size_t i = 0; i < child.size(); ++i) {
    const double a = x1[i], b = x2[i];
    if (rate < 1.0 && !(rng.uniform() < rate)) {
      child[i] = x1[i];
      continue;
    }
    const double beta = sbx_beta(rng.uniform(), eta);
    const bool first = rng.uniform() < 0.5;
    child[i] = static_cast<Gene>(first ? 0.5 * ((1.0 + beta) * a + (1.0 - beta) * b)
                                       : 0.5 * ((1.0 - beta) * a + (1.0 + beta) * b));
  }
}

namespace {

void make(const OperatorCall& call) {
  const std::size_t genes = call.layout->total();
  for (std::size_t k = 0; k < call.count; ++k) {
    sbx({call.parents[2 * k], genes}, {call.parents[2 * k + 1], genes}, {call.children[k], genes},
        call.params->sbx_eta, call.params->sbx_rate, call.rngs[k]);
  }
}

constexpr OperatorParam kParams[] = {
    {"sbx.eta", "SBX distribution index (larger: children closer to their parents)",
     &VariationParams::sbx_eta, 0.0, std::numeric_limits<double>::infinity()},
    {"sbx.rate", "SBX: probability that a gene is crossed", &VariationParams::sbx_rate, 0.0, 1.0},
};

}  // namespace

constinit const OperatorDef kSbxOperator = {
    .name = "sbx",
    .help = "batch share of simulated binary crossover (default: 0)",
    .parents = 2,
    .purpose = Purpose::kSbx,
    .make = make,
    .params = kParams,
};

}  // namespace mixme
