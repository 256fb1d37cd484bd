// CVODE wrapper: integration against analytic solutions.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "aftc/runtime/ode_integrator.hpp"

using namespace aftc;

namespace {
// Damped oscillator x'' + 2 z w x' + w^2 x = 0 with x(0) = 1, x'(0) = 0.
int oscillator(double, const double* x, double* dx, void*) noexcept {
  const double w = 10.0, z = 0.1;
  dx[0] = x[1];
  dx[1] = -w * w * x[0] - 2 * z * w * x[1];
  return 0;
}
}  // namespace

TEST(OdeIntegrator, DampedOscillatorAnalytic) {
  OdeTolerances tol;
  tol.relative = 1e-11;
  tol.absolute = 1e-14;
  OdeIntegrator ode(2, &oscillator, nullptr, nullptr, tol);
  double x[2] = {1.0, 0.0};
  ASSERT_EQ(ode.reset(0.0, x), 0);
  const double w = 10.0, z = 0.1, wd = w * std::sqrt(1 - z * z);
  for (double t : {0.1, 0.5, 1.0, 2.0}) {
    ASSERT_EQ(ode.advance(t, x), 0);
    const double exact = std::exp(-z * w * t) * (std::cos(wd * t) + z * w / wd * std::sin(wd * t));
    EXPECT_NEAR(x[0], exact, 1e-8) << t;
  }
  EXPECT_THROW(OdeIntegrator(0, &oscillator, nullptr, nullptr, tol), std::invalid_argument);
}
