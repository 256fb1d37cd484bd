// Exact ZOH discretization against the analytic scalar case and a fine integration of the
// synthesized controller and observer.
#include <gtest/gtest.h>

#include <cmath>

#include "aftc/model/discretize.hpp"
#include "aftc/design/observer_synthesis.hpp"
#include "../design_fixture.hpp"

using namespace aftc;

namespace {
/// Integrates x' = A x + B u (u held) over T with n classical RK4 steps.
Vector rk4(const StateSpace& s, Vector x, const Vector& u, double T, int n) {
  const double h = T / n;
  auto f = [&](const Vector& v) -> Vector { return s.A * v + s.B * u; };
  for (int i = 0; i < n; ++i) {
    const Vector k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}
}  // namespace

TEST(Discretize, ScalarAnalytic) {
  const double a = 3.0, b = 2.0, T = 0.01;
  StateSpace s{Matrix::Constant(1, 1, -a), Matrix::Constant(1, 1, b), Matrix::Identity(1, 1), Matrix::Zero(1, 1)};
  const DiscreteStateSpace d = discretize_zoh(s, T);
  EXPECT_NEAR(d.Ad(0, 0), std::exp(-a * T), 1e-15);
  EXPECT_NEAR(d.Bd(0, 0), b * (1 - std::exp(-a * T)) / a, 1e-15);
  EXPECT_THROW(discretize_zoh(s, 0.0), std::invalid_argument);
  EXPECT_THROW(discretize_zoh(s, std::nan("")), std::invalid_argument);
}

TEST(Discretize, ControllerAgainstFineIntegration) {
  const DesignResult& d = test::paper_design();
  const StateSpace k = d.K.as_state_space();
  const double T = 1e-3;
  const DiscreteStateSpace kd = discretize_zoh(k, T);
  Vector x = Vector::Zero(12), xd = Vector::Zero(12);
  for (int step = 0; step < 20; ++step) {
    Vector y(4);
    y << std::sin(0.3 * step), 0.1 * std::cos(0.2 * step), 0.01, -0.02 * step;
    x = rk4(k, x, y, T, 200);
    xd = kd.Ad * xd + kd.Bd * y;
  }
  EXPECT_LT((x - xd).norm(), 1e-8 * std::max(1.0, x.norm()));
}

TEST(Discretize, StiffObserverAgainstFineIntegration) {
  // The observer has poles near 8e3 rad/s: explicit integration at 1 kHz would diverge, the
  // exact discretization must match a fine (1 us) integration.
  const DesignResult& d = test::paper_design();
  const AugmentedFaultModel aug = build_augmented_fault_model(build_halfcar_model(d.config.vehicle), d.M);
  const StateSpace o = observer_state_space(aug, d.L);
  const double T = 1e-3;
  const DiscreteStateSpace od = discretize_zoh(o, T);
  EXPECT_LT(eigenvalues(od.Ad).cwiseAbs().maxCoeff(), 1.0);
  Vector x = Vector::Zero(10), xd = Vector::Zero(10);
  for (int step = 0; step < 5; ++step) {
    Vector in(6);
    in << 100.0, -50.0, 0.01 * step, 0.002, 0.003, -0.001 * step;
    x = rk4(o, x, in, T, 4000);
    xd = od.Ad * xd + od.Bd * in;
  }
  EXPECT_LT((x - xd).norm(), 1e-6 * std::max(1.0, x.norm()));
}
