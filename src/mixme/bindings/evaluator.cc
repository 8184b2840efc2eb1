// mixme._mixme.EvaluatorCore: the engine's threaded rollout evaluator on a batch of teams
// given as one float32 numpy array. The genes are copied once into a TeamBatch and the
// results once into numpy; the GIL is released while the batch runs.

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "mixme/bindings/bindings.h"
#include "mixme/bindings/team_arrays.h"
#include "mixme/core/error.h"
#include "mixme/robots/factorisation.h"
#include "mixme/rollout/robot_task.h"

namespace mixme::python {
namespace {

class EvaluatorCore {
 public:
  explicit EvaluatorCore(const RobotTaskOptions& options) : task_(options) {
    // With single_agent the partition only sizes a many-agent robot's body; it must still be
    // one of the robot's partitions.
    if (options.single_agent && !options.partition.empty()) {
      agent_views(task_.robot(), false, options.partition);
    }
  }

  const RobotTask& task() const { return task_; }

  py::dict evaluate(const py::handle& genes, std::uint64_t seed, std::uint64_t iteration,
                    std::uint64_t first_index) {
    const TaskSpec& spec = task_.spec();
    const GeneArray array = require_teams(genes, spec);
    Evaluations evals;
    std::atomic<bool> cancel{false};
    run_interruptible(&cancel, [&] {
      std::lock_guard<std::mutex> lock(mutex_);  // one batch at a time per thread pool
      const TeamBatch batch = batch_from_genes(array, spec.layout);
      CancelScope scope(task_.rollout(), &cancel);
      task_.evaluator().evaluate(batch, EvaluationKey{seed, iteration, first_index}, &evals);
    });
    return evaluations_to_dict(evals);
  }

  // Random initial teams as the run seeded `seed` draws them (team b: stream (seed,
  // kInitialTeams, 0, b)).
  GeneArray initial_teams(std::size_t n, std::uint64_t seed) const {
    TeamBatch batch(task_.spec().layout, n);
    task_.initialise(&batch, seed);
    return teams_to_numpy(batch);
  }

 private:
  RobotTask task_;
  std::mutex mutex_;
};

}  // namespace

void bind_evaluator(py::module_& m) {
  py::class_<EvaluatorCore>(m, "EvaluatorCore")
      .def(py::init([](const py::dict& task) {
             const RobotTaskOptions o = robot_task_from_python(task);
             py::gil_scoped_release release;  // the thread pool starts here
             return std::make_unique<EvaluatorCore>(o);
           }),
           py::arg("task"))
      .def_property_readonly("task_name",
                             [](const EvaluatorCore& e) { return e.task().spec().name; })
      .def_property_readonly(
          "agent_sizes",
          [](const EvaluatorCore& e) { return e.task().spec().layout.agent_sizes(); })
      .def_property_readonly("n_genes",
                             [](const EvaluatorCore& e) { return e.task().spec().layout.total(); })
      .def_property_readonly("descriptor_dim",
                             [](const EvaluatorCore& e) { return e.task().spec().descriptor_dim; })
      .def_property_readonly("descriptor_names",
                             [](const EvaluatorCore& e) { return e.task().descriptor().names; })
      .def_property_readonly("descriptor_bounds",
                             [](const EvaluatorCore& e) {
                               return py::make_tuple(e.task().spec().descriptor_low,
                                                     e.task().spec().descriptor_high);
                             })
      .def_property_readonly(
          "integrator",
          [](const EvaluatorCore& e) {
            return std::string(integrator_name(e.task().options().robot_options.integrator));
          })
      .def_property_readonly("qd_offset",
                             [](const EvaluatorCore& e) { return e.task().spec().qd_offset; })
      .def_property_readonly(
          "threads",
          [](EvaluatorCore& e) { return const_cast<RobotTask&>(e.task()).rollout().threads(); })
      .def_property_readonly("term_names",
                             [](const EvaluatorCore& e) { return e.task().robot().term_names(); })
      .def("evaluate", &EvaluatorCore::evaluate, py::arg("genes"), py::arg("seed"),
           py::arg("iteration"), py::arg("first_index"))
      .def("initial_teams", &EvaluatorCore::initial_teams, py::arg("n"), py::arg("seed"));
}

}  // namespace mixme::python
