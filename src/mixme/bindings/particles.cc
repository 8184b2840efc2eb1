// The particle world (simple_spread) for Python's ParticleEnv (python/mixme/particles.py): the
// engine's SpreadWorld, reset from the engine's streams, stepped with raw actions.

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <vector>

#include "mixme/bindings/bindings.h"
#include "mixme/core/rng.h"
#include "mixme/particles/spread_world.h"

namespace mixme::python {
namespace {

using F64 = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::array_t<double> to_array(const std::vector<double>& v, std::size_t rows, std::size_t cols) {
  py::array_t<double> out({rows, cols});
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

}  // namespace

void bind_particles(py::module_& m) {
  py::class_<SpreadWorld>(m, "SpreadWorld")
      .def(py::init<std::size_t, double>(), py::arg("agents"), py::arg("local_ratio"))
      .def_property_readonly("num_agents", &SpreadWorld::num_agents)
      .def_property_readonly("observation_size", &SpreadWorld::observation_size)
      .def(
          "reset",
          [](SpreadWorld& w, std::uint64_t seed, std::uint64_t iteration, std::uint64_t index,
             bool evaluation_stream) {
            Rng rng =
                Rng::stream(seed, evaluation_stream ? Purpose::kEvaluation : Purpose::kEnvReset,
                            iteration, index);
            w.reset(rng);
          },
          py::arg("seed"), py::arg("iteration"), py::arg("index"), py::arg("evaluation_stream"))
      .def(
          "step_actions",
          [](SpreadWorld& w, bool discrete, const F64& actions) {
            const std::size_t n = w.num_agents();
            if (actions.ndim() != 2 || static_cast<std::size_t>(actions.shape(0)) != n ||
                actions.shape(1) != static_cast<py::ssize_t>(SpreadConstants::kActionSize)) {
              throw py::value_error("actions must have shape (" + std::to_string(n) + ", 5)");
            }
            w.step_actions(discrete ? SpreadActions::kDiscrete : SpreadActions::kContinuous,
                           actions.data());
          },
          py::arg("discrete"), py::arg("actions"))
      .def(
          "step_forces",
          [](SpreadWorld& w, const F64& forces) {
            const std::size_t n = w.num_agents();
            if (forces.ndim() != 2 || static_cast<std::size_t>(forces.shape(0)) != n ||
                forces.shape(1) != 2) {
              throw py::value_error("forces must have shape (" + std::to_string(n) + ", 2)");
            }
            w.step(forces.data());
          },
          py::arg("forces"))
      .def("observe",
           [](const SpreadWorld& w, std::size_t i) {
             if (i >= w.num_agents()) throw py::index_error("no agent " + std::to_string(i));
             py::array_t<double> out(static_cast<py::ssize_t>(w.observation_size()));
             w.observe(i, out.mutable_data());
             return out;
           })
      .def("agent_rewards", [](const SpreadWorld& w) { return w.rewards().agent; })
      .def("team_reward", [](const SpreadWorld& w) { return w.rewards().team; })
      .def("colliding_pairs", [](const SpreadWorld& w) { return w.rewards().colliding_pairs; })
      .def("nearest_landmark_distance", &SpreadWorld::nearest_landmark_distance)
      .def("agent_pos",
           [](const SpreadWorld& w) { return to_array(w.agent_pos(), w.num_agents(), 2); })
      .def("agent_vel",
           [](const SpreadWorld& w) { return to_array(w.agent_vel(), w.num_agents(), 2); })
      .def("landmark_pos",
           [](const SpreadWorld& w) { return to_array(w.landmark_pos(), w.num_agents(), 2); });
}

}  // namespace mixme::python
