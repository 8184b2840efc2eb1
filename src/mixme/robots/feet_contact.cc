#include "mixme/robots/feet_contact.h"

namespace mixme {

unsigned feet_touching_floor(const mjModel* m, const mjData* d,
                             const std::vector<int>& foot_bodies) {
  unsigned mask = 0;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& contact = d->contact[c];
    if (contact.exclude != 0) continue;  // in the gap: no constraint, no force
    const int body1 = m->geom_bodyid[contact.geom1];
    const int body2 = m->geom_bodyid[contact.geom2];
    int other;
    if (body1 == 0) {
      other = body2;
    } else if (body2 == 0) {
      other = body1;
    } else {
      continue;
    }
    for (size_t f = 0; f < foot_bodies.size(); ++f) {
      if (foot_bodies[f] == other) mask |= 1u << f;
    }
  }
  return mask;
}

}  // namespace mixme
