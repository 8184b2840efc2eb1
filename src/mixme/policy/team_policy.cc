#include "mixme/policy/team_policy.h"

#include <algorithm>
#include <string>
#include <utility>

#include "mixme/core/error.h"
#include "mixme/policy/observation_gather.h"

namespace mixme {

namespace {

// Length of an mjData field as ObsSource::index addresses it (flat index).
int field_size(const mjModel* m, ObsField field) {
  switch (field) {
    case ObsField::kQpos:
      return m->nq;
    case ObsField::kQvel:
    case ObsField::kQfrcActuator:
      return m->nv;
    case ObsField::kCinert:
      return 10 * m->nbody;
    case ObsField::kCvel:
    case ObsField::kCfrcExt:
      return 6 * m->nbody;
  }
  return 0;
}

}  // namespace

MlpShape agent_mlp_shape(const AgentView& view, const std::vector<std::size_t>& hidden) {
  MlpShape shape;
  shape.input = view.observation.size();
  shape.hidden = hidden;
  shape.output = view.actuators.size();
  return shape;
}

TeamLayout team_policy_layout(const std::vector<AgentView>& views,
                              const std::vector<std::size_t>& hidden) {
  std::vector<std::size_t> sizes;
  for (const AgentView& view : views) {
    const MlpShape shape = agent_mlp_shape(view, hidden);
    shape.validate();
    sizes.push_back(shape.parameter_count());
  }
  return TeamLayout(std::move(sizes));
}

TeamPolicy::TeamPolicy(const mjModel* model, std::vector<AgentView> views,
                       const std::vector<std::size_t>& hidden)
    : views_(std::move(views)), num_actuators_(model->nu) {
  if (views_.empty()) throw InputError("policy: a team needs at least one agent view");
  std::size_t total_obs = 0, widest_action = 0;
  for (const AgentView& view : views_) {
    const std::string who = "policy: agent '" + view.name + "'";
    if (view.observation.empty()) throw InputError(who + " observes nothing");
    if (view.actuators.empty()) throw InputError(who + " drives no actuator");
    std::vector<double> low, high;
    for (int a : view.actuators) {
      if (a < 0 || a >= model->nu) {
        throw InputError(who + " drives actuator " + std::to_string(a) + " but the model has " +
                         std::to_string(model->nu));
      }
      const bool limited = model->actuator_ctrllimited[a] != 0;
      low.push_back(limited ? model->actuator_ctrlrange[2 * a] : -1.0);
      high.push_back(limited ? model->actuator_ctrlrange[2 * a + 1] : 1.0);
    }
    for (const ObsSource& source : view.observation) {
      if (source.index < 0 || source.index >= field_size(model, source.field)) {
        throw InputError(who + " observes index " + std::to_string(source.index) +
                         " outside its mjData field (size " +
                         std::to_string(field_size(model, source.field)) + ")");
      }
      clip_.push_back(source.clip);
    }
    obs_offset_.push_back(total_obs);
    total_obs += view.observation.size();
    widest_action = std::max(widest_action, view.actuators.size());
    mlps_.emplace_back(agent_mlp_shape(view, hidden), std::move(low), std::move(high));
  }
  obs_offset_.push_back(total_obs);
  layout_ = team_policy_layout(views_, hidden);
  sources_.assign(total_obs, nullptr);
  observation_ = hwy::AllocateAligned<float>(total_obs);
  std::fill(observation_.get(), observation_.get() + total_obs, 0.0f);
  agent_action_.assign(widest_action, 0.0);
}

void TeamPolicy::bind(const mjData* d) {
  std::size_t k = 0;
  for (const AgentView& view : views_) {
    for (const ObsSource& source : view.observation) {
      sources_[k++] = observation_field(d, source.field) + source.index;
    }
  }
}

void TeamPolicy::set_team(const Gene* team) {
  for (std::size_t i = 0; i < mlps_.size(); ++i) {
    mlps_[i].set_parameters(team + layout_.agent_offset(i));
  }
}

void TeamPolicy::act(double* action) {
  float* obs = observation_.get();
  const std::size_t total = sources_.size();
  for (std::size_t k = 0; k < total; ++k) {
    obs[k] = static_cast<float>(std::clamp(*sources_[k], -clip_[k], clip_[k]));
  }
  for (std::size_t i = 0; i < mlps_.size(); ++i) {
    mlps_[i].forward(obs + obs_offset_[i], agent_action_.data());
    const std::vector<int>& actuators = views_[i].actuators;
    for (std::size_t j = 0; j < actuators.size(); ++j) action[actuators[j]] = agent_action_[j];
  }
}

}  // namespace mixme
