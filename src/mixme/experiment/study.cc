#include "mixme/experiment/study.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mixme/core/error.h"
#include "mixme/experiment/build_info.h"
#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/corrected_metrics.h"
#include "mixme/experiment/experiment.h"
#include "mixme/experiment/progress.h"
#include "mixme/experiment/reevaluate.h"
#include "mixme/experiment/run_folder.h"
#include "mixme/experiment/run_lock.h"
#include "mixme/experiment/stop_signal.h"
#include "mixme/experiment/study_units.h"
#include "mixme/experiment/train.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + p.string() + "'");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// What a unit has cost so far, over every sitting (runs/<plan>/<unit>.cost.json).
struct UnitCost {
  double train_core = 0, train_wall = 0, generalise_core = 0, generalise_wall = 0;
  double correct_core = 0, correct_wall = 0;
};

UnitCost read_cost(const fs::path& path) {
  UnitCost c;
  std::error_code ec;
  if (!fs::exists(path, ec)) return c;
  try {
    const Json j = Json::parse(slurp(path));
    c.train_core = j.value("train_core_seconds", 0.0);
    c.train_wall = j.value("train_wall_seconds", 0.0);
    c.generalise_core = j.value("generalise_core_seconds", 0.0);
    c.generalise_wall = j.value("generalise_wall_seconds", 0.0);
    c.correct_core = j.value("correct_core_seconds", 0.0);
    c.correct_wall = j.value("correct_wall_seconds", 0.0);
  } catch (const std::exception&) {
    // A damaged cost file only loses the cost of earlier sittings.
  }
  return c;
}

void write_cost(const fs::path& path, const UnitCost& c) {
  Json j;
  j["train_core_seconds"] = c.train_core;
  j["train_wall_seconds"] = c.train_wall;
  j["generalise_core_seconds"] = c.generalise_core;
  j["generalise_wall_seconds"] = c.generalise_wall;
  j["correct_core_seconds"] = c.correct_core;
  j["correct_wall_seconds"] = c.correct_wall;
  write_file_atomically(path.string(), j.dump(2) + "\n");
}

// Splits one CSV line (no quoting in our files).
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  return out;
}

// The last row of a metrics.csv as column -> text.
std::map<std::string, std::string> last_metrics_row(const std::string& csv) {
  std::stringstream in(csv);
  std::string header, line, last;
  std::getline(in, header);
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  const auto names = split_csv(header);
  const auto values = split_csv(last);
  if (last.empty() || names.size() != values.size()) {
    throw std::runtime_error("metrics.csv has no complete row");
  }
  std::map<std::string, std::string> row;
  for (std::size_t i = 0; i < names.size(); ++i) row[names[i]] = values[i];
  return row;
}

// The lines of a config.yaml that matter for results: threads and the checkpoint policy
// (whose keys and defaults have changed between versions) are left out of the comparison
// of a run folder's config with the plan's.
std::string comparable(const std::string& yaml) {
  std::stringstream in(yaml);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.rfind("threads:", 0) == 0 || line.rfind("checkpoint_", 0) == 0) continue;
    out += line + "\n";
  }
  return out;
}

// The first line where the plan's and the run folder's YAML differ (for the mismatch message).
std::string first_difference(const std::string& planned, const std::string& stored) {
  const std::optional<LineDifference> d = first_line_difference(planned, stored);
  return d ? "plan: '" + d->a + "', run folder: '" + d->b + "'" : "";
}

}  // namespace

const char* unit_state_name(UnitState state) {
  switch (state) {
    case UnitState::kRecorded:
      return "recorded";
    case UnitState::kInProgress:
      return "in progress";
    case UnitState::kPending:
      return "pending";
  }
  return "?";
}

double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string thin_metrics_csv(const std::string& csv, std::size_t max_rows) {
  std::stringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    if (!line.empty()) rows.push_back(line);
  }
  std::string out = header + "\n";
  if (rows.empty()) return out;
  const std::size_t n = rows.size();
  const std::size_t keep = std::max<std::size_t>(2, max_rows);
  const std::size_t stride = n <= keep ? 1 : (n - 1 + keep - 2) / (keep - 1);
  for (std::size_t i = 0; i < n; ++i) {
    if (i % stride == 0 || i + 1 == n) out += rows[i] + "\n";
  }
  return out;
}

namespace {

fs::path results_root(const StudyPlan& plan, const StudyOptions& o) {
  return o.results_dir.empty() ? fs::path("results") / plan.name : fs::path(o.results_dir);
}
fs::path runs_root(const StudyPlan& plan, const StudyOptions& o) {
  return o.runs_dir.empty() ? fs::path("runs") / plan.name : fs::path(o.runs_dir);
}

bool is_recorded(const fs::path& unit_results) {
  std::error_code ec;
  return fs::is_regular_file(unit_results / "summary.json", ec);
}

// Moves a run folder that holds no checkpoint aside, so a fresh run can start (nothing in it
// can be resumed; it is kept, never deleted).
void move_aside(const fs::path& dir, const std::function<void(const std::string&)>& print) {
  std::string stamp = utc_now();
  for (char& c : stamp) {
    if (c == ':') c = '-';
  }
  const fs::path aside = dir.string() + ".incomplete-" + stamp;
  fs::rename(dir, aside);
  print("  " + dir.string() + " had no checkpoint; moved aside to " + aside.string());
}

// Removes <unit>.tmp-<pid> folders left by a recording process that died (kill -9 while it
// assembled the unit); a live process's folder is kept.
void remove_stale_tmp(const fs::path& unit_results) {
  std::error_code ec;
  const fs::path parent = unit_results.parent_path();
  if (!fs::is_directory(parent, ec)) return;
  const std::string prefix = unit_results.filename().string() + ".tmp-";
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid_text = name.substr(prefix.size());
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::strtol(pid_text.c_str(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      fs::remove_all(e.path(), ec);
    }
  }
}

void copy_into(const fs::path& from, const fs::path& to) {
  write_file_atomically(to.string(), slurp(from));
}

}  // namespace

StudyStatus study_status(const StudyPlan& plan, const StudyOptions& options) {
  StudyStatus s;
  s.units = filter_units(study_units(plan), options.only);
  const fs::path results = results_root(plan, options);
  const fs::path runs = runs_root(plan, options);
  for (const auto& u : s.units) {
    std::error_code ec;
    if (is_recorded(results / u.id())) {
      s.states.push_back(UnitState::kRecorded);
      ++s.recorded;
    } else if (fs::exists(runs / u.id(), ec)) {
      s.states.push_back(UnitState::kInProgress);
    } else {
      s.states.push_back(UnitState::kPending);
    }
  }
  return s;
}

StudyResult run_study(const StudyPlan& plan, const StudyOptions& options) {
  auto print = [&](const std::string& line) {
    if (options.print) options.print(line);
  };
  const std::vector<StudyUnit> units = filter_units(study_units(plan), options.only);
  const fs::path results = results_root(plan, options);
  const fs::path runs = runs_root(plan, options);
  fs::create_directories(results);
  fs::create_directories(runs);
  {  // A copy of the plan; side-by-side processes each write their own temporary file.
    const fs::path tmp = results / ("plan.yaml.tmp-" + std::to_string(getpid()));
    write_file_atomically(tmp.string(), slurp(plan.path));
    fs::rename(tmp, results / "plan.yaml");
  }
  write_study_units(plan, results.string());  // the report's list of the plan's units

  StudyResult out;
  out.units = units.size();
  // Wall seconds of recorded units, per robot, for the time estimate.
  std::map<std::string, std::vector<double>> unit_wall;
  std::vector<double> all_wall;
  for (const auto& u : units) {
    if (!is_recorded(results / u.id())) continue;
    ++out.recorded_total;
    try {
      const Json j = Json::parse(slurp(results / u.id() / "summary.json"));
      const double w =
          j["wall_seconds"].value("train", 0.0) + j["wall_seconds"].value("generalise", 0.0) +
          j["wall_seconds"].value("correct", 0.0);
      unit_wall[u.robot].push_back(w);
      all_wall.push_back(w);
    } catch (const std::exception&) {
    }
  }
  auto estimate_left = [&](std::size_t from) -> std::string {
    if (all_wall.empty()) return "unknown until a unit is recorded";
    double total = 0, all_mean = 0;
    for (double w : all_wall) all_mean += w / static_cast<double>(all_wall.size());
    for (std::size_t k = from; k < units.size(); ++k) {
      if (is_recorded(results / units[k].id())) continue;
      const auto it = unit_wall.find(units[k].robot);
      if (it == unit_wall.end()) {
        total += all_mean;
      } else {
        double m = 0;
        for (double w : it->second) m += w / static_cast<double>(it->second.size());
        total += m;
      }
    }
    return format_duration(total);
  };
  print("study " + plan.name + ": " + std::to_string(units.size()) + " units, " +
        std::to_string(out.recorded_total) + " recorded; results in " + results.string() +
        ", run folders in " + runs.string() + "; time left ~" + estimate_left(0));

  for (std::size_t k = 0; k < units.size(); ++k) {
    const StudyUnit& unit = units[k];
    const fs::path unit_results = results / unit.id();
    const fs::path unit_run = runs / unit.id();
    const fs::path cost_path = unit_run.string() + ".cost.json";
    if (is_recorded(unit_results)) continue;
    if (options.shards > 1 && static_cast<int>(k % options.shards) != options.shard) continue;
    if (options.max_units > 0 && out.recorded_now >= options.max_units) break;
    // Appended piece by piece: GCC 12's -Wrestrict misfires on "/" + std::string + ...
    std::string tag(1, '[');
    tag.append(std::to_string(out.recorded_total + 1)).push_back('/');
    tag.append(std::to_string(units.size())).append("] ").append(unit.id());
    ExperimentConfig cfg = unit.config;
    if (options.threads > 0) cfg.threads = options.threads;
    fs::create_directories(unit_run.parent_path());
    UnitCost cost = read_cost(cost_path);

    // Train (new run, or resume of an interrupted one). A unit whose run folder another
    // process holds (a second `mixme study run` of the plan) is left to it: its folder is never
    // moved or written while its lock is held.
    std::error_code ec;
    if (fs::exists(unit_run, ec)) {
      const std::string holder = run_lock_holder(unit_run.string());
      if (!holder.empty()) {
        print(tag + ": skipped: another process is running it (" + holder + ")");
        continue;
      }
    }
    const bool has_checkpoint = fs::exists(unit_run / "checkpoint.h5", ec);
    if (!has_checkpoint && fs::exists(unit_run, ec) && !fs::is_empty(unit_run, ec)) {
      try {
        const RunLock held = RunLock::acquire(unit_run.string());  // moved with the folder
        move_aside(unit_run, print);
      } catch (const InputError&) {
        print(tag + ": skipped: another process took its run folder");
        continue;
      }
    }
    TrainOptions train_options;
    train_options.quiet = options.quiet;
    if (options.evaluator_for) {
      train_options.evaluator_for = [&options, &unit](Task& task) {
        return options.evaluator_for(unit, task);
      };
    }
    const double core0 = process_cpu_seconds();
    const double wall0 = wall_seconds();
    const UnitCost cost0 = cost;
    train_options.on_iteration = [&](const IterationMetrics&) {
      cost.train_core = cost0.train_core + (process_cpu_seconds() - core0);
      cost.train_wall = cost0.train_wall + (wall_seconds() - wall0);
      write_cost(cost_path, cost);
    };
    TrainResult trained;
    if (has_checkpoint) {
      const Checkpoint ck = read_checkpoint((unit_run / "checkpoint.h5").string());
      const std::string planned = comparable(config_to_yaml(resolved_config(cfg)));
      ExperimentConfig stored_cfg = config_from_yaml(ck.config_yaml, "checkpoint config");
      stored_cfg.iterations = cfg.iterations;
      const std::string stored = comparable(config_to_yaml(stored_cfg));
      if (planned != stored) {
        throw InputError("run folder " + unit_run.string() +
                         " was trained with another config than the plan now gives unit " +
                         unit.id() + " (" + first_difference(planned, stored) +
                         "); move the folder away to rerun the unit, or restore the plan");
      }
      print(tag + ": resuming training at iteration " + std::to_string(ck.iteration) + " of " +
            std::to_string(cfg.iterations));
      std::vector<std::string> overrides = {"iterations=" + std::to_string(cfg.iterations)};
      trained = resume_run(unit_run.string(), overrides, train_options);
      if (ck.iteration >= cfg.iterations) trained.status = RunStatus::kFinished;
    } else {
      print(tag + ": training " + std::to_string(cfg.iterations) + " iterations x " +
            std::to_string(cfg.batch_size) + " offspring x " + std::to_string(cfg.episode_length) +
            " steps");
      trained = train_new_run(cfg, unit_run.string(), train_options);
    }
    if (trained.status == RunStatus::kInterrupted) {
      out.signal = trained.signal;
      print(tag + ": interrupted at iteration " + std::to_string(trained.iteration) +
            "; the next `mixme study run` resumes it");
      return out;
    }

    // Generalisation of the final archive, one CSV per perturbation in the run folder.
    if (plan.has_generalisation) {
      const StudyGeneralisation& g = plan.generalisation;
      for (const std::string& p : g.perturbations) {
        const fs::path csv = unit_run / ("generalise_" + p + ".csv");
        if (fs::exists(csv, ec)) continue;
        if (stop_signal() != 0) {
          out.signal = stop_signal();
          print(tag + ": stopped before generalising " + p);
          return out;
        }
        StoredRun run = load_run(unit_run.string());
        if (options.threads > 0) run.config.threads = options.threads;
        print(tag + ": generalising " + p + " (" + std::to_string(g.multipliers.at(p).size()) +
              " multipliers x " + (g.elites ? std::to_string(g.elites) : std::string("all")) +
              " elites x " + std::to_string(g.episodes) + " episodes)");
        const double gcore0 = process_cpu_seconds();
        const double gwall0 = wall_seconds();
        const auto rows =
            generalise(run, p, g.multipliers.at(p), g.episodes, run.checkpoint.seed, {}, g.elites,
                       g.spread);
        write_file_atomically(csv.string(), generalisation_csv(p, rows));
        cost.generalise_core += process_cpu_seconds() - gcore0;
        cost.generalise_wall += wall_seconds() - gwall0;
        write_cost(cost_path, cost);
      }
    }

    // Corrected metrics of the final archive (corrected.json in the run folder).
    if (plan.has_correction && !fs::exists(unit_run / "corrected.json", ec)) {
      if (stop_signal() != 0) {
        out.signal = stop_signal();
        print(tag + ": stopped before the corrected metrics");
        return out;
      }
      StoredRun run = load_run(unit_run.string());
      if (options.threads > 0) run.config.threads = options.threads;
      const int episodes = plan.correction.episodes_for(unit.robot);
      print(tag + ": corrected metrics (every elite x up to " + std::to_string(episodes) +
            " episodes)");
      const double ccore0 = process_cpu_seconds();
      const double cwall0 = wall_seconds();
      const CorrectedMetrics m =
          corrected_metrics(run, episodes, kCorrectionSeed, plan.correction.max_step_share);
      write_file_atomically((unit_run / "corrected.json").string(), corrected_metrics_json(m));
      cost.correct_core += process_cpu_seconds() - ccore0;
      cost.correct_wall += wall_seconds() - cwall0;
      write_cost(cost_path, cost);
    }

    // Record: build the unit folder beside its place, then rename it into place.
    const fs::path tmp = unit_results.string() + ".tmp-" + std::to_string(getpid());
    remove_stale_tmp(unit_results);
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    copy_into(unit_run / "config.yaml", tmp / "config.yaml");
    const std::string metrics = slurp(unit_run / "metrics.csv");
    write_file_atomically((tmp / "metrics.csv").string(), thin_metrics_csv(metrics, 200));
    if (plan.has_generalisation) {
      for (const std::string& p : plan.generalisation.perturbations) {
        copy_into(unit_run / ("generalise_" + p + ".csv"), tmp / ("generalise_" + p + ".csv"));
      }
    }
    const Checkpoint ck = read_checkpoint((unit_run / "checkpoint.h5").string());
    const auto last = last_metrics_row(metrics);
    auto num = [&](const std::string& col) { return std::stod(last.at(col)); };
    Json s;
    s["plan"] = plan.name;
    s["unit"] = unit.id();
    s["robot"] = unit.robot;
    s["method"] = unit.method;
    s["variant"] = unit.variant.empty() ? Json() : Json(unit.variant);
    s["seed"] = unit.seed;
    s["agents"] = ck.agent_sizes.size();
    s["hidden"] = cfg.policy_hidden;
    s["iterations"] = ck.iteration;
    s["batch_size"] = cfg.batch_size;
    s["episode_length"] = cfg.episode_length;
    s["cells"] = ck.num_cells;
    s["evaluations"] = ck.counters.evaluations;
    s["env_steps"] = ck.counters.env_steps;
    s["qd_score"] = num("qd_score");
    s["qd_score_raw"] = num("qd_score_raw");
    s["coverage"] = num("coverage");
    s["max_fitness"] = num("max_fitness");
    s["mean_fitness"] = num("mean_fitness");
    s["num_elites"] = static_cast<std::uint64_t>(num("num_elites"));
    s["reset_states"] = cfg.reset_states;
    s["qd_offset"] = ck.qd_offset;
    s["core_seconds"] = {{"train", cost.train_core}, {"generalise", cost.generalise_core}};
    s["wall_seconds"] = {{"train", cost.train_wall}, {"generalise", cost.generalise_wall}};
    if (plan.has_correction) {
      Json corrected = Json::parse(slurp(unit_run / "corrected.json"));
      corrected["core_seconds"] = cost.correct_core;
      s["corrected"] = corrected;
      s["core_seconds"]["correct"] = cost.correct_core;
      s["wall_seconds"]["correct"] = cost.correct_wall;
    }
    s["commit"] = build_commit();
    s["finished_utc"] = utc_now();
    write_file_atomically((tmp / "summary.json").string(), s.dump(2) + "\n");
    if (fs::exists(unit_results, ec)) fs::remove_all(unit_results);  // a stale partial copy
    fs::create_directories(unit_results.parent_path());
    fs::rename(tmp, unit_results);
    fsync_path(unit_results.parent_path().string());
    ++out.recorded_now;
    ++out.recorded_total;
    const double wall = cost.train_wall + cost.generalise_wall + cost.correct_wall;
    unit_wall[unit.robot].push_back(wall);
    all_wall.push_back(wall);
    char line[512];
    std::snprintf(line, sizeof(line),
                  "%s: recorded: qd_score %.6g, coverage %.4f, max_fitness %.6g; %.0f core-s "
                  "(train %.0f, generalise %.0f, correct %.0f), %.0f s wall; %zu of %zu recorded, "
                  "time left ~%s",
                  tag.c_str(), num("qd_score"), num("coverage"), num("max_fitness"),
                  cost.train_core + cost.generalise_core + cost.correct_core, cost.train_core,
                  cost.generalise_core, cost.correct_core, wall, out.recorded_total, units.size(), estimate_left(k + 1).c_str());
    print(line);
    if (options.on_recorded) options.on_recorded(unit, unit_results.string());
    if (stop_signal() != 0) {
      out.signal = stop_signal();
      return out;
    }
  }
  return out;
}

}  // namespace mixme
