// Compiled once in the core: the pool's set-up, tear-down and worker loop are not on the
// caller's hot path (parallelFor, the template every caller instantiates, stays in the header).
#include "legged_nmpc/common/thread_pool.h"

#include <stdexcept>
#include <string>

namespace legged_nmpc {

ThreadPool::ThreadPool(int num_threads) : num_threads_(num_threads) {
  if (num_threads < 1) {
    throw std::invalid_argument("ThreadPool: num_threads is " + std::to_string(num_threads) +
                                ", expected >= 1");
  }
  workers_.reserve(static_cast<std::size_t>(num_threads - 1));
  for (int t = 1; t < num_threads; ++t) {
    workers_.emplace_back([this, t] { workerLoop(t); });
  }
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(start_mutex_);
    stop_.store(true, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
  }
  start_cv_.notify_all();
  for (std::thread& w : workers_) w.join();
}

void ThreadPool::workerLoop(int thread_index) {
  std::uint64_t seen = 0;
  for (;;) {
    const bool started =
        spinUntil([&] { return generation_.load(std::memory_order_acquire) != seen; });
    if (!started) {
      std::unique_lock<std::mutex> lock(start_mutex_);
      start_cv_.wait(lock, [&] { return generation_.load(std::memory_order_acquire) != seen; });
    }
    seen = generation_.load(std::memory_order_acquire);
    // stop_ is written before the generation bump that announces it (release/acquire).
    if (stop_.load(std::memory_order_relaxed)) return;
    runChunk(thread_index);
    if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      // Lock so that the notify cannot fall between the caller's predicate check and its wait.
      { std::lock_guard<std::mutex> lock(done_mutex_); }
      done_cv_.notify_one();
    }
  }
}

}  // namespace legged_nmpc
