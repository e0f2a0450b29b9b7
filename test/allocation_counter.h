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

#include <stdlib.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <malloc.h>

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

// Eigen allocates with std::malloc, not operator new, so the C allocation functions are replaced
// too (an executable's definitions interpose glibc's; glibc keeps its own as __libc_*) -- except
// under AddressSanitizer or ThreadSanitizer, which own malloc themselves (a replacement makes
// the instrumented executable crash before main). There only operator new is counted, so the
// "allocates nothing" tests do not see Eigen's allocations: they are meaningful in the normal
// build (the one CI runs); the sanitizer builds are for memory errors and data races.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define LEGGED_NMPC_REPLACE_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define LEGGED_NMPC_REPLACE_MALLOC 0
#endif
#endif
#ifndef LEGGED_NMPC_REPLACE_MALLOC
#define LEGGED_NMPC_REPLACE_MALLOC 1
#endif

extern "C" {
inline void legged_nmpc_count_allocation() {
  if (legged_nmpc::testing::countingDepth().load(std::memory_order_relaxed) > 0) {
    legged_nmpc::testing::allocationCount().fetch_add(1, std::memory_order_relaxed);
  }
}
}  // extern "C"

#if LEGGED_NMPC_REPLACE_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) noexcept {
  legged_nmpc_count_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  legged_nmpc_count_allocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  legged_nmpc_count_allocation();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  legged_nmpc_count_allocation();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  legged_nmpc_count_allocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  legged_nmpc_count_allocation();
  *out = __libc_memalign(alignment, size);
  return *out == nullptr ? 12 /* ENOMEM */ : 0;
}
void free(void* p) noexcept { __libc_free(p); }
}  // extern "C"
#endif  // LEGGED_NMPC_REPLACE_MALLOC

// Replacement allocation functions (must not be inline; hence: one TU per executable). They go
// through malloc above, which does the counting.
void* operator new(std::size_t size) {
  if (!LEGGED_NMPC_REPLACE_MALLOC) legged_nmpc_count_allocation();  // else malloc counts
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (!LEGGED_NMPC_REPLACE_MALLOC) legged_nmpc_count_allocation();
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& t) noexcept {
  return operator new(size, t);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
