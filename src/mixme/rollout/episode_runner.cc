#include "mixme/rollout/episode_runner.h"

#include <stdexcept>
#include <utility>

namespace mixme {

EpisodeRunner::EpisodeRunner(const Robot& robot, Descriptor descriptor)
    : robot_(&robot),
      descriptor_(std::move(descriptor)),
      data_(robot.make_data()),
      step_terms_(robot.term_names().size(), 0.0),
      episode_terms_(robot.term_names().size(), 0.0),
      descriptor_state_(descriptor_.state_size, 0.0) {
  if (!data_) throw std::runtime_error("rollout: MuJoCo could not allocate mjData");
  if (!descriptor_.kind) throw std::invalid_argument("rollout: a descriptor without its kind");
}

void EpisodeRunner::reset(Rng& rng) {
  robot_->reset(data_.get(), rng);
  std::fill(step_terms_.begin(), step_terms_.end(), 0.0);
  std::fill(episode_terms_.begin(), episode_terms_.end(), 0.0);
  descriptor_.kind->reset(descriptor_, data_.get(), descriptor_state_.data());
  fitness_ = 0.0;
  steps_ = 0;
  diverged_ = false;
}

}  // namespace mixme
