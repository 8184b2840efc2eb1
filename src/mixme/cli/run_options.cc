#include "mixme/cli/run_options.h"

namespace mixme::cli {

void add_config_options(CLI::App* cmd, ConfigOptions* o, bool with_seed) {
  cmd->add_option("--config", o->config_file, "YAML config file (keys: docs/USAGE.md)");
  cmd->add_option("--set", o->sets, "override a config key: --set key=value (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--env", o->env, "robot (see `mixme envs`); same as --set env=NAME");
  cmd->add_option("--task", o->task,
                  "benchmark: sphere, rastrigin or arm; same as --set task=NAME");
  cmd->add_option("--method", o->method, "single, naive or mixme; same as --set method=NAME");
  if (with_seed) cmd->add_option("--seed", o->seed, "run seed; same as --set seed=S");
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
  return cfg;
}

bool has_config_input(const ConfigOptions& o) {
  return !o.config_file.empty() || !o.env.empty() || !o.task.empty() || !o.method.empty() ||
         o.seed.has_value();
}

}  // namespace mixme::cli
