// `mixme envs`: the table of robots (agents, observation and action sizes, feet, QD offset).

#include <cstdio>
#include <memory>

#include "mixme/cli/commands.h"
#include "mixme/cli/run_options.h"
#include "mixme/particles/particle_summary.h"
#include "mixme/robots/summary.h"

namespace mixme::cli {

void add_envs_options(CLI::App* cmd) {
  auto episode_length = std::make_shared<int>(300);
  cmd->add_option("--episode-length", *episode_length,
                  "episode length for the QD offset column (0 hides it)")
      ->check(whole_number(0, 1000000000))
      ->capture_default_str();
  cmd->callback([episode_length] {
    std::fputs(format_robot_table(robot_summaries(), *episode_length).c_str(), stdout);
    std::fputs("\n", stdout);
    std::fputs(format_particle_table().c_str(), stdout);
  });
}

}  // namespace mixme::cli
