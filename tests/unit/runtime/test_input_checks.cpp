// The rules for samples and commands from the wire (aftc/runtime/input_checks.hpp): what is
// rejected, where the limits lie, and how commands are clamped.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "aftc/runtime/input_checks.hpp"

using namespace aftc;

namespace {
const InputLimits kDefault;
/// The rule's answer for a measurement: "" if accepted, else its reason (the only place the
/// tests below call the rule).
std::string problem(const std::array<double, 4>& y, const InputLimits& l = kDefault) {
  const Status s = check_measurement(y, l);
  if (!s) {
    EXPECT_EQ(s.code, StatusCode::kInvalidInput);
  }
  return s.reason;
}
}  // namespace

TEST(InputChecks, PlausibleMeasurementsPass) {
  EXPECT_EQ(problem({0.0, 0.0, 0.0, 0.0}), "");
  EXPECT_EQ(problem({1.2, -0.4, 0.05, -0.07}), "");
  // The limits themselves are allowed.
  EXPECT_EQ(problem({20.0, -10.0, 0.3, -0.3}), "");
  EXPECT_EQ(problem({-20.0, 10.0, -0.3, 0.3}), "");
}

TEST(InputChecks, NonFiniteValuesAreRejectedInAnyPosition) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    std::array<double, 4> y{0.1, 0.01, 0.01, 0.01};
    y[i] = nan;
    EXPECT_EQ(problem(y), "not a finite number") << i;
    y[i] = -inf;
    EXPECT_EQ(problem(y), "not a finite number") << i;
  }
}

TEST(InputChecks, ValuesBeyondThePhysicalLimitsAreRejected) {
  EXPECT_EQ(problem({20.001, 0.0, 0.0, 0.0}), "heave velocity beyond 20 m/s");
  EXPECT_EQ(problem({-25.0, 0.0, 0.0, 0.0}), "heave velocity beyond 20 m/s");
  EXPECT_EQ(problem({0.0, 10.001, 0.0, 0.0}), "pitch rate beyond 10 rad/s");
  EXPECT_EQ(problem({0.0, -12.0, 0.0, 0.0}), "pitch rate beyond 10 rad/s");
  EXPECT_EQ(problem({0.0, 0.0, 0.301, 0.0}), "deflection beyond the physical travel");
  EXPECT_EQ(problem({0.0, 0.0, 0.0, -0.31}), "deflection beyond the physical travel");
  // Non-finite is named first, then the checks in the order of y.
  EXPECT_EQ(problem({30.0, 30.0, 1.0, std::nan("")}), "not a finite number");
  EXPECT_EQ(problem({30.0, 30.0, 1.0, 0.0}), "heave velocity beyond 20 m/s");
  EXPECT_EQ(problem({0.0, 30.0, 1.0, 0.0}), "pitch rate beyond 10 rad/s");
  // Other limits are honoured.
  InputLimits tight;
  tight.max_deflection_m = 0.1;
  tight.max_heave_velocity_m_s = 2.0;
  EXPECT_EQ(problem({0.0, 0.0, 0.15, 0.0}, tight), "deflection beyond the physical travel");
  EXPECT_FALSE(problem({3.0, 0.0, 0.0, 0.0}, tight).empty());
  EXPECT_EQ(problem({0.0, 0.0, 0.15, 0.0}), "");
}

TEST(InputChecks, CommandsAreClampedToTheLimit) {
  std::array<double, 2> u{1500.0, -19999.0};
  EXPECT_FALSE(clamp_command(u, kDefault));
  EXPECT_EQ(u, (std::array<double, 2>{1500.0, -19999.0}));
  u = {20000.0, -20000.0};  // at the limit: kept
  EXPECT_FALSE(clamp_command(u, kDefault));
  EXPECT_EQ(u, (std::array<double, 2>{20000.0, -20000.0}));
  u = {25000.0, 100.0};
  EXPECT_TRUE(clamp_command(u, kDefault));
  EXPECT_EQ(u, (std::array<double, 2>{20000.0, 100.0}));
  u = {0.0, -1e9};
  EXPECT_TRUE(clamp_command(u, kDefault));
  EXPECT_EQ(u, (std::array<double, 2>{0.0, -20000.0}));
  InputLimits small;
  small.command_limit_n = 500.0;
  u = {600.0, -700.0};
  EXPECT_TRUE(clamp_command(u, small));
  EXPECT_EQ(u, (std::array<double, 2>{500.0, -500.0}));
}
