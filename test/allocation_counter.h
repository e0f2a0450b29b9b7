#pragma once
/// @file allocation_counter.h
/// Heap-allocation guard for tests of hot loops ("solve allocates nothing").
///
/// Include this header in exactly ONE translation unit of a test executable (each
/// test/<area>/<name>_test.cpp is its own executable, so: in that file). It replaces the global
/// operator new/delete with versions that count allocations while a guard is alive:
///
///   legged_nmpc::testing::AllocationCounter counter;   // starts counting
///   solver.solve(...);
///   EXPECT_EQ(counter.count(), 0) << "solve() allocated";

#include <atomic>
#include <cstdlib>
#include <new>

namespace legged_nmpc::testing {

inline std::atomic<long>& allocationCount() {
  static std::atomic<long> count{0};
  return count;
}
inline std::atomic<int>& countingDepth() {
  static std::atomic<int> depth{0};
  return depth;
}

/// Counts heap allocations made (by any thread) while it is alive.
class AllocationCounter {
 public:
  AllocationCounter() : start_(allocationCount().load()) { ++countingDepth(); }
  ~AllocationCounter() { --countingDepth(); }
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  /// Allocations since construction.
  long count() const { return allocationCount().load() - start_; }

 private:
  long start_;
};

}  // namespace legged_nmpc::testing

// Replacement allocation functions (must not be inline; hence: one TU per executable).
void* operator new(std::size_t size) {
  if (legged_nmpc::testing::countingDepth().load() > 0) ++legged_nmpc::testing::allocationCount();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (legged_nmpc::testing::countingDepth().load() > 0) ++legged_nmpc::testing::allocationCount();
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& t) noexcept {
  return operator new(size, t);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
