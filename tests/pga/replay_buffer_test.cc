#include "mixme/pga/replay_buffer.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mixme/core/error.h"

namespace mixme {
namespace {

TransitionShape tiny_shape() { return TransitionShape{.state = 2, .obs = 1, .action = 1}; }

// n rows whose every float is first + row index.
Transitions rows(std::size_t n, float first) {
  Transitions t;
  t.shape = tiny_shape();
  for (std::size_t r = 0; r < n; ++r) {
    for (std::size_t k = 0; k < t.shape.row(); ++k) t.rows.push_back(first + static_cast<float>(r));
  }
  return t;
}

TEST(ReplayBuffer, FillsThenOverwritesTheOldestRows) {
  ReplayBuffer buffer(tiny_shape(), 5);
  buffer.add(rows(3, 0.0f));
  EXPECT_EQ(buffer.size(), 3u);
  buffer.add(rows(4, 10.0f));  // rows 10..13: 10, 11 fill, 12, 13 overwrite rows 0, 1
  EXPECT_EQ(buffer.size(), 5u);
  EXPECT_EQ(buffer.inserted(), 7u);
  EXPECT_EQ(buffer.row(0)[0], 12.0f);
  EXPECT_EQ(buffer.row(1)[0], 13.0f);
  EXPECT_EQ(buffer.row(2)[0], 2.0f);
  EXPECT_EQ(buffer.row(3)[0], 10.0f);
  EXPECT_EQ(buffer.row(4)[0], 11.0f);
}

TEST(ReplayBuffer, SavedStateLoadsBitForBitAndRefusesAnotherShape) {
  ReplayBuffer buffer(tiny_shape(), 4);
  buffer.add(rows(6, 1.5f));
  std::string bytes;
  buffer.save(&bytes);
  ReplayBuffer copy(tiny_shape(), 4);
  std::size_t pos = 0;
  copy.load(bytes, &pos);
  EXPECT_EQ(pos, bytes.size());
  EXPECT_TRUE(copy == buffer);
  ReplayBuffer other(tiny_shape(), 8);
  pos = 0;
  EXPECT_THROW(other.load(bytes, &pos), InputError);
  pos = 0;
  EXPECT_THROW(copy.load(bytes.substr(0, bytes.size() - 3), &pos), InputError);
}

TEST(ReplayBuffer, SamplesAreUniformIndicesFromTheStream) {
  ReplayBuffer buffer(tiny_shape(), 10);
  buffer.add(rows(10, 0.0f));
  std::vector<std::size_t> a, b;
  Rng r1 = Rng::stream(3, Purpose::kCritic, 1, 2), r2 = Rng::stream(3, Purpose::kCritic, 1, 2);
  buffer.sample(r1, 2000, &a);
  buffer.sample(r2, 2000, &b);
  EXPECT_EQ(a, b);
  std::vector<int> counts(10, 0);
  for (std::size_t i : a) ++counts.at(i);
  for (int c : counts) EXPECT_GT(c, 120);  // 200 expected each
}

TEST(ReplayBuffer, RefusesRowsOfAnotherShape) {
  ReplayBuffer buffer(tiny_shape(), 10);
  Transitions t = rows(1, 0.0f);
  t.shape.action = 2;
  t.rows.push_back(0.0f);
  EXPECT_THROW(buffer.add(t), std::invalid_argument);
}

}  // namespace
}  // namespace mixme
