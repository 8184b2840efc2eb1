#include "mixme/pga/replay_buffer.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "mixme/core/error.h"
#include "mixme/core/system_memory.h"

namespace mixme {

void put_u64(std::string* out, std::uint64_t v) {
  char b[8];
  for (int k = 0; k < 8; ++k) b[k] = static_cast<char>((v >> (8 * k)) & 0xff);
  out->append(b, 8);
}

std::uint64_t get_u64(const std::string& in, std::size_t* pos) {
  if (in.size() < *pos + 8) throw InputError("gradient state: truncated bytes");
  std::uint64_t v = 0;
  for (int k = 0; k < 8; ++k)
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in[*pos + k])) << (8 * k);
  *pos += 8;
  return v;
}

void put_floats(std::string* out, const float* data, std::size_t n) {
  static_assert(sizeof(float) == 4);
  out->append(reinterpret_cast<const char*>(data), n * sizeof(float));  // little-endian hosts
}

void get_floats(const std::string& in, std::size_t* pos, float* data, std::size_t n) {
  const std::size_t bytes = n * sizeof(float);
  if (in.size() < *pos + bytes) throw InputError("gradient state: truncated bytes");
  if (bytes > 0) std::memcpy(data, in.data() + *pos, bytes);
  *pos += bytes;
}

ReplayBuffer::ReplayBuffer(TransitionShape shape, std::size_t capacity)
    : shape_(shape), capacity_(capacity) {
  if (capacity_ == 0) throw std::invalid_argument("ReplayBuffer: capacity 0");
  if (shape_.state == 0 || shape_.obs == 0 || shape_.action == 0) {
    throw std::invalid_argument("ReplayBuffer: empty transition shape");
  }
}

void ReplayBuffer::add(const Transitions& t) {
  if (t.size() == 0) return;
  if (!(t.shape == shape_))
    throw std::invalid_argument("ReplayBuffer: transitions of another shape");
  const std::size_t w = shape_.row();
  for (std::size_t r = 0; r < t.size(); ++r) {
    const float* src = t.rows.data() + r * w;
    if (size_ < capacity_) {
      data_.insert(data_.end(), src, src + w);
      ++size_;
      next_ = size_ % capacity_;
    } else {
      std::copy(src, src + w, data_.begin() + next_ * w);
      next_ = (next_ + 1) % capacity_;
    }
    ++inserted_;
  }
}

void ReplayBuffer::sample(Rng& rng, std::size_t n, std::vector<std::size_t>* indices) const {
  if (size_ == 0) throw std::logic_error("ReplayBuffer::sample: the buffer is empty");
  indices->resize(n);
  for (std::size_t k = 0; k < n; ++k) (*indices)[k] = static_cast<std::size_t>(rng.below(size_));
}

std::uint64_t ReplayBuffer::bytes_for(const TransitionShape& shape, std::uint64_t capacity) {
  return saturating_mul(saturating_mul(capacity, shape.row()), sizeof(float));
}

void ReplayBuffer::save(std::string* out) const {
  out->append("MXRB0001", 8);
  put_u64(out, shape_.state);
  put_u64(out, shape_.obs);
  put_u64(out, shape_.action);
  put_u64(out, capacity_);
  put_u64(out, size_);
  put_u64(out, next_);
  put_u64(out, inserted_);
  put_floats(out, data_.data(), data_.size());
}

void ReplayBuffer::load(const std::string& in, std::size_t* pos) {
  if (in.compare(*pos, 8, "MXRB0001") != 0) {
    throw InputError("gradient state: the replay buffer's header is missing or damaged");
  }
  *pos += 8;
  TransitionShape shape;
  shape.state = get_u64(in, pos);
  shape.obs = get_u64(in, pos);
  shape.action = get_u64(in, pos);
  const std::uint64_t capacity = get_u64(in, pos);
  if (!(shape == shape_) || capacity != capacity_) {
    throw InputError("gradient state: the stored replay buffer has another shape or capacity (" +
                     std::to_string(capacity) + " vs td3.buffer = " + std::to_string(capacity_) +
                     ")");
  }
  const std::uint64_t size = get_u64(in, pos), next = get_u64(in, pos);
  const std::uint64_t inserted = get_u64(in, pos);
  if (size > capacity_ || next >= capacity_ || inserted < size) {
    throw InputError("gradient state: the replay buffer's counters are inconsistent");
  }
  data_.assign(size * shape_.row(), 0.0f);
  get_floats(in, pos, data_.data(), data_.size());
  size_ = size;
  next_ = next;
  inserted_ = inserted;
}

bool ReplayBuffer::operator==(const ReplayBuffer& o) const {
  return shape_ == o.shape_ && capacity_ == o.capacity_ && size_ == o.size_ && next_ == o.next_ &&
         inserted_ == o.inserted_ && data_ == o.data_;
}

}  // namespace mixme
