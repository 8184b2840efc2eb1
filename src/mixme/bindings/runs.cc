// mixme._mixme.StoredRunCore: a run folder's checkpoint read by the engine (the same checks
// and messages as `mixme eval --run`), its archive as numpy, and re-evaluation of its elites.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mixme/bindings/bindings.h"
#include "mixme/core/error.h"
#include "mixme/core/text_file.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/experiment.h"
#include "mixme/experiment/external_task.h"
#include "mixme/experiment/particle_options.h"
#include "mixme/experiment/reevaluate.h"
#include "mixme/experiment/run_folder.h"
#include "mixme/experiment/run_identity.h"

namespace mixme::python {
namespace {

py::dict stats_to_dict(const SampleStats& s) {
  py::dict out;
  out["mean"] = s.mean;
  out["std"] = s.std;
  out["median"] = s.median;
  out["min"] = s.min;
  out["max"] = s.max;
  return out;
}

// The run config of an external run's config text with the keys a resume may change zeroed,
// as YAML (config keys, then the problem block), for comparing config.yaml and checkpoint.
std::string comparable_external_config(const std::string& text, const std::string& origin) {
  const RunConfigText split = split_problem(text, origin);
  if (!split.problem) return text;
  ExperimentConfig cfg;
  apply_config_yaml(split.config_yaml, origin, &cfg);
  validate_external_config(&cfg);
  cfg.iterations = 0;
  cfg.checkpoint_every = 0;
  cfg.checkpoint_seconds = 0;
  return external_config_yaml(cfg, *split.problem);
}

// load_run (reevaluate.h), which also reads a run of a problem of the user's own: known by the
// problem block of its config.yaml (MapElites.save writes it with the checkpoint's config),
// it gets load_run's checks (folder, checkpoint, run id; config.yaml must match the
// checkpoint's config) and its config without the problem block. Any other folder (and an
// external run whose config.yaml lost its problem block, which load_run then refuses)
// goes through load_run itself.
StoredRun load_stored_run(const std::string& dir, bool* external) {
  *external = false;
  RunFolder folder = RunFolder::open_existing(dir);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(folder.config_path(), ec)) return load_run(dir);
  const std::string on_disk = read_text_file(folder.config_path(), folder.config_path());
  if (!split_problem(on_disk, folder.config_path()).problem) return load_run(dir);
  *external = true;
  StoredRun run;
  run.dir = dir;
  run.checkpoint = read_checkpoint(folder.checkpoint_path());
  check_checkpoint_identity(folder, run.checkpoint);
  const std::string origin = "checkpoint config of " + dir;
  const RunConfigText text = split_problem(run.checkpoint.config_yaml, origin);
  const std::string stored = comparable_external_config(run.checkpoint.config_yaml, origin);
  const std::string edited = comparable_external_config(on_disk, folder.config_path());
  if (const auto diff = first_line_difference(stored, edited)) {
    throw InputError("run folder " + dir +
                     ": config.yaml no longer matches the config its checkpoint was trained "
                     "with (checkpoint '" +
                     diff->a + "', config.yaml '" + diff->b +
                     "'); the checkpoint is the truth: restore config.yaml");
  }
  apply_config_yaml(text.config_yaml, origin, &run.config);
  validate_external_config(&run.config);
  return run;
}

class StoredRunCore {
 public:
  explicit StoredRunCore(const std::string& dir) : run_(load_stored_run(dir, &external_)) {}

  const StoredRun& run() const { return run_; }
  bool external() const { return external_; }

  // Each cell's elite for `episodes` fresh episodes (cell c, episode e: stream (seed,
  // kEvaluation, c, e)), as `mixme eval` reports them; csv (unless empty) gets the table of
  // `mixme eval --csv` (elite_evaluations_csv).
  py::list evaluate(const std::vector<CellIndex>& cells, int episodes, std::uint64_t seed,
                    double gravity, double leg_strength, const std::string& csv) {
    const std::size_t num_cells = run_.checkpoint.num_cells;
    for (CellIndex c : cells) {
      if (c < 0 || static_cast<std::size_t>(c) >= num_cells) {
        throw py::index_error("cell " + std::to_string(c) + " is out of range [0, " +
                              std::to_string(num_cells) + ")");
      }
      if (!run_.checkpoint.filled[c]) {
        throw InputError("cell " + std::to_string(c) + " of " + run_.dir + " is empty");
      }
    }
    if (episodes < 1) throw InputError("--episodes must be >= 1");
    if (external_) {
      throw InputError(run_.dir +
                       " is a run of a problem of your own (task external): the engine cannot "
                       "re-evaluate its elites; run them with your evaluator (e.g. "
                       "mixme.TeamEvaluator on run.archive.genes)");
    }
    Perturbation perturbation;
    perturbation.gravity = gravity;
    perturbation.leg_strength = leg_strength;
    std::vector<EliteEvaluation> results;
    std::atomic<bool> cancel{false};
    run_interruptible(&cancel, [&] {
      results = evaluate_elites(run_, cells, episodes, seed, perturbation, 0, &cancel);
    });
    if (!csv.empty()) write_file_atomically(csv, elite_evaluations_csv(results));
    py::list out;
    for (const EliteEvaluation& r : results) {
      py::dict d;
      d["cell"] = r.cell;
      d["archived_fitness"] = r.archived_fitness;
      d["archived_descriptor"] = py::array_t<double>(
          static_cast<py::ssize_t>(r.archived_descriptor.size()), r.archived_descriptor.data());
      d["fitness"] = stats_to_dict(r.fitness);
      d["mean_descriptor"] = py::array_t<double>(static_cast<py::ssize_t>(r.mean_descriptor.size()),
                                                 r.mean_descriptor.data());
      d["episodes"] = r.episodes;
      d["diverged"] = r.diverged;
      out.append(d);
    }
    return out;
  }

 private:
  bool external_ = false;
  StoredRun run_;
};

}  // namespace

void bind_runs(py::module_& m) {
  py::class_<StoredRunCore>(m, "StoredRunCore")
      .def(py::init([](const std::string& dir) {
             py::gil_scoped_release release;
             return std::make_unique<StoredRunCore>(dir);
           }),
           py::arg("dir"))
      .def_property_readonly("config_yaml",
                             [](const StoredRunCore& r) { return r.run().checkpoint.config_yaml; })
      .def_property_readonly("iteration",
                             [](const StoredRunCore& r) { return r.run().checkpoint.iteration; })
      .def_property_readonly("external", &StoredRunCore::external)
      .def_property_readonly("seed", [](const StoredRunCore& r) { return r.run().checkpoint.seed; })
      .def_property_readonly("qd_offset",
                             [](const StoredRunCore& r) { return r.run().checkpoint.qd_offset; })
      .def_property_readonly(
          "task_options",
          [](const StoredRunCore& r) -> py::object {
            // The robot task the run trained on, from its config by the route training takes
            // (robot_task_options), so an Env or Evaluator built from it is the run's.
            const ExperimentConfig& cfg = r.run().config;
            if (is_particle_config(cfg)) {
              // The particle task, by the same route (particle_task_options).
              const ParticleTaskOptions o = particle_task_options(cfg);
              py::dict d;
              d["task"] = o.task;
              d["agents"] = o.agents;
              d["actions"] = std::string(spread_actions_name(o.actions));
              d["local_ratio"] = o.local_ratio;
              d["single_agent"] = o.single_agent;
              d["episode_length"] = o.episode_length;
              d["hidden"] = o.hidden;
              d["episodes"] = o.episodes;
              d["descriptor"] = std::string(spread_descriptor_name(o.descriptor));
              d["reset_states"] = std::string(reset_states_name(o.reset_states));
              return d;
            }
            if (!cfg.is_robot()) return py::none();
            const RobotTaskOptions o = robot_task_options(cfg);
            py::dict d;
            d["robot"] = o.robot;
            d["single_agent"] = o.single_agent;
            d["partition"] = o.partition;
            d["episode_length"] = o.episode_length;
            d["hidden"] = o.hidden;
            d["episodes"] = o.episodes;
            d["contact_forces"] = o.robot_options.contact_forces;
            d["integrator"] = std::string(integrator_name(o.robot_options.integrator));
            d["descriptor"] = std::string(descriptor_kind_name(o.descriptor));
            d["reward"] = std::string(reward_kind_name(o.robot_options.reward));
            return d;
          })
      .def_property_readonly(
          "best_cell", [](const StoredRunCore& r) { return best_stored_elite(r.run().checkpoint); })
      .def("archive", [](const StoredRunCore& r) { return archive_to_dict(r.run().checkpoint); })
      .def_property_readonly("archive_info",
                             [](const StoredRunCore& r) {
                               return py::make_tuple(r.run().checkpoint.agent_sizes,
                                                     r.run().checkpoint.archive_type);
                             })
      .def(
          "archive_field",
          [](py::object self, const std::string& name) -> py::array {
            // Views of the checkpoint this object holds (no copy; made read-only in Python),
            // but the genes of a multi-agent team, stored per agent: concatenated once.
            const Checkpoint& ck = self.cast<const StoredRunCore&>().run().checkpoint;
            const auto cells = static_cast<py::ssize_t>(ck.num_cells);
            const auto dim = static_cast<py::ssize_t>(ck.descriptor_dim);
            if (name == "fitness") return py::array_t<double>({cells}, ck.fitness.data(), self);
            if (name == "descriptors") {
              return py::array_t<double>({cells, dim}, ck.descriptors.data(), self);
            }
            if (name == "centroids") {
              return py::array_t<double>({cells, dim}, ck.centroids.data(), self);
            }
            if (name == "filled") {
              static_assert(sizeof(bool) == sizeof(ck.filled[0]), "filled: one byte per cell");
              return py::array(py::dtype::of<bool>(), {cells}, {}, ck.filled.data(), self);
            }
            if (name == "genes") {
              if (ck.agent_sizes.size() == 1) {
                return py::array_t<Gene>({cells, static_cast<py::ssize_t>(ck.agent_sizes[0])},
                                         ck.agents[0].data(), self);
              }
              return checkpoint_genes(ck);
            }
            throw py::value_error("unknown archive field '" + name + "'");
          },
          py::arg("name"))
      .def("evaluate", &StoredRunCore::evaluate, py::arg("cells"), py::arg("episodes"),
           py::arg("seed"), py::arg("gravity"), py::arg("leg_strength"), py::arg("csv") = "");
}

}  // namespace mixme::python
