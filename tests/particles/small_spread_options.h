#pragma once
// The small simple_spread tasks the particle tests build: N agents, one hidden layer of 16.

#include <cstddef>

#include "mixme/particles/particle_task.h"

namespace mixme::test_support {

inline ParticleTaskOptions small_spread_options(std::size_t agents,
                                                SpreadActions actions = SpreadActions::kContinuous,
                                                int threads = 1) {
  ParticleTaskOptions o;
  o.agents = agents;
  o.actions = actions;
  o.hidden = {16};
  o.threads = threads;
  return o;
}

}  // namespace mixme::test_support
