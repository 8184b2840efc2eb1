#include "mixme/rollout/mpi_throughput.h"

#include <mpi.h>
#include <sched.h>

#include <algorithm>

#include "mixme/rollout/mpi_evaluator.h"
#include "mixme/rollout/robot_task.h"

namespace mixme {

std::optional<MpiThroughputResult> measure_mpi_throughput(const ThroughputOptions& options) {
  int initialised = 0, rank = 0, size = 1;
  MPI_Initialized(&initialised);
  if (initialised) {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  RobotTask task(throughput_task_options(options, options.threads));
  if (rank != 0) {
    mpi_worker_loop(task.evaluator());
    return std::nullopt;
  }
  MpiThroughputResult result;
  result.robot = task.robot().name();
  result.ranks = size;
  result.threads_per_rank = task.rollout().threads();
  result.frame_skip = task.robot().frame_skip();
  cpu_set_t cpus;
  if (sched_getaffinity(0, sizeof(cpus), &cpus) == 0) result.rank0_cpus = CPU_COUNT(&cpus);

  // Rank 0 measures (a) while the other ranks wait for their first command.
  result.physics_steps_per_second = measure_physics_limit(options);

  // Batches of 64 teams per thread, handed out in chunks of at least one team per thread.
  MpiEvaluator mpi(task.evaluator(), result.threads_per_rank);
  const std::size_t batch = 64 * static_cast<std::size_t>(size) * result.threads_per_rank;
  TeamBatch teams(task.spec().layout, batch);
  task.initialise(&teams, options.seed);
  // The same batches on rank 0 alone, with every thread of the job.
  RobotTask threaded(throughput_task_options(options, size * result.threads_per_rank));
  Evaluations out;
  mpi.evaluate(teams, {options.seed, 0, 0}, &out);  // warm-up
  threaded.evaluator().evaluate(teams, {options.seed, 0, 0}, &out);
  const int rounds = std::max(1, options.rounds);
  // Steps per second of `evaluator` over whole batches for seconds / rounds; iterations
  // 1, 2, ... as in a run (the same sequence for both evaluators).
  auto rate = [&](Evaluator& evaluator) {
    return evaluation_rate(evaluator, teams, {options.seed, 1, 0}, result.frame_skip,
                           options.seconds / rounds, &out)
        .wall;
  };
  for (int round = 0; round < rounds; ++round) {
    result.threads_steps_per_second =
        std::max(result.threads_steps_per_second, rate(threaded.evaluator()));
    result.mpi_steps_per_second = std::max(result.mpi_steps_per_second, rate(mpi));
  }
  mpi.stop();
  return result;
}

}  // namespace mixme
