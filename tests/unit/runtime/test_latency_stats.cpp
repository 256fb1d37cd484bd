// Latency statistics over a sliding window (aftc/runtime/latency_stats.hpp): nearest-rank
// percentiles, the window, the all-time maximum, reset, and no allocation.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "aftc/runtime/latency_stats.hpp"
#include "../alloc_counter.hpp"

using namespace aftc;

TEST(LatencyStats, EmptyWindowSummarizesToZero) {
  LatencyStats s(16);
  const LatencySummary z = s.summary();
  EXPECT_EQ(z.count, 0u);
  EXPECT_EQ(z.p50, 0.0);
  EXPECT_EQ(z.p99, 0.0);
  EXPECT_EQ(z.p999, 0.0);
  EXPECT_EQ(z.max, 0.0);
  EXPECT_EQ(s.total(), 0u);
}

TEST(LatencyStats, PercentilesOfAKnownSample) {
  // 0, 1, ..., 1000 in random order: the value at rank q (n - 1) (rounded) is q * 1000.
  std::vector<double> v(1001);
  std::iota(v.begin(), v.end(), 0.0);
  std::shuffle(v.begin(), v.end(), std::mt19937_64(5));
  LatencyStats s;
  for (double x : v) s.record(x);
  const LatencySummary r = s.summary();
  EXPECT_EQ(r.count, 1001u);
  EXPECT_EQ(r.p50, 500.0);
  EXPECT_EQ(r.p99, 990.0);
  EXPECT_EQ(r.p999, 999.0);
  EXPECT_EQ(r.max, 1000.0);
  EXPECT_EQ(s.total(), 1001u);
  // Summarizing does not disturb the window: the same again.
  const LatencySummary again = s.summary();
  EXPECT_EQ(again.p50, 500.0);
  EXPECT_EQ(again.p99, 990.0);
  // A single sample is every percentile.
  LatencyStats one(8);
  one.record(42.0);
  EXPECT_EQ(one.summary().p50, 42.0);
  EXPECT_EQ(one.summary().p999, 42.0);
}

TEST(LatencyStats, PercentilesCoverTheWindowTheMaximumEverything) {
  LatencyStats s(100);
  s.record(1e6);  // an early outlier, long out of the window
  for (int i = 0; i < 999; ++i) s.record(i);
  const LatencySummary r = s.summary();
  EXPECT_EQ(r.count, 100u);  // the window
  EXPECT_EQ(s.total(), 1000u);
  // Window: 899 .. 998; ranks round(q * 99).
  EXPECT_EQ(r.p50, 949.0);
  EXPECT_EQ(r.p99, 997.0);
  EXPECT_EQ(r.p999, 998.0);
  EXPECT_EQ(r.max, 1e6);  // since construction, not only the window
}

TEST(LatencyStats, ResetForgetsEverything) {
  LatencyStats s(10);
  for (int i = 0; i < 25; ++i) s.record(100.0 + i);
  s.reset();
  EXPECT_EQ(s.summary().count, 0u);
  EXPECT_EQ(s.summary().max, 0.0);
  EXPECT_EQ(s.total(), 0u);
  s.record(3.0);
  s.record(1.0);
  s.record(2.0);
  const LatencySummary r = s.summary();
  EXPECT_EQ(r.count, 3u);
  EXPECT_EQ(r.p50, 2.0);
  EXPECT_EQ(r.max, 3.0);
}

TEST(LatencyStats, RecordingAndSummarizingDoNotAllocate) {
  AFTC_SKIP_UNLESS_MALLOC_COUNTED();
  LatencyStats s(4096);
  for (int i = 0; i < 100; ++i) s.record(i);
  long allocations = 0;
  LatencySummary r;
  {
    test::AllocationCounter counter;
    for (int i = 0; i < 10000; ++i) s.record(1e-6 * (i % 977));
    r = s.summary();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(r.count, 4096u);
}
