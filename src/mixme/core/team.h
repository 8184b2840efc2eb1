#pragma once
// A team is a tuple of per-agent parameter vectors whose sizes may differ. TeamLayout says
// where each agent's block starts; TeamBatch stores B teams contiguously (team b occupies
// [b * layout.total(), (b + 1) * layout.total())). The single-agent baseline is a team of one.

#include <cstddef>
#include <span>
#include <vector>

#include "mixme/core/types.h"

namespace mixme {

class TeamLayout {
 public:
  TeamLayout() = default;
  // Throws InputError if agent_sizes is empty or holds a zero.
  explicit TeamLayout(std::vector<std::size_t> agent_sizes);

  std::size_t num_agents() const { return sizes_.size(); }
  std::size_t agent_size(std::size_t agent) const { return sizes_[agent]; }
  std::size_t agent_offset(std::size_t agent) const { return offsets_[agent]; }
  // Genes in one team (sum of agent sizes).
  std::size_t total() const { return total_; }
  const std::vector<std::size_t>& agent_sizes() const { return sizes_; }

  bool operator==(const TeamLayout& other) const { return sizes_ == other.sizes_; }

 private:
  std::vector<std::size_t> sizes_;
  std::vector<std::size_t> offsets_;
  std::size_t total_ = 0;
};

class TeamBatch {
 public:
  TeamBatch() = default;
  TeamBatch(TeamLayout layout, std::size_t size);

  const TeamLayout& layout() const { return layout_; }
  std::size_t size() const { return size_; }
  // Keeps the layout; contents of surviving teams are preserved.
  void resize(std::size_t size);

  Gene* team(std::size_t b) { return data_.data() + b * layout_.total(); }
  const Gene* team(std::size_t b) const { return data_.data() + b * layout_.total(); }
  Gene* agent(std::size_t b, std::size_t i) { return team(b) + layout_.agent_offset(i); }
  const Gene* agent(std::size_t b, std::size_t i) const {
    return team(b) + layout_.agent_offset(i);
  }
  std::span<Gene> team_span(std::size_t b) { return {team(b), layout_.total()}; }
  std::span<const Gene> team_span(std::size_t b) const { return {team(b), layout_.total()}; }

  // All genes, team-major.
  std::vector<Gene>& data() { return data_; }
  const std::vector<Gene>& data() const { return data_; }

 private:
  TeamLayout layout_;
  std::size_t size_ = 0;
  std::vector<Gene> data_;
};

}  // namespace mixme
