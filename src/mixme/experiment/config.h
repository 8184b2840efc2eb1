#pragma once
// The experiment configuration: typed defaults in code < YAML file < command line (--set
// key=value), validated once, then written back into the run folder as resolved YAML.
// Keys are flat names with dots ("archive.type"); YAML files may nest them
// ("archive: {type: cvt}") or spell them flat.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mixme/variation/operator_table.h"
#include "mixme/variation/variation_params.h"

namespace mixme {

struct ExperimentConfig {
  // What to optimise: exactly one of env (a robot) and task (a benchmark) is set.
  std::string env;
  std::string task;
  std::string method = "mixme";  // single | naive | mixme
  std::string partition;         // robot partition; "" = the robot's default

  std::uint64_t seed = 0;
  std::uint64_t iterations = 100;        // iterations after the initial batch (iteration 0)
  std::uint64_t batch_size = 128;        // offspring per iteration
  std::uint64_t initial_batch_size = 0;  // random teams of iteration 0; 0 = batch_size
  std::uint64_t checkpoint_every = 0;    // iterations between checkpoints; 0 = off
  double checkpoint_seconds = 60.0;      // seconds between checkpoints; 0 = off (end: always)

  // Operator parameters: one config key each, listed in the operator table
  // (variation/operator_table.h) with their valid ranges.
  VariationParams variation;
  // Batch share per operator (index = Operator, key mix.<name>). NaN until resolved: if none
  // is set, the method's defaults; if some are set, the unset ones are 0 (the user described
  // the whole mix). Entries from num_operators() on are 0 once resolved.
  std::array<double, kMaxOperators> mix;

  // Archive. "auto" / empty fields are filled from the task by resolve_archive_defaults():
  // benchmarks use their own grid, robots a CVT over the descriptor bounds ([0,1]^feet, or
  // [-30,30]^2 for descriptor final_xy).
  std::string archive_type = "auto";              // auto | grid | cvt
  std::uint64_t archive_cells = 1024;             // CVT cells
  std::vector<std::uint64_t> archive_grid_shape;  // cells per descriptor dimension (grid)
  std::vector<double> archive_low;                // descriptor bounds; one value = every dim
  std::vector<double> archive_high;
  std::uint64_t archive_cvt_samples = 50000;  // uniform samples for the CVT k-means

  // Robots.
  std::uint64_t episode_length = 300;
  std::vector<std::uint64_t> policy_hidden = {64, 64};
  std::uint64_t threads = 0;    // evaluation threads; 0 = all hardware threads
  std::uint64_t episodes = 1;   // episodes per evaluation (fitness = mean)
  bool contact_forces = false;  // Ant: observe contact forces
  // robot.integrator: integrator_names() (robots/integrator.h); default = the model's
  std::string robot_integrator = "default";
  // descriptor: descriptor_kind_names() (robots/descriptor.h: feet_contact, final_xy, ...);
  // see docs/ROBOTS.md.
  std::string descriptor = "feet_contact";
  // reward: reward_kind_names() (robots/reward_kind.h: forward, omni).
  std::string reward = "forward";
  // reset_states: per_episode (a fresh initial state for every training episode) | per_slot
  // (the paper's code: one state per batch slot, reused by every iteration); reset_states.h.
  std::string reset_states = "per_episode";

  // Benchmarks.
  std::uint64_t dimension = 0;  // genotype size; 0 = the task's default
  std::uint64_t agents = 0;     // agents the genotype is split into; 0 = 1 for single, else 4

  // Memory a run may use (memory_budget.h): "auto" = the machine's memory (or
  // $MIXME_MEMORY_LIMIT), else a size such as "8G" or "512M".
  std::string memory_limit = "auto";

  // Particle tasks (env simple_spread; experiment/particle_options.h, docs/TASKS.md): the
  // number of particles is `agents` (0 = 3).
  std::string particles_actions = "continuous";            // continuous | discrete
  double particles_local_ratio = 0.5;                      // weight of the collision reward
  std::string particles_descriptor = "landmark_distance";  // | spread_collisions
  // Whether episode_length was given (file or --set): simple_spread's default is 25, not 300.
  bool episode_length_set = false;

  ExperimentConfig();
  bool is_robot() const { return !env.empty(); }
  // "env ant" or "task sphere".
  std::string target() const;
};

// The ranges validate_config enforces (docs/USAGE.md, "Configuration").
inline constexpr std::uint64_t kMaxIterations = 1'000'000'000;
inline constexpr std::uint64_t kMaxBatch = 1u << 24;
inline constexpr std::uint64_t kMaxEpisodeLength = 1'000'000;
inline constexpr std::uint64_t kMaxEpisodes = 100'000;
inline constexpr std::uint64_t kMaxCells = 100'000'000;
inline constexpr std::uint64_t kMaxCvtSamples = 1'000'000'000;
inline constexpr std::uint64_t kMaxHidden = 1'000'000;
inline constexpr std::uint64_t kMaxDimension = 1'000'000'000;
inline constexpr std::uint64_t kMaxAgents = 1'000'000;
inline constexpr double kMaxShare = 1e6;

// Every config key, in the order config.yaml lists them.
const std::vector<std::string>& config_keys();
// One-line description of a key (for docs and --help).
std::string config_key_help(const std::string& key);

// Applies a YAML document (mapping) onto cfg. origin names the source in messages.
// Throws InputError for unknown keys (listing the valid ones), type errors (naming the key)
// and keys given twice, in any spelling ("archive: {type: cvt}" and "archive.type: grid").
void apply_config_yaml(const std::string& yaml_text, const std::string& origin,
                       ExperimentConfig* cfg);
// Throws InputError if path is missing, a folder or unreadable.
void apply_config_file(const std::string& path, ExperimentConfig* cfg);
// Applies one "key=value" override (value in YAML syntax; lists may be "a,b,c").
void apply_config_override(const std::string& assignment, ExperimentConfig* cfg);
// The key of a "key=value" assignment; throws InputError if there is no '='.
std::string override_key(const std::string& assignment);

// The tasks whose evaluators record transitions (the gradient methods, mix.pg > 0), for
// messages: "a MuJoCo robot (env: ant, ...) or simple_spread with particles.actions:
// continuous".
std::string gradient_task_choices();

// Checks every value (ranges, names of methods, tasks, robots) and resolves the operator mix.
// Throws InputError naming the key and, for names, listing the valid choices.
void validate_config(ExperimentConfig* cfg);

// The configuration as YAML (nested by prefix), every key; doubles round-trip exactly.
std::string config_to_yaml(const ExperimentConfig& cfg);
// Defaults + yaml_text, validated.
ExperimentConfig config_from_yaml(const std::string& yaml_text, const std::string& origin);

// Where two config YAML texts first differ: that line of each (of a text that ended first, "").
struct LineDifference {
  std::string a;
  std::string b;
};
// The first differing line, or nullopt if a and b are equal line for line (for the messages
// that name a config mismatch).
std::optional<LineDifference> first_line_difference(const std::string& a, const std::string& b);

}  // namespace mixme
