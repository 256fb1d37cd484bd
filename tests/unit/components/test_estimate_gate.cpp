// The controller's estimate rule (components/controller/estimate_gate.hpp): fresh within the
// staleness bound, lost beyond it, compensation back only after the settling streak.
#include <gtest/gtest.h>

#include "controller/estimate_gate.hpp"

using aftc::controller::EstimateGate;
using Change = EstimateGate::Change;

TEST(EstimateGate, FreshEstimatesMayBeUsedAndCompensate) {
  EstimateGate g(5, 500);
  for (unsigned long long k = 1; k < 100; ++k) {
    const auto v = g.update(k, true, k - 1);
    EXPECT_TRUE(v.fresh && v.valid) << k;
    EXPECT_EQ(v.change, Change::None);
  }
  // Exactly 5 samples old is still fresh; 6 is not.
  EXPECT_TRUE(g.update(105, true, 100).fresh);
  EXPECT_FALSE(g.update(106, true, 100).fresh);
}

TEST(EstimateGate, NoEstimateAtTheStartOfARunIsNotALoss) {
  EstimateGate g(5, 500);
  for (unsigned long long k = 1; k <= 5; ++k) {
    const auto v = g.update(k, false, 0);
    EXPECT_FALSE(v.valid);
    EXPECT_EQ(v.change, Change::None) << k;
  }
  EXPECT_FALSE(g.lost());
  EXPECT_EQ(g.update(6, false, 0).change, Change::Lost);
  EXPECT_TRUE(g.lost());
}

TEST(EstimateGate, ALostObserverCompensatesAgainOnlyAfterTheSettlingStreak) {
  EstimateGate g(5, 3);
  EXPECT_TRUE(g.update(10, true, 9).valid);
  const auto lost = g.update(20, true, 9);  // 11 samples old
  EXPECT_EQ(lost.change, Change::Lost);
  EXPECT_FALSE(lost.valid);
  // Fresh again: usable at once for Controller I's bookkeeping, compensation after 3 in a row.
  auto v = g.update(21, true, 21);
  EXPECT_TRUE(v.fresh);
  EXPECT_FALSE(v.valid);
  EXPECT_FALSE(g.update(22, true, 22).valid);
  // A stale sample in between restarts the streak.
  EXPECT_FALSE(g.update(40, true, 22).fresh);
  EXPECT_EQ(g.fresh_streak(), 0u);
  EXPECT_FALSE(g.update(41, true, 41).valid);
  EXPECT_FALSE(g.update(42, true, 42).valid);
  v = g.update(43, true, 43);
  EXPECT_EQ(v.change, Change::Settled);
  EXPECT_TRUE(v.valid);
  EXPECT_FALSE(g.lost());
  g.update(60, false, 43);
  g.reset();
  EXPECT_FALSE(g.lost());
  EXPECT_TRUE(g.update(61, true, 61).valid);
}
