#include "mixme/core/worker_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

namespace mixme {
namespace {

struct Counter {
  std::thread::id built_on = std::this_thread::get_id();
  std::size_t items = 0;
};

WorkerPool<Counter>::Make make_counter() {
  return [] { return std::make_unique<Counter>(); };
}

TEST(WorkerPool, EveryItemRunsOnceAcrossJobs) {
  WorkerPool<Counter> pool(3, make_counter());
  EXPECT_EQ(pool.threads(), 3);
  for (std::size_t items : {0u, 1u, 7u, 1000u}) {
    std::vector<std::atomic<int>> runs(items);
    pool.run(items, [&](Counter& c, std::size_t i) {
      ++c.items;
      ++runs[i];
    });
    for (std::size_t i = 0; i < items; ++i) EXPECT_EQ(runs[i].load(), 1) << i;
  }
}

TEST(WorkerPool, OneThreadRunsInlineInOrder) {
  WorkerPool<Counter> pool(1, make_counter());
  std::vector<std::size_t> order;
  pool.run(5, [&](Counter& c, std::size_t i) {
    EXPECT_EQ(c.built_on, std::this_thread::get_id());
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
}

TEST(WorkerPool, TheFirstExceptionIsRethrownAndThePoolStaysUsable) {
  WorkerPool<Counter> pool(2, make_counter());
  EXPECT_THROW(pool.run(100,
                        [](Counter&, std::size_t i) {
                          if (i == 10) throw std::runtime_error("item 10");
                        }),
               std::runtime_error);
  std::atomic<int> n{0};
  pool.run(20, [&](Counter&, std::size_t) { ++n; });
  EXPECT_EQ(n.load(), 20);
}

TEST(WorkerPool, ARaisedCancelFlagStartsNoItem) {
  WorkerPool<Counter> pool(2, make_counter());
  std::atomic<bool> cancel{true};
  pool.set_cancel(&cancel);
  std::atomic<int> n{0};
  pool.run(50, [&](Counter&, std::size_t) { ++n; });
  EXPECT_EQ(n.load(), 0);
  EXPECT_TRUE(pool.cancelled());
  cancel = false;
  pool.run(50, [&](Counter&, std::size_t) { ++n; });
  EXPECT_EQ(n.load(), 50);
}

TEST(WorkerPool, AFailedWorkerConstructionIsRethrown) {
  std::atomic<int> made{0};
  EXPECT_THROW(WorkerPool<Counter>(3,
                                   [&]() -> std::unique_ptr<Counter> {
                                     if (made++ == 2) throw std::runtime_error("no memory");
                                     return std::make_unique<Counter>();
                                   }),
               std::runtime_error);
}

}  // namespace
}  // namespace mixme
