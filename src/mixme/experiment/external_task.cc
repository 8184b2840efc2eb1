#include "mixme/experiment/external_task.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <utility>

#include "mixme/core/error.h"
#include "mixme/core/number_text.h"
#include "mixme/core/rng.h"
#include "mixme/emitter/method.h"
#include "mixme/experiment/memory_budget.h"

namespace mixme {
namespace {

// The stand-in task validate_config checks an external problem's config as: a benchmark has
// the same rules (no robot keys).
constexpr const char* kStandInTask = "sphere";

const std::vector<std::string>& problem_keys() {
  static const std::vector<std::string> keys = {
      "name",   "agent_sizes",    "observation_sizes", "action_sizes",
      "hidden", "descriptor_low", "descriptor_high",   "qd_offset",
      "init",   "init_low",       "init_high",         "init_sigma"};
  return keys;
}

void require(bool ok, const std::string& key, const std::string& what) {
  if (!ok) throw InputError("problem." + key + " " + what);
}

bool all_positive(const std::vector<std::size_t>& v) {
  return std::all_of(v.begin(), v.end(), [](std::size_t x) { return x > 0; });
}

std::size_t sum(const std::vector<std::size_t>& v) {
  return std::accumulate(v.begin(), v.end(), std::size_t{0});
}

class ExternalEvaluator : public Evaluator {
 public:
  explicit ExternalEvaluator(std::string name) : name_(std::move(name)) {}
  void evaluate(const TeamBatch&, const EvaluationKey&, Evaluations*) override {
    throw InputError("task '" + name_ +
                     "' is a problem of your own: the engine cannot evaluate it; evaluate the "
                     "asked teams yourself (e.g. with mixme.TeamEvaluator) and pass the results "
                     "to tell()");
  }

 private:
  std::string name_;
};

// --- YAML --------------------------------------------------------------------------------

std::string where(const std::string& origin, const std::string& key) {
  return origin + ": problem." + key;
}

std::string scalar(const YAML::Node& n, const std::string& origin, const std::string& key,
                   const std::string& expected) {
  if (!n.IsScalar()) throw InputError(where(origin, key) + " must be " + expected);
  return n.Scalar();
}

double parse_number(const YAML::Node& n, const std::string& origin, const std::string& key) {
  const std::string text = scalar(n, origin, key, "a number");
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  throw InputError(where(origin, key) + " must be a number, got '" + text + "'");
}

std::size_t parse_size(const YAML::Node& n, const std::string& origin, const std::string& key) {
  const std::string text = scalar(n, origin, key, "a whole number >= 0");
  const bool digits =
      !text.empty() && text.size() <= 18 &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!digits)
    throw InputError(where(origin, key) + " must be a whole number >= 0, got '" + text + "'");
  return static_cast<std::size_t>(std::stoull(text));
}

template <typename T, typename Parse>
std::vector<T> parse_list(const YAML::Node& n, const std::string& origin, const std::string& key,
                          Parse parse) {
  if (!n.IsSequence()) throw InputError(where(origin, key) + " must be a list");
  std::vector<T> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.push_back(parse(n[i], origin, key + "[" + std::to_string(i) + "]"));
  }
  return out;
}

void emit_sizes(YAML::Emitter& out, const char* key, const std::vector<std::size_t>& v) {
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (std::size_t x : v) out << x;
  out << YAML::EndSeq;
}

void emit_doubles(YAML::Emitter& out, const char* key, const std::vector<double>& v) {
  out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double x : v) out << shortest_text(x);
  out << YAML::EndSeq;
}

ExternalProblem parse_problem_node(const YAML::Node& node, const std::string& origin) {
  if (!node.IsMap()) throw InputError(origin + ": problem must be a mapping of problem keys");
  ExternalProblem p;
  std::set<std::string> seen;
  for (const auto& item : node) {
    const std::string key = item.first.as<std::string>();
    const YAML::Node& v = item.second;
    const auto& keys = problem_keys();
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      throw InputError(origin + ": unknown problem key '" + key +
                       "' (valid: " + join_choices(keys) + ")");
    }
    if (!seen.insert(key).second) throw InputError(where(origin, key) + " is given twice");
    if (key == "name") {
      p.name = scalar(v, origin, key, "a name");
    } else if (key == "agent_sizes") {
      p.agent_sizes = parse_list<std::size_t>(v, origin, key, parse_size);
    } else if (key == "observation_sizes") {
      p.observation_sizes = parse_list<std::size_t>(v, origin, key, parse_size);
    } else if (key == "action_sizes") {
      p.action_sizes = parse_list<std::size_t>(v, origin, key, parse_size);
    } else if (key == "hidden") {
      p.hidden = parse_list<std::size_t>(v, origin, key, parse_size);
    } else if (key == "descriptor_low") {
      p.descriptor_low = parse_list<double>(v, origin, key, parse_number);
    } else if (key == "descriptor_high") {
      p.descriptor_high = parse_list<double>(v, origin, key, parse_number);
    } else if (key == "qd_offset") {
      p.qd_offset = parse_number(v, origin, key);
    } else if (key == "init") {
      p.init = scalar(v, origin, key, "one of " + join_choices(problem_init_names()));
    } else if (key == "init_low") {
      p.init_low = parse_number(v, origin, key);
    } else if (key == "init_high") {
      p.init_high = parse_number(v, origin, key);
    } else if (key == "init_sigma") {
      p.init_sigma = parse_number(v, origin, key);
    }
  }
  try {
    validate_problem(p);
  } catch (const InputError& e) {
    throw InputError(origin + ": " + e.what());
  }
  return p;
}

}  // namespace

std::vector<std::string> problem_init_names() {
  return {"auto", "lecun_uniform", "uniform", "normal"};
}

std::string ExternalProblem::init_kind() const {
  if (init != "auto") return init;
  return is_mlp() ? "lecun_uniform" : "uniform";
}

void validate_problem(const ExternalProblem& p) {
  require(!p.name.empty(), "name", "must not be empty");
  if (p.agent_sizes.empty() == p.observation_sizes.empty()) {
    throw InputError(p.agent_sizes.empty()
                         ? "problem: give the genome as agent_sizes (genes per agent) or as "
                           "observation_sizes and action_sizes (per-agent MLPs)"
                         : "problem: agent_sizes and observation_sizes are both given; give one "
                           "(agent_sizes: genes per agent, or observation_sizes with "
                           "action_sizes: per-agent MLPs)");
  }
  if (p.is_mlp()) {
    require(p.action_sizes.size() == p.observation_sizes.size(), "action_sizes",
            "must have one entry per agent, like observation_sizes (" +
                std::to_string(p.observation_sizes.size()) + "), got " +
                std::to_string(p.action_sizes.size()));
    require(all_positive(p.observation_sizes), "observation_sizes", "must all be >= 1");
    require(all_positive(p.action_sizes), "action_sizes", "must all be >= 1");
    require(!p.hidden.empty(), "hidden", "must list at least one hidden layer size, e.g. [64, 64]");
    require(all_positive(p.hidden), "hidden", "sizes must all be >= 1");
  } else {
    require(all_positive(p.agent_sizes), "agent_sizes", "must all be >= 1");
    require(p.action_sizes.empty(), "action_sizes",
            "applies to MLP genomes (observation_sizes) only; agent_sizes is given");
    require(p.hidden.empty(), "hidden",
            "applies to MLP genomes (observation_sizes) only; agent_sizes is given");
  }
  require(!p.descriptor_low.empty(), "descriptor_low",
          "must give at least one descriptor dimension's lower bound");
  require(p.descriptor_low.size() == p.descriptor_high.size(), "descriptor_high",
          "must have as many entries as descriptor_low (" +
              std::to_string(p.descriptor_low.size()) + "), got " +
              std::to_string(p.descriptor_high.size()));
  for (std::size_t d = 0; d < p.descriptor_low.size(); ++d) {
    const double lo = p.descriptor_low[d], hi = p.descriptor_high[d];
    require(std::isfinite(lo) && std::isfinite(hi) && lo < hi,
            "descriptor_low[" + std::to_string(d) + "]",
            "must be finite and below descriptor_high[" + std::to_string(d) + "], got [" +
                shortest_text(lo) + ", " + shortest_text(hi) + "]");
  }
  require(std::isfinite(p.qd_offset), "qd_offset", "must be a finite number");
  const std::vector<std::string> inits = problem_init_names();
  if (std::find(inits.begin(), inits.end(), p.init) == inits.end()) {
    fail_unknown("problem.init", p.init, inits);
  }
  const std::string kind = p.init_kind();
  if (kind == "lecun_uniform") {
    require(p.is_mlp(), "init", "lecun_uniform needs an MLP genome (observation_sizes)");
  } else if (kind == "uniform") {
    require(std::isfinite(p.init_low) && std::isfinite(p.init_high) && p.init_low < p.init_high,
            "init_low",
            "must be finite and below init_high, got [" + shortest_text(p.init_low) + ", " +
                shortest_text(p.init_high) + "]");
  } else {
    require(std::isfinite(p.init_sigma) && p.init_sigma >= 0.0, "init_sigma",
            "must be a finite number >= 0, got " + shortest_text(p.init_sigma));
  }
}

std::vector<MlpShape> problem_mlp_shapes(const ExternalProblem& p, bool single_agent) {
  std::vector<MlpShape> shapes;
  if (!p.is_mlp()) return shapes;
  if (single_agent) {
    shapes.push_back(MlpShape{sum(p.observation_sizes), p.hidden, sum(p.action_sizes)});
    return shapes;
  }
  for (std::size_t i = 0; i < p.observation_sizes.size(); ++i) {
    shapes.push_back(MlpShape{p.observation_sizes[i], p.hidden, p.action_sizes[i]});
  }
  return shapes;
}

TeamLayout problem_layout(const ExternalProblem& p, bool single_agent) {
  if (!p.is_mlp()) {
    return single_agent ? TeamLayout({sum(p.agent_sizes)}) : TeamLayout(p.agent_sizes);
  }
  std::vector<std::size_t> sizes;
  for (const MlpShape& s : problem_mlp_shapes(p, single_agent))
    sizes.push_back(s.parameter_count());
  return TeamLayout(std::move(sizes));
}

ExternalTask::ExternalTask(ExternalProblem problem, bool single_agent)
    : problem_(std::move(problem)), single_agent_(single_agent) {
  validate_problem(problem_);
  spec_.name = problem_.name;
  spec_.layout = problem_layout(problem_, single_agent_);
  spec_.descriptor_dim = problem_.descriptor_low.size();
  spec_.descriptor_low = problem_.descriptor_low;
  spec_.descriptor_high = problem_.descriptor_high;
  spec_.qd_offset = problem_.qd_offset;
  evaluator_ = std::make_unique<ExternalEvaluator>(problem_.name);
}

void ExternalTask::initialise(TeamBatch* teams, std::uint64_t seed) const {
  if (!(teams->layout() == spec_.layout)) {
    throw InputError("task " + spec_.name + ": the batch's team layout does not match");
  }
  const std::string kind = problem_.init_kind();
  const std::vector<MlpShape> shapes = problem_mlp_shapes(problem_, single_agent_);
  if (kind == "lecun_uniform") {
    lecun_uniform_teams(shapes, seed, teams);
    return;
  }
  const std::size_t n = spec_.layout.total();
  for (std::size_t b = 0; b < teams->size(); ++b) {
    Rng rng = Rng::stream(seed, Purpose::kInitialTeams, 0, b);
    Gene* x = teams->team(b);
    for (std::size_t g = 0; g < n; ++g) {
      x[g] = kind == "uniform"
                 ? static_cast<Gene>(rng.uniform(problem_.init_low, problem_.init_high))
                 : static_cast<Gene>(problem_.init_sigma * rng.normal());
    }
  }
}

Evaluator& ExternalTask::evaluator() { return *evaluator_; }

std::string problem_to_yaml(const ExternalProblem& p) {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "problem" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << p.name;
  emit_sizes(out, "agent_sizes", p.agent_sizes);
  emit_sizes(out, "observation_sizes", p.observation_sizes);
  emit_sizes(out, "action_sizes", p.action_sizes);
  emit_sizes(out, "hidden", p.hidden);
  emit_doubles(out, "descriptor_low", p.descriptor_low);
  emit_doubles(out, "descriptor_high", p.descriptor_high);
  out << YAML::Key << "qd_offset" << YAML::Value << shortest_text(p.qd_offset);
  out << YAML::Key << "init" << YAML::Value << p.init;
  out << YAML::Key << "init_low" << YAML::Value << shortest_text(p.init_low);
  out << YAML::Key << "init_high" << YAML::Value << shortest_text(p.init_high);
  out << YAML::Key << "init_sigma" << YAML::Value << shortest_text(p.init_sigma);
  out << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

namespace {

// The YAML document of yaml_text; InputError naming origin if it is not valid YAML.
YAML::Node load_yaml(const std::string& yaml_text, const std::string& origin) {
  try {
    return YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(origin + ": not valid YAML: " + e.what());
  }
}

}  // namespace

ExternalProblem problem_from_yaml(const std::string& yaml_text, const std::string& origin) {
  const YAML::Node root = load_yaml(yaml_text, origin);
  if (!root.IsMap() || !root["problem"]) {
    throw InputError(origin + ": expected a mapping with a 'problem' entry");
  }
  return parse_problem_node(root["problem"], origin);
}

RunConfigText split_problem(const std::string& yaml_text, const std::string& origin) {
  RunConfigText out;
  YAML::Node root = load_yaml(yaml_text, origin);
  if (!root.IsMap() || !root["problem"]) {
    out.config_yaml = yaml_text;
    return out;
  }
  out.problem = parse_problem_node(root["problem"], origin);
  root.remove("problem");
  out.config_yaml = YAML::Dump(root) + "\n";
  return out;
}

void refuse_external_run(const Checkpoint& ckpt, const std::string& dir, const std::string& what) {
  const RunConfigText text = split_problem(ckpt.config_yaml, "checkpoint config of " + dir);
  if (!text.problem) return;
  throw InputError(dir + " is a run of a problem of your own (task external, problem '" +
                   text.problem->name + "'): " + what +
                   " cannot evaluate it; continue it from Python with mixme.MapElites.load('" +
                   dir + "') and your own evaluation");
}

void validate_external_config(ExperimentConfig* cfg) {
  if (!cfg->env.empty()) {
    throw InputError("env '" + cfg->env +
                     "' is set, but a problem of your own (task external) has no robot; leave "
                     "env unset");
  }
  if (!cfg->task.empty() && cfg->task != kExternalTaskName) {
    throw InputError("task '" + cfg->task + "' is set, but the task of a problem of your own is '" +
                     std::string(kExternalTaskName) + "'");
  }
  cfg->task = kStandInTask;
  try {
    validate_config(cfg);
  } catch (const InputError& e) {
    cfg->task = kExternalTaskName;
    std::string message = e.what();
    const std::string stand_in = "benchmark task '" + std::string(kStandInTask) + "'";
    for (auto at = message.find(stand_in); at != std::string::npos; at = message.find(stand_in)) {
      message.replace(at, stand_in.size(), "task '" + std::string(kExternalTaskName) + "'");
    }
    throw InputError(message);
  }
  cfg->task = kExternalTaskName;
}

std::string external_config_yaml(const ExperimentConfig& cfg, const ExternalProblem& problem) {
  return config_to_yaml(cfg) + problem_to_yaml(problem);
}

namespace {

// The task of cfg's method on the problem, after the memory check every entry point makes.
std::unique_ptr<ExternalTask> checked_task(const ExperimentConfig& cfg,
                                           const ExternalProblem& problem) {
  auto task = std::make_unique<ExternalTask>(problem, single_agent(parse_method(cfg.method)));
  TaskShape shape;
  shape.spec = task->spec();
  check_memory_budget(cfg, shape);
  return task;
}

}  // namespace

Experiment build_external_experiment(ExperimentConfig cfg, const ExternalProblem& problem) {
  validate_external_config(&cfg);
  std::unique_ptr<ExternalTask> task = checked_task(cfg, problem);
  return build_experiment(std::move(cfg), std::move(task));
}

Experiment restore_external_experiment(const Checkpoint& ckpt, const ExperimentConfig& cfg,
                                       const ExternalProblem& problem) {
  return restore_experiment(ckpt, cfg, checked_task(cfg, problem));
}

}  // namespace mixme
