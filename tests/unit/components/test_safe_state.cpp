// The plant's rule for a silent controller (components/plant/safe_state.hpp).
#include <gtest/gtest.h>

#include "plant/safe_state.hpp"

using aftc::plant::SafeStateRule;
using Command = SafeStateRule::Command;
using Change = SafeStateRule::Change;

TEST(SafeStateRule, ZeroForceFromTheFifthPeriodWithoutACommandUntilOneArrives) {
  SafeStateRule r(5);
  for (int i = 1; i <= 4; ++i) {
    const auto v = r.update(Command::Missing);
    EXPECT_FALSE(v.safe_state) << i;  // held: the previous command goes on
    EXPECT_EQ(v.change, Change::None);
  }
  auto v = r.update(Command::Missing);
  EXPECT_TRUE(v.safe_state);
  EXPECT_EQ(v.change, Change::Entered);
  v = r.update(Command::Missing);
  EXPECT_TRUE(v.safe_state);
  EXPECT_EQ(v.change, Change::None);  // entered once
  v = r.update(Command::Valid);
  EXPECT_FALSE(v.safe_state);
  EXPECT_EQ(v.change, Change::Left);
  EXPECT_EQ(r.missing_streak(), 0u);
}

TEST(SafeStateRule, ARejectedCommandNeitherCountsNorEndsASilence) {
  SafeStateRule r(3);
  r.update(Command::Missing);
  r.update(Command::Missing);
  EXPECT_FALSE(r.update(Command::Rejected).safe_state);
  EXPECT_EQ(r.missing_streak(), 2u);
  EXPECT_TRUE(r.update(Command::Missing).safe_state);
  EXPECT_TRUE(r.update(Command::Rejected).safe_state);  // still silent: no valid command
  EXPECT_EQ(r.update(Command::Valid).change, Change::Left);
}

TEST(SafeStateRule, ValidCommandsResetTheCountAndResetClearsIt) {
  SafeStateRule r(2);
  r.update(Command::Missing);
  r.update(Command::Valid);
  EXPECT_FALSE(r.update(Command::Missing).safe_state);  // the count started again
  EXPECT_TRUE(r.update(Command::Missing).safe_state);
  r.reset();
  EXPECT_FALSE(r.safe_state());
  EXPECT_FALSE(r.update(Command::Missing).safe_state);
}
