#include "mixme/variation/variation_params.h"

#include <cmath>
#include <string>

#include "mixme/core/error.h"

namespace mixme {
namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  if (!ok) {
    throw InputError(std::string(field) + " = " + std::to_string(value) + " is invalid (" + rule +
                     ")");
  }
}

}  // namespace

void validate(const VariationParams& params) {
  require(std::isfinite(params.eta) && params.eta >= 0.0, "eta", params.eta,
          "must be finite and >= 0");
  require(std::isfinite(params.mutation_rate) && params.mutation_rate >= 0.0 &&
              params.mutation_rate <= 1.0,
          "mutation_rate", params.mutation_rate, "must be in [0, 1]");
  require(std::isfinite(params.gene_low), "gene_low", params.gene_low, "must be finite");
  require(std::isfinite(params.gene_high) && params.gene_high > params.gene_low, "gene_high",
          params.gene_high, "must be finite and > gene_low");
  require(std::isfinite(params.iso_sigma) && params.iso_sigma >= 0.0, "iso_sigma", params.iso_sigma,
          "must be finite and >= 0");
  require(std::isfinite(params.line_sigma) && params.line_sigma >= 0.0, "line_sigma",
          params.line_sigma, "must be finite and >= 0");
}

}  // namespace mixme
