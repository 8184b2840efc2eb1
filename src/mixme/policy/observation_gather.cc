#include "mixme/policy/observation_gather.h"

#include <algorithm>

namespace mixme {

const double* observation_field(const mjData* d, ObsField field) {
  switch (field) {
    case ObsField::kQpos:
      return d->qpos;
    case ObsField::kQvel:
      return d->qvel;
    case ObsField::kQfrcActuator:
      return d->qfrc_actuator;
    case ObsField::kCinert:
      return d->cinert;
    case ObsField::kCvel:
      return d->cvel;
    case ObsField::kCfrcExt:
      return d->cfrc_ext;
  }
  return nullptr;
}

ObservationGather::ObservationGather(const std::vector<AgentView>& views) : owned_(views) {
  for (const AgentView& view : owned_) {
    for (const ObsSource& source : view.observation) clip_.push_back(source.clip);
  }
  sources_.assign(clip_.size(), nullptr);
}

void ObservationGather::bind(const mjData* d) {
  std::size_t k = 0;
  for (const AgentView& view : owned_) {
    for (const ObsSource& source : view.observation) {
      sources_[k++] = observation_field(d, source.field) + source.index;
    }
  }
}

void ObservationGather::gather(float* out) const {
  const std::size_t n = sources_.size();
  for (std::size_t k = 0; k < n; ++k) {
    out[k] = static_cast<float>(std::clamp(*sources_[k], -clip_[k], clip_[k]));
  }
}

}  // namespace mixme
