// Controller I designed behind the actuator's lag: the lag-augmented generalised plant (its
// frequency responses against the plant's times 1/(tau s + 1)), and the paper's, the comfort and
// the single-actuator designs made and verified on it.
#include <gtest/gtest.h>

#include <complex>

#include "aftc/design/comfort_synthesis.hpp"
#include "aftc/design/controller_synthesis.hpp"
#include "aftc/design/design.hpp"
#include "aftc/design/hinf_norm.hpp"
#include "aftc/design/single_actuator.hpp"
#include "aftc/model/state_space.hpp"
#include "../design_fixture.hpp"

using namespace aftc;

namespace {
constexpr double kTau = 1.0 / 60;  // s

HalfCarModel lagged_model() {
  HalfCarModel m = test::paper_model();
  m.actuator_time_constant_s = kTau;
  return m;
}

/// Input columns [first, first + count) and all outputs of gp's frequency response at w.
Eigen::MatrixXcd response(const GeneralizedPlant& gp, double w, int first, int count) {
  StateSpace s = gp.P;
  s.B = gp.P.B.middleCols(first, count).eval();
  s.D = gp.P.D.middleCols(first, count).eval();
  return s.frequency_response(w);
}

/// Every output seen from u is the ideal plant's behind 1/(tau s + 1), except the force
/// penalties (C rows zero), which weight u itself; disturbances reach the outputs unchanged.
void expect_behind_the_lag(const GeneralizedPlant& ideal, const GeneralizedPlant& lagged) {
  const int iu = ideal.disturbance_inputs + ideal.noise_inputs;
  ASSERT_EQ(lagged.P.states(), ideal.P.states() + kInputs);
  for (double w : {0.3, 7.0, 66.0, 900.0}) {
    const std::complex<double> lag = 1.0 / std::complex<double>(1.0, w * kTau);
    const Eigen::MatrixXcd gi = response(ideal, w, iu, kInputs), gl = response(lagged, w, iu, kInputs);
    for (Eigen::Index r = 0; r < gi.rows(); ++r) {
      const bool penalty = r < ideal.performance_outputs && ideal.P.C.row(r).isZero(0.0);
      for (Eigen::Index c = 0; c < gi.cols(); ++c) {
        const std::complex<double> expected = penalty ? gi(r, c) : gi(r, c) * lag;
        EXPECT_NEAR(std::abs(gl(r, c) - expected), 0.0, 1e-9 * (1 + std::abs(gi(r, c)))) << "row " << r << " w " << w;
      }
    }
    const Eigen::MatrixXcd di = response(ideal, w, 0, iu), dl = response(lagged, w, 0, iu);
    EXPECT_LT((dl - di).cwiseAbs().maxCoeff(), 1e-9 * (1 + di.cwiseAbs().maxCoeff())) << "w " << w;
  }
  // The force penalties keep D12 of full rank (SB10FD's and SB10HD's assumption).
  const Matrix D12 = lagged.P.D.block(0, iu, lagged.performance_outputs, kInputs);
  EXPECT_EQ(Eigen::FullPivLU<Matrix>(D12).rank(), kInputs);
}
}  // namespace

TEST(ActuatorLagDesign, IdealActuatorLeavesThePlantsUnchanged) {
  const GeneralizedPlant p = build_paper_generalized_plant(test::paper_model(), test::paper_fault_gain(), ControllerDesignConfig{});
  const GeneralizedPlant same = with_actuator_lag(p, 0.0);
  EXPECT_EQ(same.P.A, p.P.A);
  EXPECT_EQ(same.P.B, p.P.B);
  EXPECT_EQ(same.P.C, p.P.C);
  EXPECT_EQ(same.P.D, p.P.D);
  const StateSpace v = vehicle_with_actuator(test::paper_model());
  EXPECT_EQ(v.A, test::paper_model().A);
  EXPECT_EQ(v.B, test::paper_model().B);
}

TEST(ActuatorLagDesign, GeneralizedPlantsSeeTheForceBehindTheLag) {
  const ControllerDesignConfig kc;
  expect_behind_the_lag(build_paper_generalized_plant(test::paper_model(), test::paper_fault_gain(), kc),
                        build_paper_generalized_plant(lagged_model(), test::paper_fault_gain(), kc));
  const IsoDesignConfig iso;
  expect_behind_the_lag(build_iso_generalized_plant(test::paper_model(), iso),
                        build_iso_generalized_plant(lagged_model(), iso));
  // The vehicle seen by the controller: y/u = C1 (sI - A)^-1 B / (tau s + 1).
  const StateSpace ideal = vehicle_with_actuator(test::paper_model()), lagged = vehicle_with_actuator(lagged_model());
  for (double w : {1.0, 60.0}) {
    const std::complex<double> lag = 1.0 / std::complex<double>(1.0, w * kTau);
    EXPECT_LT((lagged.frequency_response(w) - ideal.frequency_response(w) * lag).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(ActuatorLagDesign, PaperDesignIsMadeAndVerifiedBehindTheLag) {
  const DesignResult& d = test::lagged_paper_design();
  EXPECT_EQ(d.K.Ac.rows(), kStates + 6);  // plant, W1, W2 and the two actuator states
  EXPECT_TRUE(d.closed_loop_stable);
  EXPECT_LE(d.hinf_norm_verified, d.gamma);
  EXPECT_LT(d.controller_loop_poles.max_real, 0);
  // The loop of the lagged vehicle with the ideal design's controller is another loop: the
  // verified norm is the lagged plant's, not the ideal one's.
  const GeneralizedPlant lagged = build_paper_generalized_plant(lagged_model(), d.M, d.config.design.controller);
  EXPECT_NEAR(hinf_norm_ab13dd(close_loop(lagged, d.K)).norm, d.hinf_norm_verified, 1e-9 * d.hinf_norm_verified);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(d.single_actuator[i].Ac.rows(), kStates + 6) << i;
    EXPECT_NEAR(d.single_actuator_verified[i], d.single_actuator_synthesized[i], 1e-6 * d.single_actuator_synthesized[i]) << i;
  }
  EXPECT_LT(sampled_figures(d, 1000.0).controller_loop_spectral_radius, 1.0);
}

TEST(ActuatorLagDesign, ComfortDesignIsMadeAndVerifiedBehindTheLag) {
  VehicleConfig c;
  c.actuator.time_constant_s = kTau;
  c.design.controller.method = ControllerMethod::IsoH2;
  const DesignResult d = design(c);
  EXPECT_EQ(d.K.Ac.rows(), kStates + 6);  // plant, Wk's 2, slow loads' 2, actuators' 2
  EXPECT_LT(d.controller_loop_poles.max_real, 0);
  EXPECT_LE(d.h2_cost, d.h2_cost_optimal * (1 + 1e-6));
  // Conditioned against the force limit: its slowest mode recovers at least twice as fast as
  // Controller I's own (the cap on the fastest conditioned pole used to leave this design with
  // no conditioning at all).
  EXPECT_LT(spectral_abscissa(d.K.Ac - d.K_conditioning * d.K.Cc), 2 * spectral_abscissa(d.K.Ac));
  // The comfort controller designed for the ideal actuator, behind the lag, costs more on the
  // lagged plant than the one designed for it (the H2 optimum is the optimum).
  const GeneralizedPlant lagged = build_iso_generalized_plant(lagged_model(), d.config.design.controller.iso);
  const Controller& ideal_K = test::comfort_design().K;
  const StateSpace ideal_in_lagged = close_loop(lagged, Controller{ideal_K.Ac, ideal_K.Bc, ideal_K.Cc, ideal_K.Dc});
  ASSERT_EQ(ideal_in_lagged.A.rows(), lagged.P.states() + ideal_K.Ac.rows());
  ASSERT_LT(spectral_abscissa(ideal_in_lagged.A), 0);
  EXPECT_GT(h2_norm(ideal_in_lagged), d.h2_cost);
}

TEST(ActuatorLagDesign, SingleActuatorPlantKeepsItsCommandPenaltyBehindTheLag) {
  const ControllerDesignConfig kc;
  for (int working = 0; working < 2; ++working) {
    const GeneralizedPlant gp = build_single_actuator_plant(lagged_model(), test::paper_fault_gain(), kc, working);
    EXPECT_EQ(gp.P.states(), kStates + 6);
    const int iu = gp.disturbance_inputs + gp.noise_inputs;
    EXPECT_NE(gp.P.D.block(0, iu, gp.performance_outputs, 1).norm(), 0.0) << working;
  }
}
