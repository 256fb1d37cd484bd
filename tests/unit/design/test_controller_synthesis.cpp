// Controller I and observer synthesis: verified results, the known traps, the observer's
// convergence on a constant actuator offset.
#include <gtest/gtest.h>

#include "aftc/config/config_error.hpp"
#include "aftc/design/controller_synthesis.hpp"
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

TEST(ControllerSynthesis, GeneralizedPlantShape) {
  const GeneralizedPlant gp = build_paper_generalized_plant(model(), M50, ControllerDesignConfig{});
  EXPECT_EQ(gp.P.states(), 12);
  EXPECT_EQ(gp.P.inputs(), 10);
  EXPECT_EQ(gp.P.outputs(), 10);
  // W1 at DC is 1 and at high frequency 1; its peak (4-12.5 Hz band) is 314.2/43.98.
  const StateSpace pl = passive_loop(gp);
  EXPECT_EQ(pl.inputs(), 4);
  EXPECT_EQ(pl.outputs(), 6);
  // D21 = [0, eps_reg I]: full row rank, the regularisation.
  EXPECT_TRUE(gp.P.D.block(6, 4, 4, 4).isApprox(1e-3 * Matrix::Identity(4, 4)));
  // D12 rows of the force outputs are Sz(5,6) I.
  EXPECT_DOUBLE_EQ(gp.P.D(4, 8), 0.15);
  EXPECT_DOUBLE_EQ(gp.P.D(5, 9), 0.15);
}

TEST(ControllerSynthesis, GammaOptIsPinnedAtThePassiveNorm) {
  const DesignResult& d = paper_design();
  // MODEL.md: at the tyre-hop frequency the body acceleration does not depend on the actuator
  // force, so no controller beats the passive norm by more than a hair.
  EXPECT_NEAR(d.gamma_opt / d.passive_norm, 1.0, 1e-3);
  EXPECT_GT(d.passive_norm, 10.0);
  EXPECT_NEAR(d.gamma, 1.05 * d.gamma_opt, 1e-12 * d.gamma);
  EXPECT_NEAR(d.hinf_peak_frequency_rad_s, std::sqrt(160000.0 / 36.0), 2.0);
}

TEST(ControllerSynthesis, VerifiedClosedLoop) {
  const DesignResult& d = paper_design();
  EXPECT_TRUE(d.closed_loop_stable);
  EXPECT_EQ(d.K.Ac.rows(), 12);
  EXPECT_EQ(d.K.Bc.cols(), 4);
  EXPECT_EQ(d.K.Cc.rows(), 2);
  EXPECT_LE(d.K.Dc.cwiseAbs().maxCoeff(), 1e-12);  // like the paper's, Dc = 0
  EXPECT_LE(d.hinf_norm_verified, d.gamma);
  EXPECT_GE(d.hinf_norm_verified, d.gamma_opt * 0.999);
  EXPECT_NEAR(d.hinf_norm_sweep, d.hinf_norm_verified, 1e-6 * d.hinf_norm_verified);
  EXPECT_LT(d.controller_loop_poles.max_real, 0.0);
}

TEST(ControllerSynthesis, BadControllerIsWorseThanGammaOpt) {
  // A stabilising but poor static controller: a negative spring of 6000 N/m on each side.
  const GeneralizedPlant gp = build_paper_generalized_plant(model(), M50, ControllerDesignConfig{});
  Controller bad;
  bad.Ac = Matrix::Zero(0, 0);
  bad.Bc = Matrix::Zero(0, 4);
  bad.Cc = Matrix::Zero(2, 0);
  bad.Dc = Matrix::Zero(2, 4);
  bad.Dc(0, 2) = 6000.0;
  bad.Dc(1, 3) = 6000.0;
  const StateSpace cl = close_loop(gp, bad);
  ASSERT_LT(spectral_abscissa(cl.A), 0.0);
  const double bad_norm = hinf_norm_ab13dd(cl).norm;
  EXPECT_GT(bad_norm, 1.1 * paper_design().gamma_opt);
}

TEST(ControllerSynthesis, Sb10fdReportsSuccessBelowTheOptimum) {
  // The trap that makes the verified bisection necessary (NOTES.md): SB10FD returns INFO = 0
  // below gamma_opt, but the loop's true norm exceeds gamma.
  const GeneralizedPlant gp = build_paper_generalized_plant(model(), M50, ControllerDesignConfig{});
  const double gamma = 0.8 * paper_design().gamma_opt;
  Controller K;
  double rcond[4];
  ASSERT_EQ(sb10fd_central_controller(gp, gamma, K, rcond), 0);  // "success" (Debian SLICOT 5.0)
  const StateSpace cl = close_loop(gp, K);
  const bool stable = spectral_abscissa(cl.A) < 0;
  EXPECT_TRUE(!stable || hinf_norm_ab13dd(cl).norm > gamma);
}

TEST(ControllerSynthesis, ResultIndependentOfRegularisationScale) {
  ControllerDesignConfig cfg;
  cfg.eps_reg = 1e-2;
  const HinfResult r = synthesize_hinf_controller(model(), M50, cfg);
  EXPECT_NEAR(r.gamma_opt, paper_design().gamma_opt, 1e-3 * r.gamma_opt);
}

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

TEST(Verification, TamperedGainsAreRejected) {
  DesignResult d = paper_design();
  d.L *= 0.0;  // observer without correction: marginal fault modes
  EXPECT_THROW(verify_design(d), DesignError);
  DesignResult k = paper_design();
  k.K.Cc *= -5.0;
  EXPECT_THROW(verify_design(k), DesignError);
}

TEST(Verification, SampledLoopsStableAt1kHz) {
  const SampledFigures f = sampled_figures(paper_design(), 1000.0);
  EXPECT_LT(f.controller_loop_spectral_radius, 1.0);
  EXPECT_LT(f.observer_spectral_radius, 1.0);
  EXPECT_THROW(sampled_figures(paper_design(), 0.0), std::invalid_argument);
}
