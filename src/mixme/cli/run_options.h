#pragma once
// Options shared by the subcommands that build an experiment config: --config FILE,
// --set key=value (repeatable), and the shortcuts --env, --task, --method, --seed.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mixme/experiment/config.h"
#include "mixme/experiment/reevaluate.h"

namespace mixme::cli {

struct ConfigOptions {
  std::string config_file;
  std::vector<std::string> sets;
  std::string env, task, method;
  std::optional<std::uint64_t> seed;
};

// Validators for numeric options: CLI11 reads "-1" into an unsigned option as 2^64-1, so every
// numeric option checks its text first. The messages name the valid range.
// A whole number in [min, max] (no sign, no fraction).
CLI::Validator whole_number(std::uint64_t min, std::uint64_t max);
// A finite number in [min, max].
CLI::Validator number_in(double min, double max);

// A whole-number option in [min, max], its default shown in the help.
template <class T>
CLI::Option* add_whole_option(CLI::App* cmd, const std::string& name, T* value,
                              const std::string& help, std::uint64_t min, std::uint64_t max) {
  return cmd->add_option(name, *value, help)->check(whole_number(min, max))->capture_default_str();
}
// A number option in [min, max], its default shown in the help.
template <class T>
CLI::Option* add_number_option(CLI::App* cmd, const std::string& name, T* value,
                               const std::string& help, double min, double max) {
  return cmd->add_option(name, *value, help)->check(number_in(min, max))->capture_default_str();
}

// The options of a subcommand that re-evaluates a stored run's elites: --run DIR (required),
// --episodes N, --seed S of the episodes' initial states, --threads N.
struct StoredRunOptions {
  explicit StoredRunOptions(int default_episodes) : episodes(default_episodes) {}
  std::string run;
  int episodes;
  std::optional<std::uint64_t> seed;
  std::optional<std::uint64_t> threads;
};
// episodes_help and max_episodes describe --episodes; seed_default says what no --seed means.
void add_stored_run_options(CLI::App* cmd, StoredRunOptions* options,
                            const std::string& episodes_help, std::uint64_t max_episodes,
                            const std::string& seed_default);
// --run DIR (required) alone.
void add_run_option(CLI::App* cmd, std::string* run);
// The run folder's run (load_run) with --threads, if given, in its config.
StoredRun load_stored_run(const StoredRunOptions& options);

// An output file option (name: "--out", "--csv") and --force to overwrite it; returns the
// file's option.
CLI::Option* add_output_file_options(CLI::App* cmd, const std::string& name, std::string* path,
                                     const std::string& help, bool* force);

// Refuses (InputError) an output file path that is a folder, sits in a missing folder, or
// exists while force is false. option names the option in the message ("--csv").
void check_output_file(const std::string& path, bool force, const std::string& option);
// Writes text to path atomically (write_file_atomically) and prints "wrote <path>".
void write_output_file(const std::string& path, const std::string& text);

// Adds the options to cmd; with_seed adds --seed.
void add_config_options(CLI::App* cmd, ConfigOptions* options, bool with_seed);
// defaults < --config < --env/--task/--method/--seed < --set, validated, and checked to fit
// in memory (check_memory_budget).
ExperimentConfig build_config(const ConfigOptions& options);
// True if any option that shapes a new config was given (not allowed with --resume).
bool has_config_input(const ConfigOptions& options);

}  // namespace mixme::cli
