// The loop-rate measurement of the nodes' health (components/common/rate_meter.hpp).
#include <gtest/gtest.h>

#include "common/rate_meter.hpp"

namespace aftc::app {
namespace {

constexpr long long kMs = 1000000LL;

TEST(RateMeter, EventsPerSecondOverTheWindow) {
  RateMeter m;
  m.restart(5 * kMs);
  m.count(100);
  EXPECT_EQ(m.events(), 100u);
  const auto r = m.close(105 * kMs);
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(*r, 1000.0);
}

TEST(RateMeter, EachReadingStartsTheNextWindow) {
  RateMeter m;
  m.restart(0);
  for (int i = 0; i < 30; ++i) m.count();
  ASSERT_TRUE(m.close(100 * kMs).has_value());
  EXPECT_EQ(m.events(), 0u);
  m.count(50);
  const auto r = m.close(200 * kMs);
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(*r, 500.0);
}

TEST(RateMeter, AWindowWithoutEventsOrLengthGivesNoReading) {
  RateMeter m;
  m.restart(10 * kMs);
  EXPECT_FALSE(m.close(110 * kMs).has_value()) << "no events";
  m.count(3);
  EXPECT_FALSE(m.close(110 * kMs).has_value()) << "no length";
  m.count(3);
  const auto r = m.close(113 * kMs);
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(*r, 1000.0);
}

TEST(RateMeter, RestartDropsTheEventsCounted) {
  RateMeter m;
  m.restart(0);
  m.count(1000);
  m.restart(50 * kMs);
  m.count(10);
  const auto r = m.close(60 * kMs);
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(*r, 1000.0);
}

}  // namespace
}  // namespace aftc::app
