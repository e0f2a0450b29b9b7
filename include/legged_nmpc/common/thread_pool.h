#pragma once
/// @file thread_pool.h
/// A minimal fork-join pool for the per-node work of the SQP (LQ approximation, line-search
/// evaluations): persistent workers created once, static partitioning, no heap allocation per
/// call.
///
///   ThreadPool pool(2);                                   // the caller + 1 worker thread
///   pool.parallelFor(n, [&](int begin, int end, int thread_index) { ... });
///
/// parallelFor splits [0, n) into numThreads() contiguous chunks of (almost) equal size; chunk t
/// is [n t / T, n (t + 1) / T) and is always run by thread t (thread 0 is the caller). Which
/// thread handles which index therefore never depends on timing, so a caller that keeps
/// per-thread scratch memory and reduces per-index results in index order gets bit-identical
/// results for any thread count.
///
/// Why not std::function / std::async: both allocate per call (captures, shared state), which
/// the solve loop must not do. The callable is passed by a type-erased pointer + trampoline,
/// valid for the duration of the (blocking) call.
///
/// Waiting: workers and the caller spin for up to kSpinDuration for the next task / for
/// completion before blocking on a condition variable, because the SQP calls parallelFor
/// several times per millisecond and a futex wake-up costs tens of microseconds. The spin is
/// bounded in time (not in polls: a pause instruction takes 10-140 cycles depending on the CPU)
/// so that an idle worker does not steal a core from the simulation or the controller.
///
/// Contract: one caller at a time (parallelFor is not re-entrant and must not be called from two
/// threads concurrently); the callable must not throw.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace legged_nmpc {

/// Fixed-size pool of persistent worker threads with a static-partitioning parallelFor.
class ThreadPool {
 public:
  /// Longest busy wait before a thread blocks on a condition variable.
  static constexpr std::chrono::microseconds kSpinDuration{30};

  /// Creates @p num_threads - 1 worker threads (the calling thread is thread 0).
  /// Throws std::invalid_argument if num_threads < 1.
  explicit ThreadPool(int num_threads);

  ~ThreadPool();

  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// Total number of threads that run chunks, including the caller.
  int numThreads() const { return num_threads_; }

  /// Chunk [begin, end) of thread @p thread_index when [0, n) is split over @p num_threads.
  static void chunk(int n, int num_threads, int thread_index, int* begin, int* end) {
    *begin = static_cast<int>(static_cast<long>(n) * thread_index / num_threads);
    *end = static_cast<int>(static_cast<long>(n) * (thread_index + 1) / num_threads);
  }

  /// Runs fn(begin, end, thread_index) for every non-empty chunk of [0, n) and returns when
  /// all chunks are done. Allocation-free. With one thread (or n <= 1) fn runs inline.
  template <typename Fn>
  void parallelFor(int n, Fn&& fn) {
    if (n <= 0) return;
    if (num_threads_ == 1 || n == 1) {
      fn(0, n, 0);
      return;
    }
    using F = std::remove_reference_t<Fn>;
    context_ = const_cast<void*>(static_cast<const void*>(std::addressof(fn)));
    trampoline_ = [](void* ctx, int b, int e, int t) { (*static_cast<F*>(ctx))(b, e, t); };
    task_size_ = n;
    remaining_.store(num_threads_ - 1, std::memory_order_relaxed);
    {
      std::lock_guard<std::mutex> lock(start_mutex_);
      generation_.fetch_add(1, std::memory_order_release);
    }
    start_cv_.notify_all();

    runChunk(0);

    if (spinUntil([this] { return remaining_.load(std::memory_order_acquire) == 0; })) return;
    std::unique_lock<std::mutex> lock(done_mutex_);
    done_cv_.wait(lock, [this] { return remaining_.load(std::memory_order_acquire) == 0; });
  }

  /// A spin-wait hint to the CPU (pause on x86, a yield elsewhere).
  static void pause() {
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();
#else
    std::this_thread::yield();
#endif
  }

 private:

  // Polls @p done (with a pause between polls) for up to kSpinDuration; returns its last value.
  template <typename Done>
  static bool spinUntil(Done done) {
    const auto deadline = std::chrono::steady_clock::now() + kSpinDuration;
    for (;;) {
      for (int i = 0; i < 16; ++i) {
        if (done()) return true;
        pause();
      }
      if (std::chrono::steady_clock::now() >= deadline) return done();
    }
  }

  void runChunk(int thread_index) {
    int begin = 0, end = 0;
    chunk(task_size_, num_threads_, thread_index, &begin, &end);
    if (begin < end) trampoline_(context_, begin, end, thread_index);
  }

  void workerLoop(int thread_index);

  const int num_threads_;
  std::vector<std::thread> workers_;

  // The current task (written by the caller before the generation bump, read after it).
  void* context_ = nullptr;
  void (*trampoline_)(void*, int, int, int) = nullptr;
  int task_size_ = 0;

  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> remaining_{0};
  std::atomic<bool> stop_{false};
  std::mutex start_mutex_;
  std::condition_variable start_cv_;
  std::mutex done_mutex_;
  std::condition_variable done_cv_;
};

}  // namespace legged_nmpc
