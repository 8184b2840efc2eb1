#pragma once
// The group protocol of mpi_training.h, for the drivers that run several units over groups of
// ranks (study/study_on_ranks.h). Only with MIXME_WITH_MPI.
#ifdef MIXME_WITH_MPI

#include <mpi.h>

#include <cstddef>
#include <functional>

#include "mixme/core/evaluator.h"
#include "mixme/core/task.h"
#include "mixme/experiment/config.h"

namespace mixme {

// The evaluator that scores unit `unit`'s batches over the group (an MpiEvaluator).
using UnitEvaluatorFor = std::function<Evaluator*(std::size_t unit, Task& task)>;

// The protocol on one rank of `group`: its first rank runs lead(evaluator_for), the others
// serve the units' tasks (unit_config(k) for unit k < units) until the first rank releases
// them. An exception on any rank ends the whole job (mpi_abort_job).
void lead_or_serve(MPI_Comm group, std::size_t units,
                   const std::function<ExperimentConfig(std::size_t)>& unit_config,
                   const std::function<void(const UnitEvaluatorFor&)>& lead);

}  // namespace mixme

#endif  // MIXME_WITH_MPI
