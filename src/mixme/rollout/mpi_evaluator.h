#pragma once
// Distributes each batch over the ranks of MPI_COMM_WORLD (compiled only with
// MIXME_WITH_MPI). Rank 0 runs the algorithm and an MpiEvaluator; every other rank runs
// mpi_worker_loop() with the same task's local evaluator.
//
// A batch of B teams is cut into contiguous slices, rank r taking [r*B/P, (r+1)*B/P) (uneven
// sizes are fine, rank 0 works too); rank r evaluates its slice with
// EvaluationKey{seed, iteration, first_index + r*B/P}, so the results are bitwise those of a
// single process. An exception on any rank prints "mixme: MPI rank <r>: <what>" and aborts
// the whole job (MPI_Abort) instead of leaving the other ranks waiting.

#include <cstddef>
#include <utility>

#include "mixme/core/evaluator.h"

namespace mixme {

// The slice [begin, end) of `count` items that rank `rank` of `size` takes.
std::pair<std::size_t, std::size_t> mpi_slice(std::size_t count, int rank, int size);

class MpiEvaluator : public Evaluator {
 public:
  // On rank 0. Without MPI running (size 1) it simply forwards to `local`.
  explicit MpiEvaluator(Evaluator& local);
  // Stops the workers (stop()).
  ~MpiEvaluator() override;
  MpiEvaluator(const MpiEvaluator&) = delete;
  MpiEvaluator& operator=(const MpiEvaluator&) = delete;

  int ranks() const { return size_; }
  void evaluate(const TeamBatch& teams, const EvaluationKey& key, Evaluations* out) override;
  // Sends the stop message; mpi_worker_loop() returns on every other rank. Idempotent.
  void stop();

 private:
  Evaluator& local_;
  int size_ = 1;
  bool stopped_ = false;
};

// On ranks != 0: receives slices, evaluates them with `local`, sends the results back, until
// rank 0 stops. Returns at once if MPI is not running.
void mpi_worker_loop(Evaluator& local);

}  // namespace mixme
