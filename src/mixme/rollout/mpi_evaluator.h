#pragma once
// Distributes each batch over the ranks of a communicator (MPI_COMM_WORLD, or one group of
// it for side-by-side runs; compiled only with MIXME_WITH_MPI). Rank 0 of the communicator
// runs the algorithm and an MpiEvaluator; every other rank runs mpi_worker_loop() with the
// same task's local evaluator.
//
// Rank 0 hands a batch out in chunks of consecutive teams as the ranks finish (guided
// self-scheduling: a chunk is about what is left / (4 P), never below min_chunk), so short,
// unequal episodes balance as they do over threads. Every worker holds up to two chunks (one
// running, one queued); rank 0 evaluates small chunks too (one team per local thread),
// serving results between them. Idle ranks wait by polling with a sleeping backoff instead
// of Open MPI's spinning, so they leave the cores to the busy ranks. A chunk
// [begin, begin + n) is evaluated with EvaluationKey{seed, iteration, first_index + begin},
// so the results are bitwise those of a single process for any rank count and any schedule.
// When the caller asks for transitions (Evaluations::record_transitions, the gradient
// methods), every rank records its chunks' and a worker sends a chunk's rows right after its
// results; rank 0 places team b's rows at transitions[b], so the batch's transitions are
// bitwise the single process's too, and its replay buffer fills in the same order.
// An exception on any rank prints "mixme: MPI rank <r>: <what>" and aborts the whole job
// (MPI_Abort) instead of leaving the other ranks waiting.

#include <mpi.h>

#include <cstddef>

#include "mixme/core/evaluator.h"

namespace mixme {

// Size of the next chunk when `remaining` teams of a batch are left on `ranks` ranks:
// ceil(remaining / (4 ranks)), at least min(min_chunk, remaining), and 0 only when nothing is left.
std::size_t mpi_chunk_size(std::size_t remaining, int ranks, std::size_t min_chunk);

class MpiEvaluator : public Evaluator {
 public:
  // On rank 0 of comm. Without MPI running (or comm of size 1) it simply forwards to `local`.
  // min_chunk: the smallest chunk handed out; 0 = local.parallelism() (the threads per rank,
  // so a chunk keeps them busy).
  explicit MpiEvaluator(Evaluator& local, std::size_t min_chunk = 0,
                        MPI_Comm comm = MPI_COMM_WORLD);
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
  std::size_t min_chunk_ = 1;
  MPI_Comm comm_;
  int size_ = 1;
  bool stopped_ = false;
};

// On ranks != 0 of comm: receives chunks, evaluates them with `local`, sends the results back,
// until rank 0 stops. Returns at once if MPI is not running.
void mpi_worker_loop(Evaluator& local, MPI_Comm comm = MPI_COMM_WORLD);

// On rank 0 of comm: ends mpi_worker_loop() on the other ranks without an MpiEvaluator (a
// unit that had nothing left to train). Same message as MpiEvaluator::stop().
void mpi_stop_workers(MPI_Comm comm);

}  // namespace mixme
