#pragma once
// The shape of one agent's MLP and where each of its parameters lives in its gene block.
//
// Parameter layout of one agent (its contiguous block of a TeamBatch): layers in order
// input -> hidden[0] -> ... -> hidden[H-1] -> output. Layer l has fan-in in_l and fan-out
// out_l and stores
//   kernel [in_l x out_l], row-major: the weight from input i to output o is at i * out_l + o,
//   then bias [out_l].
// Hidden layers apply ReLU; the output layer applies tanh, mapped onto the actuator ctrlrange.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "mixme/core/rng.h"
#include "mixme/core/team.h"
#include "mixme/core/types.h"

namespace mixme {

struct MlpShape {
  std::size_t input = 0;
  std::vector<std::size_t> hidden = {64, 64};
  std::size_t output = 0;

  std::size_t num_layers() const { return hidden.size() + 1; }
  std::size_t layer_inputs(std::size_t layer) const {
    return layer == 0 ? input : hidden[layer - 1];
  }
  std::size_t layer_outputs(std::size_t layer) const {
    return layer == hidden.size() ? output : hidden[layer];
  }
  // Offsets (in genes) of layer l's kernel and bias inside the agent's block.
  std::size_t kernel_offset(std::size_t layer) const;
  std::size_t bias_offset(std::size_t layer) const {
    return kernel_offset(layer) + layer_inputs(layer) * layer_outputs(layer);
  }
  std::size_t parameter_count() const { return kernel_offset(num_layers()); }
  // Throws InputError if the input, the output or a hidden size is zero.
  void validate() const;
};

// Lecun-uniform initialisation: every kernel weight ~ U(-sqrt(3 / in_l), +sqrt(3 / in_l)),
// every bias 0. Writes shape.parameter_count() genes.
void lecun_uniform_init(const MlpShape& shape, Rng& rng, Gene* params);

// The random initial teams of the MLP tasks: the team of slot b has agent i's genes from
// lecun_uniform_init(shapes[i]), the agents in order, all from the one stream
// Rng::stream(seed, Purpose::kInitialTeams, 0, b). shapes are the agents of teams' layout.
void lecun_uniform_teams(const std::vector<MlpShape>& shapes, std::uint64_t seed, TeamBatch* teams);

}  // namespace mixme
