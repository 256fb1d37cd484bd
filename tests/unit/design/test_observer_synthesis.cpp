// Observer synthesis (Theorem 1, Riccati method): verified result, an unachievable bound, the
// observer's convergence on a constant actuator offset.
#include "../design_fixture.hpp"
#include "aftc/config/config_error.hpp"
#include "aftc/design/observer_synthesis.hpp"
#include "aftc/model/discretize.hpp"
#include <cmath>
#include <limits>
#include <stdexcept>
#include <gtest/gtest.h>


using namespace aftc;
using aftc::test::paper_design;

namespace {
const HalfCarModel& model() { return test::paper_model(); }
const Matrix M50 = test::paper_fault_gain();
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

TEST(ObserverSynthesis, ErrorSystemIsAssembledAsDocumented) {
  // e' = (Aef - L Ce) e + [Fe, -eps_obs L] w~,  f~ = Cef e, with any L.
  const AugmentedFaultModel aug = build_augmented_fault_model(model(), M50);
  Matrix L(10, 4);
  for (Eigen::Index i = 0; i < L.size(); ++i) L.data()[i] = 0.1 * (i + 1) * (i % 3 ? 1 : -1);
  const double eps = 3e-4;
  const StateSpace e = observer_error_system(aug, L, eps);
  ASSERT_EQ(e.states(), 10);
  ASSERT_EQ(e.inputs(), 8);  // road (2), fault derivative (2), sensor noise (4)
  ASSERT_EQ(e.outputs(), 2);
  EXPECT_EQ(e.A, aug.Aef - L * aug.Ce);
  EXPECT_EQ(e.B.leftCols(4), aug.Fe);
  EXPECT_EQ(e.B.rightCols(4), -eps * L);
  EXPECT_EQ(e.C, aug.Cef);
  EXPECT_TRUE(e.D.isZero());
}

TEST(ObserverSynthesis, RiccatiGainMeetsItsBoundForSeveralBetas) {
  const AugmentedFaultModel aug = build_augmented_fault_model(model(), M50);
  for (double beta : {0.8, 1.5, 5.0}) {
    ObserverDesignConfig cfg;
    cfg.beta = beta;
    const ObserverResult r = synthesize_observer(aug, cfg);
    EXPECT_EQ(r.beta, beta);
    EXPECT_EQ(r.method, ObserverMethod::Riccati);
    // Checked here independently of the synthesis' own verification.
    const StateSpace e = observer_error_system(aug, r.L, cfg.eps_obs);
    const Eigen::VectorXcd poles = eigenvalues(e.A);
    EXPECT_NEAR(r.spectral_abscissa, poles.real().maxCoeff(), 1e-9) << beta;
    EXPECT_NEAR(r.fastest_pole_rad_s, poles.cwiseAbs().maxCoeff(), 1e-9 * r.fastest_pole_rad_s) << beta;
    EXPECT_LT(r.spectral_abscissa, 0.0) << beta;
    const double norm = hinf_norm_ab13dd(e).norm;
    EXPECT_LT(norm, beta) << beta;
    EXPECT_NEAR(r.error_norm.norm, norm, 1e-9 * norm) << beta;
    EXPECT_NEAR(r.error_norm_sweep, norm, 1e-3 * norm) << beta;
  }
}

TEST(ObserverSynthesis, RiccatiGainRejectsInvalidArguments) {
  const AugmentedFaultModel aug = build_augmented_fault_model(model(), M50);
  EXPECT_THROW(riccati_observer_gain(aug, 0.0, 2e-4), std::invalid_argument);
  EXPECT_THROW(riccati_observer_gain(aug, -0.8, 2e-4), std::invalid_argument);
  EXPECT_THROW(riccati_observer_gain(aug, 0.8, 0.0), std::invalid_argument);
  EXPECT_THROW(riccati_observer_gain(aug, std::nan(""), 2e-4), std::invalid_argument);
  EXPECT_THROW(riccati_observer_gain(aug, 0.8, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(ObserverSynthesis, LmiMethodIsVerifiedTheSameWay) {
  const AugmentedFaultModel aug = build_augmented_fault_model(model(), M50);
  ObserverDesignConfig cfg;
  cfg.method = ObserverMethod::Lmi;
  const ObserverResult r = synthesize_observer(aug, cfg);
  EXPECT_EQ(r.method, ObserverMethod::Lmi);
  const StateSpace e = observer_error_system(aug, r.L, cfg.eps_obs);
  EXPECT_LT(spectral_abscissa(e.A), 0.0);
  EXPECT_LT(hinf_norm_ab13dd(e).norm, cfg.beta);
}
