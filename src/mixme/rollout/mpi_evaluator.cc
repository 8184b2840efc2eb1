#include "mixme/rollout/mpi_evaluator.h"

#include <mpi.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "mixme/rollout/mpi_session.h"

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
};
constexpr int kHeaderWords = sizeof(Header) / sizeof(std::uint64_t);

bool mpi_running() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  return initialised && !finalised;
}

int world_size() {
  if (!mpi_running()) return 1;
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

int world_rank() {
  if (!mpi_running()) return 0;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

int checked_count(std::size_t n, const char* what) {
  if (n > static_cast<std::size_t>(INT_MAX)) {
    throw std::runtime_error(std::string("MPI message too large: ") + what);
  }
  return static_cast<int>(n);
}

// One rank's results as doubles: [n, dim, terms, env_steps, fitness[n], length[n],
// descriptors[n*dim], terms[n*terms]]. All values (int32 lengths, step counts < 2^53) are
// exact in a double.
std::vector<double> pack(const Evaluations& e) {
  const std::size_t n = e.size();
  std::vector<double> buffer = {double(n), double(e.descriptor_dim), double(e.term_names.size()),
                                double(e.env_steps)};
  buffer.insert(buffer.end(), e.fitness.begin(), e.fitness.end());
  for (std::int32_t l : e.length) buffer.push_back(l);
  buffer.insert(buffer.end(), e.descriptors.begin(), e.descriptors.end());
  buffer.insert(buffer.end(), e.terms.begin(), e.terms.end());
  return buffer;
}

// Scores one slice of the broadcast batch: the genes of `header.batch` teams arrive by
// Scatterv; the packed results leave by Gatherv. Runs on every rank, rank 0 included.
void evaluate_slice(Evaluator& local, const Header& header, const std::vector<std::size_t>& sizes,
                    const Gene* all_genes, std::vector<double>* gathered,
                    std::vector<int>* gathered_offsets, std::vector<std::string>* term_names) {
  const int size = world_size(), rank = world_rank();
  TeamLayout layout(sizes);
  const std::size_t per_team = layout.total();
  const auto [begin, end] = mpi_slice(header.batch, rank, size);
  TeamBatch slice(layout, end - begin);

  std::vector<int> counts, offsets;
  if (rank == 0) {
    for (int r = 0; r < size; ++r) {
      const auto [b, e] = mpi_slice(header.batch, r, size);
      counts.push_back(checked_count((e - b) * per_team, "team genes"));
      offsets.push_back(checked_count(b * per_team, "team genes"));
    }
  }
  MPI_Scatterv(all_genes, counts.data(), offsets.data(), MPI_FLOAT, slice.data().data(),
               checked_count(slice.data().size(), "team genes"), MPI_FLOAT, 0, MPI_COMM_WORLD);

  Evaluations result;
  local.evaluate(slice, EvaluationKey{header.seed, header.iteration, header.first_index + begin},
                 &result);
  const std::vector<double> buffer = pack(result);
  int count = checked_count(buffer.size(), "results");
  std::vector<int> recv_counts(rank == 0 ? size : 0);
  MPI_Gather(&count, 1, MPI_INT, recv_counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> recv_offsets;
  std::size_t total = 0;
  if (rank == 0) {
    for (int c : recv_counts) {
      recv_offsets.push_back(checked_count(total, "results"));
      total += c;
    }
    gathered->assign(total, 0.0);
  }
  MPI_Gatherv(buffer.data(), count, MPI_DOUBLE, rank == 0 ? gathered->data() : nullptr,
              recv_counts.data(), recv_offsets.data(), MPI_DOUBLE, 0, MPI_COMM_WORLD);
  if (rank == 0) {
    *gathered_offsets = std::move(recv_offsets);
    *term_names = std::move(result.term_names);
  }
}

void broadcast_header(Header* header) {
  MPI_Bcast(header, kHeaderWords, MPI_UINT64_T, 0, MPI_COMM_WORLD);
}

}  // namespace

std::pair<std::size_t, std::size_t> mpi_slice(std::size_t count, int rank, int size) {
  const auto bound = [&](int r) {
    return static_cast<std::size_t>(static_cast<unsigned __int128>(count) * r / size);
  };
  return {bound(rank), bound(rank + 1)};
}

MpiEvaluator::MpiEvaluator(Evaluator& local) : local_(local), size_(world_size()) {
  if (world_rank() != 0) throw std::logic_error("MpiEvaluator belongs on rank 0");
}

MpiEvaluator::~MpiEvaluator() { stop(); }

void MpiEvaluator::stop() {
  if (stopped_ || size_ == 1 || !mpi_running()) return;
  stopped_ = true;
  Header header;
  header.command = kStop;
  broadcast_header(&header);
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
    broadcast_header(&header);
    std::vector<std::uint64_t> sizes(teams.layout().agent_sizes().begin(),
                                     teams.layout().agent_sizes().end());
    MPI_Bcast(sizes.data(), checked_count(sizes.size(), "layout"), MPI_UINT64_T, 0, MPI_COMM_WORLD);

    std::vector<double> gathered;
    std::vector<int> offsets;
    Evaluations merged;
    evaluate_slice(local_, header, teams.layout().agent_sizes(), teams.data().data(), &gathered,
                   &offsets, &merged.term_names);

    // Unpack rank by rank; rank 0's shapes (its slice may be empty) are everyone's.
    const std::size_t dim = static_cast<std::size_t>(gathered[1]);
    const std::size_t num_terms = static_cast<std::size_t>(gathered[2]);
    merged.resize(teams.size(), dim);
    std::size_t b = 0;
    for (int r = 0; r < size_; ++r) {
      const double* p = gathered.data() + offsets[r];
      const std::size_t n = static_cast<std::size_t>(p[0]);
      if (static_cast<std::size_t>(p[1]) != dim || static_cast<std::size_t>(p[2]) != num_terms ||
          merged.term_names.size() != num_terms) {
        throw std::runtime_error("rank " + std::to_string(r) +
                                 " returned results of another shape (a different task?)");
      }
      merged.env_steps += static_cast<std::uint64_t>(p[3]);
      p += 4;
      for (std::size_t i = 0; i < n; ++i) merged.fitness[b + i] = p[i];
      p += n;
      for (std::size_t i = 0; i < n; ++i) merged.length[b + i] = static_cast<std::int32_t>(p[i]);
      p += n;
      std::copy(p, p + n * dim, merged.descriptors.begin() + b * dim);
      p += n * dim;
      std::copy(p, p + n * num_terms, merged.terms.begin() + b * num_terms);
      b += n;
    }
    if (b != teams.size()) throw std::runtime_error("ranks returned the wrong number of teams");
    *out = std::move(merged);
  } catch (const std::exception& e) {
    mpi_abort_job(e.what());
  }
}

void mpi_worker_loop(Evaluator& local) {
  if (!mpi_running() || world_size() == 1) return;
  try {
    for (;;) {
      Header header;
      broadcast_header(&header);
      if (header.command == kStop) return;
      if (header.command != kEvaluate) {
        throw std::runtime_error("unknown command " + std::to_string(header.command));
      }
      std::vector<std::uint64_t> sizes(header.num_agents);
      MPI_Bcast(sizes.data(), checked_count(sizes.size(), "layout"), MPI_UINT64_T, 0,
                MPI_COMM_WORLD);
      std::vector<double> unused_results;
      std::vector<int> unused_offsets;
      std::vector<std::string> unused_names;
      evaluate_slice(local, header, std::vector<std::size_t>(sizes.begin(), sizes.end()), nullptr,
                     &unused_results, &unused_offsets, &unused_names);
    }
  } catch (const std::exception& e) {
    mpi_abort_job(e.what());
  }
}

}  // namespace mixme
