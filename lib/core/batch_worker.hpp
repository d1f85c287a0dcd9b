#pragma once
// Work handed to a thread of its own a batch at a time, in order: the
// producer fills one batch while the worker does the one before (double
// buffering), so that two stages of a run overlap on two cores. The
// pipeline runs the lap predictor beside the rest of the predictions this
// way (lib/pipeline/filter_run.cpp).
//
//   struct Rows { std::vector<Row> rows; void clear() { rows.clear(); } };
//   BatchWorker<Rows> stage([&](const Rows& b) { ... });
//   for (...) {
//     stage.filling().rows.push_back(row);          // the worker gets them in order
//     if (stage.filling().rows.size() >= 4096) stage.hand_over();
//   }
//   stage.finish();                                  // the rest, then waits; rethrows its error
//
// The work function runs on the worker's thread only, never twice at once;
// what it writes may be read once finish() returned. An exception it throws
// comes out of the next hand_over(), or of finish(); batches after it are
// dropped.

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

namespace tsp {

template <typename Batch>
class BatchWorker {
 public:
  using Work = std::function<void(const Batch&)>;
  explicit BatchWorker(Work work) : work_(std::move(work)) {
    thread_ = std::thread([this] { run(); });
  }
  /// Without finish(): the batch in hand is finished, the one filling dropped.
  ~BatchWorker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  BatchWorker(const BatchWorker&) = delete;
  BatchWorker& operator=(const BatchWorker&) = delete;

  /// The batch the producer fills; the worker never touches it.
  Batch& filling() { return filling_; }
  /// Gives the filled batch to the worker once it is done with the last one,
  /// and starts an empty one (the last one's storage, cleared).
  void hand_over() {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return !busy_; });
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    std::swap(filling_, working_);
    filling_.clear();
    busy_ = true;
    lock.unlock();
    cv_.notify_all();
  }
  /// Hands over what is left and waits until the worker has done it all.
  void finish() {
    hand_over();
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [this] { return !busy_; });
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      cv_.wait(lock, [this] { return busy_ || stop_; });
      if (!busy_) return;  // stopped, nothing in hand
      lock.unlock();
      if (!failed_) {
        try {
          work_(working_);
        } catch (...) {
          lock.lock();
          error_ = std::current_exception();
          lock.unlock();
          failed_ = true;  // the worker's own: read on this thread only
        }
      }
      lock.lock();
      busy_ = false;
      cv_.notify_all();
    }
  }

  Work work_;
  Batch filling_, working_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool busy_ = false, stop_ = false, failed_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace tsp
