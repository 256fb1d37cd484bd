// The plant's real-time schedule (components/plant/realtime_schedule.hpp): a plant that falls
// behind gives the controller its full budget from each sample's publication, catches up short
// lags and re-anchors long ones.
#include <gtest/gtest.h>

#include "plant/realtime_schedule.hpp"

using aftc::plant::RealtimeSchedule;

namespace {
constexpr long long kMs = 1000000;  // 1 ms in ns (the period at 1 kHz)
constexpr long long kStart = 5000 * kMs;
}  // namespace

TEST(RealtimeSchedule, OnTimeSamplesAreDueEveryPeriodWithTheBudgetAfterIt) {
  RealtimeSchedule s(1e-3, 0.8, 20);
  s.start(0, kStart);
  EXPECT_EQ(s.due_ns(0), kStart);
  EXPECT_EQ(s.due_ns(7), kStart + 7 * kMs);
  // Step 2 done 0.3 ms after sample 2 was due: sample 3 waits for its tick.
  EXPECT_EQ(s.publish_at_ns(3, kStart + 2 * kMs + 300000), kStart + 3 * kMs);
  // Published 20 us after its tick: command 3 is awaited until 0.8 ms after the publication.
  EXPECT_EQ(s.command_deadline_ns(3, kStart + 3 * kMs + 20000), kStart + 3 * kMs + 820000);
  // Published early (cannot happen, but the due time bounds it from below).
  EXPECT_EQ(s.command_deadline_ns(3, kStart), kStart + 3 * kMs + 800000);
  EXPECT_EQ(s.overruns(), 0u);
  EXPECT_EQ(s.late_publications(), 0u);
  // Step 3 done 0.9 ms after sample 4 was due: published late (beyond the 0.8 ms budget).
  EXPECT_EQ(s.publish_at_ns(4, kStart + 4 * kMs + 900000), kStart + 4 * kMs + 900000);
  EXPECT_EQ(s.late_publications(), 1u);
}

TEST(RealtimeSchedule, AShortStallIsCaughtUpWithoutCountingTheControllerLate) {
  RealtimeSchedule s(1e-3, 0.8, 20);
  s.start(0, kStart);
  // The plant stalled 6 ms: step 10 ends when sample 11 was due 6 ms ago. It is published now...
  const long long now = kStart + 17 * kMs;
  const long long published = s.publish_at_ns(11, now);
  EXPECT_EQ(published, now);
  // ...and the controller still has 0.8 ms from then (from the tick, the budget was long gone).
  EXPECT_EQ(s.command_deadline_ns(11, published), now + 800000);
  EXPECT_LT(s.due_ns(11) + 800000, now);
  // The schedule is kept: later samples are due on the old ticks until the plant has caught up.
  EXPECT_EQ(s.due_ns(12), kStart + 12 * kMs);
  EXPECT_EQ(s.overruns(), 0u);
  // The plant's own miss is counted (not the controller's): sample 11 went out 6 ms late.
  EXPECT_EQ(s.late_publications(), 1u);
}

TEST(RealtimeSchedule, ALongStallReAnchorsTheScheduleAndIsCounted) {
  RealtimeSchedule s(1e-3, 0.8, 20);
  s.start(0, kStart);
  const long long now = kStart + 2500 * kMs;  // frozen for 2.5 s at sample 100
  EXPECT_EQ(s.publish_at_ns(100, now), now);
  EXPECT_EQ(s.overruns(), 1u);
  EXPECT_EQ(s.last_overrun_ns(), now);
  EXPECT_EQ(s.due_ns(100), now);
  EXPECT_EQ(s.due_ns(101), now + kMs);
  // Back on time: no more overruns.
  EXPECT_EQ(s.publish_at_ns(101, now + 400000), now + kMs);
  EXPECT_EQ(s.overruns(), 1u);
  // Exactly at the bound (20 periods late) it still catches up.
  EXPECT_EQ(s.publish_at_ns(102, now + 22 * kMs), now + 22 * kMs);
  EXPECT_EQ(s.overruns(), 1u);
  EXPECT_EQ(s.due_ns(103), now + 3 * kMs);
}

TEST(RealtimeSchedule, StartsAtAnySampleIndex) {
  RealtimeSchedule s(0.5e-3, 0.5, 20);  // 2 kHz
  s.start(40, kStart);
  EXPECT_EQ(s.due_ns(40), kStart);
  EXPECT_EQ(s.due_ns(42), kStart + kMs);
  EXPECT_EQ(s.command_deadline_ns(42, kStart + kMs), kStart + kMs + 250000);
}
