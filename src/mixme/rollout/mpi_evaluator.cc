#include "mixme/rollout/mpi_evaluator.h"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <deque>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mixme/rollout/mpi_session.h"
#include "mixme/rollout/mpi_wait.h"

namespace mixme {

namespace {

enum Command : std::uint64_t { kEvaluate = 1, kStop = 2 };

// Broadcast by rank 0 before every command.
struct Header {
  std::uint64_t command = kStop;
  std::uint64_t batch = 0;
  std::uint64_t num_agents = 0;
  std::uint64_t seed = 0;
  std::uint64_t iteration = 0;
  std::uint64_t first_index = 0;
  std::uint64_t record = 0;  // 1: the batch's transitions are recorded and sent back
};
constexpr int kHeaderWords = sizeof(Header) / sizeof(std::uint64_t);

bool mpi_running() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  return initialised && !finalised;
}

int checked_count(std::size_t n, const char* what) {
  if (n > static_cast<std::size_t>(INT_MAX)) {
    throw std::runtime_error(std::string("MPI message too large: ") + what);
  }
  return static_cast<int>(n);
}

int comm_size(MPI_Comm comm) {
  if (!mpi_running()) return 1;
  int size = 1;
  MPI_Comm_size(comm, &size);
  return size;
}

int comm_rank(MPI_Comm comm) {
  if (!mpi_running()) return 0;
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  return rank;
}

// Point-to-point tags of one batch: rank 0 sends a chunk header {begin, count} (count 0: the
// batch is done) followed by the chunk's genes; a worker answers with its packed results and,
// when the batch records transitions, right after them the chunk's transition rows.
constexpr int kTagChunk = 1;
constexpr int kTagGenes = 2;
constexpr int kTagResults = 3;
constexpr int kTagTransitions = 4;

// Doubles per team that describe its transitions in the packed results (pack).
constexpr std::size_t kTransitionWords = 4;

// One chunk's results as doubles: [begin, n, dim, terms, env_steps, fitness[n], length[n],
// descriptors[n*dim], terms[n*terms]], then, when transitions are recorded, per team
// [state, obs, action, rows] (its TransitionShape and row count). All values (int32 lengths,
// step and row counts, sizes and team indices < 2^53) are exact in a double.
void pack(std::uint64_t begin, const Evaluations& e, std::vector<double>* buffer) {
  const std::size_t n = e.size();
  buffer->assign({double(begin), double(n), double(e.descriptor_dim), double(e.term_names.size()),
                  double(e.env_steps)});
  buffer->insert(buffer->end(), e.fitness.begin(), e.fitness.end());
  for (std::int32_t l : e.length) buffer->push_back(l);
  buffer->insert(buffer->end(), e.descriptors.begin(), e.descriptors.end());
  buffer->insert(buffer->end(), e.terms.begin(), e.terms.end());
  if (!e.record_transitions) return;
  for (const Transitions& t : e.transitions) {
    buffer->insert(buffer->end(), {double(t.shape.state), double(t.shape.obs),
                                   double(t.shape.action), double(t.size())});
  }
}

// One chunk's transition rows as floats: every team's rows, in team order.
void pack_transitions(const Evaluations& e, std::vector<float>* rows) {
  std::size_t total = 0;
  for (const Transitions& t : e.transitions) total += t.rows.size();
  rows->clear();
  rows->reserve(total);
  for (const Transitions& t : e.transitions)
    rows->insert(rows->end(), t.rows.begin(), t.rows.end());
}

// Copies packed results (pack) into their place in `merged`, which has the batch's shapes.
// With transitions, sizes merged->transitions of the chunk's teams (shapes set, rows
// allocated) for unpack_transitions and returns the chunk's row floats; otherwise 0.
std::size_t unpack(const double* p, std::size_t count, int rank, Evaluations* merged) {
  const std::size_t dim = merged->descriptor_dim, num_terms = merged->term_names.size();
  if (count < 5) throw std::runtime_error("rank " + std::to_string(rank) + " sent no results");
  const std::size_t begin = static_cast<std::size_t>(p[0]), n = static_cast<std::size_t>(p[1]);
  const std::size_t per_team =
      2 + dim + num_terms + (merged->record_transitions ? kTransitionWords : 0);
  if (static_cast<std::size_t>(p[2]) != dim || static_cast<std::size_t>(p[3]) != num_terms ||
      count != 5 + n * per_team || begin + n > merged->size()) {
    throw std::runtime_error("rank " + std::to_string(rank) +
                             " returned results of another shape (a different task?)");
  }
  merged->env_steps += static_cast<std::uint64_t>(p[4]);
  p += 5;
  std::copy(p, p + n, merged->fitness.begin() + begin);
  p += n;
  for (std::size_t i = 0; i < n; ++i) merged->length[begin + i] = static_cast<std::int32_t>(p[i]);
  p += n;
  std::copy(p, p + n * dim, merged->descriptors.begin() + begin * dim);
  p += n * dim;
  std::copy(p, p + n * num_terms, merged->terms.begin() + begin * num_terms);
  p += n * num_terms;
  if (!merged->record_transitions) return 0;
  std::size_t floats = 0;
  for (std::size_t i = 0; i < n; ++i, p += kTransitionWords) {
    Transitions& t = merged->transitions[begin + i];
    t.shape.state = static_cast<std::size_t>(p[0]);
    t.shape.obs = static_cast<std::size_t>(p[1]);
    t.shape.action = static_cast<std::size_t>(p[2]);
    t.rows.resize(static_cast<std::size_t>(p[3]) * t.shape.row());
    floats += t.rows.size();
  }
  return floats;
}

// Copies a chunk's transition rows (pack_transitions) into the teams unpack() sized.
void unpack_transitions(const float* p, std::size_t begin, std::size_t n, Evaluations* merged) {
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<float>& rows = merged->transitions[begin + i].rows;
    std::copy(p, p + rows.size(), rows.begin());
    p += rows.size();
  }
}

// Copies evaluations of teams [begin, begin + part.size()) into `merged` (their transitions
// move).
void place(std::size_t begin, Evaluations& part, Evaluations* merged) {
  const std::size_t n = part.size(), dim = merged->descriptor_dim;
  const std::size_t num_terms = merged->term_names.size();
  if (part.descriptor_dim != dim || part.term_names.size() != num_terms) {
    throw std::runtime_error("rank 0 returned results of another shape");
  }
  merged->env_steps += part.env_steps;
  std::copy(part.fitness.begin(), part.fitness.end(), merged->fitness.begin() + begin);
  std::copy(part.length.begin(), part.length.end(), merged->length.begin() + begin);
  std::copy(part.descriptors.begin(), part.descriptors.begin() + n * dim,
            merged->descriptors.begin() + begin * dim);
  std::copy(part.terms.begin(), part.terms.begin() + n * num_terms,
            merged->terms.begin() + begin * num_terms);
  if (!merged->record_transitions) return;
  if (part.transitions.size() != n) throw std::runtime_error("rank 0 recorded no transitions");
  for (std::size_t i = 0; i < n; ++i) {
    merged->transitions[begin + i] = std::move(part.transitions[i]);
  }
}

// The worker side of one batch: chunks until the empty one. Results (and transitions) leave by
// MPI_Isend, so a worker never waits for rank 0 to take them before starting its queued
// chunk; a chunk's transition rows are freed once sent.
void serve_batch(Evaluator& local, const Header& header, const TeamLayout& layout, MPI_Comm comm) {
  std::deque<std::vector<double>> buffers;
  std::vector<MPI_Request> requests;
  std::deque<std::pair<std::vector<float>, MPI_Request>> rows;  // in flight, oldest first
  Evaluations result;
  result.record_transitions = header.record != 0;
  for (;;) {
    std::uint64_t chunk[2] = {0, 0};
    MPI_Request request;
    MPI_Irecv(chunk, 2, MPI_UINT64_T, 0, kTagChunk, comm, &request);
    mpi_wait(&request);
    if (chunk[1] == 0) break;
    TeamBatch teams(layout, static_cast<std::size_t>(chunk[1]));
    MPI_Recv(teams.data().data(), checked_count(teams.data().size(), "team genes"), MPI_FLOAT, 0,
             kTagGenes, comm, MPI_STATUS_IGNORE);
    local.evaluate(teams,
                   EvaluationKey{header.seed, header.iteration, header.first_index + chunk[0]},
                   &result);
    buffers.emplace_back();
    pack(chunk[0], result, &buffers.back());
    requests.emplace_back();
    MPI_Isend(buffers.back().data(), checked_count(buffers.back().size(), "results"), MPI_DOUBLE, 0,
              kTagResults, comm, &requests.back());
    if (!result.record_transitions) continue;
    for (int sent = 1; !rows.empty();) {
      MPI_Test(&rows.front().second, &sent, MPI_STATUS_IGNORE);
      if (!sent) break;
      rows.pop_front();
    }
    rows.emplace_back();
    pack_transitions(result, &rows.back().first);
    MPI_Isend(rows.back().first.data(), checked_count(rows.back().first.size(), "transitions"),
              MPI_FLOAT, 0, kTagTransitions, comm, &rows.back().second);
  }
  for (MPI_Request& request : requests) mpi_wait(&request);
  for (auto& in_flight : rows) mpi_wait(&in_flight.second);
}

void broadcast_header(Header* header, MPI_Comm comm) {
  mpi_broadcast(header, kHeaderWords, MPI_UINT64_T, comm);
}

}  // namespace

std::size_t mpi_chunk_size(std::size_t remaining, int ranks, std::size_t min_chunk) {
  const std::size_t parts = 4 * static_cast<std::size_t>(std::max(1, ranks));
  const std::size_t guided = (remaining + parts - 1) / parts;
  return std::min(remaining, std::max(guided, std::max<std::size_t>(1, min_chunk)));
}

MpiEvaluator::MpiEvaluator(Evaluator& local, std::size_t min_chunk, MPI_Comm comm)
    : local_(local),
      min_chunk_(std::max<std::size_t>(1, min_chunk ? min_chunk : local.parallelism())),
      comm_(comm),
      size_(comm_size(comm)) {
  if (comm_rank(comm) != 0) throw std::logic_error("MpiEvaluator belongs on rank 0");
}

MpiEvaluator::~MpiEvaluator() { stop(); }

void MpiEvaluator::stop() {
  if (stopped_ || size_ == 1 || !mpi_running()) return;
  stopped_ = true;
  mpi_stop_workers(comm_);
}

void mpi_stop_workers(MPI_Comm comm) {
  if (!mpi_running() || comm_size(comm) == 1) return;
  Header header;
  header.command = kStop;
  broadcast_header(&header, comm);
}

void MpiEvaluator::evaluate(const TeamBatch& teams, const EvaluationKey& key, Evaluations* out) {
  if (size_ == 1 || !mpi_running()) {
    local_.evaluate(teams, key, out);
    return;
  }
  if (stopped_) throw std::logic_error("MpiEvaluator used after stop()");
  try {
    Header header;
    header.command = kEvaluate;
    header.batch = teams.size();
    header.num_agents = teams.layout().num_agents();
    header.seed = key.seed;
    header.iteration = key.iteration;
    header.first_index = key.first_index;
    header.record = out->record_transitions ? 1 : 0;
    broadcast_header(&header, comm_);
    std::vector<std::uint64_t> sizes(teams.layout().agent_sizes().begin(),
                                     teams.layout().agent_sizes().end());
    mpi_broadcast(sizes.data(), checked_count(sizes.size(), "layout"), MPI_UINT64_T, comm_);

    // Rank 0's shapes are everyone's: an empty evaluation gives them (and the term names).
    const TeamLayout& layout = teams.layout();
    const std::size_t batch = teams.size(), per_team = layout.total();
    Evaluations merged, part;
    merged.record_transitions = part.record_transitions = out->record_transitions;
    local_.evaluate(TeamBatch(layout, 0), key, &part);
    merged.term_names = part.term_names;
    merged.resize(batch, part.descriptor_dim);
    merged.env_steps = 0;

    std::size_t next = 0;  // first team not handed out yet
    std::size_t outstanding = 0;
    std::deque<std::array<std::uint64_t, 2>> chunk_headers;  // alive until MPI_Waitall
    std::vector<MPI_Request> requests;
    auto send_chunk = [&](int rank) {
      const std::size_t n = mpi_chunk_size(batch - next, size_, min_chunk_);
      chunk_headers.push_back({next, n});
      requests.emplace_back();
      MPI_Isend(chunk_headers.back().data(), 2, MPI_UINT64_T, rank, kTagChunk, comm_,
                &requests.back());
      if (n == 0) return;
      requests.emplace_back();
      MPI_Isend(teams.team(next), checked_count(n * per_team, "team genes"), MPI_FLOAT, rank,
                kTagGenes, comm_, &requests.back());
      next += n;
      ++outstanding;
    };
    // Every worker gets a running and a queued chunk while there are teams left.
    for (int round = 0; round < 2; ++round) {
      for (int r = 1; r < size_ && next < batch; ++r) send_chunk(r);
    }
    std::vector<double> buffer;
    struct PendingRows {
      std::size_t begin, n;
      std::vector<float> rows;
      MPI_Request request;
    };
    std::deque<PendingRows> pending;  // transition rows on their way, oldest first
    // Places the rows that have arrived (all of them when `wait`) and frees their buffers.
    auto drain_rows = [&](bool wait) {
      while (!pending.empty()) {
        PendingRows& p = pending.front();
        if (wait) {
          mpi_wait(&p.request);
        } else {
          int done = 0;
          MPI_Test(&p.request, &done, MPI_STATUS_IGNORE);
          if (!done) return;
        }
        unpack_transitions(p.rows.data(), p.begin, p.n, &merged);
        pending.pop_front();
      }
    };
    auto receive = [&](bool wait) {
      MPI_Status status;
      int arrived = 1;
      if (wait) {
        mpi_probe(kTagResults, comm_, &status);
      } else {
        MPI_Iprobe(MPI_ANY_SOURCE, kTagResults, comm_, &arrived, &status);
      }
      if (!arrived) return false;
      int count = 0;
      MPI_Get_count(&status, MPI_DOUBLE, &count);
      buffer.resize(static_cast<std::size_t>(count));
      const int rank = status.MPI_SOURCE;
      MPI_Recv(buffer.data(), count, MPI_DOUBLE, rank, kTagResults, comm_, MPI_STATUS_IGNORE);
      const std::size_t floats = unpack(buffer.data(), buffer.size(), rank, &merged);
      if (merged.record_transitions) {
        // The chunk's rows follow its results from the same rank (MPI keeps their order);
        // received in the background, so a worker that has gone on to its queued chunk
        // (and makes no MPI progress) never holds rank 0 up.
        pending.push_back({static_cast<std::size_t>(buffer[0]), static_cast<std::size_t>(buffer[1]),
                           std::vector<float>(floats), MPI_REQUEST_NULL});
        PendingRows& p = pending.back();
        MPI_Irecv(p.rows.data(), checked_count(floats, "transitions"), MPI_FLOAT, rank,
                  kTagTransitions, comm_, &p.request);
        drain_rows(false);
      }
      --outstanding;
      if (next < batch) send_chunk(rank);
      return true;
    };
    while (next < batch || outstanding > 0) {
      while (outstanding > 0 && receive(false)) {
      }
      if (next < batch) {
        // Rank 0 takes a small chunk itself (one team per local thread), so that it serves
        // the workers' results soon after they arrive and they never run out of queued work.
        const std::size_t begin = next;
        const std::size_t n = std::min(mpi_chunk_size(batch - next, size_, min_chunk_),
                                       std::max<std::size_t>(1, local_.parallelism()));
        next += n;
        TeamBatch chunk(layout, n);
        std::copy(teams.team(begin), teams.team(begin) + n * per_team, chunk.team(0));
        local_.evaluate(chunk, EvaluationKey{key.seed, key.iteration, key.first_index + begin},
                        &part);
        place(begin, part, &merged);
      } else if (outstanding > 0) {
        receive(true);
      }
    }
    for (int r = 1; r < size_; ++r) send_chunk(r);  // next == batch: the empty chunk, "done"
    for (MPI_Request& request : requests) mpi_wait(&request);
    drain_rows(true);
    *out = std::move(merged);
  } catch (const std::exception& e) {
    mpi_abort_job(e.what());
  }
}

void mpi_worker_loop(Evaluator& local, MPI_Comm comm) {
  if (!mpi_running() || comm_size(comm) == 1) return;
  try {
    for (;;) {
      Header header;
      broadcast_header(&header, comm);
      if (header.command == kStop) return;
      if (header.command != kEvaluate) {
        throw std::runtime_error("unknown command " + std::to_string(header.command));
      }
      std::vector<std::uint64_t> sizes(header.num_agents);
      mpi_broadcast(sizes.data(), checked_count(sizes.size(), "layout"), MPI_UINT64_T, comm);
      serve_batch(local, header, TeamLayout(std::vector<std::size_t>(sizes.begin(), sizes.end())),
                  comm);
    }
  } catch (const std::exception& e) {
    mpi_abort_job(e.what());
  }
}

}  // namespace mixme
