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

// Adds the options to cmd; with_seed adds --seed.
void add_config_options(CLI::App* cmd, ConfigOptions* options, bool with_seed);
// defaults < --config < --env/--task/--method/--seed < --set, validated.
ExperimentConfig build_config(const ConfigOptions& options);
// True if any option that shapes a new config was given (not allowed with --resume).
bool has_config_input(const ConfigOptions& options);

}  // namespace mixme::cli
