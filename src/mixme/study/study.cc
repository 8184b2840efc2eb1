#include "mixme/study/study.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "mixme/core/enum_names.h"
#include "mixme/core/error.h"
#include "mixme/core/text_file.h"
#include "mixme/core/utc_time.h"
#include "mixme/experiment/build_info.h"
#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/corrected_metrics.h"
#include "mixme/experiment/experiment.h"
#include "mixme/experiment/progress.h"
#include "mixme/experiment/reevaluate.h"
#include "mixme/experiment/run_folder.h"
#include "mixme/experiment/run_lock.h"
#include "mixme/experiment/stop_signal.h"
#include "mixme/experiment/train.h"
#include "mixme/study/study_units.h"

namespace mixme {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string slurp(const fs::path& p) {
  std::optional<std::string> text = read_whole_file(p.string());
  if (!text) throw std::runtime_error("cannot read '" + p.string() + "'");
  return std::move(*text);
}

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// What a unit has cost so far, over every sitting (runs/<plan>/<unit>.cost.json).
struct UnitCost {
  double train_core = 0, train_wall = 0, generalise_core = 0, generalise_wall = 0;
  double correct_core = 0, correct_wall = 0;
};

// The cost file's keys.
constexpr std::pair<const char*, double UnitCost::*> kCostFields[] = {
    {"train_core_seconds", &UnitCost::train_core},
    {"train_wall_seconds", &UnitCost::train_wall},
    {"generalise_core_seconds", &UnitCost::generalise_core},
    {"generalise_wall_seconds", &UnitCost::generalise_wall},
    {"correct_core_seconds", &UnitCost::correct_core},
    {"correct_wall_seconds", &UnitCost::correct_wall},
};

UnitCost read_cost(const fs::path& path) {
  UnitCost c;
  std::error_code ec;
  if (!fs::exists(path, ec)) return c;
  try {
    const Json j = Json::parse(slurp(path));
    for (const auto& [key, field] : kCostFields) c.*field = j.value(key, 0.0);
  } catch (const std::exception&) {
    // A damaged cost file only loses the cost of earlier sittings.
  }
  return c;
}

void write_cost(const fs::path& path, const UnitCost& c) {
  Json j;
  for (const auto& [key, field] : kCostFields) j[key] = c.*field;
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

constexpr EnumName<UnitState> kUnitStateNames[] = {
    {UnitState::kRecorded, "recorded"},
    {UnitState::kInProgress, "in progress"},
    {UnitState::kPending, "pending"},
};

const char* unit_state_name(UnitState state) { return enum_name(kUnitStateNames, state); }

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
  std::string stamp = utc_timestamp();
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

namespace {

using Print = std::function<void(const std::string&)>;

// Where one unit's files go: its recorded results, its run folder and its cost file.
struct UnitPlaces {
  fs::path results, run, cost;
  UnitPlaces(const fs::path& results_root, const fs::path& runs_root, const StudyUnit& unit)
      : results(results_root / unit.id()),
        run(runs_root / unit.id()),
        cost(run.string() + ".cost.json") {}
};

// A copy of the plan beside the results; side-by-side processes each write their own
// temporary file.
void copy_plan(const StudyPlan& plan, const fs::path& results) {
  const fs::path tmp = results / ("plan.yaml.tmp-" + std::to_string(getpid()));
  write_file_atomically(tmp.string(), slurp(plan.path));
  fs::rename(tmp, results / "plan.yaml");
}

// The "time left" of a study: each unit not yet recorded at the mean wall seconds of the
// recorded units of its robot and method (variant included), else of its robot, else of all
// recorded units.
class TimeLeft {
 public:
  void add(const StudyUnit& unit, double wall_seconds) {
    per_group_[group_of(unit)].push_back(wall_seconds);
    per_robot_[unit.robot].push_back(wall_seconds);
    all_.push_back(wall_seconds);
  }

  // Over units[from..] not recorded under results.
  std::string estimate(const std::vector<StudyUnit>& units, std::size_t from,
                       const fs::path& results) const {
    if (all_.empty()) return "unknown until a unit is recorded";
    double total = 0;
    const double all_mean = mean(all_);
    for (std::size_t k = from; k < units.size(); ++k) {
      if (is_recorded(results / units[k].id())) continue;
      const auto group = per_group_.find(group_of(units[k]));
      const auto robot = per_robot_.find(units[k].robot);
      total += group != per_group_.end()   ? mean(group->second)
               : robot != per_robot_.end() ? mean(robot->second)
                                           : all_mean;
    }
    return format_duration(total);
  }

 private:
  static std::string group_of(const StudyUnit& unit) {
    return unit.robot + "/" + unit.method + "-" + unit.variant;
  }

  static double mean(const std::vector<double>& values) {
    double m = 0;
    for (double w : values) m += w / static_cast<double>(values.size());
    return m;
  }

  std::map<std::string, std::vector<double>> per_group_, per_robot_;
  std::vector<double> all_;
};

// The wall times (from summary.json) of every recorded unit of the plan, whether or not a
// run's --only selects it: a selection of one seed still estimates from the other seeds.
TimeLeft recorded_times(const std::vector<StudyUnit>& plan_units, const fs::path& results) {
  TimeLeft times;
  for (const auto& u : plan_units) {
    if (!is_recorded(results / u.id())) continue;
    try {
      const Json j = Json::parse(slurp(results / u.id() / "summary.json"));
      const Json& wall = j["wall_seconds"];
      times.add(
          u, wall.value("train", 0.0) + wall.value("generalise", 0.0) + wall.value("correct", 0.0));
    } catch (const std::exception&) {
    }
  }
  return times;
}

// False when the unit's run folder is another process's (a second `mixme study run` of the
// plan holds its lock): its folder is never moved or written while the lock is held. A folder
// with no checkpoint (nothing to resume) is moved aside for a fresh run.
bool claim_run_folder(const fs::path& run, const std::string& tag, const Print& print) {
  std::error_code ec;
  if (!fs::exists(run, ec)) return true;
  const std::string holder = run_lock_holder(run.string());
  if (!holder.empty()) {
    print(tag + ": skipped: another process is running it (" + holder + ")");
    return false;
  }
  if (fs::exists(run / "checkpoint.h5", ec) || fs::is_empty(run, ec)) return true;
  try {
    const RunLock held = RunLock::acquire(run.string());  // moved with the folder
    move_aside(run, print);
  } catch (const InputError&) {
    print(tag + ": skipped: another process took its run folder");
    return false;
  }
  return true;
}

// Throws InputError when the run folder's checkpoint was trained with another config than
// the plan now gives the unit (threads, checkpoint policy and iterations aside).
void check_unit_config(const Checkpoint& ck, const ExperimentConfig& cfg, const StudyUnit& unit,
                       const fs::path& run) {
  const std::string planned = comparable(config_to_yaml(resolved_config(cfg)));
  ExperimentConfig stored_cfg = config_from_yaml(ck.config_yaml, "checkpoint config");
  stored_cfg.iterations = cfg.iterations;
  const std::string stored = comparable(config_to_yaml(stored_cfg));
  if (planned != stored) {
    throw InputError("run folder " + run.string() +
                     " was trained with another config than the plan now gives unit " + unit.id() +
                     " (" + first_difference(planned, stored) +
                     "); move the folder away to rerun the unit, or restore the plan");
  }
}

// Trains the unit: a new run, or the resume of an interrupted one. Its training seconds are
// added to *cost (and written to its cost file) after every iteration.
TrainResult train_unit(const StudyUnit& unit, const ExperimentConfig& cfg, const UnitPlaces& at,
                       const StudyOptions& options, const std::string& tag, const Print& print,
                       UnitCost* cost) {
  TrainOptions train_options;
  train_options.quiet = options.quiet;
  if (options.evaluator_for) {
    train_options.evaluator_for = [&options, &unit](Task& task) {
      return options.evaluator_for(unit, task);
    };
  }
  const double core0 = process_cpu_seconds();
  const double wall0 = wall_seconds();
  const UnitCost cost0 = *cost;
  train_options.on_iteration = [&](const IterationMetrics&) {
    cost->train_core = cost0.train_core + (process_cpu_seconds() - core0);
    cost->train_wall = cost0.train_wall + (wall_seconds() - wall0);
    write_cost(at.cost, *cost);
  };
  std::error_code ec;
  if (!fs::exists(at.run / "checkpoint.h5", ec)) {
    print(tag + ": training " + std::to_string(cfg.iterations) + " iterations x " +
          std::to_string(cfg.batch_size) + " offspring x " + std::to_string(cfg.episode_length) +
          " steps");
    return train_new_run(cfg, at.run.string(), train_options);
  }
  const Checkpoint ck = read_checkpoint((at.run / "checkpoint.h5").string());
  check_unit_config(ck, cfg, unit, at.run);
  print(tag + ": resuming training at iteration " + std::to_string(ck.iteration) + " of " +
        std::to_string(cfg.iterations));
  const std::vector<std::string> overrides = {"iterations=" + std::to_string(cfg.iterations)};
  TrainResult trained = resume_run(at.run.string(), overrides, train_options);
  if (ck.iteration >= cfg.iterations) trained.status = RunStatus::kFinished;
  return trained;
}

// The unit's trained run, evaluated with the study's thread count.
StoredRun load_unit_run(const UnitPlaces& at, const StudyOptions& options) {
  StoredRun run = load_run(at.run.string());
  if (options.threads > 0) run.config.threads = options.threads;
  return run;
}

// Runs work, adds its process CPU and wall seconds to *core and *wall.
void timed(const std::function<void()>& work, double* core, double* wall) {
  const double core0 = process_cpu_seconds();
  const double wall0 = wall_seconds();
  work();
  *core += process_cpu_seconds() - core0;
  *wall += wall_seconds() - wall0;
}

// Generalisation of the final archive, one CSV per perturbation in the run folder (a CSV
// already there is kept). Returns the stop signal that ended it early, or 0.
int generalise_unit(const StudyGeneralisation& g, const UnitPlaces& at, const StudyOptions& options,
                    const std::string& tag, const Print& print, UnitCost* cost) {
  for (const std::string& p : g.perturbations) {
    const fs::path csv = at.run / ("generalise_" + p + ".csv");
    std::error_code ec;
    if (fs::exists(csv, ec)) continue;
    if (stop_signal() != 0) {
      print(tag + ": stopped before generalising " + p);
      return stop_signal();
    }
    const StoredRun run = load_unit_run(at, options);
    print(tag + ": generalising " + p + " (" + std::to_string(g.multipliers.at(p).size()) +
          " multipliers x " + (g.elites ? std::to_string(g.elites) : std::string("all")) +
          " elites x " + std::to_string(g.episodes) + " episodes)");
    timed(
        [&] {
          const auto rows = generalise(run, p, g.multipliers.at(p), g.episodes, run.checkpoint.seed,
                                       {}, g.elites, g.spread);
          write_file_atomically(csv.string(), generalisation_csv(p, rows));
        },
        &cost->generalise_core, &cost->generalise_wall);
    write_cost(at.cost, *cost);
  }
  return 0;
}

// Corrected metrics of the final archive (corrected.json in the run folder, kept if there).
// Returns the stop signal that came first, or 0.
int correct_unit(const StudyPlan& plan, const StudyUnit& unit, const UnitPlaces& at,
                 const StudyOptions& options, const std::string& tag, const Print& print,
                 UnitCost* cost) {
  std::error_code ec;
  if (fs::exists(at.run / "corrected.json", ec)) return 0;
  if (stop_signal() != 0) {
    print(tag + ": stopped before the corrected metrics");
    return stop_signal();
  }
  const StoredRun run = load_unit_run(at, options);
  const int episodes = plan.correction.episodes_for(unit.robot);
  print(tag + ": corrected metrics (every elite x up to " + std::to_string(episodes) +
        " episodes)");
  timed(
      [&] {
        const CorrectedMetrics m =
            corrected_metrics(run, episodes, kCorrectionSeed, plan.correction.max_step_share);
        write_file_atomically((at.run / "corrected.json").string(), corrected_metrics_json(m));
      },
      &cost->correct_core, &cost->correct_wall);
  write_cost(at.cost, *cost);
  return 0;
}

// A recorded unit's summary.json: what it is, its final metrics (last_row of metrics.csv) and
// what it cost.
Json unit_summary(const StudyPlan& plan, const StudyUnit& unit, const ExperimentConfig& cfg,
                  const Checkpoint& ck, const std::map<std::string, std::string>& last_row,
                  const UnitCost& cost, const fs::path& run) {
  auto num = [&](const std::string& col) { return std::stod(last_row.at(col)); };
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
    Json corrected = Json::parse(slurp(run / "corrected.json"));
    corrected["core_seconds"] = cost.correct_core;
    s["corrected"] = corrected;
    s["core_seconds"]["correct"] = cost.correct_core;
    s["wall_seconds"]["correct"] = cost.correct_wall;
  }
  s["commit"] = build_commit();
  s["finished_utc"] = utc_timestamp();
  return s;
}

// Records the unit: builds its results folder beside its place (config, thinned metrics,
// generalisation CSVs, summary.json), then renames it into place. Returns the summary.
Json record_unit(const StudyPlan& plan, const StudyUnit& unit, const ExperimentConfig& cfg,
                 const UnitPlaces& at, const UnitCost& cost) {
  const fs::path tmp = at.results.string() + ".tmp-" + std::to_string(getpid());
  remove_stale_tmp(at.results);
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  copy_into(at.run / "config.yaml", tmp / "config.yaml");
  const std::string metrics = slurp(at.run / "metrics.csv");
  write_file_atomically((tmp / "metrics.csv").string(), thin_metrics_csv(metrics, 200));
  if (plan.has_generalisation) {
    for (const std::string& p : plan.generalisation.perturbations) {
      copy_into(at.run / ("generalise_" + p + ".csv"), tmp / ("generalise_" + p + ".csv"));
    }
  }
  const Checkpoint ck = read_checkpoint((at.run / "checkpoint.h5").string());
  Json summary = unit_summary(plan, unit, cfg, ck, last_metrics_row(metrics), cost, at.run);
  write_file_atomically((tmp / "summary.json").string(), summary.dump(2) + "\n");
  std::error_code ec;
  if (fs::exists(at.results, ec)) fs::remove_all(at.results);  // a stale partial copy
  fs::create_directories(at.results.parent_path());
  fs::rename(tmp, at.results);
  fsync_path(at.results.parent_path().string());
  return summary;
}

// "[3/75] ant/mixme/seed1" (appended piece by piece: GCC 12's -Wrestrict misfires on
// "/" + std::string + ...).
std::string unit_tag(std::size_t position, std::size_t units, const StudyUnit& unit) {
  std::string tag(1, '[');
  tag.append(std::to_string(position)).push_back('/');
  tag.append(std::to_string(units)).append("] ").append(unit.id());
  return tag;
}

std::string recorded_line(const std::string& tag, const Json& summary, const UnitCost& cost,
                          std::size_t recorded, std::size_t units, const std::string& left) {
  const double wall = cost.train_wall + cost.generalise_wall + cost.correct_wall;
  char line[512];
  std::snprintf(line, sizeof(line),
                "%s: recorded: qd_score %.6g, coverage %.4f, max_fitness %.6g; %.0f core-s "
                "(train %.0f, generalise %.0f, correct %.0f), %.0f s wall; %zu of %zu recorded, "
                "time left ~%s",
                tag.c_str(), summary["qd_score"].get<double>(), summary["coverage"].get<double>(),
                summary["max_fitness"].get<double>(),
                cost.train_core + cost.generalise_core + cost.correct_core, cost.train_core,
                cost.generalise_core, cost.correct_core, wall, recorded, units, left.c_str());
  return line;
}

}  // namespace

StudyResult run_study(const StudyPlan& plan, const StudyOptions& options) {
  const Print print = [&](const std::string& line) {
    if (options.print) options.print(line);
  };
  const std::vector<StudyUnit> every_unit = study_units(plan);
  const std::vector<StudyUnit> units = filter_units(every_unit, options.only);
  const fs::path results = results_root(plan, options);
  const fs::path runs = runs_root(plan, options);
  fs::create_directories(results);
  fs::create_directories(runs);
  copy_plan(plan, results);
  write_study_units(plan, results.string());  // the report's list of the plan's units

  StudyResult out;
  out.units = units.size();
  TimeLeft times = recorded_times(every_unit, results);
  for (const auto& u : units) out.recorded_total += is_recorded(results / u.id()) ? 1 : 0;
  print("study " + plan.name + ": " + std::to_string(units.size()) + " units, " +
        std::to_string(out.recorded_total) + " recorded; results in " + results.string() +
        ", run folders in " + runs.string() + "; time left ~" + times.estimate(units, 0, results));

  for (std::size_t k = 0; k < units.size(); ++k) {
    const StudyUnit& unit = units[k];
    const UnitPlaces at(results, runs, unit);
    if (is_recorded(at.results)) continue;
    if (options.shards > 1 && static_cast<int>(k % options.shards) != options.shard) continue;
    if (options.max_units > 0 && out.recorded_now >= options.max_units) break;
    const std::string tag = unit_tag(out.recorded_total + 1, units.size(), unit);
    ExperimentConfig cfg = unit.config;
    if (options.threads > 0) cfg.threads = options.threads;
    fs::create_directories(at.run.parent_path());
    UnitCost cost = read_cost(at.cost);
    if (!claim_run_folder(at.run, tag, print)) continue;

    const TrainResult trained = train_unit(unit, cfg, at, options, tag, print, &cost);
    if (trained.status == RunStatus::kInterrupted) {
      out.signal = trained.signal;
      print(tag + ": interrupted at iteration " + std::to_string(trained.iteration) +
            "; the next `mixme study run` resumes it");
      return out;
    }
    if (plan.has_generalisation) {
      out.signal = generalise_unit(plan.generalisation, at, options, tag, print, &cost);
      if (out.signal != 0) return out;
    }
    if (plan.has_correction) {
      out.signal = correct_unit(plan, unit, at, options, tag, print, &cost);
      if (out.signal != 0) return out;
    }

    const Json summary = record_unit(plan, unit, cfg, at, cost);
    ++out.recorded_now;
    ++out.recorded_total;
    times.add(unit, cost.train_wall + cost.generalise_wall + cost.correct_wall);
    print(recorded_line(tag, summary, cost, out.recorded_total, units.size(),
                        times.estimate(units, k + 1, results)));
    if (options.on_recorded) options.on_recorded(unit, at.results.string());
    if (!plan.keep_checkpoints) {
      std::error_code ec;
      fs::remove(at.run / "checkpoint.h5", ec);
      if (ec) print(tag + ": could not delete its checkpoint.h5: " + ec.message());
    }
    if (stop_signal() != 0) {
      out.signal = stop_signal();
      return out;
    }
  }
  return out;
}

}  // namespace mixme
