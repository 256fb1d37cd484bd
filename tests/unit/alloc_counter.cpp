#include "alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_count_allocations{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_count_allocations.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace aftc::test {
AllocationCounter::AllocationCounter() : start_(g_allocations.load()) { g_count_allocations = true; }
AllocationCounter::~AllocationCounter() { g_count_allocations = false; }
long AllocationCounter::count() const { return g_allocations.load() - start_; }
}  // namespace aftc::test
