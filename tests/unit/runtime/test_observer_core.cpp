// Observer core: sampled estimation of an actuator offset, the exact correction of a late
// input, the innovation residual, bad input and reset.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "aftc/runtime/observer_core.hpp"
#include "../design_fixture.hpp"

using namespace aftc;
using aftc::test::paper_design;

TEST(ObserverCore, EstimatesAConstantOffsetFromSamples) {
  // Same plant/observer pairing as the cores run: y sampled, u held, offset f = [1, 2] units.
  const DesignResult& d = paper_design();
  const AugmentedFaultModel aug = build_augmented_fault_model(build_halfcar_model(d.config.vehicle), d.M);
  const DiscreteStateSpace plant = discretize_zoh(StateSpace{aug.Aef, aug.Bef, aug.Ce, Matrix::Zero(4, 2)}, 1e-3);
  ObserverCore obs(d, 1000.0);
  Vector s = Vector::Zero(10);
  s(8) = 1.0;
  s(9) = 2.0;
  ObserverOutput out;
  for (int k = 0; k < 3000; ++k) {
    const Vector y = aug.Ce * s;
    ASSERT_TRUE(obs.step({y(0), y(1), y(2), y(3)}, {0.0, 0.0}, out));
    s = plant.Ad * s;
  }
  EXPECT_NEAR(out.f_hat[0], 1.0, 1e-3);
  EXPECT_NEAR(out.f_hat[1], 2.0, 1e-3);
  EXPECT_LT(out.residual_norm, 0.05);  // in units of eps_obs: a raw residual below 1e-5
  EXPECT_FALSE(obs.step({std::nan(""), 0, 0, 0}, {0, 0}, out));
}

TEST(ObserverCore, InputCorrectionIsExact) {
  // A late command the plant replaced by the held one: correcting the last step to the input
  // really applied gives the state of an observer that knew it from the start.
  ObserverCore right(paper_design(), 1000.0), corrected(paper_design(), 1000.0);
  ObserverOutput out;
  const std::array<double, 4> y{0.01, -0.002, 0.004, 0.003};
  ASSERT_TRUE(right.step(y, {120.0, -80.0}, out));
  ASSERT_TRUE(corrected.step(y, {500.0, 20.0}, out));
  corrected.correct_last_input({500.0, 20.0}, {120.0, -80.0});
  for (int k = 0; k < 5; ++k) {
    ObserverOutput a, b;
    ASSERT_TRUE(right.step(y, {10.0, 10.0}, a));
    ASSERT_TRUE(corrected.step(y, {10.0, 10.0}, b));
    EXPECT_NEAR(a.f_hat[0], b.f_hat[0], 1e-9 * (1 + std::abs(a.f_hat[0])));
    EXPECT_NEAR(a.f_hat[1], b.f_hat[1], 1e-9 * (1 + std::abs(a.f_hat[1])));
  }
}

namespace {
/// The observer of the design discretized here (ZOH at 1 kHz), independently of the core.
DiscreteStateSpace sampled_observer(const DesignResult& d) {
  const AugmentedFaultModel aug = build_augmented_fault_model(build_halfcar_model(d.config.vehicle), d.M);
  return discretize_zoh(observer_state_space(aug, d.L), 1e-3);
}
}  // namespace

TEST(ObserverCore, StepsAreTheSampledObserverAndTheResidualIsTheInnovation) {
  const DesignResult& d = paper_design();
  const DiscreteStateSpace o = sampled_observer(d);
  const Matrix Ce = build_augmented_fault_model(build_halfcar_model(d.config.vehicle), d.M).Ce;
  ObserverCore obs(d, 1000.0);
  EXPECT_DOUBLE_EQ(obs.sample_time_s(), 1e-3);
  Vector s_hat = Vector::Zero(10);
  for (int k = 0; k < 50; ++k) {
    const std::array<double, 4> y{0.01 * std::sin(0.1 * k), -0.002 * k, 0.003, -0.001 * std::cos(0.2 * k)};
    const std::array<double, 2> u{150.0 * std::cos(0.05 * k), -40.0};
    Vector in(6), yv(4);
    in << u[0], u[1], y[0], y[1], y[2], y[3];
    yv = in.tail(4);
    // Before the step: the core predicts Ce s_hat_k and holds f_hat_k.
    const Vector predicted = Ce * s_hat;
    for (int i = 0; i < 4; ++i) ASSERT_NEAR(obs.predicted_measurement()[i], predicted(i), 1e-12) << k;
    ASSERT_NEAR(obs.f_hat()[0], s_hat(8), 1e-9 * (1 + std::abs(s_hat(8)))) << k;
    ObserverOutput out;
    ASSERT_TRUE(obs.step(y, u, out));
    const Vector r = yv - predicted;  // the innovation, before the update
    s_hat = o.Ad * s_hat + o.Bd * in;
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(out.residual[i], r(i), 1e-12) << k;
    EXPECT_NEAR(out.residual_norm, r.norm() / d.config.design.observer.eps_obs, 1e-9 * (1 + out.residual_norm)) << k;
    for (int i = 0; i < 8; ++i) EXPECT_NEAR(out.x_hat[i], s_hat(i), 1e-9 * (1 + std::abs(s_hat(i)))) << k;
    EXPECT_NEAR(out.f_hat[0], s_hat(8), 1e-9 * (1 + std::abs(s_hat(8)))) << k;
    EXPECT_NEAR(out.f_hat[1], s_hat(9), 1e-9 * (1 + std::abs(s_hat(9)))) << k;
  }
}

TEST(ObserverCore, BadInputLeavesTheStateAloneAndResetClearsIt) {
  ObserverCore a(paper_design(), 1000.0), b(paper_design(), 1000.0);
  const std::array<double, 4> y{0.02, 0.001, -0.004, 0.002};
  ObserverOutput oa, ob;
  ASSERT_TRUE(a.step(y, {100.0, 0.0}, oa));
  ASSERT_TRUE(b.step(y, {100.0, 0.0}, ob));
  ObserverOutput untouched;
  untouched.residual_norm = -1.0;
  EXPECT_FALSE(a.step(y, {std::nan(""), 0.0}, untouched));
  EXPECT_FALSE(a.step({0.0, std::numeric_limits<double>::infinity(), 0.0, 0.0}, {0.0, 0.0}, untouched));
  EXPECT_EQ(untouched.residual_norm, -1.0);  // output untouched as well
  a.correct_last_input({0.0, 0.0}, {std::nan(""), 0.0});  // a non-finite correction is ignored
  EXPECT_EQ(a.f_hat(), b.f_hat());
  EXPECT_EQ(a.predicted_measurement(), b.predicted_measurement());
  // Reset: back to the zero estimate, as a new core.
  a.reset();
  ObserverCore fresh(paper_design(), 1000.0);
  EXPECT_EQ(a.f_hat(), (std::array<double, 2>{0.0, 0.0}));
  EXPECT_EQ(a.predicted_measurement(), (std::array<double, 4>{0.0, 0.0, 0.0, 0.0}));
  ASSERT_TRUE(a.step(y, {100.0, 0.0}, oa));
  ASSERT_TRUE(fresh.step(y, {100.0, 0.0}, ob));
  EXPECT_EQ(oa.f_hat, ob.f_hat);
  EXPECT_EQ(oa.residual, ob.residual);
}

TEST(ObserverCore, RejectsABadRate) {
  EXPECT_THROW(ObserverCore(paper_design(), 0.0), std::invalid_argument);
  EXPECT_THROW(ObserverCore(paper_design(), -1000.0), std::invalid_argument);
  EXPECT_THROW(ObserverCore(paper_design(), std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_DOUBLE_EQ(ObserverCore(paper_design(), 2000.0).sample_time_s(), 5e-4);
}
