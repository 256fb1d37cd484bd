// The gains types of the cores (aftc/model/gains.hpp): the zero controller and the controller
// as a state-space system.
#include <gtest/gtest.h>

#include <complex>

#include "aftc/model/gains.hpp"

using namespace aftc;

TEST(Gains, ZeroControllerHasTheRequestedShape) {
  const Controller k = Controller::zeros(12, 4, 2);
  EXPECT_EQ(k.Ac.rows(), 12);
  EXPECT_EQ(k.Ac.cols(), 12);
  EXPECT_EQ(k.Bc.rows(), 12);
  EXPECT_EQ(k.Bc.cols(), 4);
  EXPECT_EQ(k.Cc.rows(), 2);
  EXPECT_EQ(k.Cc.cols(), 12);
  EXPECT_EQ(k.Dc.rows(), 2);
  EXPECT_EQ(k.Dc.cols(), 4);
  EXPECT_TRUE(k.Ac.isZero() && k.Bc.isZero() && k.Cc.isZero() && k.Dc.isZero());
  EXPECT_NO_THROW(k.as_state_space().check_dimensions("zero controller"));
}

TEST(Gains, ControllerAsStateSpaceKeepsItsMatrices) {
  // xc' = -2 xc + y, u = 3 xc + 0.5 y: K(s) = 3 / (s + 2) + 0.5.
  Controller k{Matrix::Constant(1, 1, -2.0), Matrix::Constant(1, 1, 1.0), Matrix::Constant(1, 1, 3.0),
               Matrix::Constant(1, 1, 0.5)};
  const StateSpace s = k.as_state_space();
  EXPECT_EQ(s.A, k.Ac);
  EXPECT_EQ(s.B, k.Bc);
  EXPECT_EQ(s.C, k.Cc);
  EXPECT_EQ(s.D, k.Dc);
  const std::complex<double> g = s.frequency_response(2.0)(0, 0);
  const std::complex<double> expected = 3.0 / std::complex<double>(2.0, 2.0) + 0.5;
  EXPECT_NEAR(std::abs(g - expected), 0.0, 1e-15);
}
