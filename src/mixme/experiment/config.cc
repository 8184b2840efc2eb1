#include "mixme/experiment/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "mixme/archive/archive_factory.h"
#include "mixme/benchmarks/benchmark_tasks.h"
#include "mixme/core/error.h"
#include "mixme/core/number_text.h"
#include "mixme/core/text_file.h"
#include "mixme/emitter/method.h"
#include "mixme/experiment/memory_budget.h"
#include "mixme/experiment/particle_options.h"
#include "mixme/robots/descriptor.h"
#include "mixme/robots/registry.h"
#include "mixme/robots/reward_kind.h"
#include "mixme/robots/robot.h"
#include "mixme/rollout/reset_states.h"

namespace mixme {
namespace {

constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

// ---- scalar parsing: strict, whole string, named key in every error ----

[[noreturn]] void fail_type(const std::string& key, const std::string& origin,
                            const std::string& expected, const std::string& got) {
  throw InputError(origin + ": config key '" + key + "' expects " + expected + ", got '" + got +
                   "'");
}

std::string scalar_text(const YAML::Node& node, const std::string& key, const std::string& origin,
                        const std::string& expected) {
  if (!node.IsScalar()) {
    fail_type(key, origin, expected,
              node.IsSequence() ? "a list"
              : node.IsMap()    ? "a mapping"
                                : "nothing");
  }
  return node.Scalar();
}

std::uint64_t parse_uint(const std::string& text, const std::string& key,
                         const std::string& origin) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || text.empty()) {
    fail_type(key, origin, "a non-negative integer", text);
  }
  return value;
}

double parse_double(const std::string& text, const std::string& key, const std::string& origin) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (!text.empty() && *begin == '+') ++begin;
  auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end || text.empty() || !std::isfinite(value)) {
    fail_type(key, origin, "a finite number", text);
  }
  return value;
}

bool parse_bool(const std::string& text, const std::string& key, const std::string& origin) {
  std::string t = text;
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  if (t == "true" || t == "yes" || t == "on" || t == "1") return true;
  if (t == "false" || t == "no" || t == "off" || t == "0") return false;
  fail_type(key, origin, "true or false", text);
}

// A list value: a YAML sequence, or a scalar "a,b,c" (the form --set uses).
std::vector<std::string> list_items(const YAML::Node& node, const std::string& key,
                                    const std::string& origin) {
  std::vector<std::string> items;
  if (node.IsNull()) return items;
  if (node.IsSequence()) {
    for (const auto& item : node) {
      items.push_back(scalar_text(item, key, origin, "a list of scalars"));
    }
    return items;
  }
  std::string text = scalar_text(node, key, origin, "a list");
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

// Shortest text that reads back as the same double.
std::string format_double(double v) {
  std::string s = shortest_text(v);
  // Keep it a float in YAML's eyes (1 -> 1.0) unless it uses an exponent.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// ---- the key table ----

// "a | b | c": the help text of a key whose value is one of these names.
std::string alternatives(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : " | ") + name;
  return out;
}

// archive.type: "auto" (chosen from the task) or a tessellation type.
std::vector<std::string> archive_type_names() {
  std::vector<std::string> names = {"auto"};
  const auto& types = tessellation_types();
  names.insert(names.end(), types.begin(), types.end());
  return names;
}

// Throws InputError "unknown <what> '<name>' (valid: ...)" unless name is one of valid.
void require_choice(const std::string& what, const std::string& name,
                    const std::vector<std::string>& valid) {
  if (std::find(valid.begin(), valid.end(), name) == valid.end()) fail_unknown(what, name, valid);
}

struct KeyDef {
  std::string name;
  std::string help;
  std::function<void(ExperimentConfig&, const YAML::Node&, const std::string& origin)> set;
  std::function<YAML::Node(const ExperimentConfig&)> get;
};

template <typename Field>
KeyDef uint_key(std::string name, std::string help, Field field) {
  return {name, std::move(help),
          [name, field](ExperimentConfig& c, const YAML::Node& n, const std::string& o) {
            c.*field = parse_uint(scalar_text(n, name, o, "a non-negative integer"), name, o);
          },
          [field](const ExperimentConfig& c) { return YAML::Node(std::to_string(c.*field)); }};
}

// allow_auto: the value "auto" (or nothing) leaves the key unset (NaN) for later resolution.
KeyDef double_key(const std::string& name, std::string help,
                  const std::function<double&(ExperimentConfig&)>& ref, bool allow_auto = false) {
  return {name, std::move(help),
          [name, ref, allow_auto](ExperimentConfig& c, const YAML::Node& n, const std::string& o) {
            if (allow_auto && (n.IsNull() || (n.IsScalar() && n.Scalar() == "auto"))) {
              ref(c) = kUnset;
              return;
            }
            ref(c) = parse_double(scalar_text(n, name, o, "a number"), name, o);
          },
          [ref](const ExperimentConfig& c) {
            double v = ref(const_cast<ExperimentConfig&>(c));
            return YAML::Node(std::isnan(v) ? std::string("auto") : format_double(v));
          }};
}

template <typename Field>
KeyDef string_key(std::string name, std::string help, Field field) {
  return {name, std::move(help),
          [name, field](ExperimentConfig& c, const YAML::Node& n, const std::string& o) {
            c.*field = n.IsNull() ? std::string() : scalar_text(n, name, o, "a name");
          },
          [field](const ExperimentConfig& c) { return YAML::Node(c.*field); }};
}

// A key naming one of choices() (read when the key is set: tables take registrations): the
// field keeps the name; parse(name) checks it (the table's parse function, which throws
// InputError listing the valid choices).
template <typename Field, typename Parse>
KeyDef choice_key(std::string name, std::string help, Field field,
                  std::vector<std::string> (*choices)(), Parse parse) {
  return {name, std::move(help),
          [name, field, choices, parse](ExperimentConfig& c, const YAML::Node& n,
                                        const std::string& o) {
            const std::string value = scalar_text(n, name, o, "one of " + join_choices(choices()));
            parse(value);
            c.*field = value;
          },
          [field](const ExperimentConfig& c) { return YAML::Node(c.*field); }};
}

template <typename Field>
KeyDef uint_list_key(std::string name, std::string help, Field field) {
  return {name, std::move(help),
          [name, field](ExperimentConfig& c, const YAML::Node& n, const std::string& o) {
            std::vector<std::uint64_t> values;
            for (const auto& item : list_items(n, name, o))
              values.push_back(parse_uint(item, name, o));
            c.*field = values;
          },
          [field](const ExperimentConfig& c) {
            YAML::Node list(YAML::NodeType::Sequence);
            for (auto v : c.*field) list.push_back(std::to_string(v));
            return list;
          }};
}

template <typename Field>
KeyDef double_list_key(std::string name, std::string help, Field field) {
  return {name, std::move(help),
          [name, field](ExperimentConfig& c, const YAML::Node& n, const std::string& o) {
            std::vector<double> values;
            for (const auto& item : list_items(n, name, o))
              values.push_back(parse_double(item, name, o));
            c.*field = values;
          },
          [field](const ExperimentConfig& c) {
            YAML::Node list(YAML::NodeType::Sequence);
            for (auto v : c.*field) list.push_back(format_double(v));
            return list;
          }};
}

const std::vector<KeyDef>& key_table() {
  using C = ExperimentConfig;
  static const std::vector<KeyDef> table = [] {
    std::vector<KeyDef> t;
    t.push_back(string_key("env", "robot to train (see `mixme envs`); excludes task", &C::env));
    t.push_back(string_key(
        "task", "benchmark task (" + join_choices(benchmark_task_names()) + "); excludes env",
        &C::task));
    t.push_back(string_key("method", alternatives(method_names()), &C::method));
    t.push_back(string_key("partition", "robot partition into agents; empty = robot default",
                           &C::partition));
    t.push_back(uint_key("seed", "run seed; every random stream derives from it", &C::seed));
    t.push_back(uint_key("iterations", "iterations after the initial batch", &C::iterations));
    t.push_back(uint_key("batch_size", "offspring per iteration", &C::batch_size));
    t.push_back(uint_key("initial_batch_size", "random teams at iteration 0; 0 = batch_size",
                         &C::initial_batch_size));
    t.push_back(uint_key("checkpoint_every", "iterations between checkpoints; 0 = off",
                         &C::checkpoint_every));
    t.push_back(double_key(
        "checkpoint_seconds",
        "seconds between checkpoints; 0 = off (a checkpoint is always written at the end)",
        [](C& c) -> double& { return c.checkpoint_seconds; }));
    // Operator parameters and shares, from the operator table.
    for (const OperatorParam* param : operator_params()) {
      const auto field = param->field;
      t.push_back(double_key(param->key, std::string(param->help) + "; valid " + range_text(*param),
                             [field](C& c) -> double& { return c.variation.*field; }));
    }
    for (std::size_t k = 0; k < num_operators(); ++k) {
      t.push_back(double_key(
          std::string("mix.") + operator_def(k).name, operator_def(k).help,
          [k](C& c) -> double& { return c.mix[k]; }, true));
    }
    t.push_back(string_key(
        "archive.type",
        alternatives(archive_type_names()) + " (auto: grid for benchmarks, cvt for robots)",
        &C::archive_type));
    t.push_back(uint_key("archive.cells", "CVT cells", &C::archive_cells));
    t.push_back(uint_list_key("archive.grid_shape",
                              "grid cells per descriptor dimension; "
                              "empty = task default",
                              &C::archive_grid_shape));
    t.push_back(double_list_key("archive.low", "descriptor lower bounds; empty = task default",
                                &C::archive_low));
    t.push_back(double_list_key("archive.high", "descriptor upper bounds; empty = task default",
                                &C::archive_high));
    t.push_back(uint_key("archive.cvt_samples", "uniform samples for the CVT k-means",
                         &C::archive_cvt_samples));
    t.push_back(uint_key("episode_length",
                         "control steps per episode (simple_spread: 25 unless set)",
                         &C::episode_length));
    t.back().set = [set = t.back().set](C& c, const YAML::Node& n, const std::string& o) {
      set(c, n, o);
      c.episode_length_set = true;
    };
    t.push_back(uint_list_key("policy.hidden", "hidden layer sizes of each agent's MLP",
                              &C::policy_hidden));
    t.push_back(uint_key("threads", "evaluation threads; 0 = all hardware threads", &C::threads));
    t.push_back(uint_key("episodes", "episodes per evaluation (fitness = mean)", &C::episodes));
    t.push_back({"contact_forces", "Ant: append contact forces to the observation",
                 [](C& c, const YAML::Node& n, const std::string& o) {
                   c.contact_forces = parse_bool(
                       scalar_text(n, "contact_forces", o, "true or false"), "contact_forces", o);
                 },
                 [](const C& c) { return YAML::Node(c.contact_forces ? "true" : "false"); }});
    t.push_back(choice_key("robot.integrator", "physics integrator: " + integrator_help(),
                           &C::robot_integrator, integrator_names, parse_integrator));
    t.push_back(choice_key("descriptor", "robots: " + descriptor_kind_help(), &C::descriptor,
                           descriptor_kind_names, parse_descriptor_kind));
    t.push_back(choice_key("reward", "robots: " + reward_kind_help(), &C::reward, reward_kind_names,
                           parse_reward_kind));
    t.push_back(choice_key("reset_states",
                           "robots: per_episode (a fresh initial state for every training "
                           "episode) | per_slot (the paper's protocol: one initial state per "
                           "batch slot, drawn once and reused by every iteration)",
                           &C::reset_states, reset_states_names, parse_reset_states));
    t.push_back(uint_key("dimension", "benchmark genotype size; 0 = task default", &C::dimension));
    t.push_back(uint_key("agents",
                         "benchmark agents (contiguous gene blocks); 0 = 1 for single, "
                         "4 otherwise; simple_spread: particles, 2 to 48 (0 = 3)",
                         &C::agents));
    t.push_back(string_key("memory_limit",
                           "memory a run may use: auto (the machine's, or $MIXME_MEMORY_LIMIT) "
                           "or a size such as 8G, 512M",
                           &C::memory_limit));
    t.push_back(string_key("particles.actions", "simple_spread: continuous | discrete",
                           &C::particles_actions));
    t.push_back(double_key("particles.local_ratio",
                           "simple_spread: weight of the collision reward, in [0, 1]",
                           [](C& c) -> double& { return c.particles_local_ratio; }));
    t.push_back(string_key("particles.descriptor",
                           "simple_spread: landmark_distance | spread_collisions",
                           &C::particles_descriptor));
    return t;
  }();
  return table;
}

const KeyDef* find_key(const std::string& name) {
  for (const auto& k : key_table()) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

void set_key(const std::string& key, const YAML::Node& value, const std::string& origin,
             ExperimentConfig* cfg) {
  const KeyDef* def = find_key(key);
  if (!def) {
    throw InputError(origin + ": unknown config key '" + key +
                     "' (valid: " + join_choices(config_keys()) + ")");
  }
  def->set(*cfg, value, origin);
}

// seen: every key path of the document so far (groups too), to refuse a key given twice.
void apply_node(const YAML::Node& node, const std::string& prefix, const std::string& origin,
                ExperimentConfig* cfg, std::set<std::string>* seen) {
  for (const auto& item : node) {
    if (!item.first.IsScalar()) {
      throw InputError(origin + ": config keys must be names, got a " +
                       (item.first.IsMap()        ? std::string("mapping")
                        : item.first.IsSequence() ? "list"
                                                  : "null") +
                       " as a key" + (prefix.empty() ? "" : " under '" + prefix + "'"));
    }
    const std::string key = prefix + item.first.Scalar();
    if (!seen->insert(key).second) {
      throw InputError(origin + ": config key '" + key + "' is given twice" +
                       (key.find('.') == std::string::npos
                            ? std::string()
                            : " (a nested and a flat spelling, such as \"archive: {type: cvt}\" "
                              "and \"archive.type\", name the same key)") +
                       "; keep one");
    }
    if (item.second.IsMap()) {
      apply_node(item.second, key + ".", origin, cfg, seen);
    } else {
      set_key(key, item.second, origin, cfg);
    }
  }
}

void require(bool ok, const std::string& key, const std::string& what) {
  if (!ok) throw InputError("config key '" + key + "' " + what);
}

}  // namespace

ExperimentConfig::ExperimentConfig() { mix.fill(kUnset); }

std::string ExperimentConfig::target() const { return is_robot() ? "env " + env : "task " + task; }

const std::vector<std::string>& config_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const auto& def : key_table()) k.push_back(def.name);
    return k;
  }();
  return keys;
}

std::string config_key_help(const std::string& key) {
  const KeyDef* def = find_key(key);
  if (!def) fail_unknown("config key", key, config_keys());
  return def->help;
}

void apply_config_yaml(const std::string& yaml_text, const std::string& origin,
                       ExperimentConfig* cfg) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
    if (YAML::LoadAll(yaml_text).size() > 1) {
      throw InputError(origin +
                       ": holds more than one YAML document ('---'); a config is one "
                       "mapping of config keys");
    }
  } catch (const YAML::Exception& e) {
    throw InputError(origin + ": not valid YAML: " + e.what());
  }
  if (root.IsNull()) return;
  if (!root.IsMap()) throw InputError(origin + ": expected a mapping of config keys");
  std::set<std::string> seen;
  apply_node(root, "", origin, cfg, &seen);
}

void apply_config_file(const std::string& path, ExperimentConfig* cfg) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError("config file '" + path + "' is a folder; give a YAML file (e.g. " + path +
                     "/config.yaml)");
  }
  if (!std::filesystem::exists(path, ec)) {
    throw InputError("config file '" + path + "' does not exist");
  }
  const std::string where = "config file '" + path + "'";
  apply_config_yaml(read_text_file(path, where), where, cfg);
}

std::string override_key(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--set '" + assignment + "': expected key=value");
  }
  return assignment.substr(0, eq);
}

void apply_config_override(const std::string& assignment, ExperimentConfig* cfg) {
  const std::string key = override_key(assignment);
  const std::string value = assignment.substr(key.size() + 1);
  const std::string origin = "--set " + assignment;
  YAML::Node node;
  if (!value.empty() && value.front() == '[') {
    try {
      node = YAML::Load(value);
    } catch (const YAML::Exception& e) {
      throw InputError(origin + ": not a valid YAML list: " + e.what());
    }
  } else {
    node = YAML::Node(value);
  }
  set_key(key, node, origin, cfg);
}

std::string gradient_task_choices() {
  return "a MuJoCo robot (env: " + join_choices(robot_names()) +
         ") or simple_spread with particles.actions: continuous";
}

void validate_config(ExperimentConfig* cfg) {
  ExperimentConfig& c = *cfg;
  if (c.env.empty() == c.task.empty()) {
    throw InputError(
        c.env.empty() ? "no env or task given: set env (robots: " + join_choices(robot_names()) +
                            ") or task (benchmarks: " + join_choices(benchmark_task_names()) + ")"
                      : "both env '" + c.env + "' and task '" + c.task + "' are set; choose one");
  }
  if (!c.env.empty()) {
    std::vector<std::string> envs = robot_names();
    for (const std::string& name : particle_task_names()) envs.push_back(name);
    require_choice("env (robot or particle task)", c.env, envs);
  } else {
    require_choice("task", c.task, benchmark_task_names());
    if (c.descriptor != descriptor_kind_name(default_descriptor_kind()) ||
        c.reward != reward_kind_name(default_reward_kind())) {
      throw InputError("descriptor and reward apply to robots (env) only; benchmark task '" +
                       c.task + "' has its own descriptor and fitness");
    }
    if (c.reset_states != reset_states_name(ResetStates::kPerEpisode)) {
      throw InputError("reset_states applies to robots (env) only; benchmark task '" + c.task +
                       "' is deterministic (it has no initial state)");
    }
  }
  parse_descriptor_kind(c.descriptor);  // a config built in code is checked too
  parse_reward_kind(c.reward);
  parse_reset_states(c.reset_states);
  validate_particle_config(cfg);  // particles.*, agents and episode_length of simple_spread
  const Method method = parse_method(c.method);

  // Every integer key has a stated range, checked here before anything uses it, so no value
  // wraps or is cut to 32 bits in any entry point (CLI, config file, plan, Python).
  auto in_range = [](std::uint64_t value, const char* key, std::uint64_t lo, std::uint64_t hi) {
    require(value >= lo && value <= hi, key,
            "= " + std::to_string(value) + " is out of range (valid: " + std::to_string(lo) +
                " .. " + std::to_string(hi) + ")");
  };
  in_range(c.iterations, "iterations", 0, kMaxIterations);
  in_range(c.batch_size, "batch_size", 1, kMaxBatch);
  in_range(c.initial_batch_size, "initial_batch_size", 0, kMaxBatch);
  in_range(c.checkpoint_every, "checkpoint_every", 0, kMaxIterations);
  in_range(c.episode_length, "episode_length", 1, kMaxEpisodeLength);
  in_range(c.episodes, "episodes", 1, kMaxEpisodes);
  in_range(c.archive_cells, "archive.cells", 1, kMaxCells);
  in_range(c.archive_cvt_samples, "archive.cvt_samples", 1, kMaxCvtSamples);
  for (auto s : c.archive_grid_shape) in_range(s, "archive.grid_shape", 1, kMaxCells);
  for (auto h : c.policy_hidden) in_range(h, "policy.hidden", 1, kMaxHidden);
  in_range(c.dimension, "dimension", 0, kMaxDimension);
  in_range(c.agents, "agents", 0, kMaxAgents);
  if (c.is_robot()) {
    require(c.dimension == 0, "dimension",
            "applies to benchmark tasks only (a robot's genes are its agents' MLP weights)");
    require(c.agents == 0 || is_particle_config(c), "agents",
            "applies to benchmark tasks only (a robot's agents come from its partition)");
    require(!c.contact_forces || c.env == "ant", "contact_forces",
            "applies to env ant only (Gymnasium's Ant contact-force observations), not " + c.env);
  } else {
    require(c.partition.empty(), "partition", "applies to robots (env) only");
    require(!c.contact_forces, "contact_forces", "applies to robots (env) only");
  }
  require(std::isfinite(c.checkpoint_seconds) && c.checkpoint_seconds >= 0.0, "checkpoint_seconds",
          "must be a finite number of seconds >= 0");
  require(!c.policy_hidden.empty(), "policy.hidden", "needs at least one hidden layer size");
  for (auto h : c.policy_hidden) require(h > 0, "policy.hidden", "sizes must be at least 1");
  require(c.threads <= 4096, "threads", "must be at most 4096");

  for (const OperatorParam* param : operator_params()) {
    const double value = c.variation.*(param->field);
    require(param_error(*param, value).empty(), param->key,
            "= " + format_double(value) + " is out of range (valid: " + range_text(*param) + ")");
  }
  require(c.variation.gene_low < c.variation.gene_high, "gene_low", "must be below gene_high");

  const bool any_mix =
      std::any_of(c.mix.begin(), c.mix.end(), [](double s) { return !std::isnan(s); });
  const Proportions defaults = default_proportions(method);
  double total = 0.0;
  std::string mix_keys;
  for (std::size_t k = num_operators(); k < kMaxOperators; ++k) c.mix[k] = 0.0;
  for (std::size_t k = 0; k < num_operators(); ++k) {
    const std::string key = std::string("mix.") + operator_def(k).name;
    if (std::isnan(c.mix[k])) c.mix[k] = any_mix ? 0.0 : defaults.share[k];
    require(std::isfinite(c.mix[k]) && c.mix[k] >= 0.0 && c.mix[k] <= kMaxShare, key,
            "= " + format_double(c.mix[k]) + " is out of range (valid: 0 .. " +
                format_double(kMaxShare) + "; shares are normalised)");
    total += c.mix[k];
    if (k > 0) mix_keys += (mix_keys.empty() ? "+ " : " + ") + key;
    if (single_agent(method) && operator_def(k).min_agents > 1) {
      require(c.mix[k] == 0.0, key,
              "must be 0 for method " + c.method + " (one agent; " +
                  std::string(operator_def(k).name) + " needs a team of at least " +
                  std::to_string(operator_def(k).min_agents) + " agents)");
    }
  }
  require(total > 0.0, "mix.mutation", mix_keys + " must be > 0");
  {
    const Operator pg = parse_operator(kPolicyGradientOperator.name);
    if (c.mix[pg] > 0.0) {
      const bool records = (c.is_robot() && !is_particle_config(c)) ||
                           (is_particle_config(c) && c.particles_actions == "continuous");
      require(records, "mix.pg",
              "(method " + c.method + ") needs " + gradient_task_choices() +
                  ": the policy gradients learn from the episodes' transitions and " +
                  "differentiate the actions" +
                  (is_particle_config(c) ? " (discrete actions are an argmax)" : ""));
      kPolicyGradientOperator.check(c.variation);  // whole numbers (pg.steps, td3.buffer, ...)
    }
  }
  if (single_agent(method) && !is_particle_config(c)) {
    require(c.agents <= 1, "agents", "must be 0 or 1 for method " + c.method);
  }

  require_choice("archive.type", c.archive_type, archive_type_names());
  require(c.archive_cells > 0, "archive.cells", "must be at least 1");
  for (auto s : c.archive_grid_shape) require(s > 0, "archive.grid_shape", "sizes must be >= 1");
  require(c.archive_low.size() == c.archive_high.size() || c.archive_low.size() <= 1 ||
              c.archive_high.size() <= 1,
          "archive.low", "and archive.high must have the same length");
  require(c.archive_cvt_samples > 0, "archive.cvt_samples", "must be at least 1");
  if (c.memory_limit.empty()) c.memory_limit = "auto";
  if (c.memory_limit != "auto") parse_memory_size(c.memory_limit, "config key 'memory_limit'");
}

std::optional<LineDifference> first_line_difference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(sa, la));
    const bool gb = static_cast<bool>(std::getline(sb, lb));
    if (!ga && !gb) return std::nullopt;
    if (!ga) la.clear();
    if (!gb) lb.clear();
    if (ga != gb || la != lb) return LineDifference{la, lb};
  }
}

std::string config_to_yaml(const ExperimentConfig& cfg) {
  // Group "a.b" keys under "a", keeping the table order of first appearance.
  YAML::Emitter out;
  out << YAML::BeginMap;
  std::map<std::string, bool> emitted_groups;
  const auto& table = key_table();
  for (std::size_t i = 0; i < table.size(); ++i) {
    const auto dot = table[i].name.find('.');
    if (dot == std::string::npos) {
      out << YAML::Key << table[i].name << YAML::Value;
      YAML::Node v = table[i].get(cfg);
      if (v.IsSequence()) {
        out << YAML::Flow << v;
      } else {
        out << v;
      }
      continue;
    }
    const std::string group = table[i].name.substr(0, dot);
    if (emitted_groups[group]) continue;
    emitted_groups[group] = true;
    out << YAML::Key << group << YAML::Value << YAML::BeginMap;
    for (std::size_t j = i; j < table.size(); ++j) {
      if (table[j].name.rfind(group + ".", 0) != 0) continue;
      out << YAML::Key << table[j].name.substr(dot + 1) << YAML::Value;
      YAML::Node v = table[j].get(cfg);
      if (v.IsSequence()) {
        out << YAML::Flow << v;
      } else {
        out << v;
      }
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

ExperimentConfig config_from_yaml(const std::string& yaml_text, const std::string& origin) {
  ExperimentConfig cfg;
  apply_config_yaml(yaml_text, origin, &cfg);
  validate_config(&cfg);
  return cfg;
}

}  // namespace mixme
