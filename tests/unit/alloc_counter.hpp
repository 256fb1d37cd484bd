// Counts heap allocations made by the test binary, to check that real-time paths do not
// allocate. On glibc malloc, calloc, realloc and the aligned allocators are replaced (forwarding
// to glibc's __libc_* functions) so that C allocations (Eigen dynamic storage, SUNDIALS) count
// too; elsewhere only the global operator new is replaced. Defined once in alloc_counter.cpp.
#pragma once

namespace aftc::test {

/// Counts the allocations made while it is alive (not thread-safe across counters).
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  long count() const;
  /// True if C allocations (malloc and friends) are counted, not only operator new.
  static bool sees_malloc();

 private:
  long start_;
};

}  // namespace aftc::test

/// In a no-allocation test (gtest), before its allocation check: skips the test, naming why, when
/// the counter sees only operator new (off glibc): a malloc in the checked code would go unseen.
#define AFTC_SKIP_UNLESS_MALLOC_COUNTED()                                                            \
  if (!::aftc::test::AllocationCounter::sees_malloc())                                               \
  GTEST_SKIP() << "the allocation counter sees only operator new here (malloc is counted on glibc " \
                  "only): a C allocation in the checked code would go unseen"
