#include "mixme/policy/mlp_shape.h"

#include <cmath>
#include <string>

#include "mixme/core/error.h"

namespace mixme {

std::size_t MlpShape::kernel_offset(std::size_t layer) const {
  std::size_t offset = 0;
  for (std::size_t l = 0; l < layer; ++l) {
    offset += (layer_inputs(l) + 1) * layer_outputs(l);
  }
  return offset;
}

void MlpShape::validate() const {
  if (input == 0) throw InputError("policy: an agent's MLP needs at least one input");
  if (output == 0) throw InputError("policy: an agent's MLP needs at least one output");
  for (std::size_t h = 0; h < hidden.size(); ++h) {
    if (hidden[h] == 0) {
      throw InputError("policy: hidden layer " + std::to_string(h) +
                       " has size 0 (hidden sizes must be positive, e.g. [64, 64])");
    }
  }
}

void lecun_uniform_init(const MlpShape& shape, Rng& rng, Gene* params) {
  for (std::size_t l = 0; l < shape.num_layers(); ++l) {
    const std::size_t in = shape.layer_inputs(l);
    const std::size_t out = shape.layer_outputs(l);
    const double limit = std::sqrt(3.0 / static_cast<double>(in));
    Gene* kernel = params + shape.kernel_offset(l);
    for (std::size_t k = 0; k < in * out; ++k) {
      kernel[k] = static_cast<Gene>(rng.uniform(-limit, limit));
    }
    Gene* bias = params + shape.bias_offset(l);
    for (std::size_t o = 0; o < out; ++o) bias[o] = 0.0f;
  }
}

void lecun_uniform_teams(const std::vector<MlpShape>& shapes, std::uint64_t seed,
                         TeamBatch* teams) {
  for (std::size_t b = 0; b < teams->size(); ++b) {
    Rng rng = Rng::stream(seed, Purpose::kInitialTeams, 0, b);
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      lecun_uniform_init(shapes[i], rng, teams->agent(b, i));
    }
  }
}

}  // namespace mixme
