// Actuator fault schedule: the paper's bump-road fault (triangle, RMS 5.7276 units), loss of
// effectiveness, stuck actuators, clear, validation, run-time add() ordering and allocation.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <string>
#include <vector>

#include "aftc/runtime/fault_schedule.hpp"
#include "../alloc_counter.hpp"

using namespace aftc;

namespace {

constexpr double kFaultUnitN = 50.0;  // M: one paper fault unit [N]

using aftc::test::AllocationCounter;

FaultEvent event(double t, Actuator a, FaultKind k, double value = 0.0) {
  FaultEvent e;
  e.time_s = t;
  e.actuator = a;
  e.kind = k;
  e.value = value;
  return e;
}

/// The paper's bump-road fault on both actuators: slope +5 units/s from 0.3 s, -5 from 3 s,
/// 0 from 5.7 s (given out of order to exercise the sort).
std::vector<FaultEvent> paper_bump_fault() {
  return {event(3.0, Actuator::Both, FaultKind::Ramp, -5 * kFaultUnitN),
          event(0.3, Actuator::Both, FaultKind::Ramp, 5 * kFaultUnitN),
          event(5.7, Actuator::Both, FaultKind::Ramp, 0.0)};
}

}  // namespace

TEST(FaultSchedule, NamesRoundTrip) {
  for (Actuator a : {Actuator::Front, Actuator::Rear, Actuator::Both}) {
    const std::optional<Actuator> parsed = parse_actuator(to_string(a));
    ASSERT_TRUE(parsed);
    EXPECT_EQ(*parsed, a);
  }
  for (FaultKind k : {FaultKind::Ramp, FaultKind::Offset, FaultKind::Loss, FaultKind::Stuck, FaultKind::Clear}) {
    const std::optional<FaultKind> parsed = parse_fault_kind(to_string(k));
    ASSERT_TRUE(parsed);
    EXPECT_EQ(*parsed, k);
  }
  EXPECT_EQ(parse_actuator("Front"), Actuator::Front);
  EXPECT_FALSE(parse_actuator("middle"));
  EXPECT_FALSE(parse_fault_kind("drift"));
  EXPECT_STREQ(to_string(FaultKind::Stuck), "stuck");
  EXPECT_STREQ(to_string(Actuator::Both), "both");
}

TEST(FaultSchedule, PaperBumpFaultTriangle) {
  ActuatorFaults faults(paper_bump_fault());
  const std::array<double, 2> u{120.0, -35.0};  // the fault is additive: independent of u
  double sum_sq = 0, peak = 0;
  const int n = 10000;  // 10 s at 1 kHz
  for (int k = 0; k < n; ++k) {
    const double t = k * 1e-3;
    faults.advance_to(t, u);
    const std::array<double, 2> f = faults.applied(u, t);
    const double units_front = (f[0] - u[0]) / kFaultUnitN, units_rear = (f[1] - u[1]) / kFaultUnitN;
    ASSERT_NEAR(units_front, units_rear, 1e-12) << "same fault on both actuators, t = " << t;
    sum_sq += units_front * units_front;
    peak = std::max(peak, units_front);
  }
  EXPECT_NEAR(std::sqrt(sum_sq / n), 5.7276, 1e-3);  // the paper's RMS of the true fault
  EXPECT_NEAR(peak, 13.5, 1e-9);                     // 675 N at 3 s
  EXPECT_FALSE(faults.any_active());                 // back to zero with slope 0 after 5.7 s
  EXPECT_EQ(faults.next_event_time(), std::numeric_limits<double>::infinity());

  // Exact values of the triangle, evaluated inside steps with applied(u, t).
  ActuatorFaults g(paper_bump_fault());
  const std::array<double, 2> zero{0.0, 0.0};
  g.advance_to(0.2, zero);
  EXPECT_EQ(g.applied(zero, 0.2)[0], 0.0);
  EXPECT_FALSE(g.any_active());
  EXPECT_DOUBLE_EQ(g.next_event_time(), 0.3);
  g.advance_to(1.0, zero);
  EXPECT_NEAR(g.applied(zero, 1.0)[0], 3.5 * kFaultUnitN, 1e-9);
  EXPECT_NEAR(g.applied(zero, 1.0005)[0], 3.5025 * kFaultUnitN, 1e-9);  // linear within a step
  EXPECT_TRUE(g.any_active());
  g.advance_to(3.0, zero);
  EXPECT_NEAR(g.offset(3.0)[1], 675.0, 1e-9);
  g.advance_to(4.0, zero);
  EXPECT_NEAR(g.offset(4.0)[0], 8.5 * kFaultUnitN, 1e-9);
  g.advance_to(6.0, zero);
  EXPECT_NEAR(g.offset(6.0)[0], 0.0, 1e-9);
  EXPECT_NEAR(g.offset(9.0)[0], 0.0, 1e-9);
}

TEST(FaultSchedule, LossOfEffectivenessScales) {
  ActuatorFaults faults({event(1.0, Actuator::Rear, FaultKind::Loss, 0.6),
                         event(2.0, Actuator::Rear, FaultKind::Offset, 40.0)});
  const std::array<double, 2> u{200.0, -300.0};
  faults.advance_to(0.5, u);
  EXPECT_EQ(faults.applied(u, 0.5)[1], -300.0);
  faults.advance_to(1.0, u);
  EXPECT_DOUBLE_EQ(faults.effectiveness(1), 0.6);
  EXPECT_DOUBLE_EQ(faults.effectiveness(0), 1.0);
  EXPECT_DOUBLE_EQ(faults.applied(u, 1.5)[1], 0.6 * -300.0);
  EXPECT_DOUBLE_EQ(faults.applied(u, 1.5)[0], 200.0);  // front untouched
  faults.advance_to(2.0, u);
  EXPECT_DOUBLE_EQ(faults.applied(u, 2.5)[1], 0.6 * -300.0 + 40.0);
  EXPECT_DOUBLE_EQ(faults.applied({0.0, 0.0}, 2.5)[1], 40.0);
  EXPECT_TRUE(faults.any_active());
}

TEST(FaultSchedule, StuckHoldsTheAppliedForceUntilClear) {
  ActuatorFaults faults({event(0.5, Actuator::Front, FaultKind::Ramp, 100.0),
                         event(1.0, Actuator::Front, FaultKind::Loss, 0.5),
                         event(2.0, Actuator::Front, FaultKind::Stuck),
                         event(2.5, Actuator::Front, FaultKind::Ramp, 1000.0),   // ignored while stuck
                         event(2.6, Actuator::Front, FaultKind::Offset, -50.0),  // ignored while stuck
                         event(3.0, Actuator::Both, FaultKind::Clear)});
  faults.advance_to(1.0, {300.0, 10.0});
  faults.advance_to(2.0, {300.0, 10.0});  // applied at 2 s: 0.5 * 300 + 100 * 1.5 = 300 N
  ASSERT_TRUE(faults.stuck(0));
  EXPECT_FALSE(faults.stuck(1));
  for (double t : {2.0, 2.2, 2.7, 2.99}) {
    faults.advance_to(t, {-500.0, 10.0});
    EXPECT_DOUBLE_EQ(faults.applied({-500.0, 10.0}, t)[0], 300.0) << "t = " << t;
    EXPECT_DOUBLE_EQ(faults.applied({-500.0, 10.0}, t)[1], 10.0);
  }
  EXPECT_TRUE(faults.any_active());
  faults.advance_to(3.0, {-500.0, 10.0});
  EXPECT_FALSE(faults.stuck(0));
  EXPECT_FALSE(faults.any_active());
  EXPECT_DOUBLE_EQ(faults.effectiveness(0), 1.0);
  EXPECT_EQ(faults.applied({-500.0, 10.0}, 3.5)[0], -500.0);
  EXPECT_EQ(faults.offset(7.0)[0], 0.0);
}

TEST(FaultSchedule, ClearResetsEverything) {
  ActuatorFaults faults({event(0.0, Actuator::Both, FaultKind::Ramp, 10.0),
                         event(0.0, Actuator::Rear, FaultKind::Loss, 0.0),
                         event(0.0, Actuator::Rear, FaultKind::Stuck),
                         event(1.0, Actuator::Both, FaultKind::Clear)});
  faults.advance_to(0.5, {1.0, 2.0});
  EXPECT_TRUE(faults.any_active());
  EXPECT_EQ(faults.applied({1.0, 2.0}, 0.5)[1], 0.0);  // stuck at 0 * 2 + 0 N
  faults.advance_to(1.0, {1.0, 2.0});
  EXPECT_FALSE(faults.any_active());
  const std::array<double, 2> f = faults.applied({1.0, 2.0}, 5.0);
  EXPECT_EQ(f[0], 1.0);
  EXPECT_EQ(f[1], 2.0);
}

TEST(FaultSchedule, SameTimeEventsKeepTheirOrder) {
  ActuatorFaults faults({event(1.0, Actuator::Front, FaultKind::Offset, 100.0),
                         event(0.5, Actuator::Front, FaultKind::Offset, 7.0),
                         event(1.0, Actuator::Front, FaultKind::Offset, 200.0)});
  faults.advance_to(1.0, {0.0, 0.0});
  EXPECT_EQ(faults.offset(1.0)[0], 200.0);  // stable sort: the later of the two 1 s events wins
}

TEST(FaultSchedule, InvalidEventsAreRejectedWithAReason) {
  auto reason = [](const FaultEvent& e) { return std::string(check_fault_event(e).reason); };
  EXPECT_TRUE(check_fault_event(event(0.0, Actuator::Both, FaultKind::Loss, 1.0)));
  EXPECT_TRUE(check_fault_event(event(2.0, Actuator::Front, FaultKind::Ramp, -250.0)));
  EXPECT_EQ(reason(event(-1.0, Actuator::Both, FaultKind::Clear)).rfind("time_s:", 0), 0u);
  EXPECT_EQ(reason(event(std::nan(""), Actuator::Both, FaultKind::Clear)).rfind("time_s:", 0), 0u);
  EXPECT_EQ(reason(event(1.0, Actuator::Both, FaultKind::Offset, std::numeric_limits<double>::infinity())).rfind("value:", 0), 0u);
  EXPECT_NE(reason(event(1.0, Actuator::Both, FaultKind::Loss, 1.5)).find("[0, 1]"), std::string::npos);
  EXPECT_EQ(check_fault_event(event(1.0, Actuator::Both, FaultKind::Loss, -0.1)).code, StatusCode::kInvalidInput);
  EXPECT_EQ(reason(event(1.0, static_cast<Actuator>(7), FaultKind::Ramp)).rfind("actuator:", 0), 0u);

  FaultEvent bad = event(1.0, Actuator::Rear, FaultKind::Loss, 2.0);
  bad.id = "cmd-17";
  try {
    ActuatorFaults faults({event(0.5, Actuator::Both, FaultKind::Ramp, 1.0), bad});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("#1"), std::string::npos) << what;
    EXPECT_NE(what.find("cmd-17"), std::string::npos) << what;
    EXPECT_NE(what.find("[0, 1]"), std::string::npos) << what;
  }
}

TEST(FaultSchedule, AddInsertsInTimeOrderAndRejectsThePast) {
  ActuatorFaults faults;
  faults.reserve(8);
  const std::array<double, 2> u{0.0, 0.0};
  EXPECT_EQ(faults.next_event_time(), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(faults.add(event(2.0, Actuator::Front, FaultKind::Offset, 20.0)));
  EXPECT_TRUE(faults.add(event(1.0, Actuator::Front, FaultKind::Offset, 10.0)));
  EXPECT_TRUE(faults.add(event(3.0, Actuator::Front, FaultKind::Offset, 30.0)));
  EXPECT_DOUBLE_EQ(faults.next_event_time(), 1.0);
  faults.advance_to(1.5, u);
  EXPECT_EQ(faults.offset(1.5)[0], 10.0);
  EXPECT_DOUBLE_EQ(faults.next_event_time(), 2.0);

  EXPECT_FALSE(faults.add(event(1.2, Actuator::Front, FaultKind::Offset, 99.0)));  // before 1.5 s
  EXPECT_FALSE(faults.add(event(2.5, Actuator::Front, FaultKind::Loss, 3.0)));     // invalid
  EXPECT_DOUBLE_EQ(faults.next_event_time(), 2.0);                                 // unchanged
  EXPECT_TRUE(faults.add(event(1.5, Actuator::Front, FaultKind::Offset, 15.0)));   // at the last time: ok
  EXPECT_DOUBLE_EQ(faults.next_event_time(), 1.5);
  EXPECT_TRUE(faults.add(event(2.0, Actuator::Front, FaultKind::Offset, 25.0)));   // after the 2 s one
  faults.advance_to(1.5, u);
  EXPECT_EQ(faults.offset(1.6)[0], 15.0);
  faults.advance_to(2.0, u);
  EXPECT_EQ(faults.offset(2.0)[0], 25.0);
  faults.advance_to(3.0, u);
  EXPECT_EQ(faults.offset(3.0)[0], 30.0);
  EXPECT_EQ(faults.offset(3.0)[1], 0.0);
}

TEST(FaultSchedule, RealTimePathsDoNotAllocate) {
  AFTC_SKIP_UNLESS_MALLOC_COUNTED();
  ActuatorFaults faults(paper_bump_fault());
  faults.reserve(16);
  FaultEvent command = event(4.0, Actuator::Rear, FaultKind::Loss, 0.8);
  command.id = "cmd-1";  // fits the small-string buffer
  const std::array<double, 2> u{10.0, 20.0};
  AllocationCounter counter;
  faults.advance_to(1.0, u);
  const bool added = faults.add(command);
  double last_rear = 0, last_offset = 0;
  for (int k = 1000; k < 6000; ++k) {
    const double t = k * 1e-3;
    faults.advance_to(t, u);
    last_rear = faults.applied(u, t)[1];
    last_offset = faults.offset(t)[0];
    (void)faults.next_event_time();
    (void)faults.any_active();
  }
  const long allocations = counter.count();
  EXPECT_TRUE(added);
  EXPECT_EQ(allocations, 0);
  EXPECT_DOUBLE_EQ(faults.effectiveness(1), 0.8);
  EXPECT_NEAR(last_rear, 0.8 * 20.0 + last_offset, 1e-9);  // same offset on both actuators
}
