// Observer synthesis (Theorem 1, Riccati method): verified result, an unachievable bound, the
// observer's convergence on a constant actuator offset.
#include <gtest/gtest.h>

#include "aftc/config/config_error.hpp"
#include "aftc/model/discretize.hpp"
#include "aftc/design/observer_synthesis.hpp"
#include "../design_fixture.hpp"

using namespace aftc;
using aftc::test::paper_design;

namespace {
const HalfCarModel& model() {
  static const HalfCarModel m = build_halfcar_model(VehicleParams{});
  return m;
}
const Matrix M50 = 50.0 * Matrix::Identity(2, 2);
}  // namespace

TEST(ObserverSynthesis, RiccatiObserverVerified) {
  const DesignResult& d = paper_design();
  EXPECT_EQ(d.L.rows(), 10);
  EXPECT_EQ(d.L.cols(), 4);
  EXPECT_LT(d.observer_poles.max_real, 0.0);
  EXPECT_LT(d.observer_norm_verified, 0.8);
  EXPECT_GT(d.observer_norm_verified, 0.0);
  EXPECT_NEAR(d.observer_norm_sweep, d.observer_norm_verified, 1e-3 * d.observer_norm_verified);
}

TEST(ObserverSynthesis, BetaBelowTheAchievableBoundIsRefused) {
  const AugmentedFaultModel aug = build_augmented_fault_model(model(), M50);
  ObserverDesignConfig cfg;
  cfg.beta = 1e-4;
  EXPECT_THROW(synthesize_observer(aug, cfg), DesignError);
}

TEST(ObserverSynthesis, ObserverConvergesToAConstantActuatorOffset) {
  // Plant with a constant offset f = [2, -1] fault units (100 N, -50 N), u = 0, flat road;
  // the sampled observer (exact ZOH at 1 kHz) must find it.
  const DesignResult& d = paper_design();
  const AugmentedFaultModel aug = build_augmented_fault_model(model(), d.M);
  const double T = 1e-3;
  const DiscreteStateSpace plant = discretize_zoh(StateSpace{aug.Aef, aug.Bef, aug.Ce, Matrix::Zero(4, 2)}, T);
  const DiscreteStateSpace obs = discretize_zoh(observer_state_space(aug, d.L), T);
  Vector s = Vector::Zero(10);
  s(8) = 2.0;
  s(9) = -1.0;
  Vector s_hat = Vector::Zero(10);
  Vector in = Vector::Zero(6);
  for (int k = 0; k < 3000; ++k) {
    in.tail(4) = aug.Ce * s;
    s_hat = obs.Ad * s_hat + obs.Bd * in;
    s = plant.Ad * s;
  }
  EXPECT_NEAR(s_hat(8), 2.0, 1e-3);
  EXPECT_NEAR(s_hat(9), -1.0, 1e-3);
}
