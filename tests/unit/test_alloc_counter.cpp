// The allocation counter of the no-allocation tests (alloc_counter.hpp) sees what it must.
#include <gtest/gtest.h>

#include <cstdlib>

#include "aftc/model/state_space.hpp"
#include "alloc_counter.hpp"

using namespace aftc;

TEST(AllocationCounter, SeesCAllocationsAndEigenDynamicStorage) {
  // The instrument of the no-allocation tests: without it they could not fail.
  AFTC_SKIP_UNLESS_MALLOC_COUNTED();
  void* volatile p = nullptr;
  long c_alloc = 0, eigen = 0;
  {
    test::AllocationCounter counter;
    p = std::malloc(64);
    c_alloc = counter.count();
  }
  std::free(p);
  const Matrix A = Matrix::Identity(12, 12);
  const Vector x = Vector::Ones(12);
  double sum = 0;
  {
    test::AllocationCounter counter;
    const Vector y = A * x;  // dynamic-size temporary: heap via malloc, not operator new
    sum = y.sum();
    eigen = counter.count();
  }
  EXPECT_EQ(c_alloc, 1);
  EXPECT_GE(eigen, 1);
  EXPECT_DOUBLE_EQ(sum, 12.0);
}
