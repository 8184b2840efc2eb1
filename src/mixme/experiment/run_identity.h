#pragma once
// Does a checkpoint belong to the run folder it sits in? A folder knows its run by the id in
// its run_id file (written at creation); every checkpoint of that run carries the same id.
// Folders made before run ids (no run_id file) are legacy: their checkpoint must then match
// the folder's config.yaml instead (docs/RELIABILITY.md, "The run folder").

#include <string>

#include "mixme/experiment/checkpoint.h"
#include "mixme/experiment/run_folder.h"

namespace mixme {

enum class RunIdentity {
  kMatches,  // folder and checkpoint carry the same run id
  kLegacy,   // the folder has no run id; the checkpoint's config matches config.yaml
};

// Throws InputError (reading only) if ckpt is not this folder's: a different run id, a
// checkpoint without an id in a folder with one, or (legacy) a config that differs from
// config.yaml in anything but iterations, checkpoint_every and checkpoint_seconds.
RunIdentity check_checkpoint_identity(const RunFolder& folder, const Checkpoint& ckpt);

}  // namespace mixme
