// mixme._mixme.MapElitesCore (ask/tell MAP-Elites built from a config exactly as `mixme
// train` builds it) and train()/resume() (the CLI's training runs, run folder and all).
// Configs come as the CLI's inputs: YAML text or a YAML file, then "key=value" overrides,
// so the keys, defaults and error messages are those of --config / --set.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mixme/bindings/bindings.h"
#include "mixme/bindings/team_arrays.h"
#include "mixme/core/error.h"
#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/experiment.h"
#include "mixme/experiment/external_task.h"
#include "mixme/experiment/metrics_csv.h"
#include "mixme/experiment/run_folder.h"
#include "mixme/experiment/run_identity.h"
#include "mixme/experiment/stop_signal.h"
#include "mixme/experiment/train.h"
#include "mixme/rollout/robot_task.h"

namespace mixme::python {
namespace {

// defaults < YAML (text or file) < overrides, validated: what `--config F --set k=v` gives;
// with external, for a problem of the user's own (external_task.h): the same keys, checked as
// for a benchmark, with task "external".
ExperimentConfig build_config(const std::string& yaml_text, const std::string& origin,
                              const std::string& path, const std::vector<std::string>& sets,
                              bool external = false) {
  ExperimentConfig cfg;
  if (!path.empty()) apply_config_file(path, &cfg);
  if (!yaml_text.empty()) apply_config_yaml(yaml_text, origin, &cfg);
  for (const std::string& s : sets) apply_config_override(s, &cfg);
  if (external) {
    validate_external_config(&cfg);
  } else {
    validate_config(&cfg);
  }
  return cfg;
}

// The keys a resumed run may change (those of `mixme train --resume --set`).
bool resume_may_set(const std::string& key) {
  return key == "iterations" || key == "checkpoint_every" || key == "checkpoint_seconds";
}

using Clock = std::chrono::steady_clock;

// (add_status int8, add_cell int32) of each outcome: 2 new cell, 1 improved its cell's elite,
// 0 not added, -1 rejected for a non-finite fitness or descriptor (cell -1).
std::pair<py::array_t<std::int8_t>, py::array_t<std::int32_t>> outcome_arrays(
    const std::vector<AddOutcome>& outcomes) {
  const auto n = static_cast<py::ssize_t>(outcomes.size());
  py::array_t<std::int8_t> status(n);
  py::array_t<std::int32_t> cells(n);
  for (py::ssize_t b = 0; b < n; ++b) {
    const AddOutcome& o = outcomes[b];
    status.mutable_data()[b] = o.cell < 0 ? std::int8_t{-1} : static_cast<std::int8_t>(o.status);
    cells.mutable_data()[b] = static_cast<std::int32_t>(o.cell);
  }
  return {status, cells};
}

// The loop is MapElites's (algorithm/map_elites.h): ask() and tell() are its own, with the
// evaluations converted from numpy; only the argument checks are added here. It also keeps
// the run's metrics.csv rows, so that save() writes the run folder `mixme train` writes.
class MapElitesCore {
 public:
  explicit MapElitesCore(const ExperimentConfig& cfg) : exp_(build_experiment(cfg)) {}
  MapElitesCore(const ExperimentConfig& cfg, const ExternalProblem& problem)
      : exp_(build_external_experiment(cfg, problem)), problem_(problem) {}
  // The run a run folder's checkpoint holds (MapElites.load).
  MapElitesCore(Experiment exp, std::optional<ExternalProblem> problem, std::string rows,
                double wall_time)
      : exp_(std::move(exp)),
        problem_(std::move(problem)),
        rows_(std::move(rows)),
        wall_offset_(wall_time) {}

  static std::unique_ptr<MapElitesCore> load(const std::string& dir,
                                             const std::vector<std::string>& sets) {
    RunFolder folder = RunFolder::open_existing(dir);
    const Checkpoint ckpt = read_checkpoint(folder.checkpoint_path());
    check_checkpoint_identity(folder, ckpt);
    const RunConfigText text = split_problem(ckpt.config_yaml, "checkpoint config");
    ExperimentConfig cfg;
    apply_config_yaml(text.config_yaml, "checkpoint config", &cfg);
    for (const std::string& assignment : sets) {
      const std::string key = override_key(assignment);
      if (!resume_may_set(key)) {
        throw InputError(key +
                         ": a loaded run keeps its config; only iterations, "
                         "checkpoint_every and checkpoint_seconds may change");
      }
      apply_config_override(assignment, &cfg);
    }
    if (text.problem) {
      validate_external_config(&cfg);
    } else {
      validate_config(&cfg);
    }
    const MetricsRepair repair = check_metrics_for_resume(
        folder.metrics_path(), ckpt.iteration, ckpt.metrics_rows, metrics_operators(cfg));
    Experiment exp = text.problem ? restore_external_experiment(ckpt, cfg, *text.problem)
                                  : restore_experiment(ckpt, cfg);
    auto core =
        std::make_unique<MapElitesCore>(std::move(exp), text.problem, repair.rows, ckpt.wall_time);
    core->saved_dirs_.push_back(dir);  // its own folder, even a legacy one without a run id
    return core;
  }

  const Experiment& experiment() const { return exp_; }
  // config.yaml's text: the config keys, then (a problem of the user's own) its problem block.
  std::string config_yaml() const {
    return problem_ ? external_config_yaml(exp_.config, *problem_) : config_to_yaml(exp_.config);
  }
  bool external() const { return problem_.has_value(); }
  std::string metrics_header() const { return metrics_csv_header(metrics_operators(exp_.config)); }
  const std::string& metrics_rows() const { return rows_; }
  double wall_time() const {
    return wall_offset_ + std::chrono::duration<double>(Clock::now() - start_).count();
  }
  const TaskSpec& spec() const { return exp_.task->spec(); }
  std::uint64_t iteration() const { return exp_.algorithm->iteration(); }
  bool initialised() const { return exp_.algorithm->initialised(); }
  bool pending() const { return exp_.algorithm->pending(); }
  // The iteration the pending (or next) ask() belongs to.
  std::uint64_t next_iteration() const { return exp_.algorithm->evaluation_key().iteration; }

  // Iteration 0: the random initial teams; afterwards the offspring of the next iteration.
  GeneArray ask() {
    std::lock_guard<std::mutex> lock(mutex_);
    return teams_to_numpy(exp_.algorithm->ask());
  }

  // The metrics row, plus "add_status" (int8 per team: 2 new cell, 1 improved its cell's
  // elite, 0 not added, -1 rejected for a non-finite fitness or descriptor) and "add_cell"
  // (int32 per team: the cell it competed for, -1 if rejected).
  py::dict tell(const py::handle& fitness, const py::handle& descriptors, const py::handle& lengths,
                std::optional<std::uint64_t> env_steps) {
    if (!pending()) throw py::value_error("tell() without a pending ask(): call ask() first");
    const Evaluations evals =
        evaluations_from_numpy(fitness, descriptors, lengths, env_steps,
                               exp_.algorithm->batch().size(), spec().descriptor_dim);
    IterationMetrics m;
    std::vector<AddOutcome> outcomes;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      m = exp_.algorithm->tell(evals);
      outcomes = record_iteration(m);
    }
    return iteration_dict(m, outcomes);
  }

  // ask + the task's own evaluator + tell in C++ (MapElites::step): the evaluations keep the
  // episodes' transitions, which the gradient methods (mix.pg) learn from. Returns what
  // tell() returns.
  py::dict step() {
    if (pending())
      throw py::value_error("step() with a pending ask(): tell() its evaluations first");
    IterationMetrics m;
    std::vector<AddOutcome> outcomes;
    std::atomic<bool> cancel{false};
    auto* robot_task = dynamic_cast<RobotTask*>(exp_.task.get());
    run_interruptible(&cancel, [&] {
      std::lock_guard<std::mutex> lock(mutex_);
      std::optional<CancelScope> scope;
      if (robot_task != nullptr) scope.emplace(robot_task->rollout(), &cancel);
      m = exp_.algorithm->step(exp_.task->evaluator());
      outcomes = record_iteration(m);
    });
    return iteration_dict(m, outcomes);
  }
  bool uses_gradients() const { return exp_.algorithm->gradient_learner() != nullptr; }

  // Inserts given solutions into the archive as tell() inserts a batch (the best of the
  // batch per cell competes; it replaces the elite only if strictly better), outside the
  // loop: no iteration, counter or metrics row changes. Returns (add_status, add_cell).
  py::tuple add(const py::handle& genes, const py::handle& fitness, const py::handle& descriptors) {
    const GeneArray array = require_teams(genes, spec());
    const auto n = static_cast<std::size_t>(array.shape(0));
    const Evaluations evals =
        evaluations_from_numpy(fitness, descriptors, py::none(), 0, n, spec().descriptor_dim);
    std::vector<AddOutcome> outcomes;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(mutex_);
      const TeamBatch batch = batch_from_genes(array, spec().layout);
      exp_.algorithm->mutable_archive().add(batch, evals, &outcomes);
      ++version_;
    }
    auto [status, cells] = outcome_arrays(outcomes);
    return py::make_tuple(status, cells);
  }

  // Writes the run folder of `mixme train` (docs/FORMATS.md) into dir: a new folder (it gets
  // a new run id), or the folder this run was loaded from or last saved to (same run id),
  // which is updated. Status "finished" once done, else "interrupted" (resumable).
  void save(const std::string& dir) {
    const bool done = exp_.algorithm->iteration() >= exp_.config.iterations;
    if (!exp_.algorithm->initialised()) {
      throw InputError(
          "save() before the initial batch is told: a run folder starts after "
          "iteration 0 (ask(), evaluate, tell())");
    }
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(mutex_);
    const bool fresh = RunFolder::is_fresh(dir);
    std::optional<RunFolder> folder;
    if (fresh) {
      folder.emplace(RunFolder::create(dir));
      exp_.run_id = folder->run_id();
    } else {
      folder.emplace(RunFolder::open_existing(dir));
      folder->lock();
      const std::string id = folder->run_id();
      if (id != exp_.run_id || (id.empty() && !saved_here(dir))) {
        throw InputError("'" + dir + "' holds another run" +
                         (id.empty() ? std::string() : " (run id " + id + ")") +
                         "; save to a new folder, or load that run with MapElites.load");
      }
    }
    Checkpoint ckpt = make_checkpoint(exp_, wall_time());
    ckpt.config_yaml = config_yaml();
    ckpt.metrics_rows = rows_;
    folder->write_config(ckpt.config_yaml);
    write_file_atomically(folder->metrics_path(), metrics_header() + "\n" + rows_);
    write_checkpoint(folder->checkpoint_path(), ckpt);
    folder->write_status(done ? RunStatus::kFinished : RunStatus::kInterrupted);
    folder->log((fresh ? "mixme.MapElites: run " + exp_.run_id + " " + exp_.config.target() +
                             " method=" + exp_.config.method + " seed=" +
                             std::to_string(exp_.config.seed) + " task=" + spec().name + "; saved"
                       : std::string("mixme.MapElites: saved")) +
                " at iteration " + std::to_string(exp_.algorithm->iteration()) + " of " +
                std::to_string(exp_.config.iterations) +
                (done ? "" : "; continue with mixme.MapElites.load('" + dir + "')"));
    saved_dirs_.push_back(dir);
  }

  // The task's own evaluator on genes, keyed as the training loop keys the pending batch.
  py::dict evaluate(const py::handle& genes) {
    const GeneArray array = require_teams(genes, spec());
    Evaluations evals;
    std::atomic<bool> cancel{false};
    // A robot task's rollout stops at the next team on Ctrl-C; a benchmark's batch is quick.
    auto* robot_task = dynamic_cast<RobotTask*>(exp_.task.get());
    run_interruptible(&cancel, [&] {
      std::lock_guard<std::mutex> lock(mutex_);
      const TeamBatch batch = batch_from_genes(array, spec().layout);
      std::optional<CancelScope> scope;
      if (robot_task != nullptr) scope.emplace(robot_task->rollout(), &cancel);
      exp_.task->evaluator().evaluate(batch, exp_.algorithm->evaluation_key(), &evals);
    });
    return evaluations_to_dict(evals);
  }

  py::dict archive() {
    std::lock_guard<std::mutex> lock(mutex_);
    Checkpoint ckpt;
    capture_archive(exp_.algorithm->archive(), &ckpt);
    return archive_to_dict(ckpt);
  }

  // Tells so far: the archive's content changes only with this number.
  std::uint64_t version() const { return version_; }

  // One array of the archive, copied once (capture_archive's values: NaN fitness and
  // descriptors, zero genes in empty cells), except the centroids, which never change: a
  // read-only view owned by `self` (this object's Python handle).
  py::array archive_field(const std::string& name, py::handle self) {
    std::lock_guard<std::mutex> lock(mutex_);
    const Archive& a = exp_.algorithm->archive();
    const auto cells = static_cast<py::ssize_t>(a.num_cells());
    const auto dim = static_cast<py::ssize_t>(a.descriptor_dim());
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    if (name == "centroids") {
      const std::vector<double>& c = a.tessellation().centroids();
      return py::array_t<double>({cells, dim}, c.data(), self);  // made read-only in Python
    }
    if (name == "fitness") {
      DoubleArray out(cells);
      for (py::ssize_t c = 0; c < cells; ++c) {
        out.mutable_data()[c] = a.filled(static_cast<CellIndex>(c)) ? a.fitness(c) : kNaN;
      }
      return out;
    }
    if (name == "filled") {
      py::array_t<bool> out(cells);
      for (py::ssize_t c = 0; c < cells; ++c) out.mutable_data()[c] = a.filled(c);
      return out;
    }
    if (name == "descriptors") {
      DoubleArray out({cells, dim});
      double* d = out.mutable_data();
      std::fill(d, d + cells * dim, kNaN);
      for (CellIndex c : a.filled_cells())
        std::copy(a.descriptor(c), a.descriptor(c) + dim, d + c * dim);
      return out;
    }
    if (name == "genes") {
      const auto total = static_cast<py::ssize_t>(a.layout().total());
      GeneArray out({cells, total});
      Gene* g = out.mutable_data();
      std::fill(g, g + cells * total, Gene{0});
      for (CellIndex c : a.filled_cells()) std::copy(a.team(c), a.team(c) + total, g + c * total);
      return out;
    }
    throw py::value_error("unknown archive field '" + name + "'");
  }

 private:
  // After an iteration's tell (under mutex_): a new version, the iteration's metrics.csv
  // row; returns the batch's add outcomes.
  std::vector<AddOutcome> record_iteration(const IterationMetrics& m) {
    ++version_;
    rows_ += metrics_csv_row(m, wall_time(), metrics_operators(exp_.config)) + '\n';
    return exp_.algorithm->last_outcomes();
  }

  // What tell() and step() return: the metrics row plus add_status and add_cell per team.
  static py::dict iteration_dict(const IterationMetrics& m,
                                 const std::vector<AddOutcome>& outcomes) {
    py::dict row = metrics_to_dict(m);
    auto [status, cells] = outcome_arrays(outcomes);
    row["add_status"] = status;
    row["add_cell"] = cells;
    return row;
  }

  // A legacy folder (no run id) may only be updated by the run that was saved to it.
  bool saved_here(const std::string& dir) const {
    return std::find(saved_dirs_.begin(), saved_dirs_.end(), dir) != saved_dirs_.end();
  }

  Experiment exp_;
  std::optional<ExternalProblem> problem_;
  std::string rows_;  // metrics.csv rows 0..iteration ("row\n" each)
  double wall_offset_ = 0.0;
  Clock::time_point start_ = Clock::now();
  std::vector<std::string> saved_dirs_;
  std::uint64_t version_ = 0;
  // Serialises the engine calls of Python threads sharing this object; taken only with the
  // GIL released or without waiting for the GIL while holding it, so it cannot deadlock.
  std::mutex mutex_;
};

// TrainOptions for a run driven from Python: progress(metrics dict) after each iteration
// (GIL held), and Ctrl-C (or any exception in progress) turned into the CLI's clean stop:
// checkpoint, status "interrupted". The exception is re-raised once the run has stopped.
struct PythonTrainHooks {
  py::object progress;
  std::optional<py::error_already_set> error;

  TrainOptions options(bool quiet) {
    TrainOptions o;
    o.quiet = quiet;
    o.on_iteration = [this](const IterationMetrics& m) {
      py::gil_scoped_acquire gil;
      if (error) return;
      try {
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (!progress.is_none()) progress(metrics_to_dict(m));
      } catch (py::error_already_set& e) {
        error.emplace(std::move(e));
        request_stop(SIGINT);
      }
    };
    return o;
  }
};

// Runs train_new_run or resume_run (`run`, given the options) with the GIL released and
// returns its result as a dict; the stop flag is clear before and after.
template <typename Run>
py::dict run_training(py::object progress, bool quiet, Run run) {
  PythonTrainHooks hooks{std::move(progress), std::nullopt};
  const TrainOptions options = hooks.options(quiet);
  request_stop(0);
  TrainResult r;
  try {
    py::gil_scoped_release release;
    r = run(options);
  } catch (...) {
    request_stop(0);
    throw;
  }
  request_stop(0);
  if (hooks.error) throw std::move(*hooks.error);
  py::dict out;
  out["status"] = run_status_name(r.status);
  out["iteration"] = r.iteration;
  out["dir"] = r.dir;
  out["metrics"] = metrics_to_dict(r.last);
  return out;
}

}  // namespace

py::dict archive_to_dict(const Checkpoint& ckpt) {
  const auto cells = static_cast<py::ssize_t>(ckpt.num_cells);
  const auto dim = static_cast<py::ssize_t>(ckpt.descriptor_dim);
  DoubleArray fitness(cells), descriptors({cells, dim}), centroids({cells, dim});
  py::array_t<bool> filled(cells);
  std::copy(ckpt.fitness.begin(), ckpt.fitness.end(), fitness.mutable_data());
  std::copy(ckpt.descriptors.begin(), ckpt.descriptors.end(), descriptors.mutable_data());
  std::copy(ckpt.centroids.begin(), ckpt.centroids.end(), centroids.mutable_data());
  for (py::ssize_t c = 0; c < cells; ++c) filled.mutable_data()[c] = ckpt.filled[c] != 0;
  py::dict out;
  out["fitness"] = fitness;
  out["descriptors"] = descriptors;
  out["centroids"] = centroids;
  out["filled"] = filled;
  out["genes"] = checkpoint_genes(ckpt);
  out["agent_sizes"] = ckpt.agent_sizes;
  out["archive_type"] = ckpt.archive_type;
  out["fill_order"] = ckpt.fill_order;
  return out;
}

GeneArray checkpoint_genes(const Checkpoint& ckpt) {
  const auto cells = static_cast<py::ssize_t>(ckpt.num_cells);
  std::size_t total = 0;
  for (std::size_t s : ckpt.agent_sizes) total += s;
  GeneArray genes({cells, static_cast<py::ssize_t>(total)});
  float* g = genes.mutable_data();
  std::size_t offset = 0;
  for (std::size_t a = 0; a < ckpt.agent_sizes.size(); ++a) {
    const std::size_t size = ckpt.agent_sizes[a];
    for (py::ssize_t c = 0; c < cells; ++c) {
      std::copy(ckpt.agents[a].begin() + c * size, ckpt.agents[a].begin() + (c + 1) * size,
                g + c * total + offset);
    }
    offset += size;
  }
  return genes;
}

void bind_map_elites(py::module_& m) {
  m.def("config_keys", &config_keys);
  m.def("config_key_help", &config_key_help, py::arg("key"));
  m.def(
      "resolve_config",
      [](const std::string& yaml_text, const std::string& origin, const std::string& path,
         const std::vector<std::string>& sets) {
        return config_to_yaml(build_config(yaml_text, origin, path, sets));
      },
      py::arg("yaml_text"), py::arg("origin"), py::arg("path"), py::arg("sets"));

  py::class_<MapElitesCore>(m, "MapElitesCore")
      .def(py::init([](const std::string& yaml_text, const std::string& origin,
                       const std::string& path, const std::vector<std::string>& sets,
                       const std::string& problem_yaml) {
             if (!problem_yaml.empty()) {
               const ExternalProblem problem = problem_from_yaml(problem_yaml, "problem");
               const ExperimentConfig cfg =
                   build_config(yaml_text, origin, path, sets, /*external=*/true);
               py::gil_scoped_release release;  // CVT k-means
               return std::make_unique<MapElitesCore>(cfg, problem);
             }
             const ExperimentConfig cfg = build_config(yaml_text, origin, path, sets);
             py::gil_scoped_release release;  // CVT k-means, thread pool
             return std::make_unique<MapElitesCore>(cfg);
           }),
           py::arg("yaml_text"), py::arg("origin"), py::arg("path"), py::arg("sets"),
           py::arg("problem_yaml") = "")
      .def_static(
          "load",
          [](const std::string& dir, const std::vector<std::string>& sets) {
            py::gil_scoped_release release;
            return MapElitesCore::load(dir, sets);
          },
          py::arg("dir"), py::arg("sets"))
      .def("save", &MapElitesCore::save, py::arg("dir"))
      .def("add", &MapElitesCore::add, py::arg("genes"), py::arg("fitness"), py::arg("descriptors"))
      .def_property_readonly("external", &MapElitesCore::external)
      .def_property_readonly("metrics_header", &MapElitesCore::metrics_header)
      .def_property_readonly("metrics_rows", &MapElitesCore::metrics_rows)
      .def_property_readonly("run_id", [](const MapElitesCore& c) { return c.experiment().run_id; })
      .def_property_readonly("config_yaml", &MapElitesCore::config_yaml)
      .def_property_readonly("iteration", &MapElitesCore::iteration)
      .def_property_readonly("next_iteration", &MapElitesCore::next_iteration)
      .def_property_readonly("initialised", &MapElitesCore::initialised)
      .def_property_readonly("pending", &MapElitesCore::pending)
      .def_property_readonly("task_name", [](const MapElitesCore& c) { return c.spec().name; })
      .def_property_readonly("agent_sizes",
                             [](const MapElitesCore& c) { return c.spec().layout.agent_sizes(); })
      .def_property_readonly("n_genes",
                             [](const MapElitesCore& c) { return c.spec().layout.total(); })
      .def_property_readonly("descriptor_dim",
                             [](const MapElitesCore& c) { return c.spec().descriptor_dim; })
      .def_property_readonly("qd_offset", [](const MapElitesCore& c) { return c.spec().qd_offset; })
      .def("ask", &MapElitesCore::ask)
      .def("tell", &MapElitesCore::tell, py::arg("fitness"), py::arg("descriptors"),
           py::arg("lengths"), py::arg("env_steps"))
      .def("evaluate", &MapElitesCore::evaluate, py::arg("genes"))
      .def("step", &MapElitesCore::step)
      .def_property_readonly("uses_gradients", &MapElitesCore::uses_gradients)
      .def("archive", &MapElitesCore::archive)
      .def_property_readonly("version", &MapElitesCore::version)
      .def(
          "archive_field",
          [](py::object self, const std::string& name) {
            return self.cast<MapElitesCore&>().archive_field(name, self);
          },
          py::arg("name"))
      .def_property_readonly("archive_type", [](MapElitesCore& c) {
        return c.experiment().algorithm->archive().tessellation().type();
      });

  m.def(
      "train",
      [](const std::string& yaml_text, const std::string& origin, const std::string& path,
         const std::vector<std::string>& sets, const std::string& out, py::object progress,
         bool quiet) {
        const ExperimentConfig cfg = build_config(yaml_text, origin, path, sets);
        return run_training(std::move(progress), quiet, [&](const TrainOptions& options) {
          return train_new_run(cfg, out, options);
        });
      },
      py::arg("yaml_text"), py::arg("origin"), py::arg("path"), py::arg("sets"), py::arg("out"),
      py::arg("progress"), py::arg("quiet"));

  m.def(
      "resume",
      [](const std::string& dir, const std::vector<std::string>& sets, py::object progress,
         bool quiet) {
        return run_training(std::move(progress), quiet, [&](const TrainOptions& options) {
          return resume_run(dir, sets, options);
        });
      },
      py::arg("dir"), py::arg("sets"), py::arg("progress"), py::arg("quiet"));
}

}  // namespace mixme::python
