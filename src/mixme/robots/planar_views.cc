#include "mixme/robots/planar_views.h"

namespace mixme {

AgentView planar_full_view(const std::string& name, const mjModel* m, double velocity_clip) {
  AgentView view;
  view.name = name;
  for (int i = 1; i < m->nq; ++i) view.observation.push_back({ObsField::kQpos, i});
  for (int i = 0; i < m->nv; ++i) view.observation.push_back({ObsField::kQvel, i, velocity_clip});
  for (int a = 0; a < m->nu; ++a) view.actuators.push_back(a);
  return view;
}

std::vector<ObsSource> planar_root_globals(double velocity_clip) {
  return {{ObsField::kQpos, 1},
          {ObsField::kQpos, 2},
          {ObsField::kQvel, 0, velocity_clip},
          {ObsField::kQvel, 1, velocity_clip},
          {ObsField::kQvel, 2, velocity_clip}};
}

}  // namespace mixme
