#pragma once
// PGA-ME's replay buffer: a ring of at most `capacity` transition rows (core/transitions.h),
// filled from every evaluated episode of a batch in batch order (team 0's steps first), the
// oldest rows overwritten once full (as QDax's ReplayBuffer). Rows are stored as recorded,
// so steps after a termination are never in it. Memory grows with the rows held, up to
// capacity x shape.row() floats (bytes_for). save/load give the exact state, for the
// checkpoint.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mixme/core/rng.h"
#include "mixme/core/transitions.h"

namespace mixme {

class ReplayBuffer {
 public:
  // Throws std::invalid_argument for capacity 0 or an empty shape.
  ReplayBuffer(TransitionShape shape, std::size_t capacity);

  const TransitionShape& shape() const { return shape_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t size() const { return size_; }
  // Rows inserted since the start (including the overwritten ones).
  std::uint64_t inserted() const { return inserted_; }

  // Appends every row of t (t.shape must equal shape(): std::invalid_argument otherwise).
  void add(const Transitions& t);
  // Row i (0 <= i < size(), storage order).
  const float* row(std::size_t i) const { return data_.data() + i * shape_.row(); }
  // n row indices drawn uniformly with replacement from rng; size() must be > 0.
  void sample(Rng& rng, std::size_t n, std::vector<std::size_t>* indices) const;

  // Bytes of a full buffer of this shape and capacity (the memory estimate).
  static std::uint64_t bytes_for(const TransitionShape& shape, std::uint64_t capacity);

  // "MXRB0001", the shape, capacity, size, next write position, inserted, then the rows.
  void save(std::string* out) const;
  // Reads what save wrote at *pos (advanced past it); throws InputError for another shape or
  // capacity, or truncated bytes.
  void load(const std::string& in, std::size_t* pos);

  bool operator==(const ReplayBuffer& other) const;

 private:
  TransitionShape shape_;
  std::size_t capacity_;
  std::size_t size_ = 0;
  std::size_t next_ = 0;  // row written next
  std::uint64_t inserted_ = 0;
  std::vector<float> data_;  // size_ rows (capacity_ once full)
};

// Little helpers of the learner's byte format, shared by the PGA state files.
void put_u64(std::string* out, std::uint64_t v);
std::uint64_t get_u64(const std::string& in, std::size_t* pos);
void put_floats(std::string* out, const float* data, std::size_t n);
void get_floats(const std::string& in, std::size_t* pos, float* data, std::size_t n);

}  // namespace mixme
