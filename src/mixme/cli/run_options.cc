#include "mixme/cli/run_options.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "mixme/core/error.h"
#include "mixme/experiment/memory_budget.h"
#include "mixme/experiment/run_folder.h"

namespace mixme::cli {

CLI::Validator whole_number(std::uint64_t min, std::uint64_t max) {
  const std::string range = std::to_string(min) + ".." + std::to_string(max);
  return CLI::Validator(
      [min, max, range](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        auto [ptr, ec] = std::from_chars(text.data(), end, value);
        if (text.empty() || ec != std::errc() || ptr != end || value < min || value > max) {
          return "expects a whole number in " + range + ", got '" + text + "'";
        }
        return std::string();
      },
      "INT in " + range);
}

CLI::Validator number_in(double min, double max) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        std::size_t used = 0;
        double value = 0.0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (text.empty() || used != text.size() || !std::isfinite(value) || value < min ||
            value > max) {
          return "expects a number in [" + std::to_string(min) + ", " + std::to_string(max) +
                 "], got '" + text + "'";
        }
        return std::string();
      },
      "NUMBER");
}

void check_output_file(const std::string& path, bool force, const std::string& option) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw InputError(option + " '" + path + "' is a folder; give a file name (e.g. " +
                     (fs::path(path) / "out.csv").string() + ")");
  }
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    throw InputError(option + " '" + path + "': folder '" + parent.string() + "' does not exist");
  }
  if (fs::exists(path, ec) && !force) {
    throw InputError(option + " '" + path +
                     "' already exists; nothing was changed. Add --force to overwrite it, or "
                     "choose another file");
  }
}

void add_run_option(CLI::App* cmd, std::string* run) {
  cmd->add_option("--run", *run, "run folder (with checkpoint.h5)")->required();
}

void add_stored_run_options(CLI::App* cmd, StoredRunOptions* o, const std::string& episodes_help,
                            std::uint64_t max_episodes, const std::string& seed_default) {
  add_run_option(cmd, &o->run);
  add_whole_option(cmd, "--episodes", &o->episodes, episodes_help, 1, max_episodes);
  cmd->add_option("--seed", o->seed,
                  "seed of the episodes' initial states (default: " + seed_default + ")")
      ->check(whole_number(0, std::numeric_limits<std::uint64_t>::max()));
  cmd->add_option("--threads", o->threads, "evaluation threads (default: the run's config)")
      ->check(whole_number(0, 4096));
}

StoredRun load_stored_run(const StoredRunOptions& o) {
  StoredRun run = load_run(o.run);
  if (o.threads) run.config.threads = *o.threads;
  return run;
}

void write_output_file(const std::string& path, const std::string& text) {
  write_file_atomically(path, text);
  std::printf("wrote %s\n", path.c_str());
}

CLI::Option* add_output_file_options(CLI::App* cmd, const std::string& name, std::string* path,
                                     const std::string& help, bool* force) {
  CLI::Option* option = cmd->add_option(name, *path, help);
  cmd->add_flag("--force", *force, "overwrite the " + name + " file if it exists");
  return option;
}

void add_config_options(CLI::App* cmd, ConfigOptions* o, bool with_seed) {
  cmd->add_option("--config", o->config_file, "YAML config file (keys: docs/USAGE.md)");
  cmd->add_option("--set", o->sets, "override a config key: --set key=value (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--env", o->env, "robot (see `mixme envs`); same as --set env=NAME");
  cmd->add_option("--task", o->task,
                  "benchmark: sphere, rastrigin or arm; same as --set task=NAME");
  cmd->add_option("--method", o->method, "single, naive or mixme; same as --set method=NAME");
  if (with_seed) {
    cmd->add_option("--seed", o->seed, "run seed; same as --set seed=S")
        ->check(whole_number(0, std::numeric_limits<std::uint64_t>::max()));
  }
}

ExperimentConfig build_config(const ConfigOptions& o) {
  ExperimentConfig cfg;
  if (!o.config_file.empty()) apply_config_file(o.config_file, &cfg);
  if (!o.env.empty()) {
    cfg.env = o.env;
    cfg.task.clear();
  }
  if (!o.task.empty()) {
    cfg.task = o.task;
    if (o.env.empty()) cfg.env.clear();
  }
  if (!o.method.empty()) cfg.method = o.method;
  if (o.seed) cfg.seed = *o.seed;
  for (const auto& s : o.sets) apply_config_override(s, &cfg);
  validate_config(&cfg);
  check_memory_budget(cfg);
  return cfg;
}

bool has_config_input(const ConfigOptions& o) {
  return !o.config_file.empty() || !o.env.empty() || !o.task.empty() || !o.method.empty() ||
         o.seed.has_value();
}

}  // namespace mixme::cli
