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

namespace {
struct Decay {
  double rate = 3.0;
  int rhs_calls = 0;
  int jac_calls = 0;
};

// x' = -rate x, rate from the user pointer.
int decay(double, const double* x, double* dx, void* user) noexcept {
  auto* d = static_cast<Decay*>(user);
  ++d->rhs_calls;
  dx[0] = -d->rate * x[0];
  return 0;
}
int decay_jacobian(double, const double*, double* J, void* user) noexcept {
  auto* d = static_cast<Decay*>(user);
  ++d->jac_calls;
  J[0] = -d->rate;
  return 0;
}
int failing(double t, const double* x, double* dx, void*) noexcept {
  dx[0] = -x[0];
  return t > 0.5 ? -1 : 0;  // unrecoverable from t = 0.5 on
}
}  // namespace

TEST(OdeIntegrator, ExponentialDecayMatchesTheExactSolution) {
  for (bool with_jacobian : {false, true}) {
    Decay d;
    OdeTolerances tol;
    tol.relative = 1e-10;
    tol.absolute = 1e-14;
    OdeIntegrator ode(1, &decay, with_jacobian ? &decay_jacobian : nullptr, &d, tol);
    EXPECT_EQ(ode.size(), 1);
    double x[1] = {2.0};
    ASSERT_EQ(ode.reset(0.0, x), 0);
    for (double t : {0.01, 0.1, 0.5, 1.0, 3.0}) {
      ASSERT_EQ(ode.advance(t, x), 0);
      EXPECT_DOUBLE_EQ(ode.time(), t);  // exactly at the stop time
      const double exact = 2.0 * std::exp(-3.0 * t);
      EXPECT_NEAR(x[0], exact, 1e-8 * exact + 1e-13) << t << (with_jacobian ? " with" : " without") << " Jacobian";
    }
    EXPECT_GT(d.rhs_calls, 0);
    EXPECT_EQ(d.jac_calls > 0, with_jacobian);  // the Jacobian is used when given
    EXPECT_GT(ode.total_steps(), 0);
  }
  // The default tolerances (the plant's, rtol 1e-6) keep the global error within 1e-4 here.
  Decay d;
  OdeIntegrator ode(1, &decay, nullptr, &d, OdeTolerances{});
  double x[1] = {1.0};
  ASSERT_EQ(ode.reset(0.0, x), 0);
  ASSERT_EQ(ode.advance(1.0, x), 0);
  EXPECT_NEAR(x[0], std::exp(-3.0), 1e-4 * std::exp(-3.0));
}

TEST(OdeIntegrator, ResetRestartsAndAdvancingBackwardsIsANoOp) {
  Decay d;
  d.rate = 0.5;
  OdeTolerances tol;
  tol.relative = 1e-10;
  tol.absolute = 1e-14;
  OdeIntegrator ode(1, &decay, &decay_jacobian, &d, tol);
  double x[1] = {1.0};
  ASSERT_EQ(ode.reset(0.0, x), 0);
  ASSERT_EQ(ode.advance(2.0, x), 0);
  // Not forward: the state and the time stay, nothing is integrated.
  const int calls = d.rhs_calls;
  double y[1] = {-99.0};
  EXPECT_EQ(ode.advance(2.0, y), 0);
  EXPECT_EQ(y[0], x[0]);
  EXPECT_EQ(ode.advance(1.0, y), 0);
  EXPECT_EQ(y[0], x[0]);
  EXPECT_EQ(ode.time(), 2.0);
  EXPECT_EQ(d.rhs_calls, calls);
  // A restart from another state and time (a discontinuity): the new initial value problem.
  x[0] = 5.0;
  ASSERT_EQ(ode.reset(10.0, x), 0);
  EXPECT_EQ(ode.time(), 10.0);
  ASSERT_EQ(ode.advance(12.0, x), 0);
  EXPECT_NEAR(x[0], 5.0 * std::exp(-0.5 * 2.0), 1e-8);
}

TEST(OdeIntegrator, FailuresReturnCvodesNegativeFlag) {
  // A right-hand side that fails: a negative flag, the last good time kept.
  OdeIntegrator ode(1, &failing, nullptr, nullptr, OdeTolerances{});
  double x[1] = {1.0};
  ASSERT_EQ(ode.reset(0.0, x), 0);
  ASSERT_EQ(ode.advance(0.4, x), 0);
  const double before = x[0];
  EXPECT_LT(ode.advance(1.0, x), 0);
  EXPECT_EQ(ode.time(), 0.4);
  EXPECT_EQ(x[0], before);  // x is only written on success
  // Too few steps allowed for the interval: a negative flag too.
  Decay d;
  OdeTolerances few;
  few.relative = 1e-12;
  few.absolute = 1e-16;
  few.max_steps_per_call = 3;
  OdeIntegrator short_of_steps(1, &decay, nullptr, &d, few);
  double y[1] = {1.0};
  ASSERT_EQ(short_of_steps.reset(0.0, y), 0);
  EXPECT_LT(short_of_steps.advance(100.0, y), 0);
}

TEST(OdeIntegrator, RejectsInvalidSetups) {
  OdeTolerances tol;
  EXPECT_THROW(OdeIntegrator(-1, &decay, nullptr, nullptr, tol), std::invalid_argument);
  EXPECT_THROW(OdeIntegrator(1, nullptr, nullptr, nullptr, tol), std::invalid_argument);
  OdeTolerances bad = tol;
  bad.relative = 0;
  EXPECT_THROW(OdeIntegrator(1, &decay, nullptr, nullptr, bad), std::invalid_argument);
  bad = tol;
  bad.absolute = -1e-9;
  EXPECT_THROW(OdeIntegrator(1, &decay, nullptr, nullptr, bad), std::invalid_argument);
  bad = tol;
  bad.relative = std::nan("");
  EXPECT_THROW(OdeIntegrator(1, &decay, nullptr, nullptr, bad), std::invalid_argument);
}

// After a failed advance() the wrapper keeps time() at the last good time, but CVODE has
// already overwritten the state vector with the solution at its last successful internal step
// (here ~0.43 s): a following advance(t1 <= time()) then hands out that later state as x(time()),
// and the next forward advance() continues from it. PlantCore is not affected (it resets the
// integrator from its own state at every step); a direct user that does not reset() after a
// failure is. Enable when a failed advance() leaves the state at time().
TEST(OdeIntegrator, AfterAFailureTheStateStaysAtTheLastGoodTime) {
  OdeIntegrator ode(1, &failing, nullptr, nullptr, OdeTolerances{});
  double x[1] = {1.0};
  ASSERT_EQ(ode.reset(0.0, x), 0);
  ASSERT_EQ(ode.advance(0.4, x), 0);
  const double at_last_good_time = x[0];
  ASSERT_LT(ode.advance(1.0, x), 0);
  ASSERT_EQ(ode.time(), 0.4);
  double y[1] = {0.0};
  ASSERT_EQ(ode.advance(0.4, y), 0);  // not forward: the current state
  EXPECT_EQ(y[0], at_last_good_time);
}
