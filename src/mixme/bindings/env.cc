// mixme._mixme.EnvCore: one robot episode stepped from Python through the engine's own
// episode runner (rollout/episode_runner.h), so a team driven through it gets the same return
// and descriptor as the engine's evaluation from the same initial state.
// PolicyCore: a team's MLPs applied to observations given from Python (float32, as the
// engine's TeamPolicy does), so its actions equal the engine's bit for bit.

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "mixme/bindings/bindings.h"
#include "mixme/core/error.h"
#include "mixme/core/rng.h"
#include "mixme/policy/mlp.h"
#include "mixme/policy/team_policy.h"
#include "mixme/robots/descriptor.h"
#include "mixme/robots/factorisation.h"
#include "mixme/robots/registry.h"
#include "mixme/rollout/episode_runner.h"

namespace mixme::python {
namespace {

// The team layout of MLPs with these hidden layers over the views; InputError for no hidden
// layer.
TeamLayout checked_policy_layout(const std::vector<AgentView>& views,
                                 const std::vector<std::size_t>& hidden) {
  if (hidden.empty()) {
    throw InputError("policy.hidden must list at least one hidden layer size, e.g. [64, 64]");
  }
  return team_policy_layout(views, hidden);
}

class EnvCore {
 public:
  // The task's robot, views and descriptor (its policy, threads and episodes are not used).
  explicit EnvCore(const RobotTaskOptions& options) : options_(options) {
    if (options_.episode_length < 1) {
      throw InputError("episode_length must be >= 1, got " +
                       std::to_string(options_.episode_length));
    }
    RobotOptions robot_options = options_.robot_options;
    robot_options.partition = options_.partition;
    robot_ = make_robot(options_.robot, robot_options);
    // With single_agent the partition only sizes a many-agent robot's body, as in training;
    // it must still be one of the robot's partitions.
    if (options_.single_agent && !options_.partition.empty()) {
      agent_views(*robot_, false, options_.partition);
    }
    views_ = agent_views(*robot_, options_.single_agent, options_.partition);
    // TeamPolicy checks the views as the engine does (observes something, drives something).
    TeamPolicy check(robot_->model(), views_, {1});
    runner_ =
        std::make_unique<EpisodeRunner>(*robot_, make_descriptor(*robot_, options_.descriptor));
    action_.assign(robot_->num_actuators(), 0.0);
  }

  const Robot& robot() const { return *robot_; }
  const std::vector<AgentView>& views() const { return views_; }
  const RobotTaskOptions& options() const { return options_; }
  std::string partition() const {
    if (options_.single_agent) return "single";
    return options_.partition.empty() ? robot_->joint_graph().default_partition
                                      : options_.partition;
  }

  // The state episode `index` of iteration `iteration` starts from in the engine's evaluation
  // seeded `seed` (Rng::stream(seed, kEnvReset, iteration, index)), or with evaluation_stream
  // the state of a re-evaluation episode (Rng::stream(seed, kEvaluation, cell=iteration,
  // episode=index), as `mixme eval` draws it).
  void reset(std::uint64_t seed, std::uint64_t iteration, std::uint64_t index,
             bool evaluation_stream) {
    rng_ = std::make_unique<Rng>(Rng::stream(
        seed, evaluation_stream ? Purpose::kEvaluation : Purpose::kEnvReset, iteration, index));
    start_episode();
  }
  // A new episode from the next state of the current stream (reset without a seed).
  void reset_continue() {
    if (!rng_) throw std::logic_error("reset_continue before any seeded reset");
    start_episode();
  }

  py::array_t<double> observe(std::size_t agent) const {
    const AgentView& view = views_.at(agent);
    py::array_t<double> out(view.obs_size());
    gather_observation(runner_->data(), view, out.mutable_data());
    return out;
  }
  py::array_t<double> state() const {
    const AgentView& view = robot_->full_view();
    py::array_t<double> out(view.obs_size());
    gather_observation(runner_->data(), view, out.mutable_data());
    return out;
  }

  // One control step; actions[i] holds agent i's action (its actuators, in view order).
  // Returns (reward, terminated, truncated, diverged, events [E] bool, terms [T]); events are
  // the robot's per-step events (feet touching the floor, for robots with feet).
  py::tuple step(const std::vector<DoubleArray>& actions) {
    if (!started_) throw py::value_error("step() before reset(): call env.reset(seed=...) first");
    if (done_) {
      throw py::value_error(
          "step() after the episode ended (terminated or truncated); "
          "call env.reset() first");
    }
    if (actions.size() != views_.size()) {
      throw py::value_error("one action per agent expected");
    }
    for (std::size_t i = 0; i < views_.size(); ++i) {
      const std::vector<int>& actuators = views_[i].actuators;
      if (actions[i].ndim() != 1 || actions[i].shape(0) != views_[i].act_size()) {
        throw py::value_error("action of " + views_[i].name + " must have shape (" +
                              std::to_string(views_[i].act_size()) + ",)");
      }
      const double* a = actions[i].data();
      for (std::size_t j = 0; j < actuators.size(); ++j) action_[actuators[j]] = a[j];
    }
    const StepResult result = runner_->step(action_.data());
    const std::size_t num_events = robot_->event_names().size();
    py::array_t<bool> events(static_cast<py::ssize_t>(num_events));
    for (std::size_t f = 0; f < num_events; ++f) {
      events.mutable_data()[f] = !result.diverged && ((result.event_mask >> f) & 1u);
    }
    const std::vector<double>& step_terms = runner_->step_terms();
    py::array_t<double> terms(static_cast<py::ssize_t>(step_terms.size()));
    for (std::size_t t = 0; t < step_terms.size(); ++t) {
      terms.mutable_data()[t] = result.diverged ? 0.0 : step_terms[t];
    }
    const double reward = result.diverged ? 0.0 : result.reward;
    const bool terminated = result.terminated;
    const bool truncated = !terminated && runner_->steps() >= options_.episode_length;
    done_ = terminated || truncated;
    return py::make_tuple(reward, terminated, truncated, result.diverged, events, terms);
  }

  int steps() const { return runner_->steps(); }
  bool done() const { return done_; }
  bool started() const { return started_; }
  // The engine's fitness of the episode so far: the summed reward, NaN once diverged.
  double episode_return() const { return runner_->fitness(); }
  // The episode's descriptor so far (feet_contact: fraction of the steps taken in which each
  // foot touched the floor; final_xy: the torso's x-y position).
  py::array_t<double> descriptor() const {
    py::array_t<double> out(static_cast<py::ssize_t>(runner_->descriptor().dim()));
    runner_->write_descriptor(out.mutable_data());
    return out;
  }
  const Descriptor& descriptor_spec() const { return runner_->descriptor(); }
  py::array_t<double> episode_terms() const {
    const std::vector<double>& sums = runner_->episode_terms();
    py::array_t<double> out(static_cast<py::ssize_t>(sums.size()));
    std::copy(sums.begin(), sums.end(), out.mutable_data());
    return out;
  }
  // Actuator ctrlrange of an agent's actions ([-1, 1] for an unlimited actuator), as the
  // policy maps its tanh outputs.
  std::pair<std::vector<double>, std::vector<double>> action_bounds(std::size_t agent) const {
    const mjModel* m = robot_->model();
    std::vector<double> low, high;
    for (int a : views_.at(agent).actuators) {
      const bool limited = m->actuator_ctrllimited[a] != 0;
      low.push_back(limited ? m->actuator_ctrlrange[2 * a] : -1.0);
      high.push_back(limited ? m->actuator_ctrlrange[2 * a + 1] : 1.0);
    }
    return {low, high};
  }
  // Per-source clip bound of an agent's observation (infinite: none).
  std::vector<double> observation_clip(std::size_t agent) const {
    std::vector<double> clip;
    for (const ObsSource& s : views_.at(agent).observation) clip.push_back(s.clip);
    return clip;
  }

 private:
  void start_episode() {
    runner_->reset(*rng_);
    std::fill(action_.begin(), action_.end(), 0.0);
    done_ = false;
    started_ = true;
  }

  RobotTaskOptions options_;
  std::shared_ptr<const Robot> robot_;
  std::vector<AgentView> views_;
  std::unique_ptr<EpisodeRunner> runner_;
  std::unique_ptr<Rng> rng_;
  std::vector<double> action_;
  bool done_ = false;
  bool started_ = false;
};

// A team's per-agent MLPs; act() takes each agent's observation as float64 (what the env
// returns), converts it to float32 and runs the engine's forward pass.
class PolicyCore {
 public:
  PolicyCore(const EnvCore& env, const py::handle& genes, const std::vector<std::size_t>& hidden) {
    const TeamLayout layout = checked_policy_layout(env.views(), hidden);
    const GeneArray team =
        require_genes(genes, "genes", layout.total(),
                      "a team of " + env.robot().name() + "/" + env.partition() + " with hidden " +
                          hidden_text(hidden) + " has " + std::to_string(layout.total()) + " genes",
                      true);
    for (std::size_t i = 0; i < env.views().size(); ++i) {
      auto [low, high] = env.action_bounds(i);
      mlps_.emplace_back(agent_mlp_shape(env.views()[i], hidden), low, high);
      mlps_.back().set_parameters(team.data() + layout.agent_offset(i));
    }
    names_.reserve(env.views().size());
    for (const AgentView& v : env.views()) names_.push_back(v.name);
  }

  std::vector<py::array_t<double>> act(const std::vector<py::handle>& observations) {
    if (observations.size() != mlps_.size()) throw py::value_error("one observation per agent");
    std::vector<py::array_t<double>> actions;
    for (std::size_t i = 0; i < mlps_.size(); ++i) {
      const auto n = static_cast<py::ssize_t>(mlps_[i].shape().input);
      const DoubleArray obs = require_doubles(observations[i], "observation of " + names_[i], {n});
      hwy::AlignedFreeUniquePtr<float[]> input = hwy::AllocateAligned<float>(n);
      for (py::ssize_t k = 0; k < n; ++k) input[k] = static_cast<float>(obs.data()[k]);
      py::array_t<double> action(static_cast<py::ssize_t>(mlps_[i].shape().output));
      mlps_[i].forward(input.get(), action.mutable_data());
      actions.push_back(action);
    }
    return actions;
  }

  static std::string hidden_text(const std::vector<std::size_t>& hidden) {
    std::string text = "[";
    for (std::size_t i = 0; i < hidden.size(); ++i) {
      text += (i ? ", " : "") + std::to_string(hidden[i]);
    }
    return text + "]";
  }

 private:
  std::vector<Mlp> mlps_;
  std::vector<std::string> names_;
};

}  // namespace

void bind_env(py::module_& m) {
  m.def("robot_names", &robot_names);
  m.def("integrator_names", &integrator_names);
  m.def("descriptor_names", &descriptor_kind_names);
  m.def("reward_names", &reward_kind_names);
  m.def(
      "partitions",
      [](const std::string& robot) {
        std::unique_ptr<Robot> r = make_robot(robot);
        std::vector<std::string> names;
        for (const auto& [name, agents] : r->joint_graph().partitions) names.push_back(name);
        return py::make_tuple(names, r->joint_graph().default_partition);
      },
      py::arg("robot"));

  py::class_<EnvCore>(m, "EnvCore")
      .def(py::init([](const py::dict& task) {
             return std::make_unique<EnvCore>(robot_task_from_python(task));
           }),
           py::arg("task"))
      .def_property_readonly("robot", [](const EnvCore& e) { return e.robot().name(); })
      .def_property_readonly(
          "integrator",
          [](const EnvCore& e) {
            return std::string(integrator_name(e.options().robot_options.integrator));
          })
      .def_property_readonly("partition", &EnvCore::partition)
      .def_property_readonly("episode_length",
                             [](const EnvCore& e) { return e.options().episode_length; })
      .def_property_readonly("agents",
                             [](const EnvCore& e) {
                               std::vector<std::string> names;
                               for (const AgentView& v : e.views()) names.push_back(v.name);
                               return names;
                             })
      .def("obs_size", [](const EnvCore& e, std::size_t i) { return e.views().at(i).obs_size(); })
      .def("act_size", [](const EnvCore& e, std::size_t i) { return e.views().at(i).act_size(); })
      .def("actuators", [](const EnvCore& e, std::size_t i) { return e.views().at(i).actuators; })
      .def("action_bounds", &EnvCore::action_bounds)
      .def("observation_clip", &EnvCore::observation_clip)
      .def_property_readonly("state_size",
                             [](const EnvCore& e) { return e.robot().full_view().obs_size(); })
      .def_property_readonly("term_names", [](const EnvCore& e) { return e.robot().term_names(); })
      .def_property_readonly("num_feet",
                             [](const EnvCore& e) { return e.robot().event_names().size(); })
      .def_property_readonly("descriptor_names",
                             [](const EnvCore& e) { return e.descriptor_spec().names; })
      .def_property_readonly("descriptor_bounds",
                             [](const EnvCore& e) {
                               return py::make_tuple(e.descriptor_spec().low,
                                                     e.descriptor_spec().high);
                             })
      .def_property_readonly("dt", [](const EnvCore& e) { return e.robot().dt(); })
      .def("reset", &EnvCore::reset, py::arg("seed"), py::arg("iteration"), py::arg("index"),
           py::arg("evaluation_stream"))
      .def("reset_continue", &EnvCore::reset_continue)
      .def("observe", &EnvCore::observe)
      .def("state", &EnvCore::state)
      .def("step", &EnvCore::step)
      .def_property_readonly("steps", &EnvCore::steps)
      .def_property_readonly("done", &EnvCore::done)
      .def_property_readonly("started", &EnvCore::started)
      .def_property_readonly("episode_return", &EnvCore::episode_return)
      .def("descriptor", &EnvCore::descriptor)
      .def("episode_terms", &EnvCore::episode_terms)
      .def(
          "layout",
          [](const EnvCore& e, const std::vector<std::size_t>& hidden) {
            return checked_policy_layout(e.views(), hidden).agent_sizes();
          },
          py::arg("hidden"));

  py::class_<PolicyCore>(m, "PolicyCore")
      .def(py::init<const EnvCore&, const py::handle&, const std::vector<std::size_t>&>(),
           py::arg("env"), py::arg("genes"), py::arg("hidden"), py::keep_alive<1, 2>())
      .def("act", &PolicyCore::act);
}

}  // namespace mixme::python
