// The observer's and controller's rule for a silent plant (components/common/plant_silence.hpp):
// silent after 10 loop periods and at least 100 ms without a sample, once a sample was seen.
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

TEST_F(PlantSilenceTest, TheBoundIsTenPeriodsButAtLeast100Ms) {
  EXPECT_DOUBLE_EQ(PlantSilence(1000.0).bound_s(), 0.1);
  EXPECT_DOUBLE_EQ(PlantSilence(100.0).bound_s(), 0.1);
  EXPECT_DOUBLE_EQ(PlantSilence(50.0).bound_s(), 0.2);
  EXPECT_DOUBLE_EQ(PlantSilence(10.0).bound_s(), 1.0);
}

TEST_F(PlantSilenceTest, SilentOnlyBeyondTheBoundAfterASample) {
  PlantSilence s(1000.0);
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
  // A long silence at a slow rate: the bound is 10 periods there.
  PlantSilence slow(20.0);  // 0.5 s
  EXPECT_FALSE(slow.update(kT0 + 400 * kMs, kT0, 7, "no estimates"));
  EXPECT_TRUE(slow.update(kT0 + 12500 * kMs, kT0, 7, "no estimates"));
  EXPECT_EQ(slow.detail(), "no samples from the plant for 12.500 s (last sample 7): no estimates");
}

// The detail cuts the seconds to 5 characters (std::to_string(s).substr(0, 5)): from 100000 s
// on the integer part is longer than that and loses digits, 123456 s reads "12345 s". Enable
// when the silence is formatted whole.
TEST_F(PlantSilenceTest, LongSilencesAreReportedWithAllTheirDigits) {
  PlantSilence s(1000.0);
  ASSERT_TRUE(s.update(kT0 + 123456 * 1000 * kMs, kT0, 5, "no commands"));
  EXPECT_NE(s.detail().find("for 123456"), std::string::npos) << s.detail();  // "for 12345 s"
}
