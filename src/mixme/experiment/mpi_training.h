#pragma once
// Training over the ranks of an MPI launch (mpirun -np N, srun): the one protocol "the first
// rank of a group trains, the others evaluate its batches" (rollout/mpi_evaluator.h), for
// `mixme train` (one run over every rank) and `mixme study run` (groups of ranks running units
// side by side: study/study_on_ranks.h, over mpi_groups.h). Before a unit's first batch its group's
// first rank names the unit to the group, so every rank builds the same task; after the last one it
// releases them. An exception on any rank ends the whole job (mpi_abort_job) instead of leaving the
// others waiting. Without MIXME_WITH_MPI or an MPI launch, everything runs in this process.

#include <functional>

#include "mixme/experiment/config.h"
#include "mixme/experiment/train.h"

namespace mixme {

// From the launcher's environment (before MPI is initialised; false without MIXME_WITH_MPI):
// this process is one of several ranks; it is a rank other than 0.
bool launched_on_several_ranks();
bool is_mpi_worker_rank();

// train(options) once. Under an MPI launch of several ranks, rank 0 runs it with its batches
// scored over every rank (options.evaluator_for: an MpiEvaluator), and the other ranks serve
// them with the task of worker_config(), writing nothing, and return status kFinished at
// iteration 0. Every method runs so, the gradient ones (mix.pg > 0) too: their transitions
// come back with the results, and their replay buffer and gradient steps live on rank 0.
TrainResult train_on_ranks(const std::function<TrainResult(const TrainOptions&)>& train,
                           const std::function<ExperimentConfig()>& worker_config,
                           TrainOptions options);

}  // namespace mixme
