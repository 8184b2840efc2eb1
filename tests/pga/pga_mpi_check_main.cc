// Run by mpirun (tests/pga/extra.cmake: 2 and 3 ranks). A PGA-ME run over every rank of the
// job (train_on_ranks, as `mixme train` under mpirun) must equal, bit for bit, the run one
// process makes with another thread count: metrics.csv without its wall time and the final
// checkpoint (archive, counters and the gradient state: replay buffer, critic, actor,
// optimisers). So must a run stopped half-way and resumed over the ranks. Rank 0 makes the
// one-process run itself, in its own temporary folder, before the ranks' runs.
// Usage: mixme_pga_mpi_check --method pga-mixme|pga-naive|pga-single [--env simple_spread]
// (simple_spread: the same run on the particle world, 4 agents, 25-step episodes).
#include <mpi.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "../support/run_fixtures.h"
#include "../support/unique_temp_dir.h"
#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/mpi_training.h"
#include "mixme/experiment/reevaluate.h"
#include "mixme/experiment/train.h"
#include "mixme/rollout/mpi_session.h"
#include "pga_run_config.h"

namespace {

using namespace mixme;
namespace fs = std::filesystem;
using test_support::metrics_without_time;
using test_support::pga_config;

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// Everything but the wall time and the config's threads: metrics, iteration, counters, the
// archive bit for bit (NaNs of empty cells included) and the gradient state.
bool same_run(const fs::path& a, const fs::path& b, const std::string& what) {
  const Checkpoint ca = read_checkpoint((a / "checkpoint.h5").string());
  const Checkpoint cb = read_checkpoint((b / "checkpoint.h5").string());
  const std::string metrics = metrics_without_time(a / "metrics.csv");
  const bool ok = !metrics.empty() && metrics == metrics_without_time(b / "metrics.csv") &&
                  ca.metrics_rows.size() == cb.metrics_rows.size() &&
                  ca.iteration == cb.iteration &&
                  ca.counters.evaluations == cb.counters.evaluations &&
                  ca.counters.env_steps == cb.counters.env_steps && ca.filled == cb.filled &&
                  ca.fill_order == cb.fill_order && ca.agents == cb.agents &&
                  same_bits(ca.fitness, cb.fitness) && same_bits(ca.descriptors, cb.descriptors) &&
                  !ca.gradient_state.empty() && ca.gradient_state == cb.gradient_state;
  std::printf("%-44s iteration %llu, %zu cells, %zu gradient-state bytes: %s\n", what.c_str(),
              static_cast<unsigned long long>(cb.iteration), cb.fill_order.size(),
              cb.gradient_state.size(), ok ? "identical" : "DIFFERENT");
  return ok;
}

// Rank 0's folder, known to every rank (the workers read a resumed run's config from it).
std::string broadcast_path(const std::string& path) {
  std::vector<char> text(path.begin(), path.end());
  int n = static_cast<int>(text.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
  text.resize(static_cast<std::size_t>(n));
  MPI_Bcast(text.data(), n, MPI_CHAR, 0, MPI_COMM_WORLD);
  return std::string(text.begin(), text.end());
}

// pga_config's run, on Hopper or on simple_spread.
ExperimentConfig check_config(const std::string& env, const std::string& method,
                              std::uint64_t iterations, std::uint64_t threads) {
  ExperimentConfig cfg = pga_config(method, iterations, threads);
  if (env == "simple_spread") {
    cfg.env = env;
    cfg.agents = 4;
    cfg.episode_length = 25;
    validate_config(&cfg);
  }
  return cfg;
}

}  // namespace

int main(int argc, char** argv) {
  MpiSession session(&argc, &argv);  // the train_on_ranks calls share it
  std::string method = "pga-mixme", env = "hopper";
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--method") method = argv[i + 1];
    if (std::string(argv[i]) == "--env") env = argv[i + 1];
  }
  try {
    const bool leader = session.rank() == 0;
    std::unique_ptr<test_support::UniqueTempDir> scratch;
    if (leader) scratch = std::make_unique<test_support::UniqueTempDir>("pga_mpi");
    const fs::path root = broadcast_path(leader ? scratch->str() : "");
    TrainOptions options;
    options.quiet = true;
    const fs::path one = root / "one", ranks = root / "ranks", parts = root / "parts";
    if (leader) {
      std::printf("%s on %s over %d ranks\n", method.c_str(), env.c_str(), session.size());
      train_new_run(check_config(env, method, 4, 3), one.string(), options);  // 3 threads
    }
    // 2 threads a rank: chunks of 2 teams; 1 for the stopped run: chunks of 1.
    const ExperimentConfig cfg = check_config(env, method, 4, 2);
    const ExperimentConfig half = check_config(env, method, 2, 1);
    train_on_ranks([&](const TrainOptions& o) { return train_new_run(cfg, ranks.string(), o); },
                   [&] { return cfg; },  // NOLINT(performance-no-automatic-move): a copy
                   options);
    train_on_ranks([&](const TrainOptions& o) { return train_new_run(half, parts.string(), o); },
                   [&] { return half; },  // NOLINT(performance-no-automatic-move): a copy
                   options);
    train_on_ranks(
        [&](const TrainOptions& o) { return resume_run(parts.string(), {"iterations=4"}, o); },
        [&] { return load_run(parts.string()).config; }, options);
    if (!leader) return 0;
    bool ok = session.size() >= 2;
    ok &= same_run(one, ranks, method + ": " + std::to_string(session.size()) + " ranks");
    ok &= same_run(one, parts, method + ": stopped at 2, resumed over ranks");
    std::printf("%s\n", ok ? "PGA MPI CHECK PASSED" : "PGA MPI CHECK FAILED");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    mpi_abort_job(e.what());
  }
}
