#include "mixme/experiment/reevaluate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "mixme/core/error.h"
#include "mixme/core/number_text.h"
#include "mixme/core/text_file.h"
#include "mixme/experiment/experiment.h"
#include "mixme/experiment/external_task.h"
#include "mixme/experiment/run_folder.h"
#include "mixme/experiment/run_identity.h"
#include "mixme/particles/particle_task.h"
#include "mixme/rollout/robot_task.h"

namespace mixme {
namespace {

std::string num(double v) { return shortest_text(v); }

}  // namespace

StoredRun load_run(const std::string& dir) {
  RunFolder folder = RunFolder::open_existing(dir);
  StoredRun run;
  run.dir = dir;
  run.checkpoint = read_checkpoint(folder.checkpoint_path());
  check_checkpoint_identity(folder, run.checkpoint);
  refuse_external_run(run.checkpoint, dir, "the engine (eval, generalise, correct, render)");
  run.config = config_from_yaml(run.checkpoint.config_yaml, "checkpoint config of " + dir);
  // The checkpoint's config is the truth; a config.yaml edited since is refused, so no reader
  // (eval, render, Python's load_run) mixes one config with another's archive. The keys a
  // resume may change are left out (config.yaml is rewritten before the next checkpoint).
  std::error_code ec;
  if (std::filesystem::is_regular_file(folder.config_path(), ec)) {
    ExperimentConfig on_disk;
    try {
      on_disk = config_from_yaml(read_text_file(folder.config_path(), folder.config_path()),
                                 folder.config_path());
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) + " (run folder " + dir +
                       ": restore config.yaml from the checkpoint's config)");
    }
    ExperimentConfig stored = run.config;
    for (ExperimentConfig* c : {&on_disk, &stored}) {
      c->iterations = 0;
      c->checkpoint_every = 0;
      c->checkpoint_seconds = 0;
    }
    if (const auto diff = first_line_difference(config_to_yaml(stored), config_to_yaml(on_disk))) {
      throw InputError("run folder " + dir +
                       ": config.yaml no longer matches the config its checkpoint was trained "
                       "with (checkpoint '" +
                       diff->a + "', config.yaml '" + diff->b +
                       "'); the checkpoint is the truth: restore config.yaml, or start a new "
                       "run from the edited file with --config");
    }
  }
  return run;
}

std::vector<CellIndex> stored_elites(const Checkpoint& ckpt) {
  std::vector<CellIndex> cells;
  for (std::size_t c = 0; c < ckpt.num_cells; ++c) {
    if (ckpt.filled[c]) cells.push_back(static_cast<CellIndex>(c));
  }
  return cells;
}

CellIndex best_stored_elite(const Checkpoint& ckpt) {
  CellIndex best = -1;
  for (CellIndex c : stored_elites(ckpt)) {
    if (best < 0 || ckpt.fitness[c] > ckpt.fitness[best]) best = c;
  }
  return best;
}

std::vector<CellIndex> top_stored_elites(const Checkpoint& ckpt, std::size_t max_elites) {
  std::vector<CellIndex> cells = stored_elites(ckpt);
  if (max_elites == 0 || max_elites >= cells.size()) return cells;
  std::stable_sort(cells.begin(), cells.end(),
                   [&](CellIndex a, CellIndex b) { return ckpt.fitness[a] > ckpt.fitness[b]; });
  cells.resize(max_elites);
  std::sort(cells.begin(), cells.end());
  return cells;
}

TeamBatch stored_teams(const Checkpoint& ckpt, const std::vector<CellIndex>& cells) {
  TeamLayout layout(ckpt.agent_sizes);
  TeamBatch teams(layout, cells.size());
  for (std::size_t b = 0; b < cells.size(); ++b) {
    const CellIndex c = cells[b];
    if (c < 0 || static_cast<std::size_t>(c) >= ckpt.num_cells || !ckpt.filled[c]) {
      throw InputError("cell " + std::to_string(c) + " holds no elite (the archive has " +
                       std::to_string(ckpt.num_cells) + " cells, " +
                       std::to_string(stored_elites(ckpt).size()) + " filled)");
    }
    for (std::size_t i = 0; i < layout.num_agents(); ++i) {
      const std::size_t n = layout.agent_size(i);
      std::copy(ckpt.agents[i].begin() + c * n, ckpt.agents[i].begin() + (c + 1) * n,
                teams.agent(b, i));
    }
  }
  return teams;
}

SampleStats sample_stats(std::vector<double> values) {
  SampleStats s;
  if (values.empty()) return s;
  for (double& v : values) {
    if (std::isnan(v)) v = -std::numeric_limits<double>::infinity();
  }
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  s.min = values.front();
  s.max = values.back();
  s.median = n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(n);
  double sq = 0;
  for (double v : values) sq += (v - s.mean) * (v - s.mean);
  s.std = std::isfinite(s.mean) ? std::sqrt(sq / static_cast<double>(n)) : 0.0;
  return s;
}

std::vector<EliteEvaluation> evaluate_elites(const StoredRun& run,
                                             const std::vector<CellIndex>& cells, int episodes,
                                             std::uint64_t seed, const Perturbation& perturbation,
                                             std::uint64_t first_episode,
                                             const std::atomic<bool>* cancel) {
  if (episodes < 1) throw InputError("--episodes must be at least 1");
  const Checkpoint& ckpt = run.checkpoint;
  const TeamBatch teams = stored_teams(ckpt, cells);
  const std::size_t dim = ckpt.descriptor_dim;
  std::vector<EliteEvaluation> out(cells.size());
  for (std::size_t t = 0; t < cells.size(); ++t) {
    out[t].cell = cells[t];
    out[t].archived_fitness = ckpt.fitness[cells[t]];
    out[t].archived_descriptor.assign(ckpt.descriptors.begin() + cells[t] * dim,
                                      ckpt.descriptors.begin() + (cells[t] + 1) * dim);
    out[t].episodes = static_cast<std::size_t>(episodes);
  }
  if (cells.empty()) return out;

  std::unique_ptr<Task> task = make_task(run.config, perturbation);
  if (!(task->spec().layout == teams.layout())) {
    throw InputError("run " + run.dir + ": the stored teams do not fit " + run.config.target() +
                     " as this build defines it (agent parameter counts differ)");
  }
  auto* robot = dynamic_cast<RobotTask*>(task.get());
  auto* particles = dynamic_cast<ParticleTask*>(task.get());  // episodic too
  if (robot || particles) {
    const std::vector<std::uint64_t> ids(cells.begin(), cells.end());
    if (robot) robot->rollout().set_cancel_flag(cancel);  // particle episodes are short
    const EpisodeResults r =
        robot ? robot->evaluate_episodes(teams, ids, seed, episodes, first_episode)
              : particles->evaluate_episodes(teams, ids, seed, episodes, first_episode);
    for (std::size_t t = 0; t < cells.size(); ++t) {
      std::vector<double> f(episodes);
      out[t].mean_descriptor.assign(dim, 0.0);
      for (int e = 0; e < episodes; ++e) {
        f[e] = r.episode_fitness(t, e);
        if (!std::isfinite(f[e])) ++out[t].diverged;
        out[t].env_steps += static_cast<std::uint64_t>(r.length[t * episodes + e]);
        const double* d = r.episode_descriptor(t, e);
        for (std::size_t k = 0; k < dim; ++k) out[t].mean_descriptor[k] += d[k] / episodes;
      }
      out[t].fitness = sample_stats(f);
      out[t].episode_fitness = std::move(f);
    }
  } else {
    Evaluations evals;
    task->evaluator().evaluate(teams, EvaluationKey{seed, 0, 0}, &evals);
    for (std::size_t t = 0; t < cells.size(); ++t) {
      out[t].episode_fitness.assign(episodes, evals.fitness[t]);
      out[t].fitness = sample_stats(out[t].episode_fitness);
      out[t].diverged = std::isfinite(evals.fitness[t]) ? 0 : episodes;
      out[t].mean_descriptor.assign(evals.descriptor(t), evals.descriptor(t) + dim);
    }
  }
  return out;
}

std::vector<CellIndex> spread_stored_elites(const Checkpoint& ckpt, std::size_t max_elites) {
  std::vector<CellIndex> filled = stored_elites(ckpt);  // not const: returned by move
  if (max_elites == 0 || max_elites >= filled.size()) return filled;
  const std::size_t dim = ckpt.descriptor_dim;
  auto distance2 = [&](CellIndex a, CellIndex b) {
    double d2 = 0.0;
    for (std::size_t k = 0; k < dim; ++k) {
      const double d = ckpt.descriptors[a * dim + k] - ckpt.descriptors[b * dim + k];
      d2 += d * d;
    }
    return d2;
  };
  std::vector<double> nearest(filled.size(), std::numeric_limits<double>::infinity());
  std::vector<char> chosen(filled.size(), 0);
  std::vector<CellIndex> out;
  CellIndex next = best_stored_elite(ckpt);
  while (out.size() < max_elites) {
    out.push_back(next);
    std::size_t pick = filled.size();
    for (std::size_t i = 0; i < filled.size(); ++i) {
      if (filled[i] == next) chosen[i] = 1;
      if (chosen[i]) continue;
      nearest[i] = std::min(nearest[i], distance2(filled[i], next));
      if (pick == filled.size() || nearest[i] > nearest[pick]) pick = i;  // ties: lower cell
    }
    if (pick == filled.size()) break;
    next = filled[pick];
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> perturbation_names() { return {"gravity", "leg"}; }

std::vector<double> default_multipliers(const std::string& perturbation) {
  std::vector<double> m;
  if (perturbation == "gravity") {
    for (int i = 0; i < 10; ++i) m.push_back(0.25 + 0.5 * i);
  } else if (perturbation == "leg") {
    for (int i = 0; i < 10; ++i) m.push_back(0.5 * i);
  } else {
    fail_unknown("perturbation", perturbation, perturbation_names());
  }
  return m;
}

Perturbation make_perturbation(const std::string& perturbation, double multiplier) {
  if (!std::isfinite(multiplier) || multiplier < 0) {
    throw InputError("--multipliers: " + num(multiplier) + " is not a finite value >= 0");
  }
  Perturbation p;
  if (perturbation == "gravity") {
    p.gravity = multiplier;
  } else if (perturbation == "leg") {
    p.leg_strength = multiplier;
  } else {
    fail_unknown("perturbation", perturbation, perturbation_names());
  }
  return p;
}

std::vector<GeneralisationRow> generalise(
    const StoredRun& run, const std::string& perturbation, const std::vector<double>& multipliers,
    int episodes, std::uint64_t seed, const std::function<void(const GeneralisationRow&)>& on_row,
    std::size_t max_elites, bool spread) {
  if (!run.config.is_robot()) {
    throw InputError("generalise needs a robot run; " + run.dir + " trained " +
                     run.config.target());
  }
  if (multipliers.empty()) throw InputError("--multipliers is empty");
  for (double m : multipliers) make_perturbation(perturbation, m);  // validate all first
  const std::vector<CellIndex> cells = spread ? spread_stored_elites(run.checkpoint, max_elites)
                                              : top_stored_elites(run.checkpoint, max_elites);
  if (cells.empty()) throw InputError("run " + run.dir + " has no elites to generalise");
  std::vector<GeneralisationRow> rows;
  for (double m : multipliers) {
    const auto evals =
        evaluate_elites(run, cells, episodes, seed, make_perturbation(perturbation, m));
    GeneralisationRow row;
    row.multiplier = m;
    row.num_elites = evals.size();
    row.episodes = static_cast<std::size_t>(episodes);
    std::vector<double> medians;
    for (const auto& e : evals) {
      medians.push_back(e.fitness.median);
      row.diverged += e.diverged;
      if (row.best_cell < 0 || e.fitness.median > row.max_median_fitness) {
        row.best_cell = e.cell;
        row.max_median_fitness = e.fitness.median;
        row.best_archived_fitness = e.archived_fitness;
      }
    }
    const SampleStats s = sample_stats(medians);
    row.mean_median = s.mean;
    row.median_median = s.median;
    rows.push_back(row);
    if (on_row) on_row(row);
  }
  return rows;
}

std::string generalisation_csv(const std::string& perturbation,
                               const std::vector<GeneralisationRow>& rows) {
  std::string csv =
      "perturbation,multiplier,max_median_fitness,best_cell,best_archived_fitness,mean_median,"
      "median_median,num_elites,episodes,diverged\n";
  for (const auto& r : rows) {
    csv += perturbation + "," + num(r.multiplier) + "," + num(r.max_median_fitness) + "," +
           std::to_string(r.best_cell) + "," + num(r.best_archived_fitness) + "," +
           num(r.mean_median) + "," + num(r.median_median) + "," + std::to_string(r.num_elites) +
           "," + std::to_string(r.episodes) + "," + std::to_string(r.diverged) + "\n";
  }
  return csv;
}

std::string descriptor_text(const std::vector<double>& values) {
  std::string s = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%s%.3f", i ? " " : "", values[i]);
    s += buf;
  }
  return s + "]";
}

std::string elite_evaluations_csv(const std::vector<EliteEvaluation>& results) {
  std::string csv =
      "cell,archived_fitness,mean,std,median,min,max,episodes,diverged,archived_descriptor,"
      "mean_descriptor\n";
  for (const auto& r : results) {
    char row[512];
    std::snprintf(row, sizeof(row), "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%zu,%zu,",
                  static_cast<long long>(r.cell), r.archived_fitness, r.fitness.mean, r.fitness.std,
                  r.fitness.median, r.fitness.min, r.fitness.max, r.episodes, r.diverged);
    csv += row + descriptor_text(r.archived_descriptor) + "," + descriptor_text(r.mean_descriptor) +
           "\n";
  }
  return csv;
}

}  // namespace mixme
