#include "mixme/experiment/mpi_training.h"

#include <cstdint>
#include <cstdlib>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>

#include "mixme/experiment/experiment.h"
#include "mixme/experiment/stop_signal.h"
#ifdef MIXME_WITH_MPI
#include "mixme/experiment/mpi_groups.h"
#include "mixme/rollout/mpi_evaluator.h"
#include "mixme/rollout/mpi_session.h"
#include "mixme/rollout/mpi_wait.h"
#endif

namespace mixme {
namespace {

#ifdef MIXME_WITH_MPI
// The first rank of a group: names each unit to the group's workers before its first batch
// and scores its batches with an MpiEvaluator over the group.
class GroupLeader {
 public:
  GroupLeader(MPI_Comm group, std::size_t units) : group_(group), units_(units) {}

  Evaluator* evaluator_for(std::size_t unit, Task& task) {
    if (unit >= units_) throw std::logic_error("the group leader named no unit");
    if (mpi_ && unit == current_) return mpi_.get();
    end_unit();
    std::uint64_t message = unit;
    mpi_broadcast(&message, 1, MPI_UINT64_T, group_);
    current_ = unit;
    mpi_ = std::make_unique<MpiEvaluator>(task.evaluator(), 0, group_);
    return mpi_.get();
  }

  // Stops the workers' current unit (if any) and releases them.
  void finish() {
    end_unit();
    std::uint64_t message = kDone;
    mpi_broadcast(&message, 1, MPI_UINT64_T, group_);
  }

  static constexpr std::uint64_t kDone = ~std::uint64_t{0};

 private:
  void end_unit() {
    if (mpi_) mpi_->stop();
    mpi_.reset();
  }

  MPI_Comm group_;
  std::size_t units_;
  std::unique_ptr<MpiEvaluator> mpi_;
  std::size_t current_ = 0;
};

// A worker of a group: evaluates the units its leader names until it is released.
void serve_group(MPI_Comm group, std::size_t units,
                 const std::function<ExperimentConfig(std::size_t)>& unit_config) {
  install_stop_handlers();  // a forwarded signal is the leader's to act on
  for (;;) {
    std::uint64_t message = 0;
    mpi_broadcast(&message, 1, MPI_UINT64_T, group);
    if (message == GroupLeader::kDone) return;
    if (message >= units) throw std::runtime_error("the group leader named no unit");
    std::unique_ptr<Task> task = make_task(unit_config(message));
    mpi_worker_loop(task->evaluator(), group);
  }
}

// The launcher's variable among names, if set.
const char* launcher_variable(std::initializer_list<const char*> names) {
  for (const char* name : names) {
    if (const char* v = std::getenv(name)) return v;
  }
  return nullptr;
}
#endif

}  // namespace

#ifdef MIXME_WITH_MPI
void lead_or_serve(MPI_Comm group, std::size_t units,
                   const std::function<ExperimentConfig(std::size_t)>& unit_config,
                   const std::function<void(const UnitEvaluatorFor&)>& lead) {
  int rank = 0;
  MPI_Comm_rank(group, &rank);
  try {
    if (rank != 0) {
      serve_group(group, units, unit_config);
      return;
    }
    GroupLeader leader(group, units);
    lead([&leader](std::size_t unit, Task& task) { return leader.evaluator_for(unit, task); });
    leader.finish();
  } catch (const std::exception& e) {
    mpi_abort_job(e.what());  // the group's other ranks wait for batches: end the job
  }
}
#endif

bool launched_on_several_ranks() {
#ifdef MIXME_WITH_MPI
  if (!MpiSession::launched_by_mpi()) return false;
  const char* size = launcher_variable({"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_NTASKS"});
  return size && std::atoi(size) > 1;
#else
  return false;
#endif
}

bool is_mpi_worker_rank() {
#ifdef MIXME_WITH_MPI
  if (!MpiSession::launched_by_mpi()) return false;
  const char* rank =
      launcher_variable({"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK", "SLURM_PROCID"});
  return rank && std::string(rank) != "0";
#else
  return false;
#endif
}

TrainResult train_on_ranks(const std::function<TrainResult(const TrainOptions&)>& train,
                           const std::function<ExperimentConfig()>& worker_config,
                           TrainOptions options) {
#ifdef MIXME_WITH_MPI
  if (MpiSession::launched_by_mpi()) {
    MpiSession session;
    if (session.size() > 1) {
      TrainResult result;
      result.status = RunStatus::kFinished;  // what a worker rank returns
      lead_or_serve(
          MPI_COMM_WORLD, 1, [&](std::size_t) { return worker_config(); },
          [&](const UnitEvaluatorFor& evaluator_for) {
            options.evaluator_for = [&evaluator_for](Task& task) { return evaluator_for(0, task); };
            result = train(options);
          });
      return result;
    }
  }
#else
  (void)worker_config;
#endif
  return train(options);
}

}  // namespace mixme
