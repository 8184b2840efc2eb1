#pragma once
// Parameters of the variation operators (config keys in brackets).

namespace mixme {

struct VariationParams {
  // Polynomial mutation (Deb).
  double eta = 10.0;           // [eta] distribution index
  double mutation_rate = 0.1;  // [mutation_rate] probability that a gene is mutated
  double gene_low = -0.5;      // [gene_low] bounds of the mutation; untouched genes are
  double gene_high = 0.5;      // [gene_high] never clipped
  // Isoline (Iso+LineDD).
  double iso_sigma = 0.005;  // [iso_sigma]
  double line_sigma = 0.05;  // [line_sigma]
};

// Throws InputError naming the field: eta >= 0, mutation_rate in [0, 1], gene_low < gene_high,
// iso_sigma >= 0, line_sigma >= 0, all finite.
void validate(const VariationParams& params);

}  // namespace mixme
