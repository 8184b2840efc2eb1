// The extension module mixme._mixme; the public API is the pure-Python package around it
// (python/mixme/). InputError (bad user input; the CLI prints it as `mixme: error: ...`)
// becomes ValueError with the same message.

#include <pybind11/pybind11.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "mixme/archive/archive_stats.h"
#include "mixme/bindings/bindings.h"
#include "mixme/core/error.h"
#include "mixme/experiment/config.h"
#include "mixme/experiment/experiment.h"
#include "mixme/experiment/metrics_csv.h"
#include "mixme/policy/mlp.h"
#include "mixme/robots/descriptor.h"
#include "mixme/robots/reward_kind.h"

namespace mixme::python {
void bind_view(py::module_& m);  // view.cc
namespace {

std::string shape_text(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) {
    if (d > 0) text += ", ";
    text += std::to_string(a.shape(d));
  }
  if (a.ndim() == 1) text += ",";
  return text + ")";
}

std::string dtype_name(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

}  // namespace

GeneArray require_genes(const py::handle& obj, const std::string& what, std::size_t columns,
                        const std::string& context, bool one_d) {
  if (!py::isinstance<py::array>(obj)) {
    throw py::type_error(what + " must be a numpy float32 array, got " +
                         py::str(py::type::of(obj).attr("__name__")).cast<std::string>());
  }
  py::array a = py::reinterpret_borrow<py::array>(obj);
  if (!a.dtype().is(py::dtype::of<float>())) {
    throw py::type_error(what + " must be float32 (the engine's gene type), got " + dtype_name(a) +
                         "; convert with " + what + ".astype(numpy.float32)");
  }
  const py::ssize_t ndim = one_d ? 1 : 2;
  if (a.ndim() != ndim || a.shape(ndim - 1) != static_cast<py::ssize_t>(columns)) {
    const std::string expected =
        one_d ? "(" + std::to_string(columns) + ",)" : "(n_teams, " + std::to_string(columns) + ")";
    throw py::value_error(what + " has shape " + shape_text(a) + " but must be " + expected + ": " +
                          context);
  }
  return GeneArray::ensure(a);  // a C-contiguous copy only if a is not already
}

DoubleArray require_doubles(const py::handle& obj, const std::string& what,
                            const std::vector<py::ssize_t>& shape) {
  py::array a = py::array::ensure(obj);
  if (!a) throw py::type_error(what + " must be an array of numbers");
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u' && kind != 'b') {
    throw py::type_error(what + " must hold numbers, got dtype " + dtype_name(a));
  }
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (std::size_t d = 0; ok && d < shape.size(); ++d) {
    ok = shape[d] < 0 || a.shape(d) == shape[d];
  }
  if (!ok) {
    std::string expected = "(";
    for (std::size_t d = 0; d < shape.size(); ++d) {
      if (d > 0) expected += ", ";
      expected += shape[d] < 0 ? "n" : std::to_string(shape[d]);
    }
    if (shape.size() == 1) expected += ",";
    throw py::value_error(what + " has shape " + shape_text(a) + " but must be " + expected + ")");
  }
  return DoubleArray::ensure(a);
}

Integrator parse_python_integrator(const std::string& name) {
  const std::vector<std::string> names = integrator_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    fail_unknown("integrator", name, names);
  }
  return parse_integrator(name);
}

RobotTaskOptions robot_task_from_python(const py::dict& task) {
  RobotTaskOptions o;
  o.robot = task["robot"].cast<std::string>();
  o.partition = task["partition"].cast<std::string>();
  o.single_agent = task["single_agent"].cast<bool>();
  o.episode_length = task["episode_length"].cast<int>();
  o.robot_options.perturbation.gravity = task["gravity"].cast<double>();
  o.robot_options.perturbation.leg_strength = task["leg_strength"].cast<double>();
  o.robot_options.contact_forces = task["contact_forces"].cast<bool>();
  o.descriptor = parse_descriptor_kind(task["descriptor"].cast<std::string>());
  o.robot_options.reward = parse_reward_kind(task["reward"].cast<std::string>());
  o.robot_options.integrator = parse_python_integrator(task["integrator"].cast<std::string>());
  if (task.contains("hidden")) o.hidden = task["hidden"].cast<std::vector<std::size_t>>();
  if (task.contains("threads")) o.threads = task["threads"].cast<int>();
  if (task.contains("episodes")) o.episodes = task["episodes"].cast<int>();
  return o;
}

void run_interruptible(std::atomic<bool>* cancel, const std::function<void()>& work) {
  std::mutex mutex;
  std::condition_variable finished_cv;
  bool finished = false;
  std::exception_ptr error;
  std::optional<py::error_already_set> interrupt;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        work();
      } catch (...) {
        error = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        finished = true;
      }
      finished_cv.notify_all();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!finished_cv.wait_for(lock, std::chrono::milliseconds(20), [&] { return finished; })) {
      if (interrupt) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) {
          interrupt.emplace();  // takes the pending Python exception
          cancel->store(true);
        }
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (interrupt) throw std::move(*interrupt);
  if (error) std::rethrow_exception(error);
}

TeamBatch batch_from_genes(const GeneArray& genes, const TeamLayout& layout) {
  const std::size_t n = static_cast<std::size_t>(genes.shape(0));
  TeamBatch batch(layout, n);
  if (n > 0) std::memcpy(batch.data().data(), genes.data(), n * layout.total() * sizeof(Gene));
  return batch;
}

py::dict evaluations_to_dict(const Evaluations& evals) {
  const auto n = static_cast<py::ssize_t>(evals.size());
  const auto dim = static_cast<py::ssize_t>(evals.descriptor_dim);
  const auto num_terms = static_cast<py::ssize_t>(evals.term_names.size());
  DoubleArray fitness(n), descriptors({n, dim}), terms({n, num_terms});
  py::array_t<std::int32_t> lengths(n);
  std::memcpy(fitness.mutable_data(), evals.fitness.data(), n * sizeof(double));
  std::memcpy(descriptors.mutable_data(), evals.descriptors.data(), n * dim * sizeof(double));
  std::memcpy(lengths.mutable_data(), evals.length.data(), n * sizeof(std::int32_t));
  if (evals.terms.size() == static_cast<std::size_t>(n * num_terms)) {
    std::memcpy(terms.mutable_data(), evals.terms.data(), n * num_terms * sizeof(double));
  }
  py::dict out;
  out["fitness"] = fitness;
  out["descriptors"] = descriptors;
  out["lengths"] = lengths;
  out["terms"] = terms;
  out["term_names"] = evals.term_names;
  out["env_steps"] = evals.env_steps;
  return out;
}

py::dict metrics_to_dict(const IterationMetrics& m) {
  py::dict row;
  row["iteration"] = m.iteration;
  row["evaluations"] = m.counters.evaluations;
  row["env_steps"] = m.counters.env_steps;
  for_each_archive_stat(m.stats, [&row](const char* name, auto value) { row[name] = value; });
  for (std::size_t k = 0; k < num_operators(); ++k) {
    row[py::str(std::string("emitted_") + operator_name(static_cast<Operator>(k)))] = m.emitted[k];
  }
  for (std::size_t k = 0; k < num_operators(); ++k) {
    row[py::str(std::string("added_") + operator_name(static_cast<Operator>(k)))] = m.added[k];
  }
  row["added_total"] = m.added_total;
  return row;
}

}  // namespace mixme::python

PYBIND11_MODULE(_mixme, m) {
  using namespace mixme;
  using namespace mixme::python;
  m.doc() = "Mix-ME engine bindings; use the `mixme` package, not this module directly.";
  // NOLINTNEXTLINE(performance-unnecessary-value-param): the signature pybind11 requires
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.def("simd_target", &mlp_simd_target, "The SIMD target the MLP forward pass runs on.");
  m.def("operator_names", &operator_names, "Every variation operator, in operator-table order.");
  m.def(
      "metrics_header",
      [](const std::string& config_yaml) {
        return metrics_csv_header(metrics_operators(config_from_yaml(config_yaml, "config")));
      },
      py::arg("config_yaml"), "The metrics.csv header row of a run of this (resolved) config.");
  bind_env(m);
  bind_evaluator(m);
  bind_map_elites(m);
  bind_runs(m);
  bind_team_mlp(m);
  bind_particles(m);
  bind_view(m);
}
