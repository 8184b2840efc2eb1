// mixme._mixme.TeamMlpCore: the engine's MLP forward pass (policy/mlp.h) for teams run in
// environments written in Python (mixme.TeamEvaluator): one set of per-agent MLPs per
// environment slot, each slot loaded with the team it is running, and one call per agent and
// step for all slots at once. Observations are converted to float32 as the engine's
// TeamPolicy does, so the actions equal the engine's bit for bit.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "mixme/bindings/bindings.h"
#include "mixme/core/error.h"
#include "mixme/policy/mlp.h"

namespace mixme::python {
namespace {

class TeamMlpCore {
 public:
  // Per agent: observation size, action size, the range tanh is mapped onto (a non-finite
  // bound becomes -1 / +1, as for an actuator without limits); slots: environments run at once.
  TeamMlpCore(const std::vector<std::size_t>& observation_sizes,
              const std::vector<std::size_t>& action_sizes, const std::vector<std::size_t>& hidden,
              const std::vector<std::vector<double>>& action_low,
              const std::vector<std::vector<double>>& action_high, std::size_t slots) {
    const std::size_t agents = observation_sizes.size();
    if (agents == 0 || action_sizes.size() != agents || action_low.size() != agents ||
        action_high.size() != agents) {
      throw InputError("TeamMlpCore: one observation size, action size and action range per agent");
    }
    if (hidden.empty()) {
      throw InputError("hidden must list at least one hidden layer size, e.g. (64, 64)");
    }
    if (slots == 0) throw InputError("TeamMlpCore: at least one slot");
    std::vector<std::size_t> sizes;
    for (std::size_t i = 0; i < agents; ++i) {
      shapes_.push_back(MlpShape{observation_sizes[i], hidden, action_sizes[i]});
      shapes_.back().validate();
      if (action_low[i].size() != action_sizes[i] || action_high[i].size() != action_sizes[i]) {
        throw InputError("action range of agent " + std::to_string(i) + " must have " +
                         std::to_string(action_sizes[i]) + " entries");
      }
      std::vector<double> low = action_low[i], high = action_high[i];
      for (std::size_t j = 0; j < low.size(); ++j) {
        if (!std::isfinite(low[j])) low[j] = -1.0;
        if (!std::isfinite(high[j])) high[j] = 1.0;
      }
      lows_.push_back(low);
      highs_.push_back(high);
      sizes.push_back(shapes_.back().parameter_count());
    }
    layout_ = TeamLayout(sizes);
    mlps_.resize(slots);
    for (std::size_t s = 0; s < slots; ++s) {
      for (std::size_t i = 0; i < agents; ++i)
        mlps_[s].emplace_back(shapes_[i], lows_[i], highs_[i]);
    }
    input_ = hwy::AllocateAligned<float>(widest_input());
  }

  const TeamLayout& layout() const { return layout_; }
  std::size_t slots() const { return mlps_.size(); }

  // Loads team (float32 [n_genes]) into slot.
  void set_team(std::size_t slot, const py::handle& genes) {
    check_slot(slot);
    const GeneArray team = require_genes(
        genes, "genes", layout_.total(),
        "a team of these MLPs has " + std::to_string(layout_.total()) + " genes", true);
    for (std::size_t i = 0; i < shapes_.size(); ++i) {
      mlps_[slot][i].set_parameters(team.data() + layout_.agent_offset(i));
    }
  }

  // Agent `agent`'s actions [k, action size] for observations [k, observation size] (float64,
  // converted to float32), row r run by the team loaded into slots[r].
  DoubleArray act(std::size_t agent, const std::vector<std::size_t>& slots,
                  const py::handle& observations) {
    if (agent >= shapes_.size()) throw py::index_error("agent " + std::to_string(agent));
    const auto k = static_cast<py::ssize_t>(slots.size());
    const auto n_in = static_cast<py::ssize_t>(shapes_[agent].input);
    const auto n_out = static_cast<py::ssize_t>(shapes_[agent].output);
    const DoubleArray obs =
        require_doubles(observations, "observations of agent " + std::to_string(agent), {k, n_in});
    for (std::size_t s : slots) check_slot(s);
    DoubleArray actions({k, n_out});
    const double* in = obs.data();
    double* out = actions.mutable_data();
    for (py::ssize_t r = 0; r < k; ++r) {
      for (py::ssize_t j = 0; j < n_in; ++j) input_[j] = static_cast<float>(in[r * n_in + j]);
      mlps_[slots[r]][agent].forward(input_.get(), out + r * n_out);
    }
    return actions;
  }

 private:
  std::size_t widest_input() const {
    std::size_t w = 1;
    for (const MlpShape& s : shapes_) w = std::max(w, s.input);
    return w;
  }
  void check_slot(std::size_t slot) const {
    if (slot >= mlps_.size()) {
      throw py::index_error("slot " + std::to_string(slot) + " is out of range [0, " +
                            std::to_string(mlps_.size()) + ")");
    }
  }

  std::vector<MlpShape> shapes_;
  std::vector<std::vector<double>> lows_, highs_;
  TeamLayout layout_;
  std::vector<std::vector<Mlp>> mlps_;  // [slot][agent]
  hwy::AlignedFreeUniquePtr<float[]> input_;
};

}  // namespace

void bind_team_mlp(py::module_& m) {
  py::class_<TeamMlpCore>(m, "TeamMlpCore")
      .def(py::init<const std::vector<std::size_t>&, const std::vector<std::size_t>&,
                    const std::vector<std::size_t>&, const std::vector<std::vector<double>>&,
                    const std::vector<std::vector<double>>&, std::size_t>(),
           py::arg("observation_sizes"), py::arg("action_sizes"), py::arg("hidden"),
           py::arg("action_low"), py::arg("action_high"), py::arg("slots"))
      .def_property_readonly("agent_sizes",
                             [](const TeamMlpCore& c) { return c.layout().agent_sizes(); })
      .def_property_readonly("n_genes", [](const TeamMlpCore& c) { return c.layout().total(); })
      .def_property_readonly("slots", &TeamMlpCore::slots)
      .def("set_team", &TeamMlpCore::set_team, py::arg("slot"), py::arg("genes"))
      .def("act", &TeamMlpCore::act, py::arg("agent"), py::arg("slots"), py::arg("observations"));
}

}  // namespace mixme::python
