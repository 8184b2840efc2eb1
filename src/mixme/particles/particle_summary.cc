#include "mixme/particles/particle_summary.h"

#include <cstdio>

#include "mixme/particles/particle_task.h"

namespace mixme {

// Rows start with "N=", the header with "N(agents)" and prose lines with a capital: no line
// reads as a robot row ("<robot> <partition> ...") to tools that parse the robot table.
std::string format_particle_table(int episode_length) {
  const int steps = episode_length > 0 ? episode_length : SpreadConstants::kDefaultEpisodeLength;
  std::string out;
  char line[320];
  std::snprintf(line, sizeof line,
                "Particle tasks: env simple_spread (PettingZoo MPE), --set agents=N (%zu..%zu, "
                "default 3), %d-step episodes\n",
                kMinSpreadAgents, kMaxSpreadAgents, steps);
  out += line;
  std::snprintf(line, sizeof line, "  %-9s %9s %9s %10s %10s %17s %17s %10s\n", "N(agents)",
                "obs/agent", "act/agent", "single-obs", "single-act", "landmark_distance",
                "spread_collisions", "QD-offset");
  out += line;
  for (const std::size_t n : {2, 3, 6, 12, 24, 48}) {
    const double offset = steps * -spread_min_team_reward(n, SpreadConstants::kDefaultLocalRatio);
    const std::string name = "N=" + std::to_string(n);
    std::snprintf(line, sizeof line, "  %-9s %9zu %9zu %10zu %10zu %17zu %17d %10.1f\n",
                  name.c_str(), spread_observation_size(n), SpreadConstants::kActionSize,
                  n * spread_observation_size(n), n * SpreadConstants::kActionSize, n, 2, offset);
    out += line;
  }
  out +=
      "Actions (particles.actions): continuous = tanh outputs mapped onto the reference's "
      "[0,1]^5, u = 5 (a1 - a2, a3 - a4); discrete = argmax of the 5 outputs. QD offset for "
      "particles.local_ratio 0.5 (docs/TASKS.md)\n";
  return out;
}

}  // namespace mixme
