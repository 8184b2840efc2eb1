// The `mixme` command: one subcommand per file (commands.h). Bad user input (InputError)
// prints "mixme: error: <message>" and exits 2; any other failure exits 1.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "mixme/cli/commands.h"
#include "mixme/core/error.h"

int main(int argc, char** argv) try {
  CLI::App app{
      "Mix-ME: MAP-Elites quality-diversity search over teams of cooperating agents.\n"
      "Guide: docs/USAGE.md",
      "mixme"};
  app.require_subcommand(1);
  mixme::cli::add_train_command(app);
  mixme::cli::add_eval_command(app);
  mixme::cli::add_generalise_command(app);
  mixme::cli::add_correct_command(app);
  mixme::cli::add_sweep_command(app);
  mixme::cli::add_envs_command(app);
  mixme::cli::add_bench_command(app);
  mixme::cli::add_plot_command(app);
  mixme::cli::add_render_command(app);
  mixme::cli::add_study_command(app);
  mixme::cli::add_view_command(app);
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
