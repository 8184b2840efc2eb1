#pragma once
// Persistent threads that share out the items of one job at a time, each with a worker object
// of its own (an evaluator's simulation state and policy): the rollout and particle
// evaluators. The calling thread works too (as worker 0), so a pool of one thread runs
// everything inline. Items are handed out in order from one atomic counter; which thread runs
// an item is not fixed, so a job's results must depend on the item alone.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace mixme {

template <class Worker>
class WorkerPool {
 public:
  using Make = std::function<std::unique_ptr<Worker>()>;
  using Job = std::function<void(Worker&, std::size_t)>;

  // threads >= 1 workers from make(): worker 0 on the calling thread, each other one on its
  // own thread, so its memory comes from that thread's malloc arena (no cache line shared
  // between two threads' data). The first exception of a make() is rethrown here.
  WorkerPool(int threads, const Make& make) : workers_(static_cast<std::size_t>(threads)) {
    workers_[0] = make();
    for (int t = 1; t < threads; ++t) {
      helpers_.emplace_back([this, t, &make] {
        try {
          std::unique_ptr<Worker> worker = make();
          std::lock_guard<std::mutex> lock(mutex_);
          workers_[static_cast<std::size_t>(t)] = std::move(worker);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (!error_) error_ = std::current_exception();
        }
        {
          std::lock_guard<std::mutex> lock(mutex_);
          ++constructed_;
        }
        done_.notify_all();
        helper_loop(t);
      });
    }
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return constructed_ == threads - 1; });
    if (error_) {
      const std::exception_ptr error = error_;
      stop_ = true;
      lock.unlock();
      start_.notify_all();
      for (std::thread& thread : helpers_) thread.join();
      std::rethrow_exception(error);
    }
  }

  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    start_.notify_all();
    for (std::thread& thread : helpers_) thread.join();
  }

  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()); }

  // Runs job(worker, item) for every item in [0, items), then rethrows the first exception
  // (the items not yet started are then skipped). Once the cancel flag reads true no item
  // starts; see cancelled().
  void run(std::size_t items, const Job& job) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = &job;
      items_ = items;
      next_.store(0);
      error_ = nullptr;
      running_ = static_cast<int>(helpers_.size());
      ++generation_;
    }
    start_.notify_all();
    drain(*workers_[0]);
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return running_ == 0; });
    job_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

  // A flag that stops run() handing out items once it reads true (nullptr: none).
  void set_cancel(const std::atomic<bool>* flag) { cancel_ = flag; }
  bool cancelled() const { return cancel_ != nullptr && cancel_->load(std::memory_order_relaxed); }

 private:
  void helper_loop(int index) {
    std::uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        start_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
      }
      drain(*workers_[static_cast<std::size_t>(index)]);
      std::lock_guard<std::mutex> lock(mutex_);
      if (--running_ == 0) done_.notify_one();
    }
  }

  void drain(Worker& worker) {
    for (;;) {
      if (cancelled()) return;
      const std::size_t item = next_.fetch_add(1);
      if (item >= items_) return;
      try {
        (*job_)(worker, item);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!error_) error_ = std::current_exception();
        next_.store(items_);
      }
    }
  }

  std::vector<std::unique_ptr<Worker>> workers_;
  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  int running_ = 0;
  int constructed_ = 0;  // helper threads done building their worker
  const Job* job_ = nullptr;
  std::size_t items_ = 0;
  std::atomic<std::size_t> next_{0};
  std::exception_ptr error_;
  const std::atomic<bool>* cancel_ = nullptr;
};

}  // namespace mixme
