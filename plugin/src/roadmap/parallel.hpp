#pragma once
// Deterministic data parallelism: each index writes only its own output slot, so results never
// depend on the thread count or on which thread ran an index.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace dronecine::roadmap {

template <typename F>
void parallel_for(int64_t n, int threads, F&& body) {
  threads = static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(threads, n)));
  if (threads == 1) {
    for (int64_t i = 0; i < n; ++i) body(i);
    return;
  }
  std::vector<std::exception_ptr> errors(threads);
  auto run = [&](int w) {
    const int64_t lo = n * w / threads, hi = n * (w + 1) / threads;
    try {
      for (int64_t i = lo; i < hi; ++i) body(i);
    } catch (...) {
      errors[w] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < threads; ++w) pool.emplace_back(run, w);
  run(0);
  for (auto& t : pool) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

// Workers that live across many small batches (the sphere sampler runs hundreds of batches of
// 128 queries): a thread per batch costs its creation and, on a loaded machine, a wait for the
// scheduler to run it before the join. Here the caller takes indices too, one at a time from a
// shared counter, so a batch never waits for a worker that has not started: only for an index
// a worker has already taken.
class WorkerPool {
 public:
  explicit WorkerPool(int threads) {
    for (int w = 1; w < threads; ++w) workers_.emplace_back([this] { work(); });
  }
  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
  }
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // body(i) for i in [0, n), on the caller and the workers; returns when all are done, and
  // rethrows the first exception caught.
  void for_each(int64_t n, const std::function<void(int64_t)>& body) {
    if (n <= 0) return;
    if (workers_.empty() || n == 1) {
      for (int64_t i = 0; i < n; ++i) body(i);
      return;
    }
    // Shared with the workers: one that wakes late still holds a valid (exhausted) batch.
    auto batch = std::make_shared<Batch>(body, n);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      current_ = batch;
      ++generation_;
    }
    wake_.notify_all();
    batch->run();
    {
      std::unique_lock<std::mutex> lock(batch->mutex);
      batch->finished.wait(lock, [&] { return batch->done.load(std::memory_order_acquire) == n; });
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      current_.reset();
    }
    if (batch->error) std::rethrow_exception(batch->error);
  }

 private:
  struct Batch {
    Batch(const std::function<void(int64_t)>& b, int64_t count) : body(b), n(count) {}
    // Claims indices until none is left. The body stays valid while an index is claimed and
    // not yet counted done: the caller waits for that count.
    void run() {
      for (int64_t i = next.fetch_add(1, std::memory_order_relaxed); i < n; i = next.fetch_add(1, std::memory_order_relaxed)) {
        try {
          body(i);
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!error) error = std::current_exception();
        }
        if (done.fetch_add(1, std::memory_order_acq_rel) + 1 == n) {
          std::lock_guard<std::mutex> lock(mutex);
          finished.notify_all();
        }
      }
    }
    const std::function<void(int64_t)>& body;
    const int64_t n;
    std::atomic<int64_t> next{0}, done{0};
    std::mutex mutex;
    std::condition_variable finished;
    std::exception_ptr error;
  };

  void work() {
    uint64_t seen = 0;
    for (;;) {
      std::shared_ptr<Batch> batch;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
        batch = current_;
      }
      if (batch) batch->run();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  uint64_t generation_ = 0;
  std::shared_ptr<Batch> current_;
};

}  // namespace dronecine::roadmap
