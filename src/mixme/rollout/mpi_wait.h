#pragma once
// Waiting on MPI without burning a core (compiled only with MIXME_WITH_MPI). Open MPI's
// blocking calls spin; an idle rank that spins slows the busy ones that share its machine
// (oversubscribed nodes, SMT siblings, rank 0's own physics while workers wait between
// batches). These poll, then sleep with a backoff of 20 us doubling to 1 ms: a message is seen
// at most ~1 ms late after a long idle, and within microseconds while work flows.

#include <mpi.h>

namespace mixme {

// MPI_Wait on `request`, politely.
void mpi_wait(MPI_Request* request);
// MPI_Probe for a message with `tag` from any source, politely.
void mpi_probe(int tag, MPI_Comm comm, MPI_Status* status);
// MPI_Bcast from rank 0 of comm, politely (every rank of comm calls it; it is an MPI_Ibcast,
// so it matches only this function's broadcasts, never MPI_Bcast).
void mpi_broadcast(void* data, int count, MPI_Datatype type, MPI_Comm comm);

}  // namespace mixme
