// Controller I synthesis (weighted H-infinity, verified gamma bisection): the generalised
// plant, verified results and the known traps.
#include <gtest/gtest.h>

#include <cmath>

#include "aftc/design/controller_synthesis.hpp"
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
