#pragma once
// RAII MPI session (compiled only with MIXME_WITH_MPI). Under mpirun/srun it initialises MPI
// (threads: only the constructing thread calls MPI) and finalises it on destruction; a
// process not launched by an MPI launcher gets a no-op session of rank 0 and size 1.

namespace mixme {

class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  MpiSession() : MpiSession(nullptr, nullptr) {}
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  // True if this session initialised MPI (launched by a launcher).
  bool active() const { return initialised_; }

  // True if the environment shows an MPI launcher started this process.
  static bool launched_by_mpi();

 private:
  int rank_ = 0;
  int size_ = 1;
  bool initialised_ = false;
};

// Prints "mixme: MPI rank <r>: <message>" to stderr and aborts every rank of the job.
[[noreturn]] void mpi_abort_job(const char* message);

}  // namespace mixme
