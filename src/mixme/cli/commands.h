#pragma once
// One file per subcommand, <name>_command.cc, defines add_<name>_options: the options of
// `mixme <name>` and the callback that runs it. main.cc's table of subcommands names each one
// with its help line; a subcommand's callback throws InputError for bad input (main prints it,
// exit 2).

#include <CLI/CLI.hpp>
#include <memory>

namespace mixme::cli {

// Makes cmd's callback run(C) on a C owned by the callback; returns that C, for the options to
// write into.
template <class C>
C* bind_command(CLI::App* cmd, void (*run)(const C&)) {
  auto state = std::make_shared<C>();
  cmd->callback([state, run] { run(*state); });
  return state.get();
}

void add_train_options(CLI::App* cmd);       // train_command.cc
void add_eval_options(CLI::App* cmd);        // eval_command.cc
void add_generalise_options(CLI::App* cmd);  // generalise_command.cc
void add_correct_options(CLI::App* cmd);     // correct_command.cc
void add_sweep_options(CLI::App* cmd);       // sweep_command.cc
void add_envs_options(CLI::App* cmd);        // envs_command.cc
void add_bench_options(CLI::App* cmd);       // bench_command.cc
void add_plot_options(CLI::App* cmd);        // plot_command.cc
void add_render_options(CLI::App* cmd);      // render_command.cc
void add_study_options(CLI::App* study);     // study_command.cc: `mixme study` and its subcommands
void add_view_options(CLI::App* cmd);        // view_command.cc
void add_study_view_options(CLI::App* cmd);  // view_command.cc: `mixme study view`

}  // namespace mixme::cli
