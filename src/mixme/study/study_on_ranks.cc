#include "mixme/study/study_on_ranks.h"

#include <string>
#include <vector>

#include "mixme/core/error.h"
#ifdef MIXME_WITH_MPI
#include "mixme/experiment/mpi_groups.h"
#include "mixme/rollout/mpi_session.h"
#endif

namespace mixme {

StudyResult run_study_on_ranks(const StudyPlan& plan, StudyOptions o, int ranks_per_unit) {
#ifdef MIXME_WITH_MPI
  if (MpiSession::launched_by_mpi()) {
    MpiSession session;
    if (session.size() > 1) {
      const int size = session.size(), rpu = ranks_per_unit;
      if (rpu < 1 || rpu > size || size % rpu != 0) {
        throw InputError("--ranks-per-unit " + std::to_string(rpu) +
                         ": give a divisor of the job's " + std::to_string(size) +
                         " ranks (1 = each rank runs its own units, " + std::to_string(size) +
                         " = one unit at a time over all of them)");
      }
      const int group_index = session.rank() / rpu, groups = size / rpu;
      o.shard = group_index;
      o.shards = groups;
      if (groups > 1) {
        if (group_index != 0) o.quiet = true;
        auto print = o.print;
        const std::string who = rpu == 1 ? "rank " + std::to_string(session.rank()) + ": "
                                         : "group " + std::to_string(group_index) + ": ";
        o.print = [print, who](const std::string& line) {
          if (print) print(who + line);
        };
      }
      if (rpu == 1) return run_study(plan, o);

      MPI_Comm group;
      MPI_Comm_split(MPI_COMM_WORLD, group_index, session.rank(), &group);
      const std::vector<StudyUnit> units = filter_units(study_units(plan), o.only);
      StudyResult result;
      lead_or_serve(
          group, units.size(),
          [&](std::size_t k) {
            ExperimentConfig cfg = units[k].config;
            if (o.threads > 0) cfg.threads = o.threads;
            return cfg;
          },
          [&](const UnitEvaluatorFor& evaluator_for) {
            o.evaluator_for = [&](const StudyUnit& unit, Task& task) {
              for (std::size_t k = 0; k < units.size(); ++k) {
                if (units[k].id() == unit.id()) return evaluator_for(k, task);
              }
              throw std::logic_error("unit " + unit.id() + " is not in the plan");
            };
            result = run_study(plan, o);
          });
      MPI_Comm_free(&group);
      return result;
    }
  }
#endif
  if (ranks_per_unit != 1) {
    throw InputError("--ranks-per-unit " + std::to_string(ranks_per_unit) +
                     " needs an MPI launch with that many ranks (mpirun -np N or srun)");
  }
  return run_study(plan, o);
}

}  // namespace mixme
