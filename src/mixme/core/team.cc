#include "mixme/core/team.h"

#include <string>

#include "mixme/core/error.h"

namespace mixme {

TeamLayout::TeamLayout(std::vector<std::size_t> agent_sizes) : sizes_(std::move(agent_sizes)) {
  if (sizes_.empty()) throw InputError("team layout: a team needs at least one agent");
  offsets_.reserve(sizes_.size());
  for (std::size_t i = 0; i < sizes_.size(); ++i) {
    if (sizes_[i] == 0) {
      throw InputError("team layout: agent " + std::to_string(i) + " has no parameters");
    }
    offsets_.push_back(total_);
    total_ += sizes_[i];
  }
}

TeamBatch::TeamBatch(TeamLayout layout, std::size_t size)
    : layout_(std::move(layout)), size_(size), data_(size * layout_.total()) {}

void TeamBatch::resize(std::size_t size) {
  size_ = size;
  data_.resize(size * layout_.total());
}

}  // namespace mixme
