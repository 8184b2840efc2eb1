#pragma once
// Parameters of the variation operators (config keys in brackets). Each field is listed,
// with its valid range, in its operator's entry of the operator table (operator_table.h).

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
  // Gaussian mutation (pyribs GaussianEmitter, QDax isotropic Gaussian).
  double gaussian_sigma = 0.005;  // [gaussian.sigma]
  // Simulated binary crossover (Deb & Agrawal 1995).
  double sbx_eta = 15.0;  // [sbx.eta] distribution index
  double sbx_rate = 0.5;  // [sbx.rate] probability that a gene is crossed
};

// Throws InputError naming the key and its valid range for any parameter outside its
// operator-table range (or non-finite), and for gene_high <= gene_low. Defined with the
// operator table (operator_table.cc).
void validate(const VariationParams& params);

}  // namespace mixme
