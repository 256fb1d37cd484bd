// The controller's estimate rule (components/controller/estimate_gate.hpp): fresh within the
// staleness bound, lost beyond it; compensation back at once for estimates that come back
// unbroken, else only after the settling streak.
#include <gtest/gtest.h>

#include "controller/estimate_gate.hpp"

using aftc::controller::EstimateGate;
using Change = EstimateGate::Change;

TEST(EstimateGate, FreshEstimatesMayBeUsedAndCompensate) {
  EstimateGate g(5, 500);
  for (unsigned long long k = 1; k < 100; ++k) {
    const auto v = g.update(k, true, k - 1, 0);
    EXPECT_TRUE(v.fresh && v.valid) << k;
    EXPECT_EQ(v.change, Change::None);
  }
  // Exactly 5 samples old is still fresh; 6 is not.
  EXPECT_TRUE(g.update(105, true, 100, 0).fresh);
  EXPECT_FALSE(g.update(106, true, 100, 0).fresh);
}

TEST(EstimateGate, NoEstimateAtTheStartOfARunIsNotALoss) {
  EstimateGate g(5, 500);
  for (unsigned long long k = 1; k <= 5; ++k) {
    const auto v = g.update(k, false, 0, 0);
    EXPECT_FALSE(v.valid);
    EXPECT_EQ(v.change, Change::None) << k;
  }
  EXPECT_FALSE(g.lost());
  EXPECT_EQ(g.update(6, false, 0, 0).change, Change::Lost);
  EXPECT_TRUE(g.lost());
  // Estimates that first come now have no stretch from before the loss: they must settle.
  EXPECT_FALSE(g.update(7, true, 7, 0).valid);
}

TEST(EstimateGate, ARestartedObserverCompensatesAgainOnlyAfterTheSettlingStreak) {
  EstimateGate g(5, 3);
  EXPECT_TRUE(g.update(10, true, 9, 0).valid);
  const auto lost = g.update(20, true, 9, 0);  // 11 samples old
  EXPECT_EQ(lost.change, Change::Lost);
  EXPECT_FALSE(lost.valid);
  // Fresh again from a new stretch (samples 10..20 never estimated): usable for Controller I's
  // bookkeeping at once, compensation after 3 in a row.
  auto v = g.update(21, true, 21, 21);
  EXPECT_TRUE(v.fresh);
  EXPECT_FALSE(v.valid);
  EXPECT_FALSE(g.update(22, true, 22, 21).valid);
  // A stale sample in between restarts the streak.
  EXPECT_FALSE(g.update(40, true, 22, 21).fresh);
  EXPECT_EQ(g.fresh_streak(), 0u);
  EXPECT_FALSE(g.update(41, true, 41, 41).valid);
  EXPECT_FALSE(g.update(42, true, 42, 41).valid);
  v = g.update(43, true, 43, 41);
  EXPECT_EQ(v.change, Change::Settled);
  EXPECT_TRUE(v.valid);
  EXPECT_FALSE(g.lost());
  g.update(60, false, 43, 41);
  g.reset();
  EXPECT_FALSE(g.lost());
  EXPECT_TRUE(g.update(61, true, 61, 61).valid);
}

TEST(EstimateGate, ALateObserverWhoseEstimatesComeBackUnbrokenCompensatesAtOnce) {
  EstimateGate g(4, 500);
  EXPECT_TRUE(g.update(100, true, 99, 0).valid);
  EXPECT_EQ(g.update(105, true, 100, 0).change, Change::Lost);  // 5 samples old
  EXPECT_FALSE(g.update(106, true, 100, 0).valid);
  // Its estimates 101..107 arrive together: the same stretch since sample 0, spanning the loss.
  const auto v = g.update(107, true, 107, 0);
  EXPECT_EQ(v.change, Change::Resumed);
  EXPECT_TRUE(v.fresh && v.valid);
  EXPECT_FALSE(g.lost());
  // A stretch that began after the newest estimate before a loss is a restart: it settles.
  EXPECT_EQ(g.update(120, true, 107, 0).change, Change::Lost);
  EXPECT_FALSE(g.update(121, true, 121, 108).valid);
  EXPECT_TRUE(g.lost());
}
