// Counts heap allocations made by the test binary (a replacement of the global operator new,
// defined once in alloc_counter.cpp), to check that real-time paths do not allocate.
#pragma once

namespace aftc::test {

/// Counts the allocations made while it is alive (not thread-safe across counters).
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  long count() const;

 private:
  long start_;
};

}  // namespace aftc::test
