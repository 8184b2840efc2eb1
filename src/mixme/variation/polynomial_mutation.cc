#include "mixme/variation/polynomial_mutation.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "mixme/core/error.h"

namespace mixme {

double polynomial_delta(double x, double lo, double hi, double eta, double r) {
  const double range = hi - lo;
  const double clamped = std::clamp(x, lo, hi);
  const double d1 = (clamped - lo) / range;
  const double d2 = (hi - clamped) / range;
  const double p = 1.0 / (eta + 1.0);
  if (r < 0.5) {
    const double val = 2.0 * r + (1.0 - 2.0 * r) * std::pow(1.0 - d1, eta + 1.0);
    return std::pow(val, p) - 1.0;
  }
  const double val = 2.0 * (1.0 - r) + 2.0 * (r - 0.5) * std::pow(1.0 - d2, eta + 1.0);
  return 1.0 - std::pow(val, p);
}

void polynomial_mutation(std::span<Gene> genes, const VariationParams& params, Rng& rng) {
  const double rate = params.mutation_rate;
  if (rate <= 0.0 || genes.empty()) return;
  const double lo = params.gene_low, hi = params.gene_high;
  // Index of the next selected gene: gaps between Bernoulli(rate) successes are geometric,
  // so a gene is selected with probability rate, independently, at O(rate * n) draws.
  const double log_keep = rate < 1.0 ? std::log1p(-rate) : 0.0;
  auto gap = [&]() -> std::size_t {
    if (rate >= 1.0) return 0;
    const double u = 1.0 - rng.uniform();  // (0, 1]
    const double g = std::floor(std::log(u) / log_keep);
    return g < static_cast<double>(genes.size()) ? static_cast<std::size_t>(g) : genes.size();
  };
  for (std::size_t i = gap(); i < genes.size(); i += 1 + gap()) {
    const double x = genes[i];
    const double dq = polynomial_delta(x, lo, hi, params.eta, rng.uniform());
    Gene y = static_cast<Gene>(x + dq * (hi - lo));
    // Rounding must not push an in-bounds gene out.
    if (x >= lo && x <= hi) y = std::clamp(y, static_cast<Gene>(lo), static_cast<Gene>(hi));
    genes[i] = y;
  }
}

namespace {

void make(const OperatorCall& call) {
  const std::size_t genes = call.layout->total();
  for (std::size_t k = 0; k < call.count; ++k) {
    const Gene* parent = call.parents[k];
    std::copy(parent, parent + genes, call.children[k]);
    polynomial_mutation({call.children[k], genes}, *call.params, call.rngs[k]);
  }
}

void check(const VariationParams& p) {
  if (!(p.gene_high > p.gene_low)) {
    throw InputError("gene_high = " + std::to_string(p.gene_high) +
                     " is invalid (must be > gene_low = " + std::to_string(p.gene_low) + ")");
  }
}

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr OperatorParam kParams[] = {
    {"eta", "polynomial mutation distribution index", &VariationParams::eta, 0.0, kInf},
    {"mutation_rate", "polynomial mutation: probability per gene", &VariationParams::mutation_rate,
     0.0, 1.0},
    {"gene_low", "polynomial mutation lower bound", &VariationParams::gene_low, -kInf, kInf},
    {"gene_high", "polynomial mutation upper bound (> gene_low)", &VariationParams::gene_high,
     -kInf, kInf},
};

}  // namespace

constinit const OperatorDef kPolynomialMutationOperator = {
    .name = "mutation",
    .help = "batch share of polynomial mutation (default: method)",
    .purpose = Purpose::kMutation,
    .make = make,
    .params = kParams,
    .check = check,
    .always_in_metrics = true,
};

}  // namespace mixme
