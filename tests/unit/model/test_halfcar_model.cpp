// Half-car model matrices against hand-derived entries (MODEL.md) and static equilibrium.
#include <gtest/gtest.h>

#include "aftc/model/halfcar_model.hpp"

using namespace aftc;

namespace {
const VehicleParams P;  // paper Table 1
}

TEST(HalfCarModel, HandDerivedEntries) {
  const HalfCarModel m = build_halfcar_model(P);
  ASSERT_EQ(m.A.rows(), 8);
  // MODEL.md checks
  EXPECT_DOUBLE_EQ(m.A(1, 2), (P.a * P.kf - P.b * P.kr) / P.ms);
  EXPECT_DOUBLE_EQ(m.A(1, 2), -8.0);
  EXPECT_DOUBLE_EQ(m.A(3, 2), -19.68);
  EXPECT_DOUBLE_EQ(m.B(3, 0), -P.a / P.Iy);
  EXPECT_DOUBLE_EQ(m.B(3, 1), P.b / P.Iy);
  EXPECT_DOUBLE_EQ(m.Bd(6, 0), P.ktf / P.muf);
  // heave row: -(kf+kr)/ms, -(cf+cr)/ms, ..., kf/ms, kr/ms, cf/ms, cr/ms
  EXPECT_DOUBLE_EQ(m.A(1, 0), -(P.kf + P.kr) / P.ms);
  EXPECT_DOUBLE_EQ(m.A(1, 1), -(P.cf + P.cr) / P.ms);
  EXPECT_DOUBLE_EQ(m.A(1, 3), (P.a * P.cf - P.b * P.cr) / P.ms);
  EXPECT_DOUBLE_EQ(m.A(1, 4), P.kf / P.ms);
  EXPECT_DOUBLE_EQ(m.A(1, 7), P.cr / P.ms);
  // pitch row
  EXPECT_DOUBLE_EQ(m.A(3, 0), (P.a * P.kf - P.b * P.kr) / P.Iy);
  EXPECT_DOUBLE_EQ(m.A(3, 3), -(P.a * P.a * P.cf + P.b * P.b * P.cr) / P.Iy);
  EXPECT_DOUBLE_EQ(m.A(3, 4), -P.a * P.kf / P.Iy);
  EXPECT_DOUBLE_EQ(m.A(3, 5), P.b * P.kr / P.Iy);
  // front unsprung mass
  EXPECT_DOUBLE_EQ(m.A(6, 0), P.kf / P.muf);
  EXPECT_DOUBLE_EQ(m.A(6, 2), -P.a * P.kf / P.muf);
  EXPECT_DOUBLE_EQ(m.A(6, 4), -(P.kf + P.ktf) / P.muf);
  EXPECT_DOUBLE_EQ(m.A(6, 6), -P.cf / P.muf);
  EXPECT_DOUBLE_EQ(m.B(6, 0), -1.0 / P.muf);
  // rear unsprung mass
  EXPECT_DOUBLE_EQ(m.A(7, 2), P.b * P.kr / P.mur);
  EXPECT_DOUBLE_EQ(m.A(7, 5), -(P.kr + P.ktr) / P.mur);
  EXPECT_DOUBLE_EQ(m.B(7, 1), -1.0 / P.mur);
  EXPECT_DOUBLE_EQ(m.B(1, 0), 1.0 / P.ms);
  // kinematic rows
  EXPECT_DOUBLE_EQ(m.A(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(m.A(2, 3), 1.0);
  EXPECT_DOUBLE_EQ(m.A(4, 6), 1.0);
  EXPECT_DOUBLE_EQ(m.A(5, 7), 1.0);
  // outputs
  EXPECT_DOUBLE_EQ(m.C1(2, 2), -P.a);
  EXPECT_DOUBLE_EQ(m.C1(3, 2), P.b);
  EXPECT_DOUBLE_EQ(m.C1(2, 4), -1.0);
  EXPECT_DOUBLE_EQ(m.C1(3, 5), -1.0);
  EXPECT_TRUE(m.C2.row(0).isApprox(m.A.row(1)));
  EXPECT_TRUE(m.C2.row(1).isApprox(m.A.row(3)));
  EXPECT_DOUBLE_EQ(m.D2(4, 0), 1.0);
  EXPECT_DOUBLE_EQ(m.D2(5, 1), 1.0);
  EXPECT_DOUBLE_EQ(m.D2(1, 0), -P.a / P.Iy);
}

TEST(HalfCarModel, PassiveSuspensionIsStable) {
  const HalfCarModel m = build_halfcar_model(P);
  EXPECT_LT(spectral_abscissa(m.A), -0.5);
}

TEST(HalfCarModel, StaticEquilibriumUnderConstantRoadOffset) {
  const HalfCarModel m = build_halfcar_model(P);
  // A constant road offset lifts the whole car: zero deflection, zero tyre load, zs = offset.
  Vector d(2);
  d << 0.05, 0.05;
  const Vector x = static_equilibrium(m, Vector::Zero(2), d);
  EXPECT_NEAR(x(0), 0.05, 1e-12);
  EXPECT_NEAR(x(2), 0.0, 1e-12);
  EXPECT_NEAR((m.C1 * x)(2), 0.0, 1e-12);
  EXPECT_NEAR((m.Ct * x + m.Dt * d)(0), 0.0, 1e-9);
}

TEST(HalfCarModel, StaticEquilibriumUnderConstantActuatorForce) {
  const HalfCarModel m = build_halfcar_model(P);
  // Constant forces uf, ur pushing body and wheel apart: the body's moment balance about the CG
  // gives the spring forces; each wheel carries its own force through the tyre.
  const double uf = 500.0, ur = 300.0;
  Vector u(2);
  u << uf, ur;
  const Vector x = static_equilibrium(m, u, Vector::Zero(2));
  const Vector y = m.C1 * x;
  // Body: kf defl_f = uf and kr defl_r = ur (suspension force balances the actuator on each side,
  // since the tyres take no net actuator force at equilibrium: muf zuf'' = 0 => ktf zuf = -Ff + ...).
  EXPECT_NEAR(y(2), uf / P.kf, 1e-12);
  EXPECT_NEAR(y(3), ur / P.kr, 1e-12);
  EXPECT_NEAR(x(4), 0.0, 1e-12);  // wheels stay on the ground, tyres unloaded
  EXPECT_NEAR(x(5), 0.0, 1e-12);
}

TEST(AugmentedFaultModel, Structure) {
  const HalfCarModel m = build_halfcar_model(P);
  const Matrix M = 50.0 * Matrix::Identity(2, 2);
  const AugmentedFaultModel g = build_augmented_fault_model(m, M);
  EXPECT_TRUE(g.Aef.topLeftCorner(8, 8).isApprox(m.A));
  EXPECT_TRUE(g.Aef.topRightCorner(8, 2).isApprox(m.B * 50.0));
  EXPECT_TRUE(g.Aef.bottomRows(2).isZero());
  EXPECT_TRUE(g.Bef.bottomRows(2).isZero());
  EXPECT_TRUE(g.Fe.bottomRightCorner(2, 2).isIdentity());
  EXPECT_TRUE(g.Fe.topLeftCorner(8, 2).isApprox(m.Bd));
  EXPECT_TRUE(g.Cef.rightCols(2).isIdentity());
  EXPECT_TRUE(g.Cef.leftCols(8).isZero());
  EXPECT_THROW(build_augmented_fault_model(m, Matrix::Identity(3, 3)), std::invalid_argument);
}
