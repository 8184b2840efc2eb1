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
      event_steps_(descriptor_.kind == DescriptorKind::kFeetContact ? descriptor_.dim() : 0, 0) {
  if (!data_) throw std::runtime_error("rollout: MuJoCo could not allocate mjData");
}

void EpisodeRunner::reset(Rng& rng) {
  robot_->reset(data_.get(), rng);
  std::fill(step_terms_.begin(), step_terms_.end(), 0.0);
  std::fill(episode_terms_.begin(), episode_terms_.end(), 0.0);
  std::fill(event_steps_.begin(), event_steps_.end(), 0);
  if (descriptor_.kind == DescriptorKind::kFinalXy) read_position();
  fitness_ = 0.0;
  steps_ = 0;
  diverged_ = false;
}

void EpisodeRunner::write_descriptor(double* out) const {
  if (descriptor_.kind == DescriptorKind::kFeetContact) {
    for (std::size_t f = 0; f < event_steps_.size(); ++f) {
      out[f] = steps_ > 0 ? static_cast<double>(event_steps_[f]) / steps_ : 0.0;
    }
    return;
  }
  for (int k = 0; k < 2; ++k) {
    out[k] = std::clamp(position_[k], descriptor_.low[k], descriptor_.high[k]);
  }
}

}  // namespace mixme
