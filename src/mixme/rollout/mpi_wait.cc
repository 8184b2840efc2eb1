#include "mixme/rollout/mpi_wait.h"

#include <time.h>

#include <algorithm>

namespace mixme {

namespace {

class Backoff {
 public:
  void pause() {
    if (++polls_ <= 32) return;  // a message in flight usually arrives within a few polls
    timespec t{0, static_cast<long>(sleep_us_) * 1000};
    nanosleep(&t, nullptr);
    sleep_us_ = std::min(sleep_us_ * 2, 1000);
  }

 private:
  int polls_ = 0;
  int sleep_us_ = 20;
};

}  // namespace

void mpi_wait(MPI_Request* request) {
  Backoff backoff;
  for (;;) {
    int done = 0;
    MPI_Test(request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    backoff.pause();
  }
}

void mpi_probe(int tag, MPI_Comm comm, MPI_Status* status) {
  Backoff backoff;
  for (;;) {
    int arrived = 0;
    MPI_Iprobe(MPI_ANY_SOURCE, tag, comm, &arrived, status);
    if (arrived) return;
    backoff.pause();
  }
}

void mpi_broadcast(void* data, int count, MPI_Datatype type, MPI_Comm comm) {
  MPI_Request request;
  MPI_Ibcast(data, count, type, 0, comm, &request);
  mpi_wait(&request);
}

}  // namespace mixme
