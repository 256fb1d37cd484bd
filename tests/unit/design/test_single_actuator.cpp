// The single-actuator controllers: the generalised plant for one actuator (the other stuck, its
// force measured), their synthesis and verification, and their storage in the gains file.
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

TEST(SingleActuator, DesignStoresTwoVerifiedControllers) {
  const DesignResult& d = test::paper_design();
  const HalfCarModel model = build_halfcar_model(d.config.vehicle);
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(d.has_single_actuator(i));
    EXPECT_EQ(d.single_actuator[i].Ac.rows(), 12);
    EXPECT_EQ(d.single_actuator[i].Bc.cols(), 5);
    EXPECT_EQ(d.single_actuator[i].Cc.rows(), 1);
    EXPECT_GT(d.single_actuator_gamma[i], 0);
    EXPECT_LE(d.single_actuator_norm[i], d.single_actuator_gamma[i]);
    const GeneralizedPlant gp = build_single_actuator_plant(model, d.M, d.config.design.controller, i);
    EXPECT_LT(spectral_abscissa(close_loop(gp, d.single_actuator[i]).A), 0);
  }
}

TEST(SingleActuator, VerificationRefusesUnstableOrMisshapenControllers) {
  const DesignResult& d = test::paper_design();
  const HalfCarModel model = build_halfcar_model(d.config.vehicle);
  const ControllerDesignConfig& kc = d.config.design.controller;
  Controller unstable = d.single_actuator[1];
  unstable.Ac += 100.0 * Matrix::Identity(12, 12);
  EXPECT_THROW(verify_single_actuator_controller(model, d.M, kc, 1, unstable, d.single_actuator_gamma[1]), DesignError);
  Controller narrow = d.single_actuator[1];
  narrow.Bc = narrow.Bc.leftCols(4).eval();
  narrow.Dc = narrow.Dc.leftCols(4).eval();
  EXPECT_THROW(verify_single_actuator_controller(model, d.M, kc, 1, narrow, d.single_actuator_gamma[1]), DesignError);
  // A bound below the verified norm is refused.
  EXPECT_THROW(verify_single_actuator_controller(model, d.M, kc, 1, d.single_actuator[1], 0.5 * d.single_actuator_norm[1]),
               DesignError);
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
    EXPECT_EQ(back.single_actuator_gamma[i], d.single_actuator_gamma[i]);
  }
  // Made unstable in the file: the load verifies it and names the section.
  DesignResult tampered = d;
  tampered.single_actuator[0].Ac += 100.0 * Matrix::Identity(12, 12);
  write_gains_file(tampered, path);
  try {
    load_gains_for(path, d.config);
    FAIL() << "a gains file with an unstable single-actuator controller was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("front-only controller closed loop is unstable"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}
