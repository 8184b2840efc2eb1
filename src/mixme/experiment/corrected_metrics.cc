#include "mixme/experiment/corrected_metrics.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "mixme/archive/archive.h"
#include "mixme/archive/archive_factory.h"
#include "mixme/core/error.h"
#include "mixme/experiment/experiment.h"

namespace mixme {

ArchiveStats reinserted_stats(std::unique_ptr<Tessellation> cells, const TeamBatch& teams,
                              const std::vector<EliteEvaluation>& evals, double qd_offset) {
  const std::size_t dim = cells->dim();
  Archive corrected(std::move(cells), teams.layout());
  Evaluations scored;
  scored.resize(evals.size(), dim);
  for (std::size_t t = 0; t < evals.size(); ++t) {
    // sample_stats counts a diverged episode as -inf: such a median is not finite and the
    // archive discards it.
    scored.fitness[t] = evals[t].fitness.median;
    for (std::size_t k = 0; k < dim; ++k) scored.descriptor(t)[k] = evals[t].mean_descriptor[k];
  }
  std::vector<AddOutcome> outcomes;
  corrected.add(teams, scored, &outcomes);
  return corrected.stats(qd_offset);
}

CorrectedMetrics corrected_metrics(const StoredRun& run, int episodes, std::uint64_t seed,
                                   double max_step_share) {
  if (episodes < 1) {
    throw InputError("corrected metrics: episodes must be >= 1, got " + std::to_string(episodes));
  }
  const Checkpoint& ckpt = run.checkpoint;
  const std::vector<CellIndex> cells = stored_elites(ckpt);
  if (cells.empty()) throw InputError("run " + run.dir + " has no elites to re-evaluate");
  const std::size_t dim = ckpt.descriptor_dim;
  const TeamBatch teams = stored_teams(ckpt, cells);

  CorrectedMetrics m;
  m.episodes = episodes;
  m.seed = seed;
  m.archived_elites = cells.size();
  m.qd_offset = ckpt.qd_offset;

  const ArchiveConfig config = archive_config(run.config);
  Archive stored(tessellation_from_centroids(config, dim, ckpt.centroids), teams.layout());
  for (std::size_t t = 0; t < cells.size(); ++t) {
    stored.set_cell(cells[t], ckpt.fitness[cells[t]], ckpt.descriptors.data() + cells[t] * dim,
                    teams.team(t));
  }
  m.archived = stored.stats(m.qd_offset);

  m.max_episodes = episodes;
  std::vector<EliteEvaluation> evals = evaluate_elites(run, cells, 1, seed);
  for (const EliteEvaluation& e : evals) m.env_steps += e.env_steps;
  int k = episodes;
  if (max_step_share > 0.0 && m.env_steps > 0) {
    const double affordable =
        std::floor(max_step_share * static_cast<double>(ckpt.counters.env_steps) /
                   static_cast<double>(m.env_steps));
    k = static_cast<int>(std::clamp(affordable, 1.0, static_cast<double>(episodes)));
  }
  m.episodes = k;
  if (k > 1) {
    // Episodes 1 .. k-1 added to episode 0: the same streams as one pass of k episodes.
    const std::vector<EliteEvaluation> more = evaluate_elites(run, cells, k - 1, seed, {}, 1);
    for (std::size_t t = 0; t < cells.size(); ++t) {
      EliteEvaluation& e = evals[t];
      e.episode_fitness.insert(e.episode_fitness.end(), more[t].episode_fitness.begin(),
                               more[t].episode_fitness.end());
      e.fitness = sample_stats(e.episode_fitness);
      for (std::size_t d = 0; d < dim; ++d) {
        e.mean_descriptor[d] = (e.mean_descriptor[d] + more[t].mean_descriptor[d] * (k - 1)) / k;
      }
      m.env_steps += more[t].env_steps;
    }
  }
  m.corrected = reinserted_stats(tessellation_from_centroids(config, dim, ckpt.centroids), teams,
                                 evals, m.qd_offset);
  for (const EliteEvaluation& e : evals) {
    if (!std::isfinite(e.fitness.median)) ++m.diverged_elites;
  }
  return m;
}

std::string corrected_metrics_json(const CorrectedMetrics& m) {
  nlohmann::ordered_json j;
  j["episodes"] = m.episodes;
  j["max_episodes"] = m.max_episodes;
  j["seed"] = m.seed;
  for_each_archive_stat(m.corrected, [&j](const char* name, auto value) { j[name] = value; });
  j["archived_elites"] = m.archived_elites;
  j["diverged_elites"] = m.diverged_elites;
  j["qd_offset"] = m.qd_offset;
  j["env_steps"] = m.env_steps;
  return j.dump(2) + "\n";
}

}  // namespace mixme
