// The wheelbase preview at run time: the delay tracker finds the wheelbase lag and tells a road
// that is not a wheelbase track, and the preview in Controller I withholds itself for the reasons
// it names, fades, and runs without allocating.
#include <gtest/gtest.h>

#include <random>

#include "aftc/runtime/controller_core.hpp"
#include "aftc/runtime/wheelbase_delay.hpp"
#include "../alloc_counter.hpp"
#include "../design_fixture.hpp"

using namespace aftc;

namespace {

/// Front: seeded white noise; rear: the front `lag` samples later (or independent noise).
DelayEstimate track(int lag, bool independent, double window_s = 1.0) {
  WheelbaseDelayTracker t(400, window_s, 1000.0);
  t.set_window(100, 200);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n;
  std::vector<double> front(5000);
  for (double& v : front) v = n(rng);
  for (std::size_t k = 0; k < front.size(); ++k) {
    const double rear = independent ? n(rng) : (k >= static_cast<std::size_t>(lag) ? front[k - lag] : 0.0);
    t.update(front[k], rear);
  }
  return t.estimate(0.5);
}

}  // namespace

TEST(WheelbaseDelay, FindsTheLagOfTheRearBehindTheFront) {
  const DelayEstimate e = track(137, false);
  EXPECT_TRUE(e.found);
  EXPECT_FALSE(e.same_time);
  EXPECT_NEAR(e.lag, 137.0, 0.5);
  EXPECT_GT(e.peak, 0.9);
}

TEST(WheelbaseDelay, ARearAtTheSameTimeOrIndependentIsNoTrack) {
  const DelayEstimate same = track(0, false);
  EXPECT_FALSE(same.found);
  EXPECT_TRUE(same.same_time);
  const DelayEstimate independent = track(137, true);
  EXPECT_FALSE(independent.found);
  EXPECT_FALSE(independent.same_time);
  const DelayEstimate outside = track(250, false);  // a lag outside the window searched
  EXPECT_FALSE(outside.found);
}

TEST(WheelbasePreviewCore, WithholdsForTheReasonsItNames) {
  const DesignResult& d = test::preview_design();
  PreviewConfig pc;
  pc.speed_m_s = 20.0;
  ControllerCore c(d, 1000.0, DiagnosisConfig{}, ControllerType::I, CompensationMode::Auto, IsolationConfig{}, pc);
  ASSERT_TRUE(c.has_preview());
  ControllerInput in;
  ControllerOutput out;
  ASSERT_TRUE(c.step(in, 0.0, out));
  EXPECT_EQ(out.preview_state, PreviewState::NoSpeed);  // the line does not reach back a wheelbase yet
  for (int k = 1; k < 500; ++k) ASSERT_TRUE(c.step(in, k * 1e-3, out));  // active after N + 2W = 147 samples
  EXPECT_EQ(out.preview_state, PreviewState::Active);
  EXPECT_DOUBLE_EQ(out.preview_weight, 1.0);  // faded in over 0.2 s
  in.estimate_valid = false;
  ASSERT_TRUE(c.step(in, 0.5, out));
  EXPECT_EQ(out.preview_state, PreviewState::NoEstimate);
  EXPECT_NEAR(out.preview_weight, 1.0 - 1.0 / 20, 1e-12);  // fading out over 0.02 s
  in.estimate_valid = true;
  c.set_type(ControllerType::Passive);
  ASSERT_TRUE(c.step(in, 0.501, out));
  EXPECT_EQ(out.preview_state, PreviewState::Passive);
  c.set_type(ControllerType::I);
  c.set_speed(0.0);
  ASSERT_TRUE(c.step(in, 0.502, out));
  EXPECT_EQ(out.preview_state, PreviewState::NoSpeed);
  c.set_speed(20.0);
  c.set_preview(false);
  ASSERT_TRUE(c.step(in, 0.503, out));
  EXPECT_EQ(out.preview_state, PreviewState::Off);
  // The comfort design without preview gains has none.
  ControllerCore plain(test::comfort_design(), 1000.0, DiagnosisConfig{});
  EXPECT_FALSE(plain.has_preview());
}

TEST(WheelbasePreviewCore, PreviewsTheRearWithoutAllocating) {
  AFTC_SKIP_UNLESS_MALLOC_COUNTED();
  PreviewConfig pc;
  pc.speed_m_s = 5.0;  // the longest line of these tests: 540 samples
  ControllerCore c(test::preview_design(), 1000.0, DiagnosisConfig{}, ControllerType::II, CompensationMode::Auto,
                   IsolationConfig{}, pc);
  ControllerInput in;
  ControllerOutput out;
  double largest = 0;
  test::AllocationCounter counter;
  for (int k = 0; k < 2000; ++k) {
    in.y[2] = 0.01 * std::sin(0.02 * k);  // the front deflection a road would cause
    ASSERT_TRUE(c.step(in, k * 1e-3, out));
    largest = std::max(largest, std::abs(out.preview[1]));
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(out.preview_state, PreviewState::Active);
  EXPECT_GT(largest, 1.0);  // the rear is previewed [N]
}

// Measurements the estimator's model cannot explain (a front deflection of 5 cm that moves
// neither body nor wheel: a sensor gone wrong) lower the confidence below its threshold and the
// preview is withheld; when they are consistent again it returns.
TEST(WheelbasePreviewCore, InconsistentMeasurementsWithholdItUntilTheyAreConsistentAgain) {
  PreviewConfig pc;
  pc.speed_m_s = 20.0;
  ControllerCore c(test::preview_design(), 1000.0, DiagnosisConfig{}, ControllerType::I, CompensationMode::Auto,
                   IsolationConfig{}, pc);
  ControllerInput in;
  ControllerOutput out;
  int k = 0;
  const auto run = [&](int samples) {
    for (int i = 0; i < samples; ++i, ++k) ASSERT_TRUE(c.step(in, k * 1e-3, out));
  };
  run(500);
  EXPECT_EQ(out.preview_state, PreviewState::Active);
  EXPECT_GT(out.preview_confidence, 0.99);
  in.y[2] = 0.05;
  run(200);
  EXPECT_EQ(out.preview_state, PreviewState::LowConfidence);
  EXPECT_LT(out.preview_confidence, pc.confidence_threshold);
  EXPECT_EQ(out.preview_weight, 0.0);
  in.y[2] = 0.0;
  run(3000);
  EXPECT_GT(out.preview_confidence, pc.confidence_release);
  EXPECT_EQ(out.preview_state, PreviewState::Active);
}
