#include "mixme/experiment/checkpoint_writer.h"

#include <utility>

namespace mixme {

CheckpointWriter::CheckpointWriter(std::string path)
    : path_(std::move(path)), thread_([this] { run(); }) {}

CheckpointWriter::~CheckpointWriter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    pending_.reset();
  }
  wake_.notify_all();
  thread_.join();
}

void CheckpointWriter::rethrow_failure() {
  if (failure_) {
    std::exception_ptr failure = failure_;
    failure_ = nullptr;
    std::rethrow_exception(failure);
  }
}

void CheckpointWriter::submit(Checkpoint snapshot) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    rethrow_failure();
    pending_ = std::move(snapshot);
  }
  wake_.notify_one();
}

void CheckpointWriter::drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return !pending_ && !busy_; });
  rethrow_failure();
}

void CheckpointWriter::write_now(Checkpoint ckpt) {
  drain();
  write_checkpoint(path_, std::move(ckpt));
  std::lock_guard<std::mutex> lock(mutex_);
  ++written_;
}

void CheckpointWriter::check() {
  std::lock_guard<std::mutex> lock(mutex_);
  rethrow_failure();
}

bool CheckpointWriter::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return busy_ || pending_.has_value();
}

std::size_t CheckpointWriter::written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

void CheckpointWriter::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stopping_ || pending_.has_value(); });
    if (stopping_) break;
    Checkpoint snapshot = std::move(*pending_);
    pending_.reset();
    busy_ = true;
    lock.unlock();
    std::exception_ptr failure;
    try {
      write_checkpoint(path_, std::move(snapshot));
    } catch (...) {
      failure = std::current_exception();
    }
    lock.lock();
    busy_ = false;
    if (failure) {
      failure_ = failure;
    } else {
      ++written_;
    }
    idle_.notify_all();
  }
  idle_.notify_all();
}

}  // namespace mixme
