#include <gtest/gtest.h>

#include "aftc/runtime/deadline_monitor.hpp"

namespace aftc {
namespace {

constexpr long long kMs = 1000000;

TEST(DeadlineMonitor, CountsEachGapLongerThanTheDeadlineOnce) {
  DeadlineMonitor m;
  m.arm(3 * kMs);
  long long t = 100 * kMs;
  for (int i = 0; i < 10; ++i) m.arrived(t += kMs);  // 1 ms apart: no miss
  EXPECT_EQ(m.misses(t), 0u);
  m.arrived(t += 3 * kMs);  // exactly the deadline: not longer
  EXPECT_EQ(m.misses(t), 0u);
  m.arrived(t += 3 * kMs + 1);  // just longer
  EXPECT_EQ(m.misses(t), 1u);
  m.arrived(t += 200 * kMs);  // a long gap is one miss, not one per deadline period
  EXPECT_EQ(m.misses(t), 2u);
  EXPECT_EQ(m.longest_gap_ns(t), 200 * kMs);
}

TEST(DeadlineMonitor, AnOpenGapCountsOnceAndStaysOneWhenItCloses) {
  DeadlineMonitor m;
  m.arm(3 * kMs);
  m.arrived(10 * kMs);
  EXPECT_EQ(m.misses(12 * kMs), 0u);
  EXPECT_EQ(m.misses(14 * kMs), 1u);   // silent for 4 ms: a miss while it lasts
  EXPECT_EQ(m.misses(500 * kMs), 1u);  // still the same one
  EXPECT_EQ(m.longest_gap_ns(500 * kMs), 490 * kMs);
  m.arrived(600 * kMs);
  EXPECT_EQ(m.misses(600 * kMs), 1u);
  EXPECT_EQ(m.misses(601 * kMs), 1u);
}

TEST(DeadlineMonitor, NothingBeforeTheFirstArrivalNorAfterDisarm) {
  DeadlineMonitor m;
  m.arm(3 * kMs);
  EXPECT_EQ(m.misses(1000 * kMs), 0u);  // the stream has not begun
  m.arrived(1000 * kMs);
  m.arrived(1010 * kMs);
  EXPECT_EQ(m.misses(1010 * kMs), 1u);
  m.disarm();  // the run ended: the silence after its last sample is no miss
  EXPECT_FALSE(m.armed());
  EXPECT_EQ(m.misses(5000 * kMs), 1u);
  m.arrived(6000 * kMs);  // disarmed: not counted
  EXPECT_EQ(m.misses(6000 * kMs), 1u);
  m.arm(3 * kMs);  // a new run: counts restart
  EXPECT_EQ(m.misses(6000 * kMs), 0u);
}

TEST(DeadlineMonitor, NeverArmedIsNotApplicable) {
  DeadlineMonitor m;
  m.arrived(1);
  m.arrived(1000 * kMs);
  EXPECT_FALSE(m.armed());
  EXPECT_EQ(m.misses(2000 * kMs), 0u);
  EXPECT_EQ(m.longest_gap_ns(2000 * kMs), 0);
}

}  // namespace
}  // namespace aftc
