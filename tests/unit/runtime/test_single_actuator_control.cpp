// The single-actuator controllers at run time: sampled exactly as Controller I, stepped every
// sample with the other actuator's stuck force as input, and faded in and out by the
// reconfiguration while the other actuator is stuck (and only if the design has them).
#include <gtest/gtest.h>

#include <cmath>

#include "../design_fixture.hpp"
#include "aftc/model/sampled_gains.hpp"
#include "aftc/runtime/controller_core.hpp"
#include "aftc/runtime/single_actuator_control.hpp"

using namespace aftc;

namespace {
constexpr double kRate = 1000.0;

IsolationState of(IsolatedKind k) {
  IsolationState s;
  s.kind = k;
  if (k == IsolatedKind::Stuck) s.stuck_force_n = 88;
  return s;
}
}  // namespace

TEST(SingleActuatorControl, StepsTheSampledControllerWithTheStuckForceInFaultUnits) {
  const DesignResult& d = test::paper_design();
  SingleActuatorControl control(d, kRate);
  ASSERT_TRUE(control.available(0));
  ASSERT_TRUE(control.available(1));
  const DiscreteStateSpace front = sampled_controller(d.single_actuator[0], kRate);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(12);
  const std::array<double, 2> stuck{0.0, 88.0};  // rear stuck at 88 N
  for (int k = 0; k < 50; ++k) {
    const std::array<double, 4> y{0.01 * std::sin(0.1 * k), 0.002 * k, 1e-3, -2e-3};
    std::array<double, 2> u{};
    control.step(y, stuck, u);
    Eigen::VectorXd in(5);
    in << y[0], y[1], y[2], y[3], 88.0 / d.M(1, 1);
    const double expected = (front.C * x + front.D * in)(0, 0);
    x = (front.Ad * x + front.Bd * in).eval();
    EXPECT_NEAR(u[0], expected, 1e-9 * (1 + std::abs(expected))) << "sample " << k;
  }
  control.reset();
  std::array<double, 2> u{};
  control.step({0, 0, 0, 0}, {0, 0}, u);
  EXPECT_EQ(u[0], 0.0);  // zero state, zero input
}

TEST(SingleActuatorControl, AbsentControllersGiveNothing) {
  LoopGains g = test::paper_design();
  g.single_actuator[1] = Controller{};
  SingleActuatorControl control(g, kRate);
  EXPECT_TRUE(control.available(0));
  EXPECT_FALSE(control.available(1));
  std::array<double, 2> u{1, 1};
  control.step({0.1, 0.1, 0.01, 0.01}, {0, 0}, u);
  EXPECT_EQ(u[1], 0.0);
  g.single_actuator[0].Bc = Matrix::Zero(12, 4);
  EXPECT_THROW(SingleActuatorControl(g, kRate), std::invalid_argument);
}

TEST(SingleActuatorControl, TakeoverFadesInWhileTheOtherIsStuckAndOutAfter) {
  IsolationConfig c;
  c.return_fade_s = 0.01;  // 10 samples
  Reconfiguration r(c, kRate);
  r.enable_takeover(0, true);
  r.enable_takeover(1, true);
  for (int k = 1; k <= 12; ++k) {
    r.update(of(IsolatedKind::None), of(IsolatedKind::Stuck), {0, 0}, {0, 0});
    EXPECT_NEAR(r.takeover(0), std::min(1.0, 0.1 * k), 1e-12);
    EXPECT_EQ(r.takeover(1), 0.0);  // the stuck one is not taken over
  }
  for (int k = 1; k <= 12; ++k) {
    r.update(of(IsolatedKind::None), of(IsolatedKind::None), {0, 0}, {0, 0});
    EXPECT_NEAR(r.takeover(0), std::max(0.0, 1.0 - 0.1 * k), 1e-12);
  }
  Reconfiguration without(c, kRate);  // no single-actuator controller: no takeover
  without.update(of(IsolatedKind::None), of(IsolatedKind::Stuck), {0, 0}, {0, 0});
  EXPECT_EQ(without.takeover(0), 0.0);
}
