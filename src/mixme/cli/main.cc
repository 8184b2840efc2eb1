// The `mixme` command: one subcommand per file (commands.h). Bad user input (InputError)
// prints "mixme: error: <message>" and exits 2; any other failure exits 1.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "mixme/cli/commands.h"
#include "mixme/core/error.h"

namespace mixme::cli {
namespace {

// A subcommand of `mixme`: its name, the help line `mixme --help` shows, and the function of
// its <name>_command.cc that adds its options and callback.
struct Subcommand {
  const char* name;
  const char* help;
  void (*add_options)(CLI::App* cmd);
};

// In `mixme --help` order.
const Subcommand kSubcommands[] = {
    {"train", "run MAP-Elites (single, naive or mixme) on a robot or a benchmark task",
     add_train_options},
    {"eval", "re-evaluate a run's elites over fresh episodes: fitness mean/std/median/min/max",
     add_eval_options},
    {"generalise",
     "few-shot generalisation: every elite under scaled gravity or a weakened leg, median fitness "
     "per elite, max over elites, per multiplier",
     add_generalise_options},
    {"correct",
     "corrected metrics of a run's archive: every elite re-evaluated K times, re-inserted with its "
     "median fitness and mean descriptor (uncertain QD)",
     add_correct_options},
    {"sweep", "grid search over config keys with several seeds, ranked by mean final QD score",
     add_sweep_options},
    {"envs", "list the robots and their multi-agent partitions, and the particle tasks",
     add_envs_options},
    {"bench",
     "Rollout throughput per robot: physics limit (a), engine on one thread (b) and on all threads "
     "(c), ratios and the paper workload's core-hours",
     add_bench_options},
    {"plot", "Figures (PNG, SVG + JSON description) from run folders or generalise CSVs",
     add_plot_options},
    {"render", "Video / PNG frames of an elite's episode (headless OSMesa + ffmpeg)",
     add_render_options},
    {"study", "run a study plan (robots x methods x seeds) unit by unit and report it",
     add_study_options},
    {"view",
     "write a run's archive explorer: one offline HTML file (archive map, click a cell to watch "
     "its team's replay in 3D, learning curves)",
     add_view_options},
};

}  // namespace
}  // namespace mixme::cli

int main(int argc, char** argv) try {
  CLI::App app{
      "Mix-ME: MAP-Elites quality-diversity search over teams of cooperating agents.\n"
      "Guide: docs/USAGE.md",
      "mixme"};
  app.require_subcommand(1);
  for (const mixme::cli::Subcommand& s : mixme::cli::kSubcommands) {
    s.add_options(app.add_subcommand(s.name, s.help));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a subcommand's own exit code (e.g. 130 after SIGINT)
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "mixme: error: %s (see mixme --help)\n", e.what());
    return 2;
  } catch (const mixme::InputError& e) {
    std::fprintf(stderr, "mixme: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mixme: error: %s\n", e.what());
    return 1;
  }
  return 0;
} catch (...) {  // building the commands failed (e.g. out of memory): no exception escapes
  std::fprintf(stderr, "mixme: error: the command line could not be set up\n");
  return 1;
}
