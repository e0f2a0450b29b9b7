#include "legged_nmpc/common/thread_pool.h"

#include <gtest/gtest.h>

#include <numeric>
#include <thread>
#include <vector>

#include "allocation_counter.h"

namespace legged_nmpc {
namespace {

TEST(ThreadPool, RejectsFewerThanOneThread) {
  EXPECT_THROW(ThreadPool(0), std::invalid_argument);
}

TEST(ThreadPool, ChunksPartitionTheRangeInOrder) {
  for (int threads = 1; threads <= 4; ++threads) {
    for (int n : {0, 1, 2, 3, 7, 68}) {
      int expected_begin = 0;
      for (int t = 0; t < threads; ++t) {
        int b = -1, e = -1;
        ThreadPool::chunk(n, threads, t, &b, &e);
        EXPECT_EQ(b, expected_begin) << "n=" << n << " threads=" << threads << " t=" << t;
        EXPECT_GE(e, b);
        EXPECT_LE(e - b, n / threads + 1);  // balanced
        expected_begin = e;
      }
      EXPECT_EQ(expected_begin, n);
    }
  }
}

// Every index runs exactly once, on the thread its static chunk names, and thread t > 0 is a
// different OS thread from the caller.
TEST(ThreadPool, EveryIndexRunsOnceOnItsStaticThread) {
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.numThreads(), threads);
    for (int n : {1, 2, 5, 68}) {
      std::vector<int> runs(static_cast<std::size_t>(n), 0);
      std::vector<int> owner(static_cast<std::size_t>(n), -1);
      std::vector<std::thread::id> id(static_cast<std::size_t>(n));
      pool.parallelFor(n, [&](int begin, int end, int t) {
        for (int i = begin; i < end; ++i) {
          ++runs[static_cast<std::size_t>(i)];
          owner[static_cast<std::size_t>(i)] = t;
          id[static_cast<std::size_t>(i)] = std::this_thread::get_id();
        }
      });
      for (int i = 0; i < n; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        EXPECT_EQ(runs[ui], 1) << "index " << i;
        int b = 0, e = 0;
        const int t = owner[ui];
        ASSERT_GE(t, 0);
        if (n == 1) {
          EXPECT_EQ(t, 0);  // a single index runs inline
        } else {
          ThreadPool::chunk(n, threads, t, &b, &e);
          EXPECT_TRUE(b <= i && i < e) << "index " << i << " ran on thread " << t;
        }
        EXPECT_EQ(id[ui] == std::this_thread::get_id(), t == 0) << "index " << i;
      }
    }
  }
}

TEST(ThreadPool, ManyCallsCompleteWithCorrectSums) {
  ThreadPool pool(2);
  std::vector<long> partial(2, 0);
  for (int call = 0; call < 5000; ++call) {
    const int n = 1 + call % 70;
    partial.assign(2, 0);
    pool.parallelFor(n, [&](int begin, int end, int t) {
      for (int i = begin; i < end; ++i) partial[static_cast<std::size_t>(t)] += i;
    });
    ASSERT_EQ(partial[0] + partial[1], static_cast<long>(n) * (n - 1) / 2) << "call " << call;
  }
}

TEST(ThreadPool, ParallelForDoesNotAllocate) {
  for (int threads : {1, 2}) {
    ThreadPool pool(threads);
    std::vector<double> out(100, 0.0);
    auto body = [&](int begin, int end, int) {
      for (int i = begin; i < end; ++i) out[static_cast<std::size_t>(i)] += 0.5 * i;
    };
    pool.parallelFor(100, body);  // warm-up
    long allocations = 0;
    {
      testing::AllocationCounter counter;
      for (int call = 0; call < 100; ++call) pool.parallelFor(100, body);
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0) << "threads=" << threads;
    EXPECT_DOUBLE_EQ(out[10], 101 * 5.0);
  }
}

}  // namespace
}  // namespace legged_nmpc
