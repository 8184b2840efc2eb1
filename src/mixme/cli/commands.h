#pragma once
// One function per subcommand, each defined in its own <name>_command.cc. main.cc calls them
// all; a subcommand's callback throws InputError for bad input (main prints it, exit 2).

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <utility>

namespace mixme::cli {

// A subcommand `name` of parent whose options fill one C (owned by its callback, which calls
// run(C)); returns the subcommand and the C its options are to write into.
template <class C>
std::pair<CLI::App*, C*> add_command(CLI::App& parent, const std::string& name,
                                     const std::string& help, void (*run)(const C&)) {
  auto state = std::make_shared<C>();
  CLI::App* cmd = parent.add_subcommand(name, help);
  cmd->callback([state, run] { run(*state); });
  return {cmd, state.get()};
}

void add_train_command(CLI::App& app);         // train_command.cc
void add_eval_command(CLI::App& app);          // eval_command.cc
void add_generalise_command(CLI::App& app);    // generalise_command.cc
void add_sweep_command(CLI::App& app);         // sweep_command.cc
void add_envs_command(CLI::App& app);          // envs_command.cc
void add_bench_command(CLI::App& app);         // bench_command.cc
void add_plot_command(CLI::App& app);          // plot_command.cc
void add_render_command(CLI::App& app);        // render_command.cc
void add_study_command(CLI::App& app);         // study_command.cc
void add_correct_command(CLI::App& app);       // correct_command.cc
void add_view_command(CLI::App& app);          // view_command.cc
void add_study_view_command(CLI::App& study);  // view_command.cc: `mixme study view`

}  // namespace mixme::cli
