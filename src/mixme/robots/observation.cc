#include "mixme/robots/observation.h"

#include <algorithm>

namespace mixme {
namespace {

// ObsSource::index is the flat index into the mjData array of the field (e.g. cinert of
// body b, entry k is index 10 * b + k), so a gather is one load per value.
const mjtNum* field_data(const mjData* d, ObsField field) {
  switch (field) {
    case ObsField::kQpos:
      return d->qpos;
    case ObsField::kQvel:
      return d->qvel;
    case ObsField::kCinert:
      return d->cinert;
    case ObsField::kCvel:
      return d->cvel;
    case ObsField::kQfrcActuator:
      return d->qfrc_actuator;
    case ObsField::kCfrcExt:
      return d->cfrc_ext;
  }
  return nullptr;
}

}  // namespace

bool AgentView::needs_contact_forces() const {
  return std::any_of(observation.begin(), observation.end(),
                     [](const ObsSource& s) { return s.field == ObsField::kCfrcExt; });
}

void gather_observation(const mjData* d, const AgentView& view, double* out) {
  for (const ObsSource& source : view.observation) {
    const double value = field_data(d, source.field)[source.index];
    *out++ = std::clamp(value, -source.clip, source.clip);
  }
}

}  // namespace mixme
