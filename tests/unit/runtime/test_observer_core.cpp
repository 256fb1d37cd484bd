// Observer core: sampled estimation of an actuator offset, the exact correction of a late
// input, the innovation residual, bad input and reset.
#include <gtest/gtest.h>

#include <cmath>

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
    obs.step({y(0), y(1), y(2), y(3)}, {0.0, 0.0}, out);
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
  right.step(y, {120.0, -80.0}, out);
  corrected.step(y, {500.0, 20.0}, out);
  corrected.correct_last_input({500.0, 20.0}, {120.0, -80.0});
  for (int k = 0; k < 5; ++k) {
    ObserverOutput a, b;
    right.step(y, {10.0, 10.0}, a);
    corrected.step(y, {10.0, 10.0}, b);
    EXPECT_NEAR(a.f_hat[0], b.f_hat[0], 1e-9 * (1 + std::abs(a.f_hat[0])));
    EXPECT_NEAR(a.f_hat[1], b.f_hat[1], 1e-9 * (1 + std::abs(a.f_hat[1])));
  }
}
