#pragma once
// An archived elite of a run folder as a video and/or PNG frames: the library side of
// `mixme render`. The robot, its views, descriptor and policy come from the run's config as
// training built them (experiment.h's make_task), the elite from its checkpoint
// (reevaluate.h), and the episode is the one `mixme eval` plays for that cell and episode.

#include <cstdint>

#include "mixme/core/types.h"
#include "mixme/experiment/reevaluate.h"
#include "mixme/render/episode_video.h"
#include "mixme/robots/perturbation.h"

namespace mixme {

struct EliteVideoRequest {
  CellIndex cell = -1;        // the elite's archive cell; -1 = the best elite
  std::uint64_t episode = 0;  // initial state: Rng::stream(run seed, kEvaluation, cell, episode)
  int length = 0;             // control steps at most; 0 = the run's episode_length
  Perturbation perturbation;  // gravity / leg strength multipliers (identity by default)
  EpisodeVideoOptions video;
};

struct EliteVideo {
  CellIndex cell = -1;
  double archived_fitness = 0.0;
  EpisodeSummary summary;
};

// Throws InputError if the run optimised a benchmark, its archive is empty, the cell holds no
// elite, the stored teams do not fit the config's policy, or the output options are bad.
EliteVideo render_stored_elite(const StoredRun& run, const EliteVideoRequest& request);

}  // namespace mixme
