#pragma once
// Options shared by the subcommands that build an experiment config: --config FILE,
// --set key=value (repeatable), and the shortcuts --env, --task, --method, --seed.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mixme/experiment/config.h"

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

// Refuses (InputError) an output file path that is a folder, sits in a missing folder, or
// exists while force is false. option names the option in the message ("--csv").
void check_output_file(const std::string& path, bool force, const std::string& option);

// Adds the options to cmd; with_seed adds --seed.
void add_config_options(CLI::App* cmd, ConfigOptions* options, bool with_seed);
// defaults < --config < --env/--task/--method/--seed < --set, validated, and checked to fit
// in memory (check_memory_budget).
ExperimentConfig build_config(const ConfigOptions& options);
// True if any option that shapes a new config was given (not allowed with --resume).
bool has_config_input(const ConfigOptions& options);

}  // namespace mixme::cli
