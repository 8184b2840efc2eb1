#include "mixme/core/evaluator.h"

namespace mixme {

void Evaluations::resize(std::size_t batch, std::size_t dim) {
  descriptor_dim = dim;
  fitness.assign(batch, 0.0);
  descriptors.assign(batch * dim, 0.0);
  length.assign(batch, 0);
  terms.assign(batch * term_names.size(), 0.0);
  env_steps = 0;
  if (record_transitions) {
    transitions.resize(batch);
    for (Transitions& t : transitions) t.clear();
  } else {
    transitions.clear();
  }
}

}  // namespace mixme
