#pragma once
// Writes a run's checkpoints off the training loop's critical path: the loop hands over a
// snapshot (a copy of the state, taken between iterations) and goes on; a background thread
// encodes it and replaces the checkpoint file atomically. At most one snapshot waits: a newer
// one replaces it (the newest state is the one worth keeping).

#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "mixme/experiment/checkpoint.h"

namespace mixme {

class CheckpointWriter {
 public:
  explicit CheckpointWriter(std::string path);
  ~CheckpointWriter();  // waits for the write in progress; drops a waiting snapshot
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;

  // Queues a snapshot for the background thread. Throws the error of an earlier background
  // write, if one failed (the file then still holds the last good checkpoint).
  void submit(Checkpoint snapshot);
  // Waits for the queue to drain, then writes ckpt in the calling thread. Throws on failure.
  void write_now(Checkpoint ckpt);
  // Waits until nothing is queued or being written; throws a background write's error.
  void drain();
  // Throws the error of a background write that failed (once), else nothing.
  void check();
  // True while a snapshot waits or is being written: a new one would only replace it, so
  // the loop can wait for the next iteration before paying for the copy.
  bool busy() const;
  // Snapshots written so far (background and write_now).
  std::size_t written() const;

 private:
  void run();
  void rethrow_failure();  // with mutex_ held

  std::string path_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::optional<Checkpoint> pending_;
  bool busy_ = false;
  bool stopping_ = false;
  std::exception_ptr failure_;
  std::size_t written_ = 0;
  std::thread thread_;
};

}  // namespace mixme
