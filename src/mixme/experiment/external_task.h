#pragma once
// A problem of the user's own ("bring your own problem"): MAP-Elites over a genome given by
// per-agent sizes, or by the MLP shapes of per-agent observation and action sizes, with the
// user's descriptor space and QD offset. The engine never evaluates it: the caller scores the
// asked teams and tells the results (Python's ask/tell, mixme.MapElites.for_problem).
//
// Its description is stored in the run folder as a top-level `problem:` mapping after the
// config's keys, in config.yaml and in the checkpoint's /config attribute, with
// `task: external` (docs/FORMATS.md, "A problem of your own"). The config keys themselves are
// the CLI's; only task "external" and the `problem:` block are added, so a run of a built-in
// task is unchanged.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mixme/core/task.h"
#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/experiment.h"
#include "mixme/policy/mlp_shape.h"

namespace mixme {

// The value of the `task` config key of a run of an external problem.
inline constexpr const char* kExternalTaskName = "external";

struct ExternalProblem {
  std::string name = kExternalTaskName;  // the task's name in logs and reprs
  // The genome, in one of two forms: per-agent gene counts, or per-agent MLPs (input =
  // observation size, output = action size, hidden layers as the engine's policies).
  std::vector<std::size_t> agent_sizes;
  std::vector<std::size_t> observation_sizes;
  std::vector<std::size_t> action_sizes;
  std::vector<std::size_t> hidden;
  // The descriptor space (its dimension is their length) and the QD offset.
  std::vector<double> descriptor_low;
  std::vector<double> descriptor_high;
  double qd_offset = 0.0;
  // Random initial teams: "lecun_uniform" (MLPs only; the engine's robot initialisation),
  // "uniform" (every gene in [init_low, init_high)) or "normal" (every gene init_sigma *
  // N(0, 1)); "auto" = lecun_uniform for MLPs, uniform for agent sizes.
  std::string init = "auto";
  double init_low = -1.0;
  double init_high = 1.0;
  double init_sigma = 1.0;

  bool is_mlp() const { return !observation_sizes.empty(); }
  // init with "auto" resolved.
  std::string init_kind() const;
};

// The initialisations `init` accepts ("auto" first).
std::vector<std::string> problem_init_names();
// Throws InputError naming problem.<key> for an invalid description.
void validate_problem(const ExternalProblem& problem);

// The per-agent MLP shapes of an MLP problem; single_agent: one MLP from all observations
// (concatenated in agent order) to all actions.
std::vector<MlpShape> problem_mlp_shapes(const ExternalProblem& problem, bool single_agent);
// The team layout: agent_sizes (single_agent: one agent of their sum), or the MLPs' parameter
// counts.
TeamLayout problem_layout(const ExternalProblem& problem, bool single_agent);

class ExternalTask : public Task {
 public:
  // problem validated here (InputError).
  ExternalTask(ExternalProblem problem, bool single_agent);
  const TaskSpec& spec() const override { return spec_; }
  const ExternalProblem& problem() const { return problem_; }
  bool single_agent() const { return single_agent_; }
  // Team b draws from stream (seed, kInitialTeams, 0, b): lecun_uniform exactly as a robot
  // task's MLPs (agents in order), uniform / normal gene by gene.
  void initialise(TeamBatch* teams, std::uint64_t seed) const override;
  // Throws InputError on evaluate(): the caller evaluates the teams.
  Evaluator& evaluator() override;

 private:
  ExternalProblem problem_;
  bool single_agent_;
  TaskSpec spec_;
  std::unique_ptr<Evaluator> evaluator_;
};

// The `problem:` block (a top-level YAML mapping, newline-terminated), every field; doubles
// round-trip exactly.
std::string problem_to_yaml(const ExternalProblem& problem);
// Parses the `problem` mapping of a YAML document (unknown keys, wrong types: InputError
// naming problem.<key> and origin); validated.
ExternalProblem problem_from_yaml(const std::string& yaml_text, const std::string& origin);

// A run's config text split into the config keys and, if present, its problem.
struct RunConfigText {
  std::string config_yaml;  // the text without the problem block
  std::optional<ExternalProblem> problem;
};
RunConfigText split_problem(const std::string& yaml_text, const std::string& origin);

// Throws InputError if the checkpoint is of a run of a problem of the user's own, which the
// engine cannot evaluate: `what` (e.g. "mixme train --resume") names the refused use, the
// message says how to continue it (mixme.MapElites.load(dir) in Python).
void refuse_external_run(const Checkpoint& ckpt, const std::string& dir, const std::string& what);

// validate_config for a config of an external problem: task must be "external" or empty
// (it becomes "external") and env empty; every other key is checked as for a benchmark.
void validate_external_config(ExperimentConfig* cfg);
// config.yaml of a run of the problem: the config keys, then the problem block.
std::string external_config_yaml(const ExperimentConfig& cfg, const ExternalProblem& problem);

// A fresh run of the problem (cfg validated with validate_external_config; archive defaults
// resolved from the problem's descriptor bounds), and the run a checkpoint holds. Both first
// check that the run fits in memory (check_memory_budget: InputError if not).
Experiment build_external_experiment(ExperimentConfig cfg, const ExternalProblem& problem);
Experiment restore_external_experiment(const Checkpoint& ckpt, const ExperimentConfig& cfg,
                                       const ExternalProblem& problem);

}  // namespace mixme
