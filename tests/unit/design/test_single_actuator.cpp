// The single-actuator controllers: the generalised plants for one actuator (the other stuck, its
// force measured: the comfort objective's ISO plant, which aftc-design uses, and the paper's),
// their synthesis and verification, and their storage in the gains file.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <fstream>
#include <string>

#include "../design_fixture.hpp"
#include "aftc/config/config_error.hpp"
#include "aftc/design/gains_file.hpp"
#include "aftc/design/single_actuator.hpp"

using namespace aftc;

namespace {
Matrix fault_gain() { return test::paper_fault_gain(); }
}  // namespace

TEST(SingleActuator, PlantHasOneInputAndTheStuckForceAsAMeasurement) {
  const VehicleConfig v;
  const HalfCarModel model = build_halfcar_model(v.vehicle);
  for (int working = 0; working < 2; ++working) {
    const GeneralizedPlant gp = build_single_actuator_plant(model, fault_gain(), v.design.controller, working);
    EXPECT_EQ(gp.control_inputs, 1);
    EXPECT_EQ(gp.measurements, 5);
    EXPECT_EQ(gp.performance_outputs, 5);
    EXPECT_EQ(gp.P.inputs(), 4 + 5 + 1);
    const GeneralizedPlant paper = build_paper_generalized_plant(model, fault_gain(), v.design.controller);
    // The control input is the working actuator's column of the paper's plant.
    EXPECT_EQ((gp.P.B.col(9) - paper.P.B.col(8 + working)).norm(), 0.0);
    // The fifth measurement is the stuck actuator's scaled fault input plus its own noise.
    const int stuck = 1 - working;
    const Matrix D21 = gp.P.D.bottomLeftCorner(5, 9);
    EXPECT_EQ(D21(4, 2 + stuck), v.design.controller.Sw[2 + stuck]);
    EXPECT_EQ(D21(4, 8), v.design.controller.eps_reg);
    EXPECT_EQ(Eigen::FullPivLU<Matrix>(D21).rank(), 5);  // SB10FD: D21 full row rank
  }
  EXPECT_THROW(build_single_actuator_plant(model, fault_gain(), v.design.controller, 2), std::invalid_argument);
}

TEST(SingleActuator, IsoPlantHasOneInputAndTheStuckForceAsAMeasurement) {
  const VehicleConfig v;
  const HalfCarModel model = build_halfcar_model(v.vehicle);
  const GeneralizedPlant iso = build_iso_generalized_plant(model, v.design.controller.iso);
  for (int working = 0; working < 2; ++working) {
    const GeneralizedPlant gp = build_iso_single_actuator_plant(model, fault_gain(), v.design.controller, working);
    EXPECT_EQ(gp.control_inputs, 1);
    EXPECT_EQ(gp.measurements, 5);
    EXPECT_EQ(gp.performance_outputs, iso.performance_outputs - 1);
    EXPECT_EQ(gp.P.states(), iso.P.states());
    const int m1 = iso.disturbance_inputs + iso.noise_inputs;
    EXPECT_EQ((gp.P.B.col(m1 + 1) - iso.P.B.col(m1 + working)).norm(), 0.0);
    // The fifth measurement: the stuck actuator's slow load (the force it holds) in fault units.
    const int stuck = 1 - working;
    const Matrix C2 = gp.P.C.bottomRows(5);
    EXPECT_DOUBLE_EQ(C2(4, kStates + 2 + stuck), 1.0 / fault_gain()(stuck, stuck));
    EXPECT_EQ(C2.row(4).norm(), std::abs(C2(4, kStates + 2 + stuck)));
    const Matrix D21 = gp.P.D.bottomLeftCorner(5, m1 + 1);
    EXPECT_EQ(Eigen::FullPivLU<Matrix>(D21).rank(), 5);  // SB10HD: D21 full row rank
    // No force penalty for the stuck actuator's command, the working one's kept (D12 full rank).
    EXPECT_GT(gp.P.D.topRightCorner(gp.performance_outputs, 1).norm(), 0.0);
  }
  EXPECT_THROW(build_iso_single_actuator_plant(model, fault_gain(), v.design.controller, 2), std::invalid_argument);
}

TEST(SingleActuator, DesignStoresTwoVerifiedComfortControllers) {
  const DesignResult& d = test::paper_design();
  const HalfCarModel model = build_halfcar_model(d.config.vehicle);
  const ControllerDesignConfig& kc = d.config.design.controller;
  ASSERT_TRUE(d.single_actuator_comfort);
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(d.has_single_actuator(i));
    EXPECT_EQ(d.single_actuator[i].Ac.rows(), 12);
    EXPECT_EQ(d.single_actuator[i].Bc.cols(), 5);
    EXPECT_EQ(d.single_actuator[i].Cc.rows(), 1);
    EXPECT_GT(d.single_actuator_synthesized[i], 0);  // the H2 cost as synthesized
    EXPECT_NEAR(d.single_actuator_verified[i], d.single_actuator_synthesized[i], 1e-6 * d.single_actuator_synthesized[i]);
    const GeneralizedPlant gp = build_iso_single_actuator_plant(model, d.M, kc, i);
    EXPECT_LT(spectral_abscissa(close_loop(gp, d.single_actuator[i]).A), 0);
    // The optimum: the same controller with its output 10 % stronger costs more.
    Controller stronger = d.single_actuator[i];
    stronger.Cc *= 1.1;
    EXPECT_GT(h2_norm(close_loop(gp, stronger)), d.single_actuator_verified[i]) << i;
  }
  Controller unstable = d.single_actuator[1];
  unstable.Ac += 100.0 * Matrix::Identity(12, 12);
  EXPECT_THROW(verify_iso_single_actuator_controller(model, d.M, kc, 1, unstable, d.single_actuator_synthesized[1]), DesignError);
  EXPECT_THROW(verify_iso_single_actuator_controller(model, d.M, kc, 1, d.single_actuator[1], 0.5 * d.single_actuator_synthesized[1]),
               DesignError);
}

TEST(SingleActuator, PaperWeightedVerificationRefusesUnstableOrMisshapenControllers) {
  const DesignResult& d = test::paper_design();
  const HalfCarModel model = build_halfcar_model(d.config.vehicle);
  const ControllerDesignConfig& kc = d.config.design.controller;
  const HinfResult k = synthesize_single_actuator_controller(model, d.M, kc, 1);
  EXPECT_LE(verify_single_actuator_controller(model, d.M, kc, 1, k.K, k.gamma), k.gamma);
  Controller unstable = k.K;
  unstable.Ac += 100.0 * Matrix::Identity(12, 12);
  EXPECT_THROW(verify_single_actuator_controller(model, d.M, kc, 1, unstable, k.gamma), DesignError);
  Controller narrow = k.K;
  narrow.Bc = narrow.Bc.leftCols(4).eval();
  narrow.Dc = narrow.Dc.leftCols(4).eval();
  EXPECT_THROW(verify_single_actuator_controller(model, d.M, kc, 1, narrow, k.gamma), DesignError);
  // A bound below the verified norm is refused.
  EXPECT_THROW(verify_single_actuator_controller(model, d.M, kc, 1, k.K, 0.5 * k.gamma), DesignError);
}

TEST(SingleActuator, GainsFileRoundTripAndTamperedControllerRefused) {
  const DesignResult& d = test::paper_design();
  const std::string path = ::testing::TempDir() + "aftc_single_actuator.yaml";
  write_gains_file(d, path);
  const DesignResult back = load_gains_for(path, d.config);
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(back.has_single_actuator(i));
    EXPECT_EQ((back.single_actuator[i].Ac - d.single_actuator[i].Ac).norm(), 0.0);
    EXPECT_EQ((back.single_actuator[i].Dc - d.single_actuator[i].Dc).norm(), 0.0);
    EXPECT_EQ(back.single_actuator_synthesized[i], d.single_actuator_synthesized[i]);
  }
  // Made unstable in the file: the load verifies it and names the section.
  DesignResult tampered = d;
  tampered.single_actuator[0].Ac += 100.0 * Matrix::Identity(12, 12);
  write_gains_file(tampered, path);
  try {
    load_gains_for(path, d.config);
    FAIL() << "a gains file with an unstable single-actuator controller was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("front-only comfort controller closed loop is unstable"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}
