#pragma once
// Turns a validated config into the parts of a run: the task (benchmark or robot), the
// archive (auto fields resolved from the task) and the MAP-Elites loop.

#include <cstdint>
#include <memory>
#include <string>

#include "mixme/algorithm/map_elites.h"
#include "mixme/archive/archive_factory.h"
#include "mixme/benchmarks/benchmark_tasks.h"
#include "mixme/core/task.h"
#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/config.h"
#include "mixme/robots/perturbation.h"
#include "mixme/rollout/robot_task.h"

namespace mixme {

// CVT centroids are part of the problem, not of a run: every seed of an experiment shares
// them (and the on-disk centroid cache), so archives of different seeds compare cell by cell.
inline constexpr std::uint64_t kCentroidSeed = 0;

RobotTaskOptions robot_task_options(const ExperimentConfig& cfg);
BenchmarkOptions benchmark_options(const ExperimentConfig& cfg);
// The task cfg names (cfg validated). perturbation applies to robots only. The one route from
// a config to a task: training, the memory check, studies, Python, bench and render use it.
std::unique_ptr<Task> make_task(const ExperimentConfig& cfg, const Perturbation& perturbation = {});
// The spec (and, for robots, the agent views) make_task(cfg) would give, without building it:
// no evaluator, threads or policies (the memory check's view of the task).
struct TaskShape {
  TaskSpec spec;
  std::vector<AgentView> views;    // robots only; empty for benchmarks
  std::uint64_t thread_bytes = 0;  // robots, particles: one evaluation thread's memory
  TransitionLayout transitions;    // what its evaluator records (Task::transition_layout)
};
TaskShape task_shape(const ExperimentConfig& cfg);

// Resolves the archive.* fields left "auto" / empty from the task: benchmarks a 100 per
// dimension grid over their descriptor box, robots a CVT of archive.cells over the
// descriptor bounds ([0,1]^feet, or [-30,30]^2 for final_xy);
// then broadcasts low/high and fills grid_shape as the archive factory does. Throws
// InputError naming the archive.* key for inconsistent values.
void resolve_archive_defaults(const TaskSpec& spec, ExperimentConfig* cfg);
// Every auto field: the archive (above) and, for benchmarks, dimension and agents as built.
void resolve_defaults(const TaskSpec& spec, ExperimentConfig* cfg);
// cfg with every auto field resolved from its task (resolve_defaults), as a new run's
// config.yaml holds it (cfg validated).
ExperimentConfig resolved_config(ExperimentConfig cfg);
// The archive config of a resolved cfg.
ArchiveConfig archive_config(const ExperimentConfig& cfg);
Emitter make_emitter(const ExperimentConfig& cfg);
// True if cfg gives the policy-gradient operator a share (mix.pg > 0: the pga-* methods):
// the run then has a gradient learner (PGA-ME's replay buffer and TD3 critic, pga/).
bool uses_gradients(const ExperimentConfig& cfg);
// The operators with metrics.csv columns in a run of cfg (reported_operators of its mix).
std::vector<Operator> metrics_operators(const ExperimentConfig& cfg);

struct Experiment {
  ExperimentConfig config;  // resolved: every auto field filled
  std::string run_id;       // the run folder's identity, carried by every checkpoint
  std::unique_ptr<Task> task;
  std::unique_ptr<MapElites> algorithm;
};

// A fresh run (nothing evaluated yet); cfg must be validated. Both this and restore_experiment
// first check that the run fits in memory (check_memory_budget: InputError if not).
Experiment build_experiment(ExperimentConfig cfg);
// The same with a task built by the caller (an external problem, external_task.h); no memory
// check (the caller's).
Experiment build_experiment(ExperimentConfig cfg, std::unique_ptr<Task> task);
// The run a checkpoint holds, its archive and counters restored; the tessellation is rebuilt
// from the stored centroids. cfg is the checkpoint's config (possibly with a new iterations).
Experiment restore_experiment(const Checkpoint& ckpt, const ExperimentConfig& cfg);
Experiment restore_experiment(const Checkpoint& ckpt, const ExperimentConfig& cfg,
                              std::unique_ptr<Task> task);

// A checkpoint of exp's current state (and run id); wall_time in seconds. The caller adds
// the metrics rows.
Checkpoint make_checkpoint(const Experiment& exp, double wall_time);

}  // namespace mixme
