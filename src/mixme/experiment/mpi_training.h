#pragma once
// Training over the ranks of an MPI launch (mpirun -np N, srun): the one protocol "the first
// rank of a group trains, the others evaluate its batches" (rollout/mpi_evaluator.h), for
// `mixme train` (one run over every rank) and `mixme study run` (groups of ranks running units
// side by side). Before a unit's first batch its group's first rank names the unit to the
// group, so every rank builds the same task; after the last one it releases them. An exception
// on any rank ends the whole job (mpi_abort_job) instead of leaving the others waiting.
// Without MIXME_WITH_MPI or an MPI launch, everything runs in this process.

#include <functional>

#include "mixme/experiment/config.h"
#include "mixme/experiment/study.h"
#include "mixme/experiment/train.h"

namespace mixme {

// From the launcher's environment (before MPI is initialised; false without MIXME_WITH_MPI):
// this process is one of several ranks; it is a rank other than 0.
bool launched_on_several_ranks();
bool is_mpi_worker_rank();

// train(options) once. Under an MPI launch of several ranks, rank 0 runs it with its batches
// scored over every rank (options.evaluator_for: an MpiEvaluator), and the other ranks serve
// them with the task of worker_config(), writing nothing, and return status kFinished at
// iteration 0.
TrainResult train_on_ranks(const std::function<TrainResult(const TrainOptions&)>& train,
                           const std::function<ExperimentConfig()>& worker_config,
                           TrainOptions options);

// run_study over an MPI launch of N ranks: ranks_per_unit R (a divisor of N) splits the job
// into N / R groups of R consecutive ranks that run units side by side: group g takes the
// units at positions g, g + N/R, ... of the (filtered) plan, its first rank trains them and
// the others evaluate its batches (with options.threads). R = 1: every rank runs its own
// units; R = N: the whole job trains one unit at a time. Several groups prefix their status
// lines with "rank r: " (R = 1) or "group g: ", and only group 0 prints progress. Returns an
// empty result (units == 0) on a rank that only evaluates. Throws InputError when R does not
// divide N, or R != 1 without an MPI launch.
StudyResult run_study_on_ranks(const StudyPlan& plan, StudyOptions options, int ranks_per_unit);

}  // namespace mixme
