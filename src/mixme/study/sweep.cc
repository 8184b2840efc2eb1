#include "mixme/study/sweep.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "mixme/core/error.h"
#include "mixme/core/number_text.h"
#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/experiment.h"
#include "mixme/experiment/memory_budget.h"
#include "mixme/experiment/run_folder.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;

std::string num(double v) { return shortest_text(v); }

bool is_list_key(const std::string& key) {
  return key == "policy.hidden" || key == "archive.grid_shape" || key == "archive.low" ||
         key == "archive.high";
}

// First line where the stored and the requested YAML differ, for the error message.
std::string first_difference(const std::string& stored, const std::string& requested) {
  const std::optional<LineDifference> d = first_line_difference(stored, requested);
  return d ? "stored '" + d->a + "', requested '" + d->b + "'" : "";
}

}  // namespace

SweepAxis parse_sweep_axis(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
    throw InputError("--grid '" + text + "': expected key=value1,value2,...");
  }
  SweepAxis axis;
  axis.key = text.substr(0, eq);
  config_key_help(axis.key);  // throws for an unknown key, listing the valid ones
  if (axis.key == "seed") throw InputError("--grid seed: use --seeds for seeds");
  std::stringstream ss(text.substr(eq + 1));
  std::string value;
  while (std::getline(ss, value, ',')) {
    if (value.empty()) throw InputError("--grid '" + text + "' has an empty value");
    axis.values.push_back(value);
  }
  // Each value must parse on its own.
  for (const auto& v : axis.values) {
    ExperimentConfig probe;
    std::string set_value = v;
    if (is_list_key(axis.key)) std::replace(set_value.begin(), set_value.end(), 'x', ',');
    apply_config_override(axis.key + "=" + set_value, &probe);
  }
  return axis;
}

std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::uint64_t s = 0;
    auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), s);
    if (item.empty() || ec != std::errc() || ptr != item.data() + item.size()) {
      throw InputError("--seeds '" + text +
                       "': expected a count (3 = seeds 1,2,3) or a list "
                       "(4,7,9) of non-negative integers");
    }
    seeds.push_back(s);
  }
  if (seeds.empty()) throw InputError("--seeds is empty");
  if (seeds.size() > kMaxSeeds) {
    throw InputError("--seeds lists " + std::to_string(seeds.size()) + " seeds: at most " +
                     std::to_string(kMaxSeeds));
  }
  if (seeds.size() == 1 && text.find(',') == std::string::npos) {
    const std::uint64_t n = seeds[0];
    if (n == 0) throw InputError("--seeds 0: give a count >= 1 or a list of seeds");
    if (n > kMaxSeeds) {
      throw InputError("--seeds " + std::to_string(n) + ": at most " + std::to_string(kMaxSeeds) +
                       " seeds (one run folder each)");
    }
    seeds.clear();
    for (std::uint64_t s = 1; s <= n; ++s) seeds.push_back(s);
  }
  std::set<std::uint64_t> seen;
  for (std::uint64_t s : seeds) {
    if (!seen.insert(s).second) {
      throw InputError("--seeds lists seed " + std::to_string(s) + " twice");
    }
  }
  return seeds;
}

std::vector<SweepPoint> sweep_points(const std::vector<SweepAxis>& axes) {
  std::vector<SweepPoint> points(1);
  for (const auto& axis : axes) {
    std::vector<SweepPoint> next;
    for (const auto& p : points) {
      for (const auto& v : axis.values) {
        SweepPoint q = p;
        std::string set_value = v;
        if (is_list_key(axis.key)) std::replace(set_value.begin(), set_value.end(), 'x', ',');
        q.assignments.push_back(axis.key + "=" + set_value);
        q.name += (q.name.empty() ? "" : "-") + axis.key + "_" + v;
        next.push_back(q);
      }
    }
    points = next;
  }
  if (axes.empty()) points[0].name = "base";
  return points;
}

RunSummary summarise_run(const std::string& dir) {
  RunFolder folder = RunFolder::open_existing(dir);
  const Checkpoint ckpt = read_checkpoint(folder.checkpoint_path());
  RunSummary s;
  s.dir = dir;
  s.seed = ckpt.seed;
  s.iteration = ckpt.iteration;
  double max_fitness = -INFINITY;
  for (std::size_t c = 0; c < ckpt.num_cells; ++c) {
    if (!ckpt.filled[c]) continue;
    ++s.stats.num_elites;
    s.stats.qd_score_raw += ckpt.fitness[c];
    s.stats.qd_score += ckpt.fitness[c] + ckpt.qd_offset;
    max_fitness = std::max(max_fitness, ckpt.fitness[c]);
  }
  s.stats.coverage = ckpt.num_cells ? static_cast<double>(s.stats.num_elites) / ckpt.num_cells : 0;
  if (s.stats.num_elites > 0) {
    s.stats.max_fitness = max_fitness;
    s.stats.mean_fitness = s.stats.qd_score_raw / static_cast<double>(s.stats.num_elites);
  }
  return s;
}

std::vector<RunSummary> run_seeds(const ExperimentConfig& cfg,
                                  const std::vector<std::uint64_t>& seeds,
                                  const std::string& out_dir, const TrainOptions& options,
                                  const std::function<void(const RunSummary&)>& on_run,
                                  TrainResult* interrupted) {
  std::vector<RunSummary> done;
  for (std::uint64_t seed : seeds) {
    ExperimentConfig run_cfg = cfg;
    run_cfg.seed = seed;
    const std::string dir = (fs::path(out_dir) / ("seed_" + std::to_string(seed))).string();
    TrainResult result;
    if (fs::exists(fs::path(dir) / "checkpoint.h5")) {
      const Checkpoint ckpt = read_checkpoint((fs::path(dir) / "checkpoint.h5").string());
      ExperimentConfig stored = config_from_yaml(ckpt.config_yaml, "checkpoint config of " + dir);
      ExperimentConfig requested = resolved_config(run_cfg);
      requested.iterations = stored.iterations;
      // How often it checkpoints is not part of the experiment (and older checkpoints lack
      // checkpoint_seconds): compare both as the stored run has them.
      requested.checkpoint_every = stored.checkpoint_every;
      requested.checkpoint_seconds = stored.checkpoint_seconds;
      const std::string diff = first_difference(config_to_yaml(stored), config_to_yaml(requested));
      if (!diff.empty()) {
        throw InputError("run folder '" + dir + "' holds a different experiment (" + diff +
                         "); choose another --out");
      }
      result = resume_run(dir, {"iterations=" + std::to_string(run_cfg.iterations)}, options);
    } else {
      result = train_new_run(run_cfg, dir, options);
    }
    if (result.status == RunStatus::kInterrupted) {
      if (interrupted) *interrupted = result;
      return done;
    }
    done.push_back(summarise_run(dir));
    if (on_run) on_run(done.back());
  }
  return done;
}

std::vector<SweepResult> run_sweep(const ExperimentConfig& base, const std::vector<SweepAxis>& axes,
                                   const std::vector<std::uint64_t>& seeds,
                                   const std::string& out_dir, const TrainOptions& options,
                                   const std::function<void(const RunSummary&)>& on_run,
                                   TrainResult* interrupted) {
  // Every point valid and fitting in memory before the first run starts.
  const std::vector<SweepPoint> points = sweep_points(axes);
  std::vector<ExperimentConfig> configs;
  for (const auto& p : points) {
    ExperimentConfig cfg = base;
    for (const auto& a : p.assignments) apply_config_override(a, &cfg);
    validate_config(&cfg);
    check_memory_budget(cfg);
    configs.push_back(cfg);
  }
  std::vector<SweepResult> results;
  for (std::size_t i = 0; i < points.size(); ++i) {
    SweepResult r;
    r.point = points[i];
    TrainResult stop;
    r.runs = run_seeds(configs[i], seeds, (fs::path(out_dir) / points[i].name).string(), options,
                       on_run, &stop);
    if (stop.status == RunStatus::kInterrupted) {
      if (interrupted) *interrupted = stop;
      return results;
    }
    const double n = static_cast<double>(r.runs.size());
    for (const auto& s : r.runs) {
      r.mean_qd_score += s.stats.qd_score / n;
      r.mean_coverage += s.stats.coverage / n;
      r.mean_max_fitness += s.stats.max_fitness / n;
    }
    double sq = 0;
    for (const auto& s : r.runs)
      sq += (s.stats.qd_score - r.mean_qd_score) * (s.stats.qd_score - r.mean_qd_score);
    r.std_qd_score = std::sqrt(sq / n);
    results.push_back(r);
  }
  std::stable_sort(results.begin(), results.end(), [](const SweepResult& a, const SweepResult& b) {
    return a.mean_qd_score > b.mean_qd_score;
  });
  return results;
}

std::string sweep_csv(const std::vector<SweepAxis>& axes, const std::vector<SweepResult>& results) {
  std::string csv = "rank";
  for (const auto& a : axes) csv += "," + a.key;
  csv += ",mean_qd_score,std_qd_score,mean_coverage,mean_max_fitness,seeds,folder\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const SweepResult& r = results[i];
    csv += std::to_string(i + 1);
    for (const auto& a : r.point.assignments) {
      std::string value = a.substr(a.find('=') + 1);
      std::replace(value.begin(), value.end(), ',', 'x');
      csv += "," + value;
    }
    csv += "," + num(r.mean_qd_score) + "," + num(r.std_qd_score) + "," + num(r.mean_coverage) +
           "," + num(r.mean_max_fitness) + "," + std::to_string(r.runs.size()) + "," +
           r.point.name + "\n";
  }
  return csv;
}

}  // namespace mixme
