#pragma once
// MPI throughput (compiled only with MIXME_WITH_MPI): the rollout engine distributed by
// MpiEvaluator over every rank of the job, against rank 0's one-thread physics limit and
// against the threaded engine on rank 0 with as many threads as the job has (ranks x threads
// per rank; the other ranks wait without spinning meanwhile). Batches of 64 teams per rank and
// thread; the threaded and the MPI measurement alternate round by round, so both see the same
// machine, and each rate is the best of options.rounds rounds.

#include <optional>
#include <string>

#include "mixme/rollout/throughput.h"

namespace mixme {

struct MpiThroughputResult {
  std::string robot;
  int ranks = 1;
  int threads_per_rank = 1;
  int frame_skip = 1;
  double physics_steps_per_second = 0.0;  // (a) on rank 0, one thread
  double mpi_steps_per_second = 0.0;      // the whole job
  double threads_steps_per_second = 0.0;  // rank 0 alone with ranks x threads_per_rank threads
  int rank0_cpus = 0;  // CPUs rank 0 may run on (mpirun binds ranks to cores by default)
  // mpi / (a x ranks x threads per rank).
  double scaling() const {
    return mpi_steps_per_second / (physics_steps_per_second * ranks * threads_per_rank);
  }
  // mpi / threads: what spreading over ranks costs against threads in one process.
  double vs_threads() const { return mpi_steps_per_second / threads_steps_per_second; }
};

// Collective: every rank calls it with the same options (options.threads = threads per rank,
// 0 = all cores). Rank 0 gets the result; the other ranks serve it and get nullopt.
std::optional<MpiThroughputResult> measure_mpi_throughput(const ThroughputOptions& options);

}  // namespace mixme
