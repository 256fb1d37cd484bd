// Controller I synthesis (weighted H-infinity, verified gamma bisection): the generalised
// plant, verified results and the known traps.
#include <gtest/gtest.h>

#include <cmath>

#include "aftc/design/controller_synthesis.hpp"
#include "../design_fixture.hpp"

using namespace aftc;
using aftc::test::paper_design;

namespace {
const HalfCarModel& model() { return test::paper_model(); }
const Matrix M50 = test::paper_fault_gain();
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

namespace {
/// F_l(P, K)(jw) from the blocks of P(jw) and K(jw), for u = K y (positive feedback):
///   P11 + P12 K (I - P22 K)^-1 P21.
Eigen::MatrixXcd lft_from_frequency_responses(const GeneralizedPlant& gp, const Controller& K, double w) {
  const Eigen::MatrixXcd P = gp.P.frequency_response(w);
  const Eigen::MatrixXcd k = K.as_state_space().frequency_response(w);
  const int nw = gp.disturbance_inputs + gp.noise_inputs, nz = gp.performance_outputs;
  const int nu = gp.control_inputs, ny = gp.measurements;
  const Eigen::MatrixXcd P11 = P.topLeftCorner(nz, nw), P12 = P.topRightCorner(nz, nu);
  const Eigen::MatrixXcd P21 = P.bottomLeftCorner(ny, nw), P22 = P.bottomRightCorner(ny, nu);
  const Eigen::MatrixXcd I = Eigen::MatrixXcd::Identity(ny, ny);
  return P11 + P12 * k * (I - P22 * k).partialPivLu().solve(P21);
}
}  // namespace

TEST(ControllerSynthesis, CloseLoopIsTheLowerFractionalTransformation) {
  const GeneralizedPlant gp = build_paper_generalized_plant(model(), M50, ControllerDesignConfig{});
  const Controller& K = paper_design().K;
  const StateSpace cl = close_loop(gp, K);
  EXPECT_EQ(cl.states(), gp.P.states() + K.Ac.rows());
  EXPECT_EQ(cl.inputs(), 8);
  EXPECT_EQ(cl.outputs(), 6);
  // A static controller with feedthrough as well, for the Dc terms.
  Controller K2 = K;
  K2.Dc(0, 2) = 3000.0;
  K2.Dc(1, 3) = -1500.0;
  for (const Controller* k : {&K, static_cast<const Controller*>(&K2)}) {
    const StateSpace c = close_loop(gp, *k);
    for (double w : {0.5, 9.0, 66.7, 300.0}) {
      const Eigen::MatrixXcd expected = lft_from_frequency_responses(gp, *k, w);
      EXPECT_LT((c.frequency_response(w) - expected).norm(), 1e-8 * expected.norm()) << w;
    }
  }
}

TEST(ControllerSynthesis, PassiveLoopIsTheDisturbanceToPerformanceBlock) {
  const GeneralizedPlant gp = build_paper_generalized_plant(model(), M50, ControllerDesignConfig{});
  const StateSpace pl = passive_loop(gp);
  for (double w : {0.1, 10.0, 70.0}) {
    const Eigen::MatrixXcd P = gp.P.frequency_response(w);
    EXPECT_LT((pl.frequency_response(w) - P.topLeftCorner(6, 4)).norm(), 1e-12 * P.norm()) << w;
  }
  // Its norm is the passive norm of the design.
  EXPECT_NEAR(hinf_norm_ab13dd(pl).norm, paper_design().passive_norm, 1e-9 * paper_design().passive_norm);
}

TEST(ControllerSynthesis, Sb10fdAboveTheOptimumGivesAVerifiedController) {
  const GeneralizedPlant gp = build_paper_generalized_plant(model(), M50, ControllerDesignConfig{});
  const double gamma = 1.5 * paper_design().gamma_opt;
  Controller K;
  double rcond[4];
  ASSERT_EQ(sb10fd_central_controller(gp, gamma, K, rcond), 0);
  EXPECT_EQ(K.Ac.rows(), 12);
  const StateSpace cl = close_loop(gp, K);
  EXPECT_LT(spectral_abscissa(cl.A), 0.0);
  EXPECT_LE(hinf_norm_ab13dd(cl).norm, gamma);
  for (double r : rcond) EXPECT_GT(r, 0.0);
}
