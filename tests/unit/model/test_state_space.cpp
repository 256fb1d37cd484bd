// State-space basics (aftc/model/state_space.hpp): frequency responses of systems with known
// transfer functions, eigenvalues and the spectral abscissa, dimension checks.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

#include "aftc/model/state_space.hpp"

using namespace aftc;

namespace {
using cd = std::complex<double>;

StateSpace first_order(double a, double b, double d) {
  // G(s) = b / (s + a) + d
  return StateSpace{Matrix::Constant(1, 1, -a), Matrix::Constant(1, 1, b), Matrix::Constant(1, 1, 1.0),
                    Matrix::Constant(1, 1, d)};
}
}  // namespace

TEST(StateSpace, FrequencyResponseOfAFirstOrderLag) {
  const double a = 4.0, b = 8.0, d = 0.5;
  const StateSpace s = first_order(a, b, d);
  for (double w : {0.0, 0.1, 4.0, 40.0, 1e4}) {
    const cd expected = b / cd(a, w) + d;
    const Eigen::MatrixXcd g = s.frequency_response(w);
    ASSERT_EQ(g.rows(), 1);
    ASSERT_EQ(g.cols(), 1);
    EXPECT_NEAR(std::abs(g(0, 0) - expected), 0.0, 1e-14 * std::abs(expected)) << w;
  }
  // At the corner w = a: |b/(s + a)| = b / (a sqrt 2), phase -45 degrees.
  const cd corner = first_order(a, b, 0.0).frequency_response(a)(0, 0);
  EXPECT_NEAR(std::abs(corner), b / (a * std::sqrt(2.0)), 1e-14);
  EXPECT_NEAR(std::arg(corner), -std::atan(1.0), 1e-14);
}

TEST(StateSpace, FrequencyResponseOfASecondOrderSystemAtResonance) {
  // w0^2 / (s^2 + 2 z w0 s + w0^2) in companion form: at w = w0 it is -j / (2 z).
  const double w0 = 30.0, z = 0.05;
  StateSpace s;
  s.A = Matrix(2, 2);
  s.A << 0.0, 1.0, -w0 * w0, -2 * z * w0;
  s.B = Matrix(2, 1);
  s.B << 0.0, 1.0;
  s.C = Matrix(1, 2);
  s.C << w0 * w0, 0.0;
  s.D = Matrix::Zero(1, 1);
  const cd g = s.frequency_response(w0)(0, 0);
  EXPECT_NEAR(g.real(), 0.0, 1e-12);
  EXPECT_NEAR(g.imag(), -1.0 / (2 * z), 1e-10);
  EXPECT_NEAR(std::abs(s.frequency_response(0.0)(0, 0) - 1.0), 0.0, 1e-14);  // unit DC gain
  // Two decades above: |G| ~ (w0/w)^2.
  EXPECT_NEAR(std::abs(s.frequency_response(100 * w0)(0, 0)), 1e-4, 1e-6);
}

TEST(StateSpace, FrequencyResponseOfAMimoSystemIsEntrywise) {
  // Two decoupled lags and a cross feedthrough: G = [[1/(s+1), 2], [0, 3/(s+2)]].
  StateSpace s;
  s.A = Matrix::Zero(2, 2);
  s.A.diagonal() << -1.0, -2.0;
  s.B = Matrix::Identity(2, 2);
  s.C = Matrix::Zero(2, 2);
  s.C.diagonal() << 1.0, 3.0;
  s.D = Matrix::Zero(2, 2);
  s.D(0, 1) = 2.0;
  const double w = 1.7;
  const Eigen::MatrixXcd g = s.frequency_response(w);
  EXPECT_NEAR(std::abs(g(0, 0) - 1.0 / cd(1.0, w)), 0.0, 1e-14);
  EXPECT_NEAR(std::abs(g(0, 1) - 2.0), 0.0, 1e-14);
  EXPECT_NEAR(std::abs(g(1, 0)), 0.0, 1e-14);
  EXPECT_NEAR(std::abs(g(1, 1) - 3.0 / cd(2.0, w)), 0.0, 1e-14);
  EXPECT_EQ(s.states(), 2);
  EXPECT_EQ(s.inputs(), 2);
  EXPECT_EQ(s.outputs(), 2);
}

TEST(StateSpace, StaticGainWithoutStatesIsItsFeedthrough) {
  StateSpace s{Matrix::Zero(0, 0), Matrix::Zero(0, 2), Matrix::Zero(3, 0), Matrix::Zero(3, 2)};
  s.D << 1, 2, 3, 4, 5, 6;
  EXPECT_NO_THROW(s.check_dimensions("static gain"));
  const Eigen::MatrixXcd g = s.frequency_response(10.0);
  ASSERT_EQ(g.rows(), 3);
  ASSERT_EQ(g.cols(), 2);
  EXPECT_EQ(g.real(), s.D);
  EXPECT_TRUE(g.imag().isZero());
}

TEST(StateSpace, EigenvaluesAndSpectralAbscissa) {
  // Companion matrix of (s + 1)(s + 2)(s + 3) = s^3 + 6 s^2 + 11 s + 6.
  Matrix companion(3, 3);
  companion << 0, 1, 0, 0, 0, 1, -6, -11, -6;
  Eigen::VectorXd re = eigenvalues(companion).real();
  std::sort(re.data(), re.data() + re.size());
  EXPECT_NEAR(re(0), -3.0, 1e-12);
  EXPECT_NEAR(re(1), -2.0, 1e-12);
  EXPECT_NEAR(re(2), -1.0, 1e-12);
  EXPECT_TRUE(eigenvalues(companion).imag().isZero(1e-12));
  EXPECT_NEAR(spectral_abscissa(companion), -1.0, 1e-12);
  // Upper triangular: the diagonal, whatever the coupling.
  Matrix tri(2, 2);
  tri << -1.0, 500.0, 0.0, -3.0;
  EXPECT_DOUBLE_EQ(spectral_abscissa(tri), -1.0);
  // An unstable oscillation 0.5 +- 2j.
  Matrix rot(2, 2);
  rot << 0.5, 2.0, -2.0, 0.5;
  EXPECT_NEAR(spectral_abscissa(rot), 0.5, 1e-14);
  EXPECT_NEAR(std::abs(eigenvalues(rot)(0).imag()), 2.0, 1e-14);
  // No states: nothing can be unstable.
  EXPECT_EQ(spectral_abscissa(Matrix::Zero(0, 0)), -std::numeric_limits<double>::infinity());
}

TEST(StateSpace, CheckDimensionsNamesTheCallerAndTheSizes) {
  const StateSpace good = first_order(1.0, 1.0, 0.0);
  EXPECT_NO_THROW(good.check_dimensions("good"));
  auto expect_bad = [](const StateSpace& s, const std::string& sizes) {
    try {
      s.check_dimensions("my system");
      FAIL() << sizes;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("my system: inconsistent state-space dimensions", 0), 0u) << what;
      EXPECT_NE(what.find(sizes), std::string::npos) << what;
    }
  };
  StateSpace s = good;
  s.A = Matrix::Zero(1, 2);  // not square
  expect_bad(s, "(A 1x2, B 1x1, C 1x1, D 1x1)");
  s = good;
  s.B = Matrix::Zero(2, 1);  // B rows != states
  expect_bad(s, "B 2x1");
  s = good;
  s.C = Matrix::Zero(1, 3);  // C columns != states
  expect_bad(s, "C 1x3");
  s = good;
  s.D = Matrix::Zero(2, 1);  // D rows != outputs
  expect_bad(s, "D 2x1");
  s = good;
  s.D = Matrix::Zero(1, 2);  // D columns != inputs
  expect_bad(s, "D 1x2");
}
