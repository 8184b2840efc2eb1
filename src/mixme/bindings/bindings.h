#pragma once
// Shared pieces of the pybind11 extension mixme._mixme: argument checks that raise the
// Python exception a user expects (TypeError for a wrong dtype, ValueError for a wrong shape
// or value), conversions of engine results to numpy, and the per-concept binders.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "mixme/algorithm/iteration_metrics.h"
#include "mixme/core/evaluator.h"
#include "mixme/core/team.h"
#include "mixme/experiment/checkpoint.h"
#include "mixme/robots/robot.h"
#include "mixme/rollout/robot_task.h"
#include "mixme/rollout/rollout_evaluator.h"

namespace mixme::python {

namespace py = pybind11;

using GeneArray = py::array_t<float, py::array::c_style>;
using DoubleArray = py::array_t<double, py::array::c_style>;

// `what` as a C-contiguous float32 array of shape [rows, columns] (rows < 0: any), or of shape
// [columns] when one_d. Raises TypeError for another dtype, ValueError for another shape;
// context names what the columns are ("a team of hopper/3x1 has 8963 genes").
GeneArray require_genes(const py::handle& obj, const std::string& what, std::size_t columns,
                        const std::string& context, bool one_d = false);
// A numeric array converted to float64 with the given shape (-1: any extent); TypeError for a
// non-numeric dtype, ValueError for another shape.
DoubleArray require_doubles(const py::handle& obj, const std::string& what,
                            const std::vector<py::ssize_t>& shape);

// The integrator named by a Python `integrator=` argument (integrator_names()); InputError
// (ValueError) naming the argument and the valid choices otherwise.
Integrator parse_python_integrator(const std::string& name);

// The robot task of the dict Python's Env and Evaluator pass (mixme/env.py, robot_task()):
// robot, partition ("" = the robot's default), single_agent, episode_length, gravity,
// leg_strength, contact_forces, descriptor, reward and integrator (names, parsed here:
// ValueError naming the valid choices), and, for an Evaluator, hidden, threads and episodes
// (else RobotTaskOptions' defaults). With single_agent the partition only sizes a many-agent
// robot's body, but it must still be one of the robot's partitions.
RobotTaskOptions robot_task_from_python(const py::dict& task);

// Runs work (which must not touch Python objects) on a new thread while the calling thread,
// GIL released, checks for signals every 20 ms (PyErr_CheckSignals; only the main thread
// sees them). When a signal handler raises (Ctrl-C: KeyboardInterrupt), *cancel is set (work
// is expected to stop soon, e.g. a RolloutEvaluator given cancel as its cancel flag), work is
// awaited and the Python exception is raised; otherwise work's own exception, if any.
void run_interruptible(std::atomic<bool>* cancel, const std::function<void()>& work);

// Gives a rollout evaluator a cancel flag for the scope's lifetime.
class CancelScope {
 public:
  CancelScope(RolloutEvaluator& rollout, const std::atomic<bool>* flag) : rollout_(rollout) {
    rollout_.set_cancel_flag(flag);
  }
  ~CancelScope() { rollout_.set_cancel_flag(nullptr); }
  CancelScope(const CancelScope&) = delete;
  CancelScope& operator=(const CancelScope&) = delete;

 private:
  RolloutEvaluator& rollout_;
};

// Copies genes [n, layout.total()] into a new batch (no GIL needed).
TeamBatch batch_from_genes(const GeneArray& genes, const TeamLayout& layout);
// fitness, descriptors, lengths, terms, term_names, env_steps as numpy arrays (one copy).
py::dict evaluations_to_dict(const Evaluations& evals);
// One metrics.csv row (docs/FORMATS.md) without wall_time, as a dict.
py::dict metrics_to_dict(const IterationMetrics& m);
// An archive's cells (fitness, descriptors, centroids, filled, genes [cells x team genes]).
py::dict archive_to_dict(const Checkpoint& ckpt);
// The checkpoint's genes [cells x team genes] (its per-agent blocks concatenated), one copy.
GeneArray checkpoint_genes(const Checkpoint& ckpt);

void bind_env(py::module_& m);
void bind_evaluator(py::module_& m);
void bind_map_elites(py::module_& m);
void bind_runs(py::module_& m);
void bind_team_mlp(py::module_& m);
void bind_particles(py::module_& m);  // particles.cc

}  // namespace mixme::python
