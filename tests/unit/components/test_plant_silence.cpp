// The observer's and controller's rule for a silent plant (components/common/plant_silence.hpp):
// silent after 5 loop periods without a sample in real time (10 periods and at least 100 ms in
// lockstep), once a sample was seen; due at the moment the bound passes.
#include <gtest/gtest.h>

#include <spdlog/spdlog.h>

#include "common/plant_silence.hpp"

using aftc::app::PlantSilence;

namespace {
constexpr long long kMs = 1000000;  // ns
constexpr long long kT0 = 7000 * kMs;

class PlantSilenceTest : public testing::Test {
 protected:
  void SetUp() override { spdlog::set_level(spdlog::level::off); }  // the rule logs its changes
  void TearDown() override { spdlog::set_level(spdlog::level::info); }
};
}  // namespace

TEST_F(PlantSilenceTest, TheBoundIsFivePeriodsInRealTimeAndTenButAtLeast100MsInLockstep) {
  EXPECT_DOUBLE_EQ(PlantSilence(1000.0).bound_s(), 0.005);
  EXPECT_DOUBLE_EQ(PlantSilence(5000.0).bound_s(), 0.001);
  EXPECT_DOUBLE_EQ(PlantSilence(10.0).bound_s(), 0.5);
  auto lockstep = [](double rate_hz) {
    PlantSilence s(rate_hz);
    s.set_realtime(false);
    return s.bound_s();
  };
  EXPECT_DOUBLE_EQ(lockstep(1000.0), 0.1);
  EXPECT_DOUBLE_EQ(lockstep(100.0), 0.1);
  EXPECT_DOUBLE_EQ(lockstep(50.0), 0.2);
  EXPECT_DOUBLE_EQ(lockstep(10.0), 1.0);
}

TEST_F(PlantSilenceTest, DueTheMomentTheBoundPassesAndOnlyUntilDeclared) {
  PlantSilence s(1000.0);
  EXPECT_EQ(s.silent_at_ns(0), 0);  // no sample yet: nothing to wait for
  EXPECT_EQ(s.silent_at_ns(kT0), kT0 + 5 * kMs + 1);
  EXPECT_FALSE(s.declare_due(kT0 + 5 * kMs, kT0));
  EXPECT_TRUE(s.declare_due(kT0 + 5 * kMs + 1, kT0));
  // A node's wake-up: the earlier of its own time (the health) and the bound.
  EXPECT_EQ(s.wake_ns(kT0 + 100 * kMs, kT0), kT0 + 5 * kMs + 1);
  EXPECT_EQ(s.wake_ns(kT0 + 2 * kMs, kT0), kT0 + 2 * kMs);
  EXPECT_EQ(s.wake_ns(kT0 + 100 * kMs, 0), kT0 + 100 * kMs);
  // Declared: no longer due (the health says it; the next wake-up is the node's own).
  ASSERT_TRUE(s.update(kT0 + 5 * kMs + 1, kT0, 41, "no commands"));
  EXPECT_TRUE(s.silent());
  EXPECT_FALSE(s.declare_due(kT0 + 50 * kMs, kT0));
  EXPECT_EQ(s.wake_ns(kT0 + 100 * kMs, kT0), kT0 + 100 * kMs);
  // The samples are back: due again 5 periods after the newest.
  ASSERT_FALSE(s.update(kT0 + 60 * kMs, kT0 + 59 * kMs, 42, "no commands"));
  EXPECT_EQ(s.silent_at_ns(kT0 + 59 * kMs), kT0 + 64 * kMs + 1);
}

TEST_F(PlantSilenceTest, SilentOnlyBeyondTheBoundAfterASample) {
  PlantSilence s(1000.0);
  s.set_realtime(false);  // lockstep: 100 ms
  // No sample yet (before a run's first one): never silent, however long.
  EXPECT_FALSE(s.update(kT0 + 10000 * kMs, 0, 0, "no commands"));
  // Exactly at the bound: not yet; just beyond: silent.
  EXPECT_FALSE(s.update(kT0 + 100 * kMs, kT0, 41, "no commands"));
  EXPECT_TRUE(s.update(kT0 + 100 * kMs + 1000, kT0, 41, "no commands"));
  EXPECT_TRUE(s.update(kT0 + 250 * kMs, kT0, 42, "no commands"));
  EXPECT_EQ(s.detail(), "no samples from the plant for 0.250 s (last sample 42): no commands");
  // A sample again: not silent; the detail of the last silence stays for the record.
  EXPECT_FALSE(s.update(kT0 + 251 * kMs, kT0 + 250 * kMs, 43, "no commands"));
  EXPECT_EQ(s.detail(), "no samples from the plant for 0.250 s (last sample 42): no commands");
  // Real time: 5 periods.
  s.set_realtime(true);
  EXPECT_FALSE(s.update(kT0 + 255 * kMs, kT0 + 250 * kMs, 43, "no commands"));
  EXPECT_TRUE(s.update(kT0 + 256 * kMs, kT0 + 250 * kMs, 43, "no commands"));
  EXPECT_EQ(s.detail(), "no samples from the plant for 0.006 s (last sample 43): no commands");
  // A long silence at a slow rate: the bound is 5 periods there.
  PlantSilence slow(20.0);  // 0.25 s
  EXPECT_FALSE(slow.update(kT0 + 200 * kMs, kT0, 7, "no estimates"));
  EXPECT_TRUE(slow.update(kT0 + 12500 * kMs, kT0, 7, "no estimates"));
  EXPECT_EQ(slow.detail(), "no samples from the plant for 12.500 s (last sample 7): no estimates");
}

// A silence of more than a day keeps every digit of its seconds in the detail.
TEST_F(PlantSilenceTest, LongSilencesAreReportedWithAllTheirDigits) {
  PlantSilence s(1000.0);
  ASSERT_TRUE(s.update(kT0 + 123456 * 1000 * kMs, kT0, 5, "no commands"));
  EXPECT_NE(s.detail().find("for 123456"), std::string::npos) << s.detail();  // "for 12345 s"
}

// A sample ends a declared silence at once: the bound is armed again from it, so a plant lost
// right after a short silence is declared 5 periods after its last sample, not at the next
// health update.
TEST_F(PlantSilenceTest, ASampleEndsTheSilenceAndArmsTheBoundAgain) {
  PlantSilence s(1000.0);
  ASSERT_TRUE(s.update(kT0 + 6 * kMs, kT0, 41, "no commands"));
  EXPECT_EQ(s.silent_at_ns(kT0), 0);  // declared: not due again
  s.sample_handled();                  // sample 42 at kT0 + 7 ms
  EXPECT_FALSE(s.silent());
  EXPECT_EQ(s.silent_at_ns(kT0 + 7 * kMs), kT0 + 12 * kMs + 1);
  EXPECT_TRUE(s.declare_due(kT0 + 12 * kMs + 1, kT0 + 7 * kMs));
  ASSERT_TRUE(s.update(kT0 + 13 * kMs, kT0 + 7 * kMs, 42, "no commands"));
  EXPECT_EQ(s.detail(), "no samples from the plant for 0.006 s (last sample 42): no commands");
  s.sample_handled();
  s.sample_handled();  // no silence to end: nothing changes
  EXPECT_FALSE(s.silent());
}
