#include "mixme/experiment/experiment.h"

#include <algorithm>
#include <utility>

#include "mixme/core/error.h"
#include "mixme/emitter/method.h"
#include "mixme/experiment/memory_budget.h"
#include "mixme/experiment/particle_options.h"
#include "mixme/pga/pga_learner.h"
#include "mixme/rollout/reset_states.h"

namespace mixme {

RobotTaskOptions robot_task_options(const ExperimentConfig& cfg) {
  RobotTaskOptions o;
  o.robot = cfg.env;
  o.single_agent = single_agent(parse_method(cfg.method));
  o.partition = cfg.partition;
  o.episode_length = static_cast<int>(cfg.episode_length);
  o.hidden.assign(cfg.policy_hidden.begin(), cfg.policy_hidden.end());
  o.threads = static_cast<int>(cfg.threads);
  o.episodes = static_cast<int>(cfg.episodes);
  o.robot_options.contact_forces = cfg.contact_forces;
  o.robot_options.integrator = parse_integrator(cfg.robot_integrator);
  o.robot_options.reward = parse_reward_kind(cfg.reward);
  o.descriptor = parse_descriptor_kind(cfg.descriptor);
  o.reset_states = parse_reset_states(cfg.reset_states);
  return o;
}

BenchmarkOptions benchmark_options(const ExperimentConfig& cfg) {
  BenchmarkOptions o;
  o.dimension = cfg.dimension;
  const bool single = single_agent(parse_method(cfg.method));
  o.num_agents = cfg.agents > 0 ? cfg.agents : (single ? 1 : 4);
  return o;
}

std::unique_ptr<Task> make_task(const ExperimentConfig& cfg, const Perturbation& perturbation) {
  if (is_particle_config(cfg)) {
    if (!perturbation.is_identity()) throw InputError("perturbations apply to robots only");
    return std::make_unique<ParticleTask>(particle_task_options(cfg));
  }
  if (cfg.is_robot()) {
    return std::make_unique<RobotTask>(robot_task_options(cfg), perturbation);
  }
  if (!perturbation.is_identity()) {
    throw InputError("perturbations apply to robots only; task '" + cfg.task + "' is a benchmark");
  }
  return make_benchmark_task(cfg.task, benchmark_options(cfg));
}

TaskShape task_shape(const ExperimentConfig& cfg) {
  TaskShape shape;
  if (is_particle_config(cfg)) {
    shape.spec = particle_task_spec(particle_task_options(cfg));
    shape.thread_bytes = particle_thread_bytes(particle_task_options(cfg));
    shape.transitions = particle_transition_layout(particle_task_options(cfg));
  } else if (cfg.is_robot()) {
    RobotTaskShape robot = robot_task_shape(robot_task_options(cfg));
    shape.spec = std::move(robot.spec);
    shape.views = std::move(robot.views);
    shape.thread_bytes = robot.thread_bytes;
    shape.transitions = std::move(robot.transitions);
  } else {
    shape.spec = make_benchmark_task(cfg.task, benchmark_options(cfg))->spec();
  }
  return shape;
}

void resolve_archive_defaults(const TaskSpec& spec, ExperimentConfig* cfg) {
  ExperimentConfig& c = *cfg;
  const std::size_t dim = spec.descriptor_dim;
  if (c.archive_type == "auto") c.archive_type = c.is_robot() ? "cvt" : "grid";
  if (c.archive_low.empty()) c.archive_low = spec.descriptor_low;
  if (c.archive_high.empty()) c.archive_high = spec.descriptor_high;
  if (c.archive_type == "grid" && c.archive_grid_shape.empty() && !c.is_robot()) {
    c.archive_grid_shape.assign(dim, kBenchmarkGridCells);
  }
  const ArchiveConfig resolved = resolve_archive_config(archive_config(c), dim);
  c.archive_low = resolved.low;
  c.archive_high = resolved.high;
  if (c.archive_type == "grid") {
    c.archive_grid_shape.assign(resolved.grid_shape.begin(), resolved.grid_shape.end());
  }
}

void resolve_defaults(const TaskSpec& spec, ExperimentConfig* cfg) {
  resolve_archive_defaults(spec, cfg);
  if (!cfg->is_robot()) {
    cfg->dimension = spec.layout.total();
    cfg->agents = spec.layout.num_agents();
  }
  if (is_particle_config(*cfg)) cfg->agents = particle_task_options(*cfg).agents;
}

ArchiveConfig archive_config(const ExperimentConfig& cfg) {
  ArchiveConfig a;
  a.type = cfg.archive_type;
  a.cells = cfg.archive_cells;
  a.grid_shape.assign(cfg.archive_grid_shape.begin(), cfg.archive_grid_shape.end());
  a.low = cfg.archive_low;
  a.high = cfg.archive_high;
  a.cvt_samples = cfg.archive_cvt_samples;
  a.centroid_seed = kCentroidSeed;
  return a;
}

Emitter make_emitter(const ExperimentConfig& cfg) { return Emitter(cfg.variation, {cfg.mix}); }

bool uses_gradients(const ExperimentConfig& cfg) {
  const Operator pg = parse_operator(kPolicyGradientOperator.name);
  return cfg.mix[pg] > 0.0;
}

std::vector<Operator> metrics_operators(const ExperimentConfig& cfg) {
  return reported_operators({cfg.mix});
}

namespace {

// The gradient learner of a pga run (nullptr otherwise), from the transitions the task's
// evaluator records.
std::unique_ptr<GradientLearner> make_learner(const ExperimentConfig& cfg, Task& task) {
  if (!uses_gradients(cfg)) return nullptr;
  const TransitionLayout layout = task.transition_layout();
  if (layout.empty()) {
    throw InputError("mix.pg (method " + cfg.method + ") needs a task that records transitions (" +
                     gradient_task_choices() + "): task " + task.spec().name + " records none");
  }
  const std::vector<std::size_t> hidden(cfg.policy_hidden.begin(), cfg.policy_hidden.end());
  return std::make_unique<PgaLearner>(pga_agents(layout, hidden), layout.shape, cfg.variation,
                                      task.evaluator().parallelism());
}

MapElitesOptions loop_options(const ExperimentConfig& cfg) {
  MapElitesOptions o;
  o.seed = cfg.seed;
  o.batch_size = cfg.batch_size;
  o.initial_batch_size = cfg.initial_batch_size;
  return o;
}

}  // namespace

ExperimentConfig resolved_config(ExperimentConfig cfg) {
  const std::unique_ptr<Task> task = make_task(cfg);
  resolve_defaults(task->spec(), &cfg);
  return cfg;
}

Experiment build_experiment(ExperimentConfig cfg) {
  check_memory_budget(cfg);  // every entry point refuses a run that cannot fit, up front
  std::unique_ptr<Task> task = make_task(cfg);
  return build_experiment(std::move(cfg), std::move(task));
}

Experiment build_experiment(ExperimentConfig cfg, std::unique_ptr<Task> task) {
  Experiment exp;
  exp.task = std::move(task);
  const TaskSpec& spec = exp.task->spec();
  resolve_defaults(spec, &cfg);
  auto archive = std::make_unique<Archive>(
      make_tessellation(archive_config(cfg), spec.descriptor_dim), spec.layout);
  exp.algorithm = std::make_unique<MapElites>(*exp.task, std::move(archive), make_emitter(cfg),
                                              loop_options(cfg));
  exp.algorithm->set_gradient_learner(make_learner(cfg, *exp.task));
  exp.config = std::move(cfg);
  return exp;
}

Experiment restore_experiment(const Checkpoint& ckpt, const ExperimentConfig& cfg) {
  check_memory_budget(cfg);
  return restore_experiment(ckpt, cfg, make_task(cfg));
}

Experiment restore_experiment(const Checkpoint& ckpt, const ExperimentConfig& cfg,
                              std::unique_ptr<Task> task) {
  Experiment exp;
  exp.config = cfg;
  exp.run_id = ckpt.run_id;
  exp.task = std::move(task);
  const TaskSpec& spec = exp.task->spec();
  if (ckpt.descriptor_dim != spec.descriptor_dim) {
    throw InputError("checkpoint descriptors are " + std::to_string(ckpt.descriptor_dim) +
                     "-D but " + cfg.target() + " has " + std::to_string(spec.descriptor_dim));
  }
  auto archive = std::make_unique<Archive>(
      tessellation_from_centroids(archive_config(cfg), spec.descriptor_dim, ckpt.centroids),
      spec.layout);
  restore_archive(ckpt, archive.get());
  exp.algorithm = std::make_unique<MapElites>(*exp.task, std::move(archive), make_emitter(cfg),
                                              loop_options(cfg));
  exp.algorithm->restore(ckpt.iteration, ckpt.counters);
  exp.algorithm->set_gradient_learner(make_learner(cfg, *exp.task));
  if (GradientLearner* learner = exp.algorithm->gradient_learner()) {
    if (ckpt.gradient_state.empty()) {
      throw InputError(
          "the checkpoint holds no gradient state (replay buffer, critic) but "
          "method " +
          cfg.method + " needs one: it was written by a run without mix.pg");
    }
    learner->load(ckpt.gradient_state);
  }
  return exp;
}

Checkpoint make_checkpoint(const Experiment& exp, double wall_time) {
  Checkpoint ckpt;
  ckpt.run_id = exp.run_id;
  ckpt.config_yaml = config_to_yaml(exp.config);
  ckpt.iteration = exp.algorithm->iteration();
  ckpt.seed = exp.config.seed;
  ckpt.counters = exp.algorithm->counters();
  ckpt.wall_time = wall_time;
  ckpt.qd_offset = exp.task->spec().qd_offset;
  capture_archive(exp.algorithm->archive(), &ckpt);
  if (const GradientLearner* learner = exp.algorithm->gradient_learner()) {
    ckpt.gradient_state = learner->save();
  }
  return ckpt;
}

}  // namespace mixme
