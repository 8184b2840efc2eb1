#include "mixme/experiment/run_identity.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "mixme/core/error.h"
#include "mixme/core/text_file.h"
#include "mixme/experiment/config.h"

namespace mixme {
namespace {

// The config as YAML without the keys a resume may change.
std::string comparable_config(ExperimentConfig cfg) {
  cfg.iterations = 0;
  cfg.checkpoint_every = 0;
  cfg.checkpoint_seconds = 0;
  return config_to_yaml(cfg);
}

// The first differing line of the checkpoint's and config.yaml's YAML, for the message.
std::string first_difference(const std::string& checkpoint, const std::string& config_yaml) {
  const std::optional<LineDifference> d = first_line_difference(checkpoint, config_yaml);
  return d ? "checkpoint '" + d->a + "' vs config.yaml '" + d->b + "'" : "";
}

}  // namespace

RunIdentity check_checkpoint_identity(const RunFolder& folder, const Checkpoint& ckpt) {
  const std::string folder_id = folder.run_id();
  const std::string where = "run folder '" + folder.dir() + "'";
  const std::string nothing = "; nothing was changed. ";
  if (!folder_id.empty()) {
    if (ckpt.run_id == folder_id) return RunIdentity::kMatches;
    if (ckpt.run_id.empty()) {
      throw InputError(folder.checkpoint_path() + " has no run id (a version " +
                       std::to_string(ckpt.version) + " checkpoint from an older build) but " +
                       where + " is run " + folder_id + ": it was copied in from elsewhere" +
                       nothing + "Put this run's own checkpoint.h5 back");
    }
    throw InputError(folder.checkpoint_path() + " belongs to run " + ckpt.run_id + ", but " +
                     where + " is run " + folder_id +
                     " (its run_id file): the checkpoint was copied in from another run "
                     "folder" +
                     nothing + "Put this run's own checkpoint.h5 back, or resume the other " +
                     "run in its own folder");
  }
  // Legacy folder: the config it was trained with must be the checkpoint's.
  const std::optional<std::string> text = read_whole_file(folder.config_path());
  if (!text) {
    throw InputError(where +
                     " has no run_id file (made before run ids) and no config.yaml to check "
                     "its checkpoint against" +
                     nothing + "Restore config.yaml from a backup");
  }
  ExperimentConfig on_disk, stored;
  try {
    on_disk = config_from_yaml(*text, folder.config_path());
  } catch (const InputError& e) {
    throw InputError(where +
                     " (made before run ids) has a config.yaml that cannot be read, so "
                     "its checkpoint cannot be checked against it: " +
                     std::string(e.what()));
  }
  stored = config_from_yaml(ckpt.config_yaml, "checkpoint config of " + folder.dir());
  const std::string a = comparable_config(stored);
  const std::string b = comparable_config(on_disk);
  if (a != b) {
    throw InputError(folder.checkpoint_path() + " was trained with another config than " + where +
                     "'s config.yaml (" + first_difference(a, b) +
                     "): it was copied in from another run folder" + nothing +
                     "Put this run's own checkpoint.h5 back");
  }
  return RunIdentity::kLegacy;
}

}  // namespace mixme
