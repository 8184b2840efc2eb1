#pragma once
// `mixme study run` over the ranks of an MPI launch: groups of ranks running units side by side,
// each group under the protocol of experiment/mpi_training.h.

#include "mixme/study/study.h"

namespace mixme {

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
